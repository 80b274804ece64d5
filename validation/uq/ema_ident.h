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

#endif
