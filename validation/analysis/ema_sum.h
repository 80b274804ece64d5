/* ema_sum.h - Neumaier's compensated summation (A. Neumaier, "Rundungs-
 * fehleranalyse einiger Verfahren zur Summation endlicher Summen", ZAMM 54,
 * 1974), the one used by every accumulator of emaref: the harmonic
 * integrals (ema_harm.c), the quadrature of the integrator's nodes and the
 * covered window of a run (run/ema_quad.c, run/ema_run.c).
 *
 * The sum is *s + *c: *s the running sum, *c the rounding errors it lost.
 * Unlike Kahan's, the branch takes the error from the larger of *s and v,
 * so an addend larger than the sum loses nothing either.  Inline so that
 * the accumulators' inner loops keep it unrolled, as a static function in
 * each file did; the operations and their order are the same everywhere
 * (with -ffp-contract=off, no fused multiply-add can change them).
 */
#ifndef EMA_SUM_H
#define EMA_SUM_H

#include <math.h>

/* Neumaier's compensated *s += v (*c the compensation). */
static inline void ema_neumaier(double *s, double *c, double v)
{
	double t = *s + v;

	if (fabs(*s) >= fabs(v))
		*c += (*s - t) + v;
	else
		*c += (v - t) + *s;
	*s = t;
}

#endif
