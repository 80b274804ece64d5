/* ema_spectrum_peaks.c - the peak rule of the spectral pipeline on an
 * arbitrary frequency grid (uniform or not): the peak within +-delta of a
 * frequency, the strongest line in a band, the background level around
 * it (ema_spectrum.h states the rule); used on the spectra of time
 * records and on measured spectra alike. */
#include "ema_spectrum.h"
#include "ema_error.h"

#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_statistics_double.h>

/* ---- the peak rule on an arbitrary grid ---- */

/* Inclusive |a - b| <= tol with a relative slack of 4 eps on the larger
 * (the rule of ema_spec_harmonic_peak). */
static int within(double a, double b, double tol)
{
	double slack = 4 * DBL_EPSILON * fmax(fabs(a), fabs(b));
	return fabs(a - b) <= tol + slack;
}

/* First index with f[k] >= x (n if none). */
static size_t lower_bound(const double *f, size_t n, double x)
{
	size_t lo = 0, hi = n;

	while (lo < hi) {
		size_t mid = lo + (hi - lo) / 2;
		if (f[mid] < x)
			lo = mid + 1;
		else
			hi = mid;
	}
	return lo;
}

int ema_spectrum_peak(const double *f, const double *a, size_t n,
		      double target, double delta, double *amp,
		      double *f_peak)
{
	size_t k, best = SIZE_MAX;

	if (!(delta > 0) || !isfinite(delta) || !isfinite(target) || n == 0)
		return EMA_ERROR(EMA_ECONFIG, "peak window needs delta > 0 and "
				 "a finite target (delta %g, target %g)", delta,
				 target);
	k = lower_bound(f, n, target - delta);
	k = k > 0 ? k - 1 : 0;
	for (; k < n && f[k] <= target + 2 * delta; k++) {
		if (!within(f[k], target, delta))
			continue;
		if (best == SIZE_MAX || a[k] > a[best])
			best = k;
	}
	if (best == SIZE_MAX)
		return EMA_ERROR(EMA_ECONFIG,
				 "no spectral point within %g Hz of %g Hz "
				 "(spectrum %g .. %g Hz)", delta, target, f[0],
				 f[n - 1]);
	*amp = a[best];
	if (f_peak)
		*f_peak = f[best];
	return EMA_OK;
}

int ema_spectrum_find(const double *f, const double *a, size_t n, double lo,
		      double hi, int refine, double *fb, double *f_bin,
		      double *a_bin, int *edge)
{
	size_t k, k0, k1 = SIZE_MAX, best = SIZE_MAX;
	double off = 0;

	if (!(lo < hi) || lo < 0 || !isfinite(hi) || n == 0)
		return EMA_ERROR(EMA_ECONFIG,
				 "peak search band %g:%g Hz needs 0 <= lo < hi",
				 lo, hi);
	k0 = lower_bound(f, n, lo);
	for (k = k0; k < n && f[k] <= hi; k++) {
		if (!(f[k] > 0))
			continue;
		if (k1 == SIZE_MAX)
			k0 = k;
		k1 = k;
		if (best == SIZE_MAX || a[k] > a[best])
			best = k;
	}
	if (best == SIZE_MAX)
		return EMA_ERROR(EMA_ECONFIG,
				 "peak search band %g:%g Hz holds no bin "
				 "(spectrum %g .. %g Hz, spacing %g Hz)", lo, hi,
				 f[0], f[n - 1], n > 1 ? f[1] - f[0] : 0.0);
	*edge = best == k0 && best > 0 ? -1 : best == k1 && best + 1 < n ? 1 : 0;
	if (k0 == k1)
		*edge = 0;
	if (refine && best > 0 && best + 1 < n && a[best - 1] > 0 &&
	    a[best + 1] > 0 && a[best] > 0) {
		/* parabola y = yb + p u + q u^2, u = f - f_best, through the
		 * log-amplitudes of the three points */
		double ya = log(a[best - 1]), yb = log(a[best]),
		       yc = log(a[best + 1]);
		double d0 = f[best - 1] - f[best], d2 = f[best + 1] - f[best];
		double det = d0 * d2 * (d2 - d0);
		double p = ((ya - yb) * d2 * d2 - (yc - yb) * d0 * d0) / det;
		double q = ((yc - yb) * d0 - (ya - yb) * d2) / det;
		if (q < 0)	/* a true maximum of the parabola */
			off = -p / (2 * q);
		off = fmax(0.5 * d0, fmin(0.5 * d2, off));
	}
	*fb = f[best] + off;
	*f_bin = f[best];
	*a_bin = a[best];
	return EMA_OK;
}

static int cmp_double(const void *pa, const void *pb)
{
	double a = *(const double *)pa, b = *(const double *)pb;
	return (a > b) - (a < b);
}

int ema_spectrum_background(const double *f, const double *a, size_t n,
			    double target, double halfwidth, double *median)
{
	size_t k0, k1, k, cnt;
	double *tmp;

	if (!(halfwidth > 0) || !isfinite(halfwidth) || !isfinite(target) ||
	    n == 0)
		return EMA_ERROR(EMA_ECONFIG, "background needs halfwidth > 0");
	k0 = lower_bound(f, n, target - halfwidth);
	for (k1 = k0; k1 < n && f[k1] <= target + halfwidth; k1++)
		;
	if (k1 == k0)
		return EMA_ERROR(EMA_ECONFIG,
				 "no point within %g Hz of %g Hz", halfwidth,
				 target);
	cnt = k1 - k0;
	tmp = malloc(cnt * sizeof *tmp);
	if (!tmp)
		return EMA_ERROR(EMA_ENOMEM, "no memory for the background");
	for (k = 0; k < cnt; k++)
		tmp[k] = a[k0 + k];
	qsort(tmp, cnt, sizeof *tmp, cmp_double);
	*median = gsl_stats_median_from_sorted_data(tmp, 1, cnt);
	free(tmp);
	return EMA_OK;
}

