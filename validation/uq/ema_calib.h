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
	double f_tol;		/* relative objective agreement of two refinements
				 * counted as the same minimum (0: 1e-6) */
} ema_calib_opts;

typedef struct ema_calib_result {
	double f;		/* the best objective */
	size_t evals;		/* objective evaluations */
	size_t iters;		/* simplex iterations, all refinements */
	int converged;		/* the best refinement met size_tol */
	double size;		/* the best refinement's final simplex size (z) */
	size_t refined;		/* refinements run */
	size_t n_converged;	/* of them, those that met size_tol */
	size_t n_agree;		/* those that ended at the best minimum (f_tol) */
} ema_calib_result;

/* k inputs; u_best gets the best point.  Errors: EMA_ECONFIG (sizes),
 * EMA_ENOMEM. */
int ema_calib_minimise(size_t k, ema_calib_fn f, void *ctx,
		       const ema_calib_opts *o, double *u_best,
		       ema_calib_result *res);

/* The global calibration: the objective at the given start points (rows of
 * k, e.g. a scan's best points), then Nelder-Mead from the o->refine best
 * of them (0: every one).  The convergence criterion is the simplex size
 * (gsl_multimin_test_size, mean vertex distance from the centroid in z)
 * below size_tol; res says whether the best refinement met it and how many
 * refinements ended at the same minimum.  Errors as ema_calib_minimise. */
int ema_calib_minimise_from(size_t k, ema_calib_fn f, void *ctx,
			    const ema_calib_opts *o, const double *starts,
			    size_t nstarts, double *u_best, ema_calib_result *res);

#endif
