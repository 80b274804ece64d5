/* ema_spec.c - amplitude spectra, harmonic peaks, FC (Eq. 34), envelope and
 * wavelet denoising.  Method, references and conventions: ema_spec.h.
 *
 * Internally every transform works on a complex spectrum X_k, k = 0 ..
 * floor(n/2), unpacked from GSL's half-complex layout (mixed-radix path) or
 * taken from a full complex DFT (Bluestein path), so the amplitude,
 * envelope and peak code is written once.
 */
#include "ema_spec.h"
#include "ema_error.h"

#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_fft_complex.h>
#include <gsl/gsl_fft_real.h>
#include <gsl/gsl_math.h>
#include <gsl/gsl_statistics_double.h>
#include <gsl/gsl_wavelet.h>

struct ema_spec {
	size_t n, nbins;	/* n: transform length */
	size_t nd;		/* data length (n unless zero-padded) */
	ema_spec_window win;
	int blue;		/* Bluestein path */
	double *w;		/* window, n */
	double wsum;
	double *y;		/* real scratch, n */
	double *X;		/* one-sided spectrum, 2 nbins (re, im) */
	double *z;		/* complex scratch, 2 n */
	double *amp;		/* amplitude buffer of ema_spec_harmonics */
	/* mixed radix */
	gsl_fft_real_wavetable *rwt;
	gsl_fft_real_workspace *rws;
	gsl_fft_complex_wavetable *cwt;
	gsl_fft_complex_workspace *cws;
	/* Bluestein */
	size_t m;		/* power of two >= 2n - 1 */
	double *chirp;		/* exp(+i pi j^2 / n), 2 n */
	double *bhat;		/* FFT of the wrapped chirp, 2 m */
	double *cbuf;		/* convolution scratch, 2 m */
};

static const double flattop_a[5] = {
	0.21557895, 0.41663158, 0.277263158, 0.083578947, 0.006947368
};

const char *ema_spec_window_name(ema_spec_window w)
{
	switch (w) {
	case EMA_SPEC_RECT: return "rect";
	case EMA_SPEC_HANN: return "hann";
	case EMA_SPEC_FLATTOP: return "flattop";
	default: return "unknown";
	}
}

int ema_spec_window_parse(const char *name, ema_spec_window *w)
{
	if (!name)
		return EMA_ERROR(EMA_ECONFIG, "window name missing");
	if (!strcmp(name, "rect") || !strcmp(name, "rectangular"))
		*w = EMA_SPEC_RECT;
	else if (!strcmp(name, "hann") || !strcmp(name, "hanning"))
		*w = EMA_SPEC_HANN;
	else if (!strcmp(name, "flattop") || !strcmp(name, "flat-top"))
		*w = EMA_SPEC_FLATTOP;
	else
		return EMA_ERROR(EMA_ECONFIG,
				 "window '%s' is not one of rect, hann, flattop",
				 name);
	return EMA_OK;
}

/* Largest prime factor of n (n >= 1). */
static size_t largest_prime_factor(size_t n)
{
	size_t p, best = 1;

	for (p = 2; p * p <= n; p++)
		while (n % p == 0) {
			best = p;
			n /= p;
		}
	return n > 1 ? n : best;
}

void ema_spec_free(ema_spec *s)
{
	if (!s)
		return;
	free(s->w);
	free(s->y);
	free(s->X);
	free(s->z);
	free(s->amp);
	if (s->rwt)
		gsl_fft_real_wavetable_free(s->rwt);
	if (s->rws)
		gsl_fft_real_workspace_free(s->rws);
	if (s->cwt)
		gsl_fft_complex_wavetable_free(s->cwt);
	if (s->cws)
		gsl_fft_complex_workspace_free(s->cws);
	free(s->chirp);
	free(s->bhat);
	free(s->cbuf);
	free(s);
}

static void make_window(ema_spec *s)
{
	size_t j, n = s->nd;
	double sum = 0;

	for (j = 0; j < n; j++) {
		/* phase 2 pi j / n, periodic (DFT-even) window */
		double ph = 2 * M_PI * (double)j / (double)n, v;
		switch (s->win) {
		case EMA_SPEC_HANN:
			v = 0.5 - 0.5 * cos(ph);
			break;
		case EMA_SPEC_FLATTOP:
			v = flattop_a[0] - flattop_a[1] * cos(ph) +
			    flattop_a[2] * cos(2 * ph) -
			    flattop_a[3] * cos(3 * ph) +
			    flattop_a[4] * cos(4 * ph);
			break;
		default:
			v = 1.0;
		}
		s->w[j] = v;
		sum += v;
	}
	s->wsum = sum;
}

/* Precompute the Bluestein chirp and the transform of its wrapped copy. */
static void make_bluestein(ema_spec *s)
{
	size_t j, n = s->n, m = s->m;
	uint64_t two_n = 2 * (uint64_t)n;

	for (j = 0; j < n; j++) {
		/* pi j^2 / n, with j^2 reduced mod 2n exactly in integers */
		uint64_t q = ((uint64_t)j * (uint64_t)j) % two_n;
		double ph = M_PI * (double)q / (double)n;
		s->chirp[2 * j] = cos(ph);
		s->chirp[2 * j + 1] = sin(ph);
	}
	memset(s->bhat, 0, 2 * m * sizeof *s->bhat);
	for (j = 0; j < n; j++) {
		s->bhat[2 * j] = s->chirp[2 * j];
		s->bhat[2 * j + 1] = s->chirp[2 * j + 1];
		if (j > 0) {
			s->bhat[2 * (m - j)] = s->chirp[2 * j];
			s->bhat[2 * (m - j) + 1] = s->chirp[2 * j + 1];
		}
	}
	gsl_fft_complex_radix2_forward(s->bhat, 1, m);
}

int ema_spec_alloc(ema_spec **out, size_t n, ema_spec_window win,
		   ema_spec_fft fft)
{
	return ema_spec_alloc_padded(out, n, n, win, fft);
}

int ema_spec_alloc_padded(ema_spec **out, size_t nd, size_t n,
			  ema_spec_window win, ema_spec_fft fft)
{
	ema_spec *s;

	*out = NULL;
	if (nd < 2)
		return EMA_ERROR(EMA_ECONFIG,
				 "a spectrum needs at least 2 samples (got %zu)",
				 nd);
	if (n < nd || n > ((size_t)1 << 40))
		return EMA_ERROR(EMA_ECONFIG,
				 "transform length %zu must be at least the "
				 "record length %zu and at most 2^40", n, nd);
	if (win != EMA_SPEC_RECT && win != EMA_SPEC_HANN &&
	    win != EMA_SPEC_FLATTOP)
		return EMA_ERROR(EMA_ECONFIG, "unknown window %d", (int)win);
	s = calloc(1, sizeof *s);
	if (!s)
		return EMA_ERROR(EMA_ENOMEM, "no memory for a spectrum of %zu",
				 n);
	s->n = n;
	s->nd = nd;
	s->nbins = n / 2 + 1;
	s->win = win;
	if (fft == EMA_SPEC_FFT_BLUESTEIN)
		s->blue = 1;
	else if (fft == EMA_SPEC_FFT_MIXED)
		s->blue = 0;
	else
		s->blue = largest_prime_factor(n) > EMA_SPEC_MAX_RADIX;
	s->w = malloc(nd * sizeof *s->w);
	s->y = malloc(n * sizeof *s->y);
	s->X = malloc(2 * s->nbins * sizeof *s->X);
	s->z = malloc(2 * n * sizeof *s->z);
	s->amp = malloc(s->nbins * sizeof *s->amp);
	if (!s->w || !s->y || !s->X || !s->z || !s->amp)
		goto nomem;
	if (s->blue) {
		s->m = 1;
		while (s->m < 2 * n - 1)
			s->m *= 2;
		s->chirp = malloc(2 * n * sizeof *s->chirp);
		s->bhat = malloc(2 * s->m * sizeof *s->bhat);
		s->cbuf = malloc(2 * s->m * sizeof *s->cbuf);
		if (!s->chirp || !s->bhat || !s->cbuf)
			goto nomem;
		make_bluestein(s);
	} else {
		s->rwt = gsl_fft_real_wavetable_alloc(n);
		s->rws = gsl_fft_real_workspace_alloc(n);
		s->cwt = gsl_fft_complex_wavetable_alloc(n);
		s->cws = gsl_fft_complex_workspace_alloc(n);
		if (!s->rwt || !s->rws || !s->cwt || !s->cws)
			goto nomem;
	}
	make_window(s);
	*out = s;
	return EMA_OK;
nomem:
	ema_spec_free(s);
	return EMA_ERROR(EMA_ENOMEM, "no memory for a spectrum of %zu samples",
			 n);
}

size_t ema_spec_length(const ema_spec *s) { return s->n; }
size_t ema_spec_data_length(const ema_spec *s) { return s->nd; }
size_t ema_spec_nbins(const ema_spec *s) { return s->nbins; }
ema_spec_window ema_spec_get_window(const ema_spec *s) { return s->win; }
double ema_spec_window_sum(const ema_spec *s) { return s->wsum; }
int ema_spec_uses_bluestein(const ema_spec *s) { return s->blue; }
const double *ema_spec_last_amplitude(const ema_spec *s) { return s->amp; }

/* Forward DFT of the complex z[0 .. n-1] in place by Bluestein:
 * X_k = conj(c_k) sum_j (z_j conj(c_j)) c_{k-j}, c_j = exp(i pi j^2 / n). */
static void bluestein_forward(ema_spec *s, double *z)
{
	size_t j, n = s->n, m = s->m;
	double *a = s->cbuf;
	const double *c = s->chirp, *b = s->bhat;

	for (j = 0; j < n; j++) {
		double zr = z[2 * j], zi = z[2 * j + 1];
		double cr = c[2 * j], ci = c[2 * j + 1];
		a[2 * j] = zr * cr + zi * ci;
		a[2 * j + 1] = zi * cr - zr * ci;
	}
	memset(a + 2 * n, 0, 2 * (m - n) * sizeof *a);
	gsl_fft_complex_radix2_forward(a, 1, m);
	for (j = 0; j < m; j++) {
		double ar = a[2 * j], ai = a[2 * j + 1];
		double br = b[2 * j], bi = b[2 * j + 1];
		a[2 * j] = ar * br - ai * bi;
		a[2 * j + 1] = ar * bi + ai * br;
	}
	gsl_fft_complex_radix2_inverse(a, 1, m);
	for (j = 0; j < n; j++) {
		double ar = a[2 * j], ai = a[2 * j + 1];
		double cr = c[2 * j], ci = c[2 * j + 1];
		z[2 * j] = ar * cr + ai * ci;
		z[2 * j + 1] = ai * cr - ar * ci;
	}
}

/* One-sided DFT of the real s->y into s->X (k = 0 .. nbins-1). */
static void dft_real(ema_spec *s)
{
	size_t k, n = s->n;
	double *X = s->X, *y = s->y;

	if (s->blue) {
		for (k = 0; k < n; k++) {
			s->z[2 * k] = y[k];
			s->z[2 * k + 1] = 0;
		}
		bluestein_forward(s, s->z);
		memcpy(X, s->z, 2 * s->nbins * sizeof *X);
		X[1] = 0;		/* exactly real by symmetry */
		if (n % 2 == 0)
			X[2 * (n / 2) + 1] = 0;
		return;
	}
	gsl_fft_real_transform(y, 1, n, s->rwt, s->rws);
	/* half-complex: y[0] = X_0, (y[2k-1], y[2k]) = X_k, y[n-1] = X_{n/2} */
	X[0] = y[0];
	X[1] = 0;
	for (k = 1; k < s->nbins; k++) {
		if (2 * k < n) {
			X[2 * k] = y[2 * k - 1];
			X[2 * k + 1] = y[2 * k];
		} else {
			X[2 * k] = y[n - 1];
			X[2 * k + 1] = 0;
		}
	}
}

/* Inverse DFT (normalised by 1/n) of the complex s->z in place. */
static void idft_complex(ema_spec *s)
{
	size_t j, n = s->n;
	double *z = s->z;

	if (!s->blue) {
		gsl_fft_complex_inverse(z, 1, n, s->cwt, s->cws);
		return;
	}
	/* IDFT(Z) = conj(DFT(conj(Z))) / n */
	for (j = 0; j < n; j++)
		z[2 * j + 1] = -z[2 * j + 1];
	bluestein_forward(s, z);
	for (j = 0; j < n; j++) {
		z[2 * j] /= (double)n;
		z[2 * j + 1] = -z[2 * j + 1] / (double)n;
	}
}

/* s->y = x - mean(x) (two-pass mean: the second pass removes the first
 * pass's rounding), EMA_EINPUT if x is not finite. */
static int load_centred(ema_spec *s, const double *x, size_t stride)
{
	size_t j, n = s->nd;
	double sum = 0, mean, corr = 0;

	for (j = 0; j < n; j++) {
		double v = x[j * stride];
		if (!isfinite(v))
			return EMA_ERROR(EMA_EINPUT,
					 "sample %zu of the record is not finite (%g)",
					 j, v);
		sum += v;
	}
	mean = sum / (double)n;
	for (j = 0; j < n; j++)
		corr += x[j * stride] - mean;
	mean += corr / (double)n;
	for (j = 0; j < n; j++)
		s->y[j] = x[j * stride] - mean;
	for (j = n; j < s->n; j++)	/* zero padding */
		s->y[j] = 0;
	return EMA_OK;
}

int ema_spec_amplitude(ema_spec *s, const double *x, size_t stride,
		       double *amp)
{
	size_t j, k, n = s->n;
	int rc = load_centred(s, x, stride);

	if (rc)
		return rc;
	if (s->win != EMA_SPEC_RECT)
		for (j = 0; j < s->nd; j++)
			s->y[j] *= s->w[j];
	dft_real(s);
	for (k = 0; k < s->nbins; k++) {
		double a = hypot(s->X[2 * k], s->X[2 * k + 1]) / s->wsum;
		/* DC and (even n) Nyquist have no negative-frequency twin */
		int single = k == 0 || (n % 2 == 0 && k == n / 2);
		amp[k] = single ? a : 2 * a;
	}
	return EMA_OK;
}

int ema_spec_envelope(ema_spec *s, const double *x, size_t stride,
		      double fs, double lo, double hi, double *env)
{
	size_t j, k, n = s->n;
	double df;
	int rc, any = 0;

	if (!(fs > 0) || !isfinite(fs))
		return EMA_ERROR(EMA_ECONFIG, "sample rate %g Hz must be positive",
				 fs);
	if (!(lo >= 0) || !(hi > lo))
		return EMA_ERROR(EMA_ECONFIG,
				 "envelope band %g:%g Hz needs 0 <= lo < hi",
				 lo, hi);
	if (s->nd != n)
		return EMA_ERROR(EMA_ECONFIG,
				 "the envelope needs an unpadded workspace "
				 "(record %zu, transform %zu)", s->nd, n);
	rc = load_centred(s, x, stride);
	if (rc)
		return rc;
	dft_real(s);
	df = fs / (double)n;
	memset(s->z, 0, 2 * n * sizeof *s->z);
	for (k = 0; k < s->nbins; k++) {
		double f = (double)k * df;
		int single = k == 0 || (n % 2 == 0 && k == n / 2);
		double g = single ? 1.0 : 2.0;	/* analytic signal */
		if (f < lo || f > hi)
			continue;
		s->z[2 * k] = g * s->X[2 * k];
		s->z[2 * k + 1] = g * s->X[2 * k + 1];
		any = 1;
	}
	if (!any)
		return EMA_ERROR(EMA_ECONFIG,
				 "envelope band %g:%g Hz holds no frequency bin "
				 "(resolution %g Hz, Nyquist %g Hz)",
				 lo, hi, df, fs / 2);
	idft_complex(s);
	for (j = 0; j < n; j++)
		env[j] = hypot(s->z[2 * j], s->z[2 * j + 1]);
	return EMA_OK;
}

/* Inclusive |a - b| <= tol with a relative slack of 4 eps on the larger. */
static int within(double a, double b, double tol)
{
	double slack = 4 * DBL_EPSILON * fmax(fabs(a), fabs(b));
	return fabs(a - b) <= tol + slack;
}

int ema_spec_harmonic_peak(const double *amp, size_t nbins, double df,
			   double f, double delta, double *peak,
			   double *f_peak)
{
	size_t k, k0, k1, best = SIZE_MAX;

	if (!(df > 0) || !(delta > 0) || !isfinite(f) || f < 0 ||
	    !isfinite(delta) || nbins == 0)
		return EMA_ERROR(EMA_ECONFIG,
				 "harmonic peak needs df > 0, delta > 0, f >= 0 "
				 "(df %g, delta %g, f %g)", df, delta, f);
	if (f - delta > (double)(nbins - 1) * df * (1 + 4 * DBL_EPSILON))
		return EMA_ERROR(EMA_ECONFIG,
				 "no spectral bin within %g Hz of %g Hz "
				 "(resolution %g Hz, last bin %g Hz)",
				 delta, f, df, (double)(nbins - 1) * df);
	/* candidate bins, then the exact inclusive test */
	k0 = (f - delta) / df > 1 ? (size_t)floor((f - delta) / df) - 1 : 0;
	k1 = (size_t)fmin(ceil((f + delta) / df) + 1, (double)(nbins - 1));
	for (k = k0; k <= k1 && k < nbins; k++) {
		if (!within((double)k * df, f, delta))
			continue;
		if (best == SIZE_MAX || amp[k] > amp[best])
			best = k;
	}
	if (best == SIZE_MAX)
		return EMA_ERROR(EMA_ECONFIG,
				 "no spectral bin within %g Hz of %g Hz "
				 "(resolution %g Hz, last bin %g Hz)",
				 delta, f, df, (double)(nbins - 1) * df);
	*peak = amp[best];
	if (f_peak)
		*f_peak = (double)best * df;
	return EMA_OK;
}

int ema_spec_find_peak(const double *amp, size_t nbins, double df,
		       double lo, double hi, int refine, double *f,
		       double *peak)
{
	size_t k, best = SIZE_MAX;
	double off = 0;

	if (!(df > 0) || !(lo < hi) || lo < 0)
		return EMA_ERROR(EMA_ECONFIG,
				 "peak search band %g:%g Hz needs 0 <= lo < hi",
				 lo, hi);
	for (k = 1; k < nbins; k++) {
		double fk = (double)k * df;
		if (fk < lo || fk > hi)
			continue;
		if (best == SIZE_MAX || amp[k] > amp[best])
			best = k;
	}
	if (best == SIZE_MAX)
		return EMA_ERROR(EMA_ECONFIG,
				 "peak search band %g:%g Hz holds no bin "
				 "(resolution %g Hz, last bin %g Hz)",
				 lo, hi, df, (double)(nbins - 1) * df);
	if (refine && best > 0 && best + 1 < nbins && amp[best - 1] > 0 &&
	    amp[best + 1] > 0 && amp[best] > 0) {
		double a = log(amp[best - 1]), b = log(amp[best]),
		       c = log(amp[best + 1]);
		double den = a - 2 * b + c;
		if (den < 0)	/* a true maximum of the parabola */
			off = 0.5 * (a - c) / den;
		off = fmax(-0.5, fmin(0.5, off));
	}
	*f = ((double)best + off) * df;
	if (peak)
		*peak = amp[best];
	return EMA_OK;
}

static int cmp_double(const void *pa, const void *pb)
{
	double a = *(const double *)pa, b = *(const double *)pb;
	return (a > b) - (a < b);
}

int ema_spec_background(const double *amp, size_t nbins, double df,
			double f, double halfwidth, double *median)
{
	size_t k, cnt = 0, k0, k1;
	double *tmp;

	if (!(df > 0) || !(halfwidth > 0) || !isfinite(f) || f < 0 ||
	    !isfinite(halfwidth) || nbins == 0)
		return EMA_ERROR(EMA_ECONFIG,
				 "background needs df > 0 and halfwidth > 0");
	if (f - halfwidth > (double)(nbins - 1) * df)
		return EMA_ERROR(EMA_ECONFIG,
				 "no bin within %g Hz of %g Hz", halfwidth, f);
	k0 = f - halfwidth > 0 ? (size_t)ceil((f - halfwidth) / df) : 0;
	k1 = (size_t)fmin(floor((f + halfwidth) / df), (double)(nbins - 1));
	if (k1 < k0 || k0 >= nbins)
		return EMA_ERROR(EMA_ECONFIG,
				 "no bin within %g Hz of %g Hz", halfwidth, f);
	tmp = malloc((k1 - k0 + 1) * sizeof *tmp);
	if (!tmp)
		return EMA_ERROR(EMA_ENOMEM, "no memory for the background");
	for (k = k0; k <= k1; k++)
		tmp[cnt++] = amp[k];
	qsort(tmp, cnt, sizeof *tmp, cmp_double);
	*median = gsl_stats_median_from_sorted_data(tmp, 1, cnt);
	free(tmp);
	return EMA_OK;
}

int ema_spec_harmonics(ema_spec *s, const double *x, size_t stride,
		       double fs, double f_b, double delta, int nharm,
		       double *P, double *f_peak)
{
	int h, rc;
	double df = fs / (double)s->n;

	if (!(fs > 0) || nharm < 1)
		return EMA_ERROR(EMA_ECONFIG,
				 "harmonics need fs > 0 and nharm >= 1 "
				 "(fs %g, nharm %d)", fs, nharm);
	rc = ema_spec_amplitude(s, x, stride, s->amp);
	if (rc)
		return rc;
	for (h = 1; h <= nharm; h++) {
		rc = ema_spec_harmonic_peak(s->amp, s->nbins, df, h * f_b,
					    delta, &P[h - 1],
					    f_peak ? &f_peak[h - 1] : NULL);
		if (rc)
			return rc;
	}
	return EMA_OK;
}

int ema_spec_fc(const double pn[3], const double pf[3], double *fc)
{
	int h;

	for (h = 0; h < 3; h++) {
		if (!isfinite(pn[h]) || !isfinite(pf[h]))
			return EMA_ERROR(EMA_EINPUT,
					 "FC: harmonic %d peak not finite "
					 "(normal %g, faulty %g)", h + 1,
					 pn[h], pf[h]);
		if (pn[h] == 0)
			return EMA_ERROR(EMA_EINPUT,
					 "FC: normal peak P_n%d is zero", h + 1);
	}
	/* Eq. (34) */
	*fc = (pn[0] - pf[0]) / pn[0] + (pn[1] - pf[1]) / pn[1] +
	      (pf[2] - pn[2]) / pn[2];
	return EMA_OK;
}

/* ---- wavelet denoising ---- */

struct ema_spec_wavelet {
	size_t n, N;
	int member, levels, J;
	gsl_wavelet *wav;
	gsl_wavelet_workspace *work;
	double *buf;		/* N */
	double *tmp;		/* N/2, for the median */
};

void ema_spec_wavelet_free(ema_spec_wavelet *w)
{
	if (!w)
		return;
	if (w->wav)
		gsl_wavelet_free(w->wav);
	if (w->work)
		gsl_wavelet_workspace_free(w->work);
	free(w->buf);
	free(w->tmp);
	free(w);
}

int ema_spec_wavelet_alloc(ema_spec_wavelet **out, size_t n,
			   const ema_spec_wavelet_opts *o)
{
	ema_spec_wavelet *w;
	int member = o && o->member ? o->member : 8;
	int levels = o ? o->levels : 0;
	size_t N = 1;
	int J = 0;

	*out = NULL;
	if (n < 2)
		return EMA_ERROR(EMA_ECONFIG,
				 "wavelet denoising needs at least 2 samples");
	if (member < 4 || member > 20 || member % 2)
		return EMA_ERROR(EMA_ECONFIG,
				 "Daubechies member %d must be even in 4..20",
				 member);
	while (N < n) {
		N *= 2;
		J++;
	}
	if (levels < 0 || levels > J)
		return EMA_ERROR(EMA_ECONFIG,
				 "wavelet levels %d must be in 0..%d "
				 "(log2 of the padded length %zu)", levels, J, N);
	w = calloc(1, sizeof *w);
	if (!w)
		return EMA_ERROR(EMA_ENOMEM, "no memory for wavelet denoising");
	w->n = n;
	w->N = N;
	w->J = J;
	w->member = member;
	w->levels = levels ? levels : J;
	w->wav = gsl_wavelet_alloc(gsl_wavelet_daubechies, (size_t)member);
	w->work = gsl_wavelet_workspace_alloc(N);
	w->buf = malloc(N * sizeof *w->buf);
	w->tmp = malloc((N / 2) * sizeof *w->tmp);
	if (!w->wav || !w->work || !w->buf || !w->tmp) {
		ema_spec_wavelet_free(w);
		return EMA_ERROR(EMA_ENOMEM, "no memory for wavelet denoising "
				 "of %zu samples", n);
	}
	*out = w;
	return EMA_OK;
}

size_t ema_spec_wavelet_padded(const ema_spec_wavelet *w) { return w->N; }
int ema_spec_wavelet_member(const ema_spec_wavelet *w) { return w->member; }
int ema_spec_wavelet_levels(const ema_spec_wavelet *w) { return w->levels; }

int ema_spec_wavelet_denoise(ema_spec_wavelet *w, double *x, double *sigma,
			     double *lambda)
{
	/* Gaussian-consistent MAD: median |N(0,1)| = Phi^{-1}(3/4) */
	static const double mad_scale = 0.6744897501960817;
	size_t i, n = w->n, N = w->N, first;
	double sg, lam;

	for (i = 0; i < n; i++) {
		if (!isfinite(x[i]))
			return EMA_ERROR(EMA_EINPUT,
					 "sample %zu of the record is not finite",
					 i);
		w->buf[i] = x[i];
	}
	for (i = n; i < N; i++)		/* half-sample symmetric extension */
		w->buf[i] = x[n - 1 - (i - n)];
	gsl_wavelet_transform_forward(w->wav, w->buf, 1, N, w->work);
	/* packed layout: level j's details at [2^j, 2^{j+1}); finest at
	 * [N/2, N) */
	for (i = 0; i < N / 2; i++)
		w->tmp[i] = fabs(w->buf[N / 2 + i]);
	sg = gsl_stats_median(w->tmp, 1, N / 2) / mad_scale;
	lam = sg * sqrt(2 * log((double)N));
	first = N >> w->levels;
	if (first < 1)
		first = 1;
	for (i = first; i < N; i++) {
		double d = w->buf[i], a = fabs(d) - lam;
		w->buf[i] = a > 0 ? copysign(a, d) : 0.0;
	}
	gsl_wavelet_transform_inverse(w->wav, w->buf, 1, N, w->work);
	memcpy(x, w->buf, n * sizeof *x);
	if (sigma)
		*sigma = sg;
	if (lambda)
		*lambda = lam;
	return EMA_OK;
}
