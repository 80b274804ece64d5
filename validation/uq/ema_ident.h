/* ema_ident.h - practical identifiability from a sensitivity matrix
 * (Brun, Reichert, Kuensch 2001, Water Resour. Res. 37, 1015).
 *
 * What: given the normalised sensitivity matrix s_ij = dQ_i/dp_j x
 * (range of p_j) / (scale of Q_i) of nq published quantities against k
 * parameters, this gives
 *   - the importance of each parameter, delta_j = sqrt(1/nq sum_i s_ij^2);
 *   - the singular values of the column-normalised matrix S~ (columns
 *     s_j / |s_j|): a near-zero one is a combination of parameters the
 *     quantities cannot determine;
 *   - the collinearity index gamma_K = 1 / sigma_min(S~_K) of parameter
 *     subsets K (all pairs; the worst subset of each size up to kmax), and
 *     gamma > 10 taken as "not jointly identifiable" (Brun et al.'s range
 *     is 10 to 15);
 *   - the identifiable set: parameters taken in order of importance and
 *     kept while gamma of the kept set stays <= the threshold and delta_j
 *     is at least delta_min of the largest delta.
 * Method: SVD by gsl_linalg_SV_decomp (one-sided Jacobi when nq >= k).
 * A column of zeros (a parameter nothing depends on) has delta 0, is never
 * identifiable and is left out of S~ (gamma of a subset holding it: inf).
 */
#ifndef EMA_IDENT_H
#define EMA_IDENT_H

#include <stddef.h>

#define EMA_IDENT_GAMMA_MAX 10.0

typedef struct ema_ident {
	size_t k, kmax;
	double *delta;		/* k importances */
	double *sv;		/* k singular values of S~, descending */
	double *gamma2;		/* k x k pair indices (diagonal 1) */
	double *worst_gamma;	/* [s] for subset size s = 2..kmax */
	int *worst_set;		/* [s * k ..]: the subset (input indices), -1 padded */
	int *ident;		/* identifiable set, in order of importance, -1 padded */
	size_t n_ident;
	double ident_gamma;	/* gamma of that set */
} ema_ident;

/* S: nq x k row-major (nq >= 1).  kmax: largest subset size examined
 * exhaustively (2..k; subsets above 6 are costly).  delta_min: relative
 * importance below which a parameter is not identifiable (e.g. 0.01). */
int ema_ident_analyse(const double *S, size_t nq, size_t k, size_t kmax,
		      double delta_min, ema_ident *out);
/* gamma of one subset (indices set[0..n)) */
double ema_ident_gamma(const double *S, size_t nq, size_t k, const int *set,
		       size_t n);
void ema_ident_free(ema_ident *id);

/* ---- identifiability over a region (many points, not one) ----------
 * The sensitivity matrix at M points spread over the region by forward
 * differences in unit coordinates (a step du of the parameter's range, so
 * that s_ij = dQ_i/du_j / scale_i is the linearised change over the whole
 * range in units of the quantity's scale; with the scale the data's
 * uncertainty, delta_j is Brun et al.'s delta^msqr against it).
 * ema_ident_fd_design: X gets M (k + 1) rows of k units, per point the
 * point U0[m] and then the point with coordinate j moved by +du (by -du
 * where u + du > 1); h[m k + j] the signed step.
 * ema_ident_fd_matrix: S gets M blocks of nq x k from Y (the M (k + 1)
 * rows' nq values) and scale[nq] (> 0); a quantity not finite at the
 * point or at one of its moved points is NaN in that block's row (the
 * analysis leaves the row out there). */
int ema_ident_fd_design(size_t k, size_t M, const double *U0, double du,
			double *X, double *h);
int ema_ident_fd_matrix(size_t k, size_t M, size_t nq, const double *Y,
			const double *h, const double *scale, double *S);

/* Per point (its finite rows): the importances delta_j, the singular
 * values of the column-normalised matrix, the pair indices gamma, and the
 * identifiable set (in order of importance, delta_j >= delta_min in
 * absolute terms, kept while gamma <= EMA_IDENT_GAMMA_MAX); over the
 * points the distributions below.  The region's identifiable set: the
 * parameters identifiable at at least half the points, with its gamma
 * over the points.  eligible[j] 0 (eligible NULL: all 1) keeps parameter j
 * out of every identifiable set (its importance is still reported: the
 * caller knows, e.g. from Sobol indices, that it does not act on the
 * quantities over the region).  A point with no finite row is not used
 * (nused). */
typedef struct ema_ident_global {
	size_t k, M, nused;
	double delta_min;
	double *delta_med, *delta_max;		/* k */
	double *frac_important;			/* k: delta_j >= delta_min */
	double *frac_ident;			/* k: in the point's identifiable set */
	double *pair_frac;			/* k x k: gamma <= EMA_IDENT_GAMMA_MAX */
	double *pair_med, *pair_max;		/* k x k (inf: collinear) */
	double *sv_med, *sv_min, *sv_max;	/* k: the i-th singular value */
	int *set;				/* the region's set, -1 padded */
	size_t nset;
	double set_frac, set_med, set_max;	/* its gamma <= threshold; median, max */
} ema_ident_global;

int ema_ident_global_analyse(const double *S, size_t M, size_t nq, size_t k,
			     double delta_min, const unsigned char *eligible,
			     ema_ident_global *out);
void ema_ident_global_free(ema_ident_global *g);

#endif
