/* ema_calib.h - bounded minimisation on the unit cube: multi-start from
 * Sobol points, then Nelder-Mead (gsl_multimin nmsimplex2) from the best
 * starts, on the unbounded variables z with u = (1 + sin z) / 2, so that
 * every trial point lies in the box and the edges are reachable.
 *
 * The objective may return NaN or inf for a point where the model failed;
 * such a point counts as worse than any finite one.  The evaluations are
 * counted; the best point seen anywhere (start or simplex) is returned.
 */
#ifndef EMA_CALIB_H
#define EMA_CALIB_H

#include <stddef.h>

typedef double (*ema_calib_fn)(void *ctx, const double *u);

typedef struct ema_calib_opts {
	size_t starts;		/* Sobol start points (>= 1) */
	size_t refine;		/* best starts refined by Nelder-Mead */
	size_t max_iter;	/* simplex iterations per refinement */
	double size_tol;	/* stop when the simplex size is below (in z) */
	double step;		/* initial simplex step in z (e.g. 0.3) */
} ema_calib_opts;

typedef struct ema_calib_result {
	double f;		/* the best objective */
	size_t evals;		/* objective evaluations */
	size_t iters;		/* simplex iterations, all refinements */
	int converged;		/* the best refinement met size_tol */
} ema_calib_result;

/* k inputs; u_best gets the best point.  Errors: EMA_ECONFIG (sizes),
 * EMA_ENOMEM. */
int ema_calib_minimise(size_t k, ema_calib_fn f, void *ctx,
		       const ema_calib_opts *o, double *u_best,
		       ema_calib_result *res);

#endif
