/* ema_case_results.c - FFT-peak harmonics and RMS of a finished case
 * (ema_case_results.h). */
#include "ema_case_results.h"
#include "ema_error.h"

#include <math.h>
#include <string.h>

static size_t first_sample(const ema_case *c, double t_start)
{
	size_t k = 0;

	while (k < c->ns && c->t[k] < t_start)
		k++;
	return k;
}

double ema_fft_delta(const ema_case *c, const ema_fft_opts *o)
{
	size_t n = c->ns - first_sample(c, o->t_start);
	double df = n ? c->p.sample_rate / (double)n : INFINITY;

	/* at least half a bin (and a hair), so that some bin always qualifies */
	return fmax(o->delta, 0.5 * df * (1.0 + 1e-9));
}

int ema_case_fft(const ema_case *c, const ema_fft_opts *o,
		 double P[EMA_NDOF][EMA_NHARM], double f[EMA_NDOF][EMA_NHARM])
{
	size_t k0 = first_sample(c, o->t_start), n = c->ns - k0;
	ema_spec *s = NULL;
	int rc;

	if (c->ns < 2 || n < 2)
		return EMA_ERROR(EMA_ECONFIG, "fewer than two samples after t = %g s: "
				 "no spectrum (raise simulation.t_end above "
				 "simulation.t_settle)", o->t_start);
	if ((rc = ema_spec_alloc(&s, n, o->window, EMA_SPEC_FFT_AUTO)))
		return rc;
	for (int ch = 0; ch < EMA_NDOF && !rc; ch++) {
		double ff[EMA_NHARM];
		rc = ema_spec_harmonics(s, c->a + 8 * k0 + ch, 8, c->p.sample_rate,
					c->d.f_b, ema_fft_delta(c, o), EMA_NHARM, P[ch], ff);
		if (f)
			memcpy(f[ch], ff, sizeof ff);
	}
	ema_spec_free(s);
	return rc;
}

void ema_case_rms(const ema_case *c, double t_start, double rms[EMA_NDOF])
{
	size_t k0 = first_sample(c, t_start);

	if (k0 >= c->ns)
		k0 = 0;
	for (int ch = 0; ch < EMA_NDOF; ch++) {
		double s = 0.0;
		for (size_t k = k0; k < c->ns; k++)
			s += c->a[8 * k + ch] * c->a[8 * k + ch];
		rms[ch] = c->ns > k0 ? sqrt(s / (double)(c->ns - k0)) : 0.0;
	}
}

void ema_case_results_compute(const ema_case *c, const ema_fft_opts *o,
			      ema_case_results *r)
{
	memset(r, 0, sizeof *r);
	r->fft = *o;
	ema_case_rms(c, o->t_start, r->rms);
	r->rms_t_start = first_sample(c, o->t_start) < c->ns ? o->t_start :
			 c->ns ? c->t[0] : 0.0;	/* the window ema_case_rms used */
	if (c->harm_ok && c->ns) {
		/* too few samples after t_start: run.json has no FFT peaks */
		r->fft_ok = ema_case_fft(c, o, r->fft_P, NULL) == EMA_OK;
		if (r->fft_ok)
			r->delta_used = ema_fft_delta(c, o);
		else
			ema_error_clear();
	}
}
