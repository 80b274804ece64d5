/* test_spec.c - spectra, harmonic peaks, FC, envelope, wavelet denoising
 * (ema_spec), exact harmonics (ema_harm) and CSV records (ema_record).
 *
 * Layer 5 of STYLE.md (property tests of the FFT and the harmonic
 * estimators on synthetic signals with known answers) and layer 6 (error
 * paths).  Every assertion states its tolerance:
 *   Parseval, mixed radix and Bluestein            1e-12 relative
 *   on-bin sines, every window, both FFT paths     1e-12 of the largest
 *                                                  amplitude (FFT rounding
 *                                                  scales with the record)
 *   Bluestein against mixed radix                  1e-12 of the largest bin
 *   off-bin (scalloping) losses: rect <= 36.4 %, Hann <= 15.2 %,
 *     flat-top <= 0.12 %; rect >= 36.2 % and Hann >= 15.0 % half-way
 *   envelope of an on-bin AM tone                  1e-12
 *   exact harmonics of a periodic piecewise polynomial with jumps 1e-10
 *   FC arithmetic                                  1e-15; spec §11 FC 1e-4
 * Random records come from GSL's mt19937 with fixed seeds.
 */
#include "ema_test.h"

#include "ema_error.h"
#include "ema_harm.h"
#include "ema_record.h"
#include "ema_spec.h"

#include <complex.h>
#include <string.h>
#include <unistd.h>

#include <gsl/gsl_math.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

static double *random_record(size_t n, unsigned long seed)
{
	gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
	double *x = malloc(n * sizeof *x);
	size_t j;

	gsl_rng_set(r, seed);
	for (j = 0; j < n; j++)
		x[j] = gsl_ran_gaussian(r, 1.0) + 0.3;
	gsl_rng_free(r);
	return x;
}

/* ---- spectra ---- */

START_TEST(test_parseval)
{
	/* mixed radix (even, odd), Bluestein (prime, 2 x prime), power of 2 */
	static const size_t lens[] = { 1000, 1001, 1009, 2 * 1031, 4096, 2, 3 };
	size_t li;

	for (li = 0; li < sizeof lens / sizeof lens[0]; li++) {
		size_t n = lens[li], j, k, nb;
		double *x = random_record(n, 11 + li), *amp, mean = 0, ms = 0,
		       sum = 0;
		ema_spec *s;

		ck_assert_int_eq(ema_spec_alloc(&s, n, EMA_SPEC_RECT,
						EMA_SPEC_FFT_AUTO), 0);
		nb = ema_spec_nbins(s);
		amp = malloc(nb * sizeof *amp);
		ck_assert_int_eq(ema_spec_amplitude(s, x, 1, amp), 0);
		for (j = 0; j < n; j++)
			mean += x[j] / (double)n;
		for (j = 0; j < n; j++)
			ms += (x[j] - mean) * (x[j] - mean) / (double)n;
		/* mean square = A_0^2 + sum A_k^2 / 2 + A_{n/2}^2 (even n) */
		for (k = 0; k < nb; k++) {
			int single = k == 0 || (n % 2 == 0 && k == n / 2);
			sum += single ? amp[k] * amp[k] : 0.5 * amp[k] * amp[k];
		}
		ck_assert_msg(fabs(sum - ms) <= 1e-12 * ms,
			      "n = %zu (%s): Parseval %.17g vs %.17g", n,
			      ema_spec_uses_bluestein(s) ? "Bluestein" : "mixed",
			      sum, ms);
		ema_spec_free(s);
		free(amp);
		free(x);
	}
}
END_TEST

START_TEST(test_on_bin_sines)
{
	/* tones >= 5 bins from each other and from DC and Nyquist: every
	 * cosine-sum window (at most 4 side bins) recovers them exactly */
	static const size_t lens[] = { 1200, 1201, 1031 };
	static const size_t bins[] = { 50, 131, 277 };
	static const double amps[] = { 1.5, 0.25, 3.0 }, ph[] = { 0.3, -1.1, 2.0 };
	const double fs = 2000.0;
	size_t li, j, t;
	int w, e;

	for (li = 0; li < 3; li++)
		for (w = 0; w < 3; w++)
			for (e = 0; e <= 2; e += 2) {	/* auto, Bluestein */
				size_t n = lens[li];
				double *x = malloc(n * sizeof *x), *amp;
				ema_spec *s;
				ck_assert_int_eq(ema_spec_alloc(&s, n, (ema_spec_window)w,
								(ema_spec_fft)e), 0);
				amp = malloc(ema_spec_nbins(s) * sizeof *amp);
				for (j = 0; j < n; j++) {
					x[j] = 7.0;	/* removed with the mean */
					for (t = 0; t < 3; t++)
						x[j] += amps[t] * sin(2 * M_PI * (double)(bins[t] * j % n) / (double)n + ph[t]);
				}
				ck_assert_int_eq(ema_spec_amplitude(s, x, 1, amp), 0);
				for (t = 0; t < 3; t++) {
					double P, f;
					ck_assert_msg(fabs(amp[bins[t]] - amps[t]) <= 1e-12 * 3.0,
						      "n %zu window %s fft %d bin %zu: %.17g want %.17g (tol 1e-12 x 3)",
						      n, ema_spec_window_name((ema_spec_window)w), e,
						      bins[t], amp[bins[t]], amps[t]);
					/* the harmonic-peak selection returns the same bin */
					ck_assert_int_eq(ema_spec_harmonic_peak(amp, ema_spec_nbins(s),
						fs / (double)n, (double)bins[t] * fs / (double)n, 2.0, &P, &f), 0);
					ck_assert_abs(P, amp[bins[t]], 0.0);
				}
				ema_spec_free(s);
				free(amp);
				free(x);
			}
}
END_TEST

START_TEST(test_nyquist_dc)
{
	/* a Nyquist tone a (-1)^j is not doubled: A_{n/2} = a; DC after mean
	 * removal is 0 */
	size_t n = 64, j, nb;
	double x[64], amp[33];
	ema_spec *s;

	for (j = 0; j < n; j++)
		x[j] = 2.0 + 0.75 * (j % 2 ? -1.0 : 1.0);
	ck_assert_int_eq(ema_spec_alloc(&s, n, EMA_SPEC_RECT, EMA_SPEC_FFT_AUTO), 0);
	nb = ema_spec_nbins(s);
	ck_assert_uint_eq(nb, 33);
	ck_assert_int_eq(ema_spec_amplitude(s, x, 1, amp), 0);
	ck_assert_abs(amp[32], 0.75, 1e-14);
	ck_assert_abs(amp[0], 0.0, 1e-14);
	ema_spec_free(s);
	/* Bluestein path, same answer */
	ck_assert_int_eq(ema_spec_alloc(&s, n, EMA_SPEC_RECT, EMA_SPEC_FFT_BLUESTEIN), 0);
	ck_assert_int_eq(ema_spec_amplitude(s, x, 1, amp), 0);
	ck_assert_abs(amp[32], 0.75, 1e-14);
	ema_spec_free(s);
}
END_TEST

START_TEST(test_bluestein_matches_mixed)
{
	size_t n = 2 * 3 * 211, k, nb;	/* 211 > EMA_SPEC_MAX_RADIX */
	double *x = random_record(n, 5), *a1, *a2, big = 0;
	ema_spec *s1, *s2;
	int w;

	for (w = 0; w < 3; w++) {
		ck_assert_int_eq(ema_spec_alloc(&s1, n, (ema_spec_window)w, EMA_SPEC_FFT_MIXED), 0);
		ck_assert_int_eq(ema_spec_alloc(&s2, n, (ema_spec_window)w, EMA_SPEC_FFT_AUTO), 0);
		ck_assert_int_eq(ema_spec_uses_bluestein(s2), 1);
		nb = ema_spec_nbins(s1);
		a1 = malloc(nb * sizeof *a1);
		a2 = malloc(nb * sizeof *a2);
		ck_assert_int_eq(ema_spec_amplitude(s1, x, 1, a1), 0);
		ck_assert_int_eq(ema_spec_amplitude(s2, x, 1, a2), 0);
		for (k = 0; k < nb; k++)
			big = fmax(big, a1[k]);
		for (k = 0; k < nb; k++)
			ck_assert_msg(fabs(a1[k] - a2[k]) <= 1e-12 * big,
				      "bin %zu: mixed %.17g Bluestein %.17g (tol 1e-12 x %.3g)",
				      k, a1[k], a2[k], big);
		free(a1);
		free(a2);
		ema_spec_free(s1);
		ema_spec_free(s2);
	}
	free(x);
}
END_TEST

START_TEST(test_scalloping)
{
	/* one tone at bin 500 + d, n = 4096; loss = 1 - P / a with P the
	 * harmonic peak within +-2 bins.  Bounds: rect 1 - 2/pi = 0.3634,
	 * Hann 1 - 8/(3 pi) = 0.1512, flat-top 0.0011 (measured 0.00112 at
	 * d = 1/2); asserted with a 0.1 % (absolute) allowance for the finite
	 * n and the negative-frequency image. */
	static const double bound[3] = { 0.36338, 0.15117, 0.0011 };
	size_t n = 4096, j;
	double *x = malloc(n * sizeof *x), *amp = malloc((n / 2 + 1) * sizeof *amp);
	int w, i;

	for (w = 0; w < 3; w++) {
		ema_spec *s;
		ck_assert_int_eq(ema_spec_alloc(&s, n, (ema_spec_window)w, EMA_SPEC_FFT_AUTO), 0);
		for (i = 0; i <= 10; i++) {
			double d = 0.05 * i, P, f, loss;
			for (j = 0; j < n; j++)
				x[j] = cos(2 * M_PI * (500 + d) * (double)j / (double)n + 0.3);
			ck_assert_int_eq(ema_spec_amplitude(s, x, 1, amp), 0);
			ck_assert_int_eq(ema_spec_harmonic_peak(amp, n / 2 + 1, 1.0, 500 + d, 2.0, &P, &f), 0);
			loss = 1 - P;
			ck_assert_msg(loss <= bound[w] + 1e-3 && loss >= -1e-3,
				      "%s d = %.2f: loss %.6f exceeds the bound %.5f (+0.001)",
				      ema_spec_window_name((ema_spec_window)w), d, loss, bound[w]);
			if (i == 10 && w < 2)	/* the bound is attained half-way */
				ck_assert_msg(loss >= bound[w] - 1e-3,
					      "%s half-bin loss %.6f below %.5f - 0.001",
					      ema_spec_window_name((ema_spec_window)w), loss, bound[w]);
		}
		ema_spec_free(s);
	}
	free(x);
	free(amp);
}
END_TEST

START_TEST(test_harmonic_peak_delta)
{
	/* df = 0.5 Hz: bins at 0, 0.5, ...; f = 10 Hz, delta = 2 Hz covers
	 * 8.0 .. 12.0 inclusive */
	double amp[64] = { 0 }, P, f;

	amp[15] = 9.0;	/* 7.5 Hz: outside */
	amp[25] = 8.0;	/* 12.5 Hz: outside */
	amp[24] = 3.0;	/* 12.0 Hz: on the boundary, inside */
	amp[20] = 2.0;	/* 10.0 Hz */
	ck_assert_int_eq(ema_spec_harmonic_peak(amp, 64, 0.5, 10.0, 2.0, &P, &f), 0);
	ck_assert_abs(P, 3.0, 0.0);
	ck_assert_abs(f, 12.0, 0.0);
	amp[16] = 4.0;	/* 8.0 Hz: lower boundary, inside, now the largest */
	ck_assert_int_eq(ema_spec_harmonic_peak(amp, 64, 0.5, 10.0, 2.0, &P, &f), 0);
	ck_assert_abs(f, 8.0, 0.0);
	/* narrower band */
	ck_assert_int_eq(ema_spec_harmonic_peak(amp, 64, 0.5, 10.0, 0.5, &P, &f), 0);
	ck_assert_abs(f, 10.0, 0.0);
	/* boundary reached through rounding: 3 x (10/3) with delta 2 */
	ck_assert_int_eq(ema_spec_harmonic_peak(amp, 64, 0.5, 3 * (10.0 / 3), 2.0, &P, &f), 0);
	ck_assert_abs(f, 8.0, 0.0);
	/* no bin within delta */
	ck_assert_int_eq(ema_spec_harmonic_peak(amp, 64, 0.5, 10.25, 0.2, &P, &f), EMA_ECONFIG);
	ck_assert_ptr_nonnull(strstr(ema_error_message(), "no spectral bin"));
	ck_assert_int_eq(ema_spec_harmonic_peak(amp, 64, 0.5, 100.0, 2.0, &P, &f), EMA_ECONFIG);
}
END_TEST

START_TEST(test_find_peak_refine)
{
	/* Hann, tone at bin 100.3: the parabola on log-amplitudes brings the
	 * estimate within 0.05 bin (Hann's log-parabola bias is < 0.03 bin);
	 * the unrefined estimate is the bin, 100 */
	size_t n = 2048, j;
	double *x = malloc(n * sizeof *x), *amp = malloc((n / 2 + 1) * sizeof *amp), f, P;
	ema_spec *s;

	ck_assert_int_eq(ema_spec_alloc(&s, n, EMA_SPEC_HANN, EMA_SPEC_FFT_AUTO), 0);
	for (j = 0; j < n; j++)
		x[j] = sin(2 * M_PI * 100.3 * (double)j / (double)n);
	ck_assert_int_eq(ema_spec_amplitude(s, x, 1, amp), 0);
	ck_assert_int_eq(ema_spec_find_peak(amp, n / 2 + 1, 1.0, 80, 120, 0, &f, &P), 0);
	ck_assert_abs(f, 100.0, 0.0);
	ck_assert_int_eq(ema_spec_find_peak(amp, n / 2 + 1, 1.0, 80, 120, 1, &f, &P), 0);
	ck_assert_abs(f, 100.3, 0.05);
	ck_assert_int_eq(ema_spec_find_peak(amp, n / 2 + 1, 1.0, 2000, 3000, 1, &f, &P), EMA_ECONFIG);
	ema_spec_free(s);
	free(x);
	free(amp);
}
END_TEST

START_TEST(test_background)
{
	double amp[101], med;
	size_t k;

	for (k = 0; k < 101; k++)
		amp[k] = (double)(k % 7);	/* values 0..6 */
	amp[50] = 1000;
	/* +-3 Hz at df 1 around 50: bins 47..53 = 5,6,1000,1,2,3,4 -> 4 */
	ck_assert_int_eq(ema_spec_background(amp, 101, 1.0, 50, 3, &med), 0);
	ck_assert_abs(med, 4.0, 0.0);
	ck_assert_int_eq(ema_spec_background(amp, 101, 1.0, 500, 3, &med), EMA_ECONFIG);
}
END_TEST

START_TEST(test_fc)
{
	/* Eq. (34): (2-1)/2 + (4-5)/4 + (3-1)/1 = 0.5 - 0.25 + 2 = 2.25 */
	const double pn[3] = { 2, 4, 1 }, pf[3] = { 1, 5, 3 }, z[3] = { 1, 0, 1 };
	/* spec §11: Table 2 read as increase rates r_h (%), P_n = 1 and
	 * P_f = 1 + r_h/100 give FC = (-r1 - r2 + r3)/100 */
	static const double r[4][3] = {
		{ 46.9832, -11.2515, 111.486 }, { 59.3389, -15.1929, 88.1544 },
		{ 10.7598, -58.4076, 58.8222 }, { 22.3039, -40.7564, 71.6203 } };
	static const double want[4] = { 0.7576, 0.4400, 1.0647, 0.9008 };
	double fc, one[3] = { 1, 1, 1 }, f[3];
	int i, h;

	ck_assert_int_eq(ema_spec_fc(pn, pf, &fc), 0);
	ck_assert_abs(fc, 2.25, 1e-15);
	ck_assert_int_eq(ema_spec_fc(pn, pn, &fc), 0);
	ck_assert_abs(fc, 0.0, 0.0);
	ck_assert_int_eq(ema_spec_fc(z, pf, &fc), EMA_EINPUT);
	ck_assert_ptr_nonnull(strstr(ema_error_message(), "P_n2 is zero"));
	for (i = 0; i < 4; i++) {
		for (h = 0; h < 3; h++)
			f[h] = 1 + r[i][h] / 100;
		ck_assert_int_eq(ema_spec_fc(one, f, &fc), 0);
		ck_assert_abs(fc, want[i], 1e-4);	/* rounded as published */
	}
}
END_TEST

START_TEST(test_envelope_am)
{
	/* x = (1 + m cos(w_m t)) cos(w_c t), carrier and modulation on-bin,
	 * band 800:1200 Hz holds the carrier and both side bands; the
	 * analytic-signal envelope is 1 + m cos(w_m t) (1e-12) and its
	 * amplitude spectrum has m at 50 Hz (1e-12), for both FFT paths */
	const double fs = 4000, m = 0.4;
	size_t n = 4000, j;
	double *x = malloc(n * sizeof *x), *env = malloc(n * sizeof *env),
	       *amp = malloc((n / 2 + 1) * sizeof *amp);
	int e;

	for (j = 0; j < n; j++) {
		double t = (double)j / fs;
		x[j] = (1 + m * cos(2 * M_PI * 50 * t)) * cos(2 * M_PI * 1000 * t) + 0.2;
	}
	for (e = 1; e <= 2; e++) {
		ema_spec *s;
		ck_assert_int_eq(ema_spec_alloc(&s, n, EMA_SPEC_RECT, (ema_spec_fft)e), 0);
		ck_assert_int_eq(ema_spec_envelope(s, x, 1, fs, 800, 1200, env), 0);
		for (j = 0; j < n; j++)
			ck_assert_abs(env[j], 1 + m * cos(2 * M_PI * 50 * (double)j / fs), 1e-12);
		ck_assert_int_eq(ema_spec_amplitude(s, env, 1, amp), 0);
		ck_assert_abs(amp[50], m, 1e-12);
		ck_assert_abs(amp[100], 0.0, 1e-12);
		/* a band with no bin */
		ck_assert_int_eq(ema_spec_envelope(s, x, 1, fs, 5000, 6000, env), EMA_ECONFIG);
		ema_spec_free(s);
	}
	free(x);
	free(env);
	free(amp);
}
END_TEST

START_TEST(test_wavelet_denoise)
{
	/* a smooth signal plus white noise sigma = 0.1; n = 3000 (padded to
	 * 4096).  Asserted: the MAD estimate of sigma within 10 %, the
	 * threshold = sigma sqrt(2 ln 4096), the error RMS at most 0.6 of the
	 * noise RMS (measured 0.51). */
	size_t n = 3000, j;
	double *x = malloc(n * sizeof *x), *clean = malloc(n * sizeof *clean);
	double sg, lam, e0 = 0, e1 = 0;
	gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
	ema_spec_wavelet *w;

	gsl_rng_set(r, 42);
	for (j = 0; j < n; j++) {
		double t = (double)j / (double)n;
		clean[j] = sin(2 * M_PI * 3 * t) + 0.5 * sin(2 * M_PI * 7 * t);
		x[j] = clean[j] + gsl_ran_gaussian(r, 0.1);
		e0 += (x[j] - clean[j]) * (x[j] - clean[j]);
	}
	gsl_rng_free(r);
	ck_assert_int_eq(ema_spec_wavelet_alloc(&w, n, NULL), 0);
	ck_assert_uint_eq(ema_spec_wavelet_padded(w), 4096);
	ck_assert_int_eq(ema_spec_wavelet_member(w), 8);
	ck_assert_int_eq(ema_spec_wavelet_levels(w), 12);
	ck_assert_int_eq(ema_spec_wavelet_denoise(w, x, &sg, &lam), 0);
	for (j = 0; j < n; j++)
		e1 += (x[j] - clean[j]) * (x[j] - clean[j]);
	ck_assert_rel(sg, 0.1, 0.1);
	ck_assert_rel(lam, sg * sqrt(2 * log(4096.0)), 1e-15);
	ck_assert_msg(sqrt(e1 / n) <= 0.6 * sqrt(e0 / n),
		      "denoised RMS error %.6g vs noise %.6g", sqrt(e1 / n), sqrt(e0 / n));
	ema_spec_wavelet_free(w);
	{
		ema_spec_wavelet_opts o = { 5, 0 };
		ck_assert_int_eq(ema_spec_wavelet_alloc(&w, n, &o), EMA_ECONFIG);
		o.member = 4;
		o.levels = 13;
		ck_assert_int_eq(ema_spec_wavelet_alloc(&w, n, &o), EMA_ECONFIG);
	}
	free(x);
	free(clean);
}
END_TEST

START_TEST(test_spec_errors)
{
	ema_spec *s;
	ema_spec_window w;
	double x[4] = { 1, NAN, 2, 3 }, amp[3];

	ck_assert_int_eq(ema_spec_alloc(&s, 1, EMA_SPEC_RECT, EMA_SPEC_FFT_AUTO), EMA_ECONFIG);
	ck_assert_ptr_null(s);
	ck_assert_int_eq(ema_spec_window_parse("hamming", &w), EMA_ECONFIG);
	ck_assert_int_eq(ema_spec_window_parse("flat-top", &w), 0);
	ck_assert_int_eq(w, EMA_SPEC_FLATTOP);
	ck_assert_int_eq(ema_spec_alloc(&s, 4, EMA_SPEC_HANN, EMA_SPEC_FFT_AUTO), 0);
	ck_assert_int_eq(ema_spec_amplitude(s, x, 1, amp), EMA_EINPUT);
	ck_assert_ptr_nonnull(strstr(ema_error_message(), "sample 1"));
	ema_spec_free(s);
	ema_spec_free(NULL);
	ema_spec_wavelet_free(NULL);
}
END_TEST

/* ---- exact harmonics ---- */

/* A period-T signal of u = frac((t - T0) / T) with jumps at u = 0.3, 0.75
 * and 1: three polynomial pieces (coefficients in u, ascending). */
#define HT 0.4
#define HT0 0.11
static const double piece_u[4] = { 0.0, 0.3, 0.75, 1.0 };
static const double piece_c[3][4] = {
	{ 1, 2, -3, 0 }, { -0.5, 0, 0, 1 }, { 2, -1, 0, 0 } };

static double poly(const double *c, double u, int deriv)
{
	double v = 0;
	int k, d;

	for (k = 3; k >= deriv; k--) {
		double f = c[k];
		for (d = 0; d < deriv; d++)
			f *= k - d;
		v = v * u + f;
	}
	return v;
}

typedef struct hctx {
	int calls;
} hctx;

static int eval_pw(void *ctx, double t, double *out)
{
	double u = (t - HT0) / HT;
	int i;

	((hctx *)ctx)->calls++;
	u -= floor(u);
	for (i = 0; i < 3; i++)
		if (u < piece_u[i + 1] || i == 2)
			break;
	/* intervals split at the jumps: nodes are interior, so u is never on
	 * a jump except by rounding at the very end of a piece */
	out[0] = poly(piece_c[i], u, 0);
	out[1] = -2 * out[0] + 0.5;	/* second channel, linear in the first */
	return 0;
}

/* int_a^b p(u) e^{s u} du = [e^{s u} sum_k (-1)^k p^(k)(u) / s^(k+1)] */
static double complex poly_exp_int(const double *c, double a, double b,
				   double complex s)
{
	double complex F[2];
	double ends[2] = { a, b };
	int e, k;

	if (s == 0) {
		double v = 0;
		for (k = 0; k < 4; k++)
			v += c[k] * (pow(b, k + 1) - pow(a, k + 1)) / (k + 1);
		return v;
	}
	for (e = 0; e < 2; e++) {
		double complex acc = 0, sp = s;
		for (k = 0; k <= 3; k++) {
			acc += (k % 2 ? -1.0 : 1.0) * poly(c, ends[e], k) / sp;
			sp *= s;
		}
		F[e] = cexp(s * ends[e]) * acc;
	}
	return F[1] - F[0];
}

/* c_h over whole periods from t_a: 2 e^{2 pi i h (t_a - T0)/T} int_0^1
 * x(u) e^{-2 pi i h u} du (the mean without the 2) */
static double complex exact_coeff(int h, double t_a)
{
	double complex s = -2 * M_PI * I * h, sum = 0;
	int i;

	for (i = 0; i < 3; i++)
		sum += poly_exp_int(piece_c[i], piece_u[i], piece_u[i + 1], s);
	if (h == 0)
		return sum;
	return 2 * cexp(2 * M_PI * I * h * (t_a - HT0) / HT) * sum;
}

static int cmp_d(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;
	return (x > y) - (x < y);
}

START_TEST(test_harm_piecewise)
{
	const double t_a = 0.37, f_b = 1 / HT;
	const int K = 3, H = 6;
	double t_e = t_a + K * HT, bounds[512];
	size_t nb = 0, i;
	int m, j, h;
	ema_harm *acc;
	hctx ctx = { 0 };

	/* boundaries: the jumps from before the window to after it, the
	 * window's ends, and 5 unequal steps per piece */
	for (m = -1; m <= K + 1; m++)
		for (j = 0; j < 3; j++) {
			double u0 = piece_u[j], u1 = piece_u[j + 1];
			static const double frac[5] = { 0, 0.13, 0.4, 0.55, 0.81 };
			int q;
			for (q = 0; q < 5; q++)
				bounds[nb++] = HT0 + (m + u0 + frac[q] * (u1 - u0)) * HT;
		}
	bounds[nb++] = t_a;
	bounds[nb++] = t_e;
	qsort(bounds, nb, sizeof bounds[0], cmp_d);
	ck_assert_int_eq(ema_harm_alloc(&acc, 2, H, f_b, t_a, K, 0), 0);
	for (i = 0; i + 1 < nb; i++)
		ck_assert_int_eq(ema_harm_add(acc, bounds[i], bounds[i + 1], eval_pw, &ctx), 0);
	ck_assert_int_eq(ema_harm_check(acc), 0);
	ck_assert_abs(ema_harm_covered(acc), K * HT, 1e-14);
	for (h = 0; h <= H; h++) {
		double complex want = exact_coeff(h, t_a);
		double re, im, amp, phase;
		ck_assert_int_eq(ema_harm_coeff(acc, 0, h, &re, &im), 0);
		ck_assert_msg(cabs(re + I * im - want) <= 1e-10,
			      "h = %d: c = %.17g%+.17gi, want %.17g%+.17gi (tol 1e-10)",
			      h, re, im, creal(want), cimag(want));
		/* channel 1 = -2 x + 0.5: -2 c_h (+0.5 in the mean) */
		ck_assert_int_eq(ema_harm_amplitude(acc, 1, h, &amp, &phase), 0);
		ck_assert_abs(amp, cabs(-2 * want + (h == 0 ? 0.5 : 0)), 1e-10);
	}
	/* an interval outside the window costs nothing */
	ctx.calls = 0;
	ck_assert_int_eq(ema_harm_add(acc, t_e, t_e + 1, eval_pw, &ctx), 0);
	ck_assert_int_eq(ema_harm_add(acc, 0, t_a, eval_pw, &ctx), 0);
	ck_assert_int_eq(ctx.calls, 0);
	ck_assert_int_eq(ema_harm_add(acc, 1.0, 0.5, eval_pw, &ctx), EMA_ECONFIG);
	/* a skipped interval is caught */
	ema_harm_reset(acc);
	for (i = 0; i + 1 < nb; i++)
		if (!(bounds[i] >= t_a + HT && bounds[i] < t_a + 1.2 * HT))
			ck_assert_int_eq(ema_harm_add(acc, bounds[i], bounds[i + 1], eval_pw, &ctx), 0);
	ck_assert_int_eq(ema_harm_check(acc), EMA_ECONFIG);
	ck_assert_int_eq(ema_harm_coeff(acc, 2, 0, &t_e, &t_e), EMA_ECONFIG);
	ema_harm_free(acc);
	ema_harm_free(NULL);
}
END_TEST

typedef struct cosctx {
	double f_b, t_a, a, phi;
	int h;
} cosctx;

static int eval_cos(void *ctx, double t, double *out)
{
	cosctx *c = ctx;
	out[0] = c->a * cos(2 * M_PI * c->h * c->f_b * (t - c->t_a) + c->phi) + 1.25;
	return 0;
}

START_TEST(test_harm_phase_window)
{
	/* a cos(2 pi h f_b (t - t_a) + phi) gives c_h = a e^{i phi} (1e-12),
	 * over K = 382 periods of 40.29 Hz after t_settle = 0.5 s (the
	 * paper's run), 0.1 ms steps */
	cosctx c = { 40.29, 0.5, 0.8, 0.7, 2 };
	double t_a, t_e, t, amp, phase, re, im;
	int K, h;
	ema_harm *acc;

	ck_assert_int_eq(ema_harm_window(0.5, 10.0, 1 / 40.29, &K, &t_a, &t_e), 0);
	ck_assert_int_eq(K, 382);
	ck_assert_abs(t_e, 0.5 + 382 / 40.29, 1e-13);
	ck_assert_int_eq(ema_harm_alloc(&acc, 1, 3, c.f_b, t_a, K, 0), 0);
	for (t = 0; t < 10.0; t += 1e-4) {
		double t1 = fmin(t + 1e-4, 10.0);
		/* the window end is an interval boundary */
		if (t < t_e && t1 > t_e) {
			ck_assert_int_eq(ema_harm_add(acc, t, t_e, eval_cos, &c), 0);
			ck_assert_int_eq(ema_harm_add(acc, t_e, t1, eval_cos, &c), 0);
		} else {
			ck_assert_int_eq(ema_harm_add(acc, t, t1, eval_cos, &c), 0);
		}
	}
	ck_assert_int_eq(ema_harm_check(acc), 0);
	ck_assert_int_eq(ema_harm_amplitude(acc, 0, 2, &amp, &phase), 0);
	ck_assert_abs(amp, 0.8, 1e-12);
	ck_assert_abs(phase, 0.7, 1e-12);
	ck_assert_int_eq(ema_harm_coeff(acc, 0, 0, &re, &im), 0);
	ck_assert_abs(re, 1.25, 1e-12);
	for (h = 1; h <= 3; h += 2) {
		ck_assert_int_eq(ema_harm_amplitude(acc, 0, h, &amp, NULL), 0);
		ck_assert_abs(amp, 0.0, 1e-12);
	}
	ema_harm_free(acc);
	/* a whole number of periods computed with rounding is kept whole */
	ck_assert_int_eq(ema_harm_window(0, 1, 0.1, &K, &t_a, &t_e), 0);
	ck_assert_int_eq(K, 10);
	ck_assert_int_eq(ema_harm_window(0.5, 0.5 + 7 * 0.013, 0.013, &K, &t_a, &t_e), 0);
	ck_assert_int_eq(K, 7);
	ck_assert_int_eq(ema_harm_window(0.5, 0.51, 0.1, &K, &t_a, &t_e), EMA_ECONFIG);
	ck_assert_ptr_nonnull(strstr(ema_error_message(), "shorter than one period"));
	ck_assert_int_eq(ema_harm_alloc(&acc, 0, 3, 1, 0, 1, 0), EMA_ECONFIG);
}
END_TEST

/* ---- records ---- */

static char *tmpdir_path;

static const char *write_tmp(const char *name, const char *text)
{
	static char path[512];
	FILE *f;

	snprintf(path, sizeof path, "%s/%s", tmpdir_path, name);
	f = fopen(path, "wb");
	ck_assert_ptr_nonnull(f);
	fputs(text, f);
	fclose(f);
	return path;
}

static void setup_tmp(void) { tmpdir_path = ema_test_tmpdir(); }
static void teardown_tmp(void) { ema_test_rmdir(tmpdir_path); tmpdir_path = NULL; }

START_TEST(test_record_ok)
{
	const char *p = write_tmp("ok.csv",
		"\"t\", a ,b,c\r\n0.0,1,2,3\r\n0.001,4,5,6\r\n0.002,7,8,9\r\n\r\n");
	ema_record_opts o = { 0, "c, a", 0, 0, 0, 0 };
	ema_record *r;

	ck_assert_int_eq(ema_record_read(p, &o, &r), 0);
	ck_assert_uint_eq(r->n, 3);
	ck_assert_uint_eq(r->nchan, 2);
	ck_assert_str_eq(r->names[0], "c");
	ck_assert_str_eq(r->names[1], "a");
	ck_assert_rel(r->rate, 1000, 1e-12);
	ck_assert_int_eq(r->has_time, 1);
	ck_assert_abs(ema_record_channel(r, 0)[2], 9, 0);
	ck_assert_abs(ema_record_channel(r, 1)[1], 4, 0);
	ck_assert_int_eq(ema_record_find(r, "a"), 1);
	ck_assert_int_eq(ema_record_find(r, "t"), -1);
	ema_record_free(r);
	/* all channels, and a stated rate that agrees */
	o.channels = NULL;
	o.rate = 1000;
	ck_assert_int_eq(ema_record_read(p, &o, &r), 0);
	ck_assert_uint_eq(r->nchan, 3);
	ema_record_free(r);
	/* no time column: the stated rate */
	p = write_tmp("notime.csv", "x,y\n1,2\n3,4\n");
	o.rate = 250;
	ck_assert_int_eq(ema_record_read(p, &o, &r), 0);
	ck_assert_abs(r->rate, 250, 0);
	ck_assert_int_eq(r->has_time, 0);
	ck_assert_abs(ema_record_channel(r, 1)[1], 4, 0);
	ema_record_free(r);
	ema_record_free(NULL);
}
END_TEST

static void expect_bad(const char *name, const char *text, double rate,
		       const char *channels, int status, const char *msg)
{
	const char *p = write_tmp(name, text);
	ema_record_opts o = { rate, channels, 0, 0, 0, 0 };
	ema_record *r = (ema_record *)1;
	int rc = ema_record_read(p, &o, &r);

	ck_assert_msg(rc == status, "%s: status %d (%s), want %d; message: %s",
		      name, rc, ema_strerror(rc), status, ema_error_message());
	ck_assert_ptr_null(r);
	ck_assert_msg(strstr(ema_error_message(), msg) != NULL,
		      "%s: message '%s' lacks '%s'", name, ema_error_message(), msg);
	ck_assert_msg(strstr(ema_error_message(), name) != NULL,
		      "%s: message '%s' does not name the file", name, ema_error_message());
}

START_TEST(test_record_errors)
{
	expect_bad("nonnum.csv", "t,a\n0,1\n0.5,abc\n", 0, NULL, EMA_EINPUT,
		   "nonnum.csv:3: column 2 ('a'): 'abc' is not a number");
	expect_bad("trail.csv", "t,a\n0,1\n0.5,2x\n", 0, NULL, EMA_EINPUT,
		   ":3: column 2 ('a'): '2x' is not a number");
	expect_bad("nan.csv", "t,a\n0,1\n0.5,nan\n", 0, NULL, EMA_EINPUT,
		   ":3: column 2 ('a'): 'nan' is not a finite number");
	expect_bad("short.csv", "t,a,b\n0,1,2\n0.5,2\n", 0, NULL, EMA_EINPUT,
		   "short.csv:3: 2 fields, the header has 3 (ragged row)");
	expect_bad("long.csv", "t,a\n0,1\n0.5,2,3,4\n", 0, NULL, EMA_EINPUT,
		   "long.csv:3: 4 fields, the header has 2 (ragged row)");
	expect_bad("emptyfield.csv", "t,a,b\n0,1,2\n0.5,,3\n", 0, NULL, EMA_EINPUT,
		   ":3: column 2 ('a') is empty");
	expect_bad("mono.csv", "t,a\n0,1\n0.5,2\n0.5,3\n", 0, NULL, EMA_EINPUT,
		   "mono.csv:4: column 1 ('t'): time 0.5 s does not increase");
	expect_bad("uneven.csv", "t,a\n0,1\n1,2\n2.1,3\n3,4\n", 0, NULL, EMA_EINPUT,
		   "uneven.csv:4: time 2.1");
	expect_bad("empty.csv", "", 0, NULL, EMA_EINPUT, "empty file");
	expect_bad("blank.csv", "\n \n", 0, NULL, EMA_EINPUT, "empty file");
	expect_bad("header.csv", "t,a\n", 0, NULL, EMA_EINPUT, "no data rows");
	expect_bad("unknown.csv", "t,a,b\n0,1,2\n1,2,3\n", 0, "a,zz", EMA_EINPUT,
		   "no column 'zz' (columns: t, a, b)");
	expect_bad("norate.csv", "a,b\n1,2\n", 0, NULL, EMA_EINPUT,
		   "no time column");
	expect_bad("rate.csv", "t,a\n0,1\n0.001,2\n", 500, NULL, EMA_EINPUT,
		   "stated rate 500 Hz disagrees");
	expect_bad("onlytime.csv", "time\n0\n1\n", 0, NULL, EMA_EINPUT,
		   "no channel columns");
	{
		ema_record *r;
		ck_assert_int_eq(ema_record_read("/nonexistent/x.csv", NULL, &r), EMA_EIO);
		ck_assert_ptr_nonnull(strstr(ema_error_message(), "/nonexistent/x.csv"));
	}
}
END_TEST

Suite *make_suite(void)
{
	Suite *s = suite_create("spec");
	TCase *tc;

	tc = ema_tcase(s, "fft", 1, 60);
	tcase_add_test(tc, test_parseval);
	tcase_add_test(tc, test_nyquist_dc);
	tcase_add_test(tc, test_bluestein_matches_mixed);
	tcase_add_test(tc, test_spec_errors);
	tc = ema_tcase(s, "windows", 0, 60);
	tcase_add_test(tc, test_on_bin_sines);
	tcase_add_test(tc, test_scalloping);
	tcase_add_test(tc, test_find_peak_refine);
	tc = ema_tcase(s, "peaks", 1, 60);
	tcase_add_test(tc, test_harmonic_peak_delta);
	tcase_add_test(tc, test_background);
	tcase_add_test(tc, test_fc);
	tcase_add_test(tc, test_envelope_am);
	tcase_add_test(tc, test_wavelet_denoise);
	tc = ema_tcase(s, "harmonics", 1, 60);
	tcase_add_test(tc, test_harm_piecewise);
	tc = ema_tcase(s, "harmonics_long", 0, 60);
	tcase_add_test(tc, test_harm_phase_window);
	tc = ema_tcase(s, "records", 1, 60);
	tcase_add_checked_fixture(tc, setup_tmp, teardown_tmp);
	tcase_add_test(tc, test_record_ok);
	tcase_add_test(tc, test_record_errors);
	return s;
}

EMA_TEST_MAIN()
