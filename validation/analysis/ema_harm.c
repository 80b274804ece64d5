/* ema_harm.c - exact steady-state harmonics by Gauss-Legendre quadrature of
 * the Fourier integrals over whole periods.  Method: ema_harm.h; spec §10.
 */
#include "ema_harm.h"
#include "ema_error.h"
#include "ema_sum.h"

#include <float.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_integration.h>
#include <gsl/gsl_math.h>

struct ema_harm {
	size_t nchan;
	int nharm, K, nodes;
	double f_b, t_a, t_e, T;	/* T = K T_b */
	double *xg, *wg;	/* nodes and weights on [-1, 1] */
	double *val;		/* nchan channel values */
	double *part;		/* one interval's sums, 2 nchan (nharm+1) */
	double *sum, *comp;	/* Neumaier accumulators, same size */
	double covered, covered_c;
};

int ema_harm_window(double t_settle, double t_end, double T_b, int *K,
		    double *t_a, double *t_e)
{
	double span = t_end - t_settle, q;

	if (!(T_b > 0) || !isfinite(T_b) || !isfinite(t_settle) ||
	    !isfinite(t_end))
		return EMA_ERROR(EMA_ECONFIG,
				 "harmonic window: T_b = %g s must be positive "
				 "and t_settle, t_end finite", T_b);
	if (!(span > 0))
		return EMA_ERROR(EMA_ECONFIG,
				 "harmonic window: t_end = %g s must exceed "
				 "t_settle = %g s", t_end, t_settle);
	q = span / T_b;
	q = floor(q + 8 * DBL_EPSILON * fmax(q, 1.0));
	if (q < 1)
		return EMA_ERROR(EMA_ECONFIG,
				 "harmonic window: t_end - t_settle = %g s is "
				 "shorter than one period T_b = %g s", span, T_b);
	if (q > INT_MAX)
		return EMA_ERROR(EMA_ECONFIG,
				 "harmonic window: %g periods is too many", q);
	*K = (int)q;
	*t_a = t_settle;
	*t_e = fmin(t_settle + q * T_b, t_end);
	return EMA_OK;
}

void ema_harm_free(ema_harm *h)
{
	if (!h)
		return;
	free(h->xg);
	free(h->wg);
	free(h->val);
	free(h->part);
	free(h->sum);
	free(h->comp);
	free(h);
}

void ema_harm_reset(ema_harm *h)
{
	size_t sz = 2 * h->nchan * (size_t)(h->nharm + 1);

	memset(h->sum, 0, sz * sizeof *h->sum);
	memset(h->comp, 0, sz * sizeof *h->comp);
	h->covered = h->covered_c = 0;
}

int ema_harm_alloc(ema_harm **out, size_t nchan, int nharm, double f_b,
		   double t_a, int K, int nodes)
{
	ema_harm *h;
	gsl_integration_glfixed_table *tab;
	size_t sz, i;

	*out = NULL;
	if (nodes == 0)
		nodes = EMA_HARM_NODES;
	if (nchan == 0 || nharm < 1 || !(f_b > 0) || !isfinite(f_b) ||
	    K < 1 || nodes < 1 || nodes > 64 || !isfinite(t_a))
		return EMA_ERROR(EMA_ECONFIG,
				 "exact harmonics need channels >= 1 (%zu), "
				 "harmonics >= 1 (%d), f_b > 0 (%g Hz), K >= 1 "
				 "(%d), 1 <= nodes <= 64 (%d)", nchan, nharm,
				 f_b, K, nodes);
	h = calloc(1, sizeof *h);
	if (!h)
		return EMA_ERROR(EMA_ENOMEM, "no memory for harmonics");
	h->nchan = nchan;
	h->nharm = nharm;
	h->K = K;
	h->nodes = nodes;
	h->f_b = f_b;
	h->t_a = t_a;
	h->T = K / f_b;
	h->t_e = t_a + h->T;
	sz = 2 * nchan * (size_t)(nharm + 1);
	h->xg = malloc((size_t)nodes * sizeof *h->xg);
	h->wg = malloc((size_t)nodes * sizeof *h->wg);
	h->val = malloc(nchan * sizeof *h->val);
	h->part = malloc(sz * sizeof *h->part);
	h->sum = malloc(sz * sizeof *h->sum);
	h->comp = malloc(sz * sizeof *h->comp);
	tab = gsl_integration_glfixed_table_alloc((size_t)nodes);
	if (!h->xg || !h->wg || !h->val || !h->part || !h->sum || !h->comp ||
	    !tab) {
		if (tab)
			gsl_integration_glfixed_table_free(tab);
		ema_harm_free(h);
		return EMA_ERROR(EMA_ENOMEM, "no memory for harmonics");
	}
	for (i = 0; i < (size_t)nodes; i++)
		gsl_integration_glfixed_point(-1, 1, i, &h->xg[i], &h->wg[i],
					      tab);
	gsl_integration_glfixed_table_free(tab);
	ema_harm_reset(h);
	*out = h;
	return EMA_OK;
}

void ema_harm_get_window(const ema_harm *h, double *t_a, double *t_e)
{
	*t_a = h->t_a;
	*t_e = h->t_e;
}

int ema_harm_add(ema_harm *h, double t0, double t1,
		 int (*eval)(void *ctx, double t, double *out), void *ctx)
{
	double a, b, mid, half;
	size_t c, sz = 2 * h->nchan * (size_t)(h->nharm + 1);
	int i, k, H = h->nharm;

	if (!isfinite(t0) || !isfinite(t1) || t1 < t0)
		return EMA_ERROR(EMA_ECONFIG,
				 "harmonics: interval [%.17g, %.17g] is not "
				 "an ordered finite interval", t0, t1);
	a = fmax(t0, h->t_a);
	b = fmin(t1, h->t_e);
	if (!(b > a))
		return EMA_OK;		/* outside the window: no work */
	mid = 0.5 * (a + b);
	half = 0.5 * (b - a);
	memset(h->part, 0, sz * sizeof *h->part);
	for (i = 0; i < h->nodes; i++) {
		double t = mid + half * h->xg[i], wt = half * h->wg[i];
		double u = (t - h->t_a) * h->f_b;
		int rc = eval(ctx, t, h->val);
		if (rc)
			return rc;
		for (c = 0; c < h->nchan; c++)
			if (!isfinite(h->val[c]))
				return EMA_ERROR(EMA_EINPUT,
						 "harmonics: channel %zu is not "
						 "finite at t = %.17g s", c, t);
		for (k = 0; k <= H; k++) {
			/* exp(-2 pi i k u), the phase reduced to whole cycles */
			double v = k * u, ang = 2 * M_PI * (v - nearbyint(v));
			double cr = cos(ang) * wt, ci = -sin(ang) * wt;
			for (c = 0; c < h->nchan; c++) {
				double *p = h->part + 2 * (c * (size_t)(H + 1) + (size_t)k);
				p[0] += h->val[c] * cr;
				p[1] += h->val[c] * ci;
			}
		}
	}
	for (c = 0; c < sz; c++)
		ema_neumaier(&h->sum[c], &h->comp[c], h->part[c]);
	ema_neumaier(&h->covered, &h->covered_c, b - a);
	return EMA_OK;
}

double ema_harm_covered(const ema_harm *h)
{
	return h->covered + h->covered_c;
}

int ema_harm_check(const ema_harm *h)
{
	double cov = ema_harm_covered(h);
	double tol = 64 * DBL_EPSILON * (fabs(h->t_e) + fabs(h->t_a));

	if (fabs(cov - h->T) > tol)
		return EMA_ERROR(EMA_ECONFIG,
				 "harmonics: the intervals covered %.17g s of "
				 "the window [%.17g, %.17g] s (%.17g s)", cov,
				 h->t_a, h->t_e, h->T);
	return EMA_OK;
}

int ema_harm_coeff(const ema_harm *h, size_t chan, int harm, double *re,
		   double *im)
{
	size_t idx;
	double scale;

	if (chan >= h->nchan || harm < 0 || harm > h->nharm)
		return EMA_ERROR(EMA_ECONFIG,
				 "harmonics: channel %zu / harmonic %d out of "
				 "range (%zu channels, harmonics 0..%d)", chan,
				 harm, h->nchan, h->nharm);
	idx = 2 * (chan * (size_t)(h->nharm + 1) + (size_t)harm);
	scale = (harm == 0 ? 1.0 : 2.0) / h->T;
	*re = scale * (h->sum[idx] + h->comp[idx]);
	*im = scale * (h->sum[idx + 1] + h->comp[idx + 1]);
	return EMA_OK;
}

int ema_harm_amplitude(const ema_harm *h, size_t chan, int harm,
		       double *amp, double *phase)
{
	double re, im;
	int rc = ema_harm_coeff(h, chan, harm, &re, &im);

	if (rc)
		return rc;
	*amp = hypot(re, im);
	if (phase)
		*phase = atan2(im, re);
	return EMA_OK;
}
