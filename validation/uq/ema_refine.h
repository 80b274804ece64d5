/* ema_refine.h - adaptive refinement of 1-D base grids: every change of a
 * set of integer features between neighbours located to a stated step.
 *
 * What: S slices (e.g. the values of the other parameters of a scan), each
 * with its own sorted base grid along one coordinate x.  At every point m
 * integer features are evaluated (the sign of a channel's FC, whether a
 * pattern holds: 1 or 0); EMA_REFINE_UNKNOWN marks a feature that could
 * not be evaluated (a failed model point) and never counts as a change.
 * Method: bisection of every neighbour pair of a slice whose features
 * differ, until the pair is no wider than step; each round collects the
 * midpoints of every slice into one batch (so that the caller can evaluate
 * them in parallel, e.g. through the sweep engine), and rounds repeat until
 * no pair needs one or max_rounds is reached.  A change between two base
 * neighbours with equal features (an even number of changes inside one base
 * step) is invisible to this method: the base step is the resolution of
 * the search, the refinement only the accuracy of each change found.
 * Ownership: ema_refine_run allocates the result's arrays;
 * ema_refine_free releases them (NULL and a zeroed struct are accepted).
 */
#ifndef EMA_REFINE_H
#define EMA_REFINE_H

#include <limits.h>
#include <stddef.h>

#define EMA_REFINE_UNKNOWN INT_MIN

/* Evaluate the m features at n points (slice[i], x[i]) into feat[i * m + j].
 * Returns 0 or an error status (the refinement stops with it). */
typedef int (*ema_refine_fn)(void *ctx, const size_t *slice, const double *x,
			     size_t n, int *feat);

typedef struct ema_refine_change {
	size_t slice, feature;
	double lo, hi;		/* the bracket (neighbours), hi - lo <= step when resolved */
	int from, to;		/* the feature's values at lo and at hi */
	int resolved;		/* hi - lo <= step */
} ema_refine_change;

typedef struct ema_refine_slice {
	size_t n, cap;
	double *x;		/* sorted points, base and added */
	int *feat;		/* n x m */
} ema_refine_slice;

typedef struct ema_refine {
	size_t m, nslice;
	ema_refine_slice *sl;
	size_t base_points, added, rounds;
	double step;
	double finest;		/* the smallest spacing of neighbours reached */
	ema_refine_change *ch;	/* every change, by slice then x */
	size_t nch;
	int complete;		/* every change resolved to step */
} ema_refine;

/* Slice s's base grid is x0[off[s] .. off[s + 1]) (sorted increasing, at
 * least 2 points).  f evaluates the base points (one batch) and then each
 * round's midpoints.  Returns 0, EMA_ECONFIG (sizes, an unsorted grid, step
 * <= 0), EMA_ENOMEM or f's status. */
int ema_refine_run(size_t nslice, const size_t *off, const double *x0,
		   size_t m, double step, size_t max_rounds, ema_refine_fn f,
		   void *ctx, ema_refine *R);

void ema_refine_free(ema_refine *R);

#endif
