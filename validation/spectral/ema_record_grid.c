/* ema_record_grid.c - the abscissa checks of a CSV record (see
 * ema_record.h): the sample rate from the time column and the uniform-grid
 * check of the stamps with their printed precision (the increments against
 * their median, then the endpoint grid for exact stamps or a least-squares
 * line for rounded ones), and the spacing statistics of a spectrum's
 * frequency column.  The printed unit comes from the row parser of
 * ema_record_rows.c; called by parse() in ema_record.c; shared declarations
 * in ema_record_priv.h.
 */
#include "ema_record_priv.h"
#include "ema_error.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>


/* Stamps must resolve the interval: |t| DBL_EPSILON below dt / 100. */
#define TIME_RESOLVE 100.0
/* Rounding larger than this fraction of dt (2 Q) cannot be told from
 * jitter. */
#define MAX_ROUNDING 0.25
/* Spacings within this fraction of the mean count as uniform. */
#define UNIFORM_TOL 1e-6

/* The rounding Q a stamp of the column may carry: half its printed unit,
 * plus a float32 ulp (half for the conversion to float32, half for a value
 * rounded before it) when the digits are finer than float32 and every value
 * is a float32 value. */
static double rounding_of(const xinfo *xi, double tmax)
{
	double Q = 0.5 * xi->qmax;

	if (xi->f32 && tmax <= FLT_MAX) {
		float f = (float)tmax;
		double ulp = (double)nextafterf(f, INFINITY) - (double)f;
		if (xi->qmax < ulp)
			Q += ulp;
	}
	return Q;
}

static int cmp_double(const void *pa, const void *pb)
{
	double a = *(const double *)pa, b = *(const double *)pb;
	return (a > b) - (a < b);
}

/* Median of t[i] - t[i-1] (n >= 2). */
static int median_increment(const double *t, size_t n, double *med)
{
	double *d = malloc((n - 1) * sizeof *d);
	size_t i, m = n - 1;

	if (!d)
		return EMA_ERROR(EMA_ENOMEM, "no memory for %zu time steps", m);
	for (i = 0; i < m; i++)
		d[i] = t[i + 1] - t[i];
	qsort(d, m, sizeof *d, cmp_double);
	*med = m % 2 ? d[m / 2] : 0.5 * (d[m / 2 - 1] + d[m / 2]);
	free(d);
	return EMA_OK;
}

/* Rate from the time column and the uniform-grid check (ema_record.h). */
int ema_rec_check_time(const char *path, const double *t,
		       const size_t *lines, size_t n, double tol,
		       const char *tname, const xinfo *xi, ema_record *r)
{
	double dt, span, rate, tmax, Q, slack, lim, worst = 0, dmed = 0;
	size_t i, bad = 0;
	int rc;

	if (n < 2)
		return EMA_ERROR(EMA_EINPUT,
				 "%s: one sample is not enough to infer a rate "
				 "from '%s'", path, tname);
	span = t[n - 1] - t[0];
	if (!isfinite(span))
		return EMA_ERROR(EMA_EINPUT,
				 "%s:%zu: the time column '%s' spans %.17g .. "
				 "%.17g s, a span that overflows", path,
				 lines[n - 1], tname, t[0], t[n - 1]);
	dt = span / (double)(n - 1);
	rate = (double)(n - 1) / span;
	if (!isfinite(rate) || rate > EMA_RECORD_MAX_RATE)
		return EMA_ERROR(EMA_EINPUT,
				 "%s: the time column '%s' gives a sample "
				 "interval of %.17g s (rate %g Hz): beyond the "
				 "plausible %g Hz", path, tname, dt, rate,
				 EMA_RECORD_MAX_RATE);
	tmax = fmax(fabs(t[0]), fabs(t[n - 1]));
	if (tmax * DBL_EPSILON * TIME_RESOLVE >= dt)
		return EMA_ERROR(EMA_EINPUT,
				 "%s: time stamps of magnitude %.17g s cannot "
				 "resolve the sample interval %.17g s in double "
				 "precision", path, tmax, dt);
	Q = rounding_of(xi, tmax);
	slack = 8 * DBL_EPSILON * tmax;
	/* increments first, against their median (which one gap does not
	 * move): a gap or a repeated stamp is named where it is */
	rc = median_increment(t, n, &dmed);
	if (rc)
		return rc;
	lim = fmin(2 * Q, MAX_ROUNDING * dmed) + tol * dmed + slack;
	for (i = 1; i < n; i++) {
		double d = t[i] - t[i - 1];
		if (fabs(d - dmed) > lim)
			return EMA_ERROR(EMA_EINPUT,
					 "%s:%zu: time %.17g s follows %.17g s "
					 "(line %zu) after %.6g sample intervals "
					 "instead of 1 (interval %.10g s, "
					 "tolerance %.3g): dropped samples or a "
					 "jump in the time stamps", path,
					 lines[i], t[i], t[i - 1], lines[i - 1],
					 d / dmed, dmed, lim / dmed);
	}
	/* exact stamps: the endpoint grid */
	for (i = 1; i < n; i++) {
		double dev = fabs(t[i] - (t[0] + (double)i * dt));
		if (dev > tol * dt && !bad)
			bad = i;
		worst = fmax(worst, dev / dt);
	}
	if (!bad || Q <= tol * dt || 2 * Q >= MAX_ROUNDING * dt) {
		if (bad) {
			double want = t[0] + (double)bad * dt;
			return EMA_ERROR(EMA_EINPUT,
					 "%s:%zu: time %.17g s is off the "
					 "uniform grid t0 + i/rate (%.17g s, "
					 "rate %.10g Hz) by %.3g sample "
					 "intervals (tolerance %g%s)", path,
					 lines[bad], t[bad], want, 1 / dt,
					 fabs(t[bad] - want) / dt, tol,
					 Q > tol * dt ? "; the column's printed "
					 "digits are too coarse to tell rounding "
					 "from jitter" : "");
		}
		r->rate = rate;
		r->t0 = t[0];
		r->time_quantum = 0;
	} else {
		/* rounded stamps: least-squares line t0 + i dt through
		 * t_i - t_0 (centred in i, so the normal equations are
		 * diagonal) */
		double ibar = 0.5 * (double)(n - 1), sxx, sxy = 0, sy = 0;
		double a, b;
		for (i = 0; i < n; i++)
			sy += t[i] - t[0];
		sy /= (double)n;
		for (i = 0; i < n; i++)
			sxy += ((double)i - ibar) * (t[i] - t[0] - sy);
		sxx = (double)n * ((double)n * (double)n - 1) / 12.0;
		b = sxy / sxx;
		a = t[0] + sy - b * ibar;
		if (!(b > 0) || !isfinite(1 / b))
			return EMA_ERROR(EMA_EINPUT,
					 "%s: no positive sample interval fits "
					 "the time column '%s'", path, tname);
		lim = Q + tol * b + slack;
		worst = 0;
		for (i = 0; i < n; i++) {
			double want = a + (double)i * b;
			double dev = fabs(t[i] - want);
			if (dev > lim)
				return EMA_ERROR(EMA_EINPUT,
						 "%s:%zu: time %.17g s is off the "
						 "least-squares grid (%.17g s, rate "
						 "%.10g Hz) by %.3g sample intervals, "
						 "more than its printed precision "
						 "allows (%.3g)", path, lines[i],
						 t[i], want, 1 / b, dev / b,
						 lim / b);
			worst = fmax(worst, dev / b);
		}
		r->rate = 1 / b;
		r->t0 = a;
		r->rate_fitted = 1;
		r->time_quantum = Q;
	}
	r->max_dev = worst;
	return EMA_OK;
}

/* Frequency column checks: spacing statistics (ema_record.h). */
int ema_rec_check_freq(const char *path, const double *f, size_t n,
		       const xinfo *xi, ema_record *r)
{
	double span, df, dmax = 0, lim;
	size_t i;

	if (n < 2)
		return EMA_ERROR(EMA_EINPUT,
				 "%s: a spectrum needs at least 2 frequencies",
				 path);
	span = f[n - 1] - f[0];
	if (!isfinite(span) || !(span > 0))
		return EMA_ERROR(EMA_EINPUT, "%s: the frequencies span %.17g .. "
				 "%.17g Hz", path, f[0], f[n - 1]);
	df = span / (double)(n - 1);
	/* rounding of the printed values counts when it is fine against the
	 * spacing (short exact values such as "0.5" say nothing) */
	lim = UNIFORM_TOL * df + 8 * DBL_EPSILON * f[n - 1] +
	      (xi->qmax < 0.01 * df ? xi->qmax : 0);
	r->uniform = 1;
	for (i = 1; i < n; i++) {
		double d = f[i] - f[i - 1];
		dmax = fmax(dmax, d);
		if (fabs(d - df) > lim)
			r->uniform = 0;
	}
	r->df = df;
	r->df_max = dmax;
	return EMA_OK;
}
