/* ema_gsa.h - global sensitivity analysis and propagation on the unit cube.
 *
 * What: the sampling designs and estimators of emaref's uncertainty study,
 * independent of the model: a function of k inputs u in [0,1)^k (the
 * caller maps them onto its parameter ranges) with m outputs is evaluated
 * on the rows of a design, and the estimators read the outputs back.
 * Designs are plain row-major arrays, so that the rows can be handed to
 * any engine (the serial loop, the MPI sweep) and evaluated in any order.
 *
 * - Sobol indices (Saltelli et al. 2010, Comput. Phys. Commun. 181, 259):
 *   two base matrices A, B of N rows from one Sobol sequence of dimension
 *   2k (gsl_qrng_sobol; A its first k coordinates, B the others, the
 *   sequence's first point, the origin, skipped), and the k matrices E_i =
 *   A with column i taken from B.  The design's rows are A, B, E_1..E_k
 *   (N (k + 2) rows, the layout of OpenTURNS' SobolIndicesExperiment, so
 *   the same rows can be fed to both).  First order by Saltelli 2010,
 *   V_i = 1/N sum f(B)(f(E_i) - f(A)) on outputs centred by the mean of
 *   A and B (the estimator's variance grows with the mean otherwise);
 *   total by Jansen 1999,
 *   VT_i = 1/(2N) sum (f(A) - f(E_i))^2; both over the variance V of the
 *   2N outputs of A and B.  95 % intervals: percentile bootstrap over the
 *   N row indices (the same resampled rows for A, B and every E_i).
 * - Morris screening (Morris 1991; mu* of Campolongo et al. 2007): r
 *   random one-at-a-time trajectories on a p-level grid with step
 *   Delta = p / (2 (p - 1)); elementary effects in unit-cube coordinates,
 *   so mu* of a linear function is |coefficient| x range.  The number of
 *   levels is chosen so that every value of a discrete input is visited
 *   (ema_gsa_morris_levels: with 5 values, 6 levels reach all of them,
 *   while 4 levels reach values 0, 1, 3, 4 and never the middle one).
 * - Quasi-Monte-Carlo propagation: the first n points of a Sobol sequence
 *   of dimension k (origin skipped); mean, standard deviation, quantiles.
 * Errors: EMA_ECONFIG for sizes out of range (gsl_qrng_sobol supports up to
 * 40 dimensions, so k <= 20 for Sobol indices), EMA_ENOMEM.
 */
#ifndef EMA_GSA_H
#define EMA_GSA_H

#include <stddef.h>

/* The Sobol-indices design: X gets N (k + 2) rows of k values. */
int ema_gsa_saltelli_design(size_t k, size_t N, double *X);

typedef struct ema_sobol_index {
	double S1, S1_lo, S1_hi;	/* first order, 95 % bootstrap interval */
	double ST, ST_lo, ST_hi;	/* total */
} ema_sobol_index;

/* Indices of each of m outputs from Y (N (k + 2) rows of m values, in the
 * design's row order): idx[j * k + i] for output j and input i; var[j] the
 * output variance (idx NaN where it is 0 or not finite).  nboot
 * resamples (0 = no intervals: NaN). */
int ema_gsa_sobol(size_t k, size_t N, size_t m, const double *Y,
		  size_t nboot, unsigned long seed, ema_sobol_index *idx,
		  double *var);

/* The first-order sum of one output and its 95 % bootstrap interval. */
typedef struct ema_sobol_sum {
	double S1, lo, hi;
	size_t n;		/* base rows used */
} ema_sobol_sum;

/* ema_gsa_sobol with the first-order sums of the m outputs (sum[j], or
 * NULL: none). */
int ema_gsa_sobol_sum(size_t k, size_t N, size_t m, const double *Y,
		      size_t nboot, unsigned long seed, ema_sobol_index *idx,
		      double *var, ema_sobol_sum *sum);

/* The rule by which one output's indices are resolved (0 fields: the
 * defaults): every total index >= st_min has a 95 % interval no wider than
 * +-st_halfwidth, and the first-order sum's interval meets [0, 1] with a
 * half-width <= sum_halfwidth. */
typedef struct ema_sobol_rule {
	double st_min;		/* 0.1 */
	double st_halfwidth;	/* 0.05 */
	double sum_halfwidth;	/* 0.1 */
} ema_sobol_rule;

/* 1 when idx[0..k) and sum of one output meet the rule, else 0 with the
 * first reason in why. */
int ema_gsa_sobol_resolved(const ema_sobol_index *idx, const ema_sobol_sum *sum,
			   size_t k, const ema_sobol_rule *rule, char *why, size_t nwhy);
/* the same, naming input i names[i] in the reason (names NULL: "input i") */
int ema_gsa_sobol_resolved_named(const ema_sobol_index *idx, const ema_sobol_sum *sum,
				 size_t k, const ema_sobol_rule *rule,
				 const char *const *names, char *why, size_t nwhy);

/* The Sobol indices at a growing N (the study's loop, and tests): the
 * design starts at g->N0 base rows and doubles while an output of
 * g->judged[] fails the rule and 2N <= g->Nmax.  Each doubling continues
 * the Sobol sequence: the rows of N are the rows of N/2 (each block's
 * prefix) and new ones, and only the new rows are handed to eval (in
 * block order A, B, E_1..E_k), so no point is computed twice.  eval(ctx,
 * U, n, Y) fills Y (n rows of m) from U (n rows of k); 0 or an error. */
typedef int ema_gsa_eval_fn(void *ctx, const double *U, size_t n, double *Y);

typedef struct ema_sobol_growth {
	size_t N0, Nmax;		/* start; cap (< N0: no growth) */
	size_t nboot;
	unsigned long seed;
	ema_sobol_rule rule;
	const size_t *judged;		/* outputs the rule must hold for */
	size_t njudged;
	const char *const *names;	/* input names in the reasons (NULL: "input i") */
} ema_sobol_growth;

typedef struct ema_sobol_run {
	size_t N;			/* the base rows reached */
	double *U, *Y;			/* N (k + 2) rows of k units, m outputs (owned) */
	int all_resolved;
	int capped;			/* stopped at the cap, unresolved */
	size_t doublings;
} ema_sobol_run;

/* idx (m k), var (m), sum (m) as ema_gsa_sobol_sum at the N reached;
 * resolved[t], why[t] per judged output.  run->U, run->Y are malloc'ed
 * (free them, also after an error). */
int ema_gsa_sobol_grow(size_t k, size_t m, const ema_sobol_growth *g,
		       ema_gsa_eval_fn *eval, void *ctx, ema_sobol_run *run,
		       ema_sobol_index *idx, double *var, ema_sobol_sum *sum,
		       int *resolved, char (*why)[160]);

/* Morris design: r trajectories of k + 1 rows (X: r (k + 1) rows of k);
 * step[t * k + s] is the input changed between rows s and s + 1 of
 * trajectory t, and sign[t * k + s] its direction (+1, -1). */
int ema_gsa_morris_design(size_t k, size_t r, int levels, unsigned long seed,
			  double *X, int *step, int *sign);

/* The smallest even number of levels in [pmin, pmax] at which every value
 * of every discrete input (nvalues[i] values; 0 or 1 for a continuous
 * input) is the image of some level j / (p - 1) under the ranges' mapping
 * values[min(floor(u n), n - 1)]; EMA_ECONFIG when none is. */
int ema_gsa_morris_levels(size_t k, const size_t *nvalues, int pmin, int pmax);

typedef struct ema_morris_index {
	double mu, mu_star, sigma;	/* of the elementary effects */
	size_t n;			/* finite effects used */
} ema_morris_index;

/* Elementary effects of each of m outputs: idx[j * k + i]. */
int ema_gsa_morris(size_t k, size_t r, int levels, size_t m, const double *Y,
		   const int *step, const int *sign, ema_morris_index *idx);

/* Morris screening (the rule the study states): input i is retained when,
 * on some output j of out[0..nout), its mu* >= frac x the largest mu* on
 * j or its sigma >= frac x the largest sigma on j (sigma: an input acting
 * through interactions or non-linearly, whose mean effect may be small).
 * keep[i] 1/0; ratio[i] the largest of mu*_i/max mu* and sigma_i/max sigma
 * over the outputs (NaN where no output has a finite effect).  Returns the
 * number retained, or EMA_ECONFIG. */
int ema_gsa_morris_screen(size_t k, size_t m, const ema_morris_index *idx,
			  const size_t *out, size_t nout, double frac, int *keep,
			  double *ratio);

/* QMC design: n rows of k values. */
int ema_gsa_qmc_design(size_t k, size_t n, double *X);

typedef struct ema_moments {
	double mean, sd, q025, q975, min, max;
	size_t n;			/* finite values */
} ema_moments;

/* Moments of column j of Y (n rows of m values); non-finite values are
 * left out and counted in n. */
int ema_gsa_moments(const double *Y, size_t n, size_t m, size_t j,
		    ema_moments *out);

#endif
