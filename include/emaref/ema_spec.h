/* ema_spec.h - amplitude spectra of sampled records (spec §10, paper method),
 * harmonic peaks, the fault characteristic of Eq. (34), the envelope
 * spectrum and wavelet denoising.
 *
 * Amplitude spectrum.  For a record x_0 .. x_{n-1} sampled at f_s: the mean
 * is removed, the window w is applied, y_j = (x_j - mean) w_j, and with
 * X_k = sum_j y_j exp(-2 pi i j k / n) the one-sided amplitude is
 *   A_0 = |X_0| / S,  A_k = 2 |X_k| / S (0 < k < n/2),  A_{n/2} = |X_{n/2}| / S
 * (the last only for even n), S = sum_j w_j, at f_k = k f_s / n,
 * k = 0 .. floor(n/2).  A sine of amplitude a exactly on bin k (0 < k < n/2)
 * gives A_k = a for every window below.
 *
 * Windows are the periodic (DFT-even) cosine sums w_j = sum_m (-1)^m a_m
 * cos(2 pi m j / n): rectangular (a_0 = 1); Hann (1/2, 1/2); flat-top with
 * the coefficients of MATLAB's flattopwin / the SRS flat-top (0.21557895,
 * 0.41663158, 0.277263158, 0.083578947, 0.006947368).  Worst-case
 * scalloping (a tone half-way between two bins, n large): rectangular
 * 1 - 2/pi = 36.3 %, Hann 1 - 8/(3 pi) = 15.1 %, flat-top 0.11 %
 * (tests/test_spec.c asserts these bounds).
 *
 * FFT.  Any length n >= 2.  When every prime factor of n is at most
 * EMA_SPEC_MAX_RADIX, GSL's mixed-radix transforms are used
 * (gsl_fft_real_transform, gsl_fft_complex_inverse).  GSL's generic
 * odd-prime pass costs O(n p) for a prime factor p (0.5 s for the CWRU
 * record of 121 991 = 43 x 2837 samples) and loses accuracy (relative
 * errors of 4e-12 measured for n = 1201, prime), so for lengths with a larger
 * prime factor the DFT of length n is evaluated exactly (to rounding) by
 * Bluestein's chirp-z identity 2jk = j^2 + k^2 - (k - j)^2 as a cyclic
 * convolution of power-of-two length m >= 2n - 1 through GSL's radix-2
 * complex FFT (L. I. Bluestein, IEEE Trans. Audio Electroacoust. 18 (1970)
 * 451-455).  The chirp phases pi j^2 / n are reduced exactly in integers
 * (j^2 mod 2n) before the sine and cosine.  Both paths give the same
 * X_k to a few ulps times log2 m; the tests compare them.
 *
 * Envelope (rolling-element diagnosis; R. B. Randall & J. Antoni, Mech.
 * Syst. Signal Process. 25 (2011) 485-520): the mean is removed, the DFT
 * is band-passed by a rectangular mask lo <= f_k <= hi, the analytic signal
 * z = IDFT(Z) is formed with Z_k = 2 X_k for 0 < k < n/2, Z_0 = X_0,
 * Z_{n/2} = X_{n/2} (even n), Z_k = 0 for the negative frequencies (the
 * discrete Hilbert transform of Marple, IEEE Trans. Signal Process. 47
 * (1999) 2600-2603), and the envelope is |z_j|.  Its amplitude spectrum is
 * then taken exactly as above (mean removed, windowed): the envelope
 * spectrum.
 *
 * Wavelet denoising (Donoho & Johnstone, Biometrika 81 (1994) 425-455,
 * "VisuShrink"): GSL's orthogonal Daubechies DWT (gsl_wavelet_daubechies,
 * default member 8 = db4, four vanishing moments, periodic boundary) of the
 * record extended to the next power of two N by half-sample symmetric
 * extension on the right (x_{n+i} = x_{n-1-i}); soft thresholding
 * d <- sign(d) max(|d| - lambda, 0) of the detail coefficients of the
 * `levels` finest levels (default 0 = every level); universal threshold
 * lambda = sigma sqrt(2 ln N) with sigma = median(|d_finest|) / 0.6744897501960817
 * (the MAD of the finest details, the Gaussian-consistent scale); inverse
 * DWT and cropping back to n samples.
 *
 * Ownership: ema_spec and ema_spec_wavelet objects are created by their
 * _alloc function and freed by their _free (NULL accepted).  They hold
 * every buffer and table for one length, so repeated transforms allocate
 * nothing.  A workspace is not thread-safe; use one per thread.
 * Arguments are validated before any GSL call so that GSL's error handler
 * is never reached; allocation failures return EMA_ENOMEM.
 */
#ifndef EMA_SPEC_H
#define EMA_SPEC_H

#include "ema_export.h"
#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Largest prime factor handled by GSL's mixed-radix passes; above it the
 * Bluestein path is used (GSL's own optimised radices are 2 .. 7; a generic
 * prime pass of p <= 64 costs no more than the Bluestein overhead). */
#define EMA_SPEC_MAX_RADIX 64

typedef enum ema_spec_window {
	EMA_SPEC_RECT = 0,	/* rectangular (the paper; default) */
	EMA_SPEC_HANN = 1,
	EMA_SPEC_FLATTOP = 2
} ema_spec_window;

typedef enum ema_spec_fft {
	EMA_SPEC_FFT_AUTO = 0,	/* mixed radix when possible, else Bluestein */
	EMA_SPEC_FFT_MIXED = 1,	/* always GSL mixed radix */
	EMA_SPEC_FFT_BLUESTEIN = 2	/* always Bluestein (for tests) */
} ema_spec_fft;

/* "rect", "hann", "flattop"; never NULL. */
EMAREF_API const char *ema_spec_window_name(ema_spec_window w);
/* Parse a window name ("rect"/"rectangular", "hann", "flattop"/"flat-top");
 * EMA_ECONFIG naming the accepted values otherwise. */
EMAREF_API int ema_spec_window_parse(const char *name, ema_spec_window *w);

typedef struct ema_spec ema_spec;

/* A workspace for records of length n >= 2 with window w.
 * Returns 0, EMA_ECONFIG (n < 2, unknown window) or EMA_ENOMEM. */
EMAREF_API int ema_spec_alloc(ema_spec **s, size_t n, ema_spec_window w,
			      ema_spec_fft fft);
/* A zero-padded workspace: records of nd >= 2 samples, mean removed and
 * windowed over those nd samples (S = sum of the nd window values), then
 * padded with zeros to the transform length n >= nd; bin k is at
 * k f_s / n, nbins = floor(n/2) + 1.  Padding interpolates the spectrum of
 * the same record (it adds no resolution), so a line between two bins of
 * the unpadded spectrum is read closer to its height.  ema_spec_alloc(s, n,
 * ...) is ema_spec_alloc_padded(s, n, n, ...).  ema_spec_envelope needs
 * nd = n.  Returns as ema_spec_alloc, EMA_ECONFIG also for n < nd. */
EMAREF_API int ema_spec_alloc_padded(ema_spec **s, size_t nd, size_t n,
				     ema_spec_window w, ema_spec_fft fft);
EMAREF_API void ema_spec_free(ema_spec *s);

EMAREF_API size_t ema_spec_length(const ema_spec *s);	/* transform length */
EMAREF_API size_t ema_spec_data_length(const ema_spec *s);	/* record length */
/* floor(n/2) + 1 amplitude bins. */
EMAREF_API size_t ema_spec_nbins(const ema_spec *s);
EMAREF_API ema_spec_window ema_spec_get_window(const ema_spec *s);
/* The sum S of the window's samples. */
EMAREF_API double ema_spec_window_sum(const ema_spec *s);
/* 1 when the Bluestein path is in use. */
EMAREF_API int ema_spec_uses_bluestein(const ema_spec *s);

/* One-sided amplitude spectrum of x[j * stride], j < n, into
 * amp[0 .. nbins-1] (same units as x), bin k at k f_s / n.  x is not
 * modified.  Returns 0 or EMA_EINPUT if x holds a non-finite value. */
EMAREF_API int ema_spec_amplitude(ema_spec *s, const double *x, size_t stride,
				  double *amp);

/* Envelope |z_j| of x[j * stride] band-passed to lo <= f <= hi (Hz) at
 * sample rate fs, into env[0 .. n-1] (may not alias x).  lo = 0 and
 * hi >= fs/2 keep the full band.  Returns 0, EMA_ECONFIG (fs <= 0,
 * lo < 0, hi <= lo, or no bin in the band) or EMA_EINPUT (non-finite x). */
EMAREF_API int ema_spec_envelope(ema_spec *s, const double *x, size_t stride,
				 double fs, double lo, double hi, double *env);

/* Harmonic peak (spec §10): the largest amp[k] with |k df - f| <= delta
 * (the comparison carries a slack of 4 DBL_EPSILON f_k so that a bin on
 * the boundary counts); *peak and *f_peak receive the amplitude and its
 * bin frequency.  Returns 0, or EMA_ECONFIG when no bin lies in the band
 * (delta < df/2, f beyond the last bin) or df, delta are not positive. */
EMAREF_API int ema_spec_harmonic_peak(const double *amp, size_t nbins, double df,
				      double f, double delta, double *peak,
				      double *f_peak);

/* Strongest bin with lo <= f_k <= hi (DC excluded).  With refine != 0 the
 * frequency is refined by fitting a parabola through the logarithms of the
 * peak bin and its two neighbours (exact for a Gaussian line shape, within
 * a few hundredths of a bin for Hann; the offset is clamped to +-1/2 bin
 * and not applied at the spectrum's ends or to a zero neighbour).
 * *f gets the frequency, *peak (may be NULL) the bin's amplitude.
 * Returns 0 or EMA_ECONFIG (empty band, lo >= hi). */
EMAREF_API int ema_spec_find_peak(const double *amp, size_t nbins, double df,
				  double lo, double hi, int refine, double *f,
				  double *peak);

/* Median of amp[k] over |k df - f| <= halfwidth, into *median: the
 * "background" a line is judged against (peak / median is the background
 * ratio; CWRU README uses +-25 Hz).  Returns 0, EMA_ECONFIG (no bin) or
 * EMA_ENOMEM (a scratch copy is made). */
EMAREF_API int ema_spec_background(const double *amp, size_t nbins, double df,
				   double f, double halfwidth, double *median);

/* Convenience for simulations: amplitude spectrum of x (stride) at rate fs
 * into the workspace's own buffer, then the peaks P[h-1], f_peak[h-1]
 * (f_peak may be NULL) for h = 1 .. nharm around h f_b with half-width
 * delta.  Returns as ema_spec_amplitude / ema_spec_harmonic_peak. */
EMAREF_API int ema_spec_harmonics(ema_spec *s, const double *x, size_t stride,
				  double fs, double f_b, double delta, int nharm,
				  double *P, double *f_peak);
/* The amplitude buffer filled by the last ema_spec_harmonics (nbins). */
EMAREF_API const double *ema_spec_last_amplitude(const ema_spec *s);

/* Fault characteristic, Eq. (34), from the normal (pn) and faulty (pf)
 * peaks at f_b, 2 f_b, 3 f_b:
 *   FC = (Pn1 - Pf1)/Pn1 + (Pn2 - Pf2)/Pn2 + (Pf3 - Pn3)/Pn3.
 * Returns 0 or EMA_EINPUT when a normal peak is zero or a value is not
 * finite (the message names which). */
EMAREF_API int ema_spec_fc(const double pn[3], const double pf[3], double *fc);

/* Wavelet denoising workspace for records of length n >= 2. */
typedef struct ema_spec_wavelet_opts {
	int member;	/* Daubechies member k (4, 6, ..., 20); 0 = 8 (db4) */
	int levels;	/* finest detail levels thresholded; 0 = all */
} ema_spec_wavelet_opts;

typedef struct ema_spec_wavelet ema_spec_wavelet;

/* o may be NULL (defaults).  Returns 0, EMA_ECONFIG (n < 2, member not
 * an even number in 4..20, levels < 0 or more than log2 N) or
 * EMA_ENOMEM. */
EMAREF_API int ema_spec_wavelet_alloc(ema_spec_wavelet **w, size_t n,
				      const ema_spec_wavelet_opts *o);
EMAREF_API void ema_spec_wavelet_free(ema_spec_wavelet *w);
/* The padded power-of-two length N, the member and levels in force
 * (levels resolved: 0 becomes log2 N). */
EMAREF_API size_t ema_spec_wavelet_padded(const ema_spec_wavelet *w);
EMAREF_API int ema_spec_wavelet_member(const ema_spec_wavelet *w);
EMAREF_API int ema_spec_wavelet_levels(const ema_spec_wavelet *w);

/* Denoise x[0 .. n-1] in place.  sigma and lambda (either may be NULL)
 * receive the noise scale and the threshold used.  Returns 0 or
 * EMA_EINPUT (non-finite x). */
EMAREF_API int ema_spec_wavelet_denoise(ema_spec_wavelet *w, double *x, double *sigma,
					double *lambda);

#ifdef __cplusplus
}
#endif

#endif
