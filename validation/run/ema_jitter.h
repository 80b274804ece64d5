/* ema_jitter.h - a system whose right-hand side sees its state perturbed
 * by a few units in the last place: the measurement of a run's rounding
 * floor (issue 10).
 *
 * Rounding in a double-precision run enters in two ways, both of size
 * DBL_EPSILON times the magnitudes involved, not times the result: the
 * model sums large cancelling terms (preload forces of tens of newtons
 * whose differences are the small vibration), and every stored position,
 * which carries the static preload deflection, is rounded at every step
 * (a random walk of ulp-sized errors in the state).  The wrapper
 * reproduces both: it keeps an offset d_i per component, adds to it
 * u ulps DBL_EPSILON |y_i| (u uniform in [-1, 1), fresh at every call)
 * and evaluates f(t, y + d).  So the rhs sees a fresh perturbation of
 * the size of its own rounding at every call and a random-walk state
 * error at least as large as the stored state's rounding (one increment
 * per call, several calls per step).  Rerunning a quantity with
 * different seeds and taking the spread of the results measures how far
 * rounding moves it; a refinement in rtol cannot see that part (it does
 * not shrink with rtol).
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
#define EMA_JITTER_ULPS 0.5
#define EMA_JITTER_RUNS 3
#define EMA_JITTER_FS 3.0

typedef struct ema_jitter {
	const ema_system *in;
	double ulps;
	gsl_rng *rng;
	double y[EMA_JITTER_MAXDIM];
	double d[EMA_JITTER_MAXDIM];	/* the random-walk offsets */
	ema_system sys;		/* the wrapper: hand &sys to the driver */
} ema_jitter;

/* Wrap in (dim <= EMA_JITTER_MAXDIM) with random-walk increments of up
 * to ulps units (> 0) in the last place per call, seeded with seed.  0 or
 * an error status. */
int ema_jitter_init(ema_jitter *j, const ema_system *in, double ulps, unsigned long seed);
void ema_jitter_free(ema_jitter *j);

/* The rounding floor of a quantity from its plain value q0 and its
 * values q[0..n-1] in n jittered reruns: EMA_JITTER_FS max |q_k - q0|
 * (NaN if any value is not finite). */
double ema_jitter_floor(double q0, const double *q, int n);

#endif
