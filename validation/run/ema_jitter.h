/* ema_jitter.h - a system whose right-hand side sees its state perturbed
 * by a few units in the last place: the measurement of a run's rounding
 * floor (issue 10).
 *
 * Rounding in a double-precision run enters at every right-hand side:
 * the model sums large cancelling terms (preload forces of tens of
 * newtons whose differences are the small vibration), so each evaluation
 * carries an error of order DBL_EPSILON times the terms that cancel, not
 * times the result.  Evaluating f(t, y~) with y~_i = y_i (1 + u_i ulps
 * DBL_EPSILON), u_i uniform in [-1, 1) and fresh at every call, injects
 * errors of exactly that kind (the positions carry the static preload
 * deflection, so J dy is DBL_EPSILON times the preload accelerations).
 * Rerunning a quantity with different seeds and taking the spread of the
 * results measures how far rounding moves it; a refinement in rtol cannot
 * see that part (it does not shrink with rtol).
 *
 * Random numbers: GSL's gsl_rng_mt19937, seeded with `seed` (reproducible).
 * Ownership: ema_jitter_init allocates the generator; ema_jitter_free
 * (a zeroed or failed-init ema_jitter accepted) releases it.  The inner
 * system must outlive the wrapper.
 */
#ifndef EMA_JITTER_H
#define EMA_JITTER_H

#include "ema_system.h"

#include <gsl/gsl_rng.h>

#define EMA_JITTER_MAXDIM 64
/* The measurement's rule: EMA_JITTER_RUNS reruns (seeds 1, 2, ...) with
 * EMA_JITTER_ULPS units in the last place; the floor is EMA_JITTER_FS
 * times the largest distance of a rerun from the plain run. */
#define EMA_JITTER_ULPS 4.0
#define EMA_JITTER_RUNS 3
#define EMA_JITTER_FS 3.0

typedef struct ema_jitter {
	const ema_system *in;
	double ulps;
	gsl_rng *rng;
	double y[EMA_JITTER_MAXDIM];
	ema_system sys;		/* the wrapper: hand &sys to the driver */
} ema_jitter;

/* Wrap in (dim <= EMA_JITTER_MAXDIM) with perturbations of ulps units
 * (> 0) in the last place, seeded with seed.  0 or an error status. */
int ema_jitter_init(ema_jitter *j, const ema_system *in, double ulps, unsigned long seed);
void ema_jitter_free(ema_jitter *j);

/* The rounding floor of a quantity from its plain value q0 and its
 * values q[0..n-1] in n jittered reruns: EMA_JITTER_FS max |q_k - q0|
 * (NaN if any value is not finite). */
double ema_jitter_floor(double q0, const double *q, int n);

#endif
