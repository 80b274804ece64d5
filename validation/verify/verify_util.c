/* verify_util.c - what the sections of the verification report share
 * (verify_internal.h): checks, JSON numbers, the least-squares slope
 * (gsl_fit_linear), the median (gsl_stats_median), log-log figures and
 * the case runner. */
#include "verify_internal.h"

#include "ema_error.h"
#include "ema_plot.h"

#include <gsl/gsl_fit.h>
#include <gsl/gsl_statistics_double.h>

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

double ema_vf_now(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void ema_vf_say(vctx *v, const char *what)
{
	if (v->o->progress)
		v->o->progress(v->o->ctx, what);
}

void ema_vf_check(vctx *v, const char *name, int pass, const char *fmt, ...)
{
	char buf[512];
	va_list ap;

	va_start(ap, fmt);
	vsnprintf(buf, sizeof buf, fmt, ap);
	va_end(ap);
	v->s->checks++;
	if (!pass && v->s->failed++ == 0)
		snprintf(v->s->first_failure, sizeof v->s->first_failure, "%s: %s", name, buf);
	json_array_append_new(v->checks, json_pack("{s:s,s:b,s:s}", "name", name, "pass", pass,
						   "detail", buf));
}

json_t *ema_vf_jarr(const double *x, int n)
{
	json_t *a = json_array();
	for (int i = 0; i < n; i++)
		json_array_append_new(a, ema_json_finite(x[i]));
	return a;
}

double ema_vf_slope(const double *x, const double *y, int n)
{
	double a[64], b[64], c0, c1, c00, c01, c11, ss;
	size_t m = 0;

	for (int i = 0; i < n && m < 64; i++)
		if (x[i] > 0 && y[i] > EFLOOR) {
			a[m] = log10(x[i]);
			b[m++] = log10(y[i]);
		}
	if (m < 2 || gsl_fit_linear(a, 1, b, 1, m, &c0, &c1, &c00, &c01, &c11, &ss))
		return NAN;
	return c1;
}

void ema_vf_plot_loglog(vctx *v, const char *name, const char *title, const char *xl,
			const char *yl, int nser, const char *const *labels,
			const double *x, const double *y, const int *n, int stride)
{
	ema_plot *f;

	if (ema_plot_create(&f, title, xl, yl, 0, 0))
		return;
	ema_plot_set_log(f, 0, 1, 1);
	for (int i = 0; i < nser; i++)
		ema_plot_add_series(f, 0, labels[i], x + i * stride, y + i * stride,
				    (size_t)n[i], EMA_PLOT_LINESPOINTS);
	if (ema_plot_write(f, v->figdir, name))
		ema_error_clear();	/* figure missing: the .dat/.gp remain */
	ema_plot_free(f);
}

int ema_vf_run_case(const ema_params *p0, const char *method, double rtol, int fault,
		    double t_end, int max_periods, int samples, double jitter, unsigned long seed,
		    ema_case *c)
{
	ema_params p = *p0;
	ema_case_opts o = { 0 };
	int rc;

	snprintf(p.method, sizeof p.method, "%s", method);
	p.rtol = rtol;
	p.fault = fault ? EMA_FAULT_SPALL : EMA_FAULT_NONE;
	p.t_end = t_end;
	o.t_end = t_end;
	o.keep_samples = samples;
	o.harmonics = 1;
	o.max_periods = max_periods;
	o.jitter_ulps = jitter;
	o.jitter_seed = seed;
	rc = ema_case_run(&p, &o, c);
	return rc;
}

double ema_vf_median(double *x, int n)
{
	return gsl_stats_median(x, 1, (size_t)n);
}
