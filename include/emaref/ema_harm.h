/* ema_harm.h - exact steady-state harmonics (spec §10, "exact method").
 *
 * After t_settle the response is periodic with period T_b = 1/f_b, so its
 * harmonic amplitudes are defined without windowing or resolution:
 *   c_h = (2 / (K T_b)) int_{t_a}^{t_a + K T_b} x(t) exp(-2 pi i h f_b (t - t_a)) dt,
 *   P_h = |c_h|,   h = 1 .. H,  t_a = t_settle,  K >= 1 whole periods,
 * and c_0 = (1 / (K T_b)) int x dt is the mean.  With these conventions
 * x(t) = c_0 + Re sum_h c_h exp(2 pi i h f_b (t - t_a)), i.e. a component
 * a cos(2 pi h f_b (t - t_a) + phi) has c_h = a exp(i phi).
 *
 * The integral is accumulated interval by interval during integration:
 * ema_harm_add() integrates over the intersection of [t0, t1] with the
 * window by n-point Gauss-Legendre quadrature (GSL
 * gsl_integration_glfixed_table; default n = 8, exact for polynomials of
 * degree 15, so a step's degree-4/5 dense output times the smooth kernel
 * is integrated to rounding for steps short against the period of the
 * highest harmonic).  The caller (the integration driver) guarantees that
 * the window's ends and every event (jump of x or of a derivative) are
 * interval boundaries, that the intervals do not overlap, and that eval()
 * returns the channel values from the step's dense output.  An interval
 * that misses the window returns at once without calling eval(), so the
 * accumulator costs nothing outside the window.
 *
 * The kernel phase is reduced exactly to whole cycles (u = (t - t_a) f_b h,
 * angle 2 pi (u - round(u))) before the sine and cosine, and the interval
 * contributions are added with Neumaier's compensated summation, so the
 * sum over ~10^5 steps loses no more than the quadrature itself.
 *
 * Ownership: ema_harm_alloc() creates, ema_harm_free() frees (NULL
 * accepted); nothing is allocated after creation.
 */
#ifndef EMA_HARM_H
#define EMA_HARM_H

#include "ema_export.h"
#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Default number of Gauss-Legendre nodes per interval. */
#define EMA_HARM_NODES 8

/* The exact-harmonics window for a run from t_settle to t_end with ball
 * period T_b: K = the number of whole periods that fit (a count within
 * 8 DBL_EPSILON of an integer is taken as that integer), t_a = t_settle,
 * t_e = t_a + K T_b (never beyond t_end).  Returns 0 or EMA_ECONFIG when
 * T_b <= 0, t_end <= t_settle or not even one period fits (the message
 * gives the numbers). */
EMAREF_API int ema_harm_window(double t_settle, double t_end, double T_b, int *K,
			       double *t_a, double *t_e);

typedef struct ema_harm ema_harm;

/* An accumulator for nchan channels and harmonics 0 .. nharm of f_b over
 * [t_a, t_a + K / f_b]; nodes Gauss-Legendre points per interval (0 =
 * EMA_HARM_NODES).  Returns 0, EMA_ECONFIG (nchan = 0, nharm < 1,
 * f_b <= 0, K < 1, nodes < 0 or > 64) or EMA_ENOMEM. */
EMAREF_API int ema_harm_alloc(ema_harm **h, size_t nchan, int nharm, double f_b,
			      double t_a, int K, int nodes);
EMAREF_API void ema_harm_free(ema_harm *h);
/* Forget what was accumulated (same window). */
EMAREF_API void ema_harm_reset(ema_harm *h);

/* The window [*t_a, *t_e]. */
EMAREF_API void ema_harm_get_window(const ema_harm *h, double *t_a, double *t_e);

/* Integrate over [t0, t1] intersected with the window.  eval(ctx, t, out)
 * writes the nchan channel values at t and returns 0 or a negative
 * ema_status, which is returned unchanged.  Returns EMA_ECONFIG when
 * t1 < t0 or either is not finite, EMA_EINPUT when eval gives a
 * non-finite value (the message names channel and time). */
EMAREF_API int ema_harm_add(ema_harm *h, double t0, double t1,
			    int (*eval)(void *ctx, double t, double *out), void *ctx);

/* Length of the window covered so far by ema_harm_add (seconds). */
EMAREF_API double ema_harm_covered(const ema_harm *h);
/* 0 when the covered length equals K T_b to 64 DBL_EPSILON (t_e + |t_a|),
 * else EMA_ECONFIG with both lengths in the message: call it before
 * reading results to catch a driver that skipped part of the window. */
EMAREF_API int ema_harm_check(const ema_harm *h);

/* The complex coefficient c_h (h = 0 .. nharm) of channel chan;
 * returns 0 or EMA_ECONFIG for an index out of range. */
EMAREF_API int ema_harm_coeff(const ema_harm *h, size_t chan, int harm, double *re,
			      double *im);
/* P_h = |c_h| and the phase arg c_h in (-pi, pi] (phase may be NULL). */
EMAREF_API int ema_harm_amplitude(const ema_harm *h, size_t chan, int harm,
				  double *amp, double *phase);

#ifdef __cplusplus
}
#endif

#endif
