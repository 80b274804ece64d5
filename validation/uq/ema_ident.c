/* ema_ident.c - collinearity indices and SVD of the sensitivity matrix
 * (ema_ident.h). */
#include "ema_ident.h"

#include "ema_error.h"

#include <gsl/gsl_linalg.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static double colnorm(const double *S, size_t nq, size_t k, size_t j)
{
	double s = 0;
	for (size_t i = 0; i < nq; i++)
		s += S[i * k + j] * S[i * k + j];
	return sqrt(s);
}

/* singular values of the nq x n matrix of the normalised columns set[] */
static int subset_sv(const double *S, size_t nq, size_t k, const int *set,
		     size_t n, double *sv)
{
	size_t rows = nq > n ? nq : n;	/* SV_decomp needs rows >= cols */
	gsl_matrix *A = gsl_matrix_calloc(rows, n), *V = gsl_matrix_alloc(n, n);
	gsl_vector *s = gsl_vector_alloc(n), *w = gsl_vector_alloc(n);
	int rc = 0;
	if (!A || !V || !s || !w) {
		rc = EMA_ERROR(EMA_ENOMEM, "identifiability SVD %zu x %zu", nq, n);
		goto out;
	}
	for (size_t c = 0; c < n; c++) {
		double nrm = colnorm(S, nq, k, (size_t)set[c]);
		if (!(nrm > 0) || !isfinite(nrm)) {
			for (size_t q = 0; q < n; q++)
				sv[q] = q == n - 1 ? 0 : NAN;
			goto out;
		}
		for (size_t i = 0; i < nq; i++)
			gsl_matrix_set(A, i, c, S[i * k + (size_t)set[c]] / nrm);
	}
	gsl_linalg_SV_decomp(A, V, s, w);
	for (size_t q = 0; q < n; q++)
		sv[q] = gsl_vector_get(s, q);
out:
	gsl_matrix_free(A);
	gsl_matrix_free(V);
	gsl_vector_free(s);
	gsl_vector_free(w);
	return rc;
}

double ema_ident_gamma(const double *S, size_t nq, size_t k, const int *set,
		       size_t n)
{
	double sv[64];
	if (n == 0 || n > 64 || subset_sv(S, nq, k, set, n, sv))
		return NAN;
	return sv[n - 1] > 0 ? 1 / sv[n - 1] : INFINITY;
}

/* next combination of n out of k in lexicographic order; 0 at the end */
static int next_comb(int *c, size_t n, size_t k)
{
	for (size_t i = n; i-- > 0;)
		if ((size_t)c[i] < k - n + i) {
			c[i]++;
			for (size_t j = i + 1; j < n; j++)
				c[j] = c[j - 1] + 1;
			return 1;
		}
	return 0;
}

int ema_ident_analyse(const double *S, size_t nq, size_t k, size_t kmax,
		      double delta_min, ema_ident *out)
{
	memset(out, 0, sizeof *out);
	if (nq < 1 || k < 1 || k > 64)
		return EMA_ERROR(EMA_ECONFIG, "identifiability of %zu parameters from %zu quantities", k, nq);
	if (kmax > k)
		kmax = k;
	if (kmax < 2)
		kmax = k >= 2 ? 2 : 1;
	out->k = k;
	out->kmax = kmax;
	out->delta = calloc(k, sizeof *out->delta);
	out->sv = calloc(k, sizeof *out->sv);
	out->gamma2 = calloc(k * k, sizeof *out->gamma2);
	out->worst_gamma = calloc(kmax + 1, sizeof *out->worst_gamma);
	out->worst_set = malloc((kmax + 1) * k * sizeof *out->worst_set);
	out->ident = malloc(k * sizeof *out->ident);
	int *all = malloc(k * sizeof *all), *c = malloc(k * sizeof *c);
	int rc = 0;
	if (!out->delta || !out->sv || !out->gamma2 || !out->worst_gamma ||
	    !out->worst_set || !out->ident || !all || !c) {
		rc = EMA_ERROR(EMA_ENOMEM, "identifiability of %zu parameters", k);
		goto out;
	}
	double dmax = 0;
	size_t nz = 0;
	for (size_t j = 0; j < k; j++) {
		out->delta[j] = colnorm(S, nq, k, j) / sqrt((double)nq);
		if (out->delta[j] > dmax)
			dmax = out->delta[j];
		if (out->delta[j] > 0)
			all[nz++] = (int)j;
	}
	/* singular values of the informative columns; zeros for the rest */
	for (size_t j = 0; j < k; j++)
		out->sv[j] = 0;
	if (nz && (rc = subset_sv(S, nq, k, all, nz, out->sv)))
		goto out;
	for (size_t a = 0; a < k; a++)
		for (size_t b = 0; b < k; b++) {
			int p[2] = { (int)a, (int)b };
			out->gamma2[a * k + b] = a == b ? 1 : ema_ident_gamma(S, nq, k, p, 2);
		}
	for (size_t j = 0; j < (kmax + 1) * k; j++)
		out->worst_set[j] = -1;
	for (size_t n = 2; n <= kmax; n++) {
		for (size_t i = 0; i < n; i++)
			c[i] = (int)i;
		double worst = -1;
		do {
			double g = ema_ident_gamma(S, nq, k, c, n);
			if (!isfinite(g))
				g = INFINITY;
			if (g > worst) {
				worst = g;
				memcpy(out->worst_set + n * k, c, n * sizeof *c);
			}
		} while (next_comb(c, n, k));
		out->worst_gamma[n] = worst;
	}
	/* greedy identifiable set in order of importance */
	for (size_t j = 0; j < k; j++)
		all[j] = (int)j;
	for (size_t a = 1; a < k; a++)	/* insertion sort, descending delta */
		for (size_t b = a; b > 0 && out->delta[all[b]] > out->delta[all[b - 1]]; b--) {
			int t = all[b];
			all[b] = all[b - 1];
			all[b - 1] = t;
		}
	out->n_ident = 0;
	out->ident_gamma = NAN;
	for (size_t a = 0; a < k; a++) {
		int j = all[a];
		if (!(out->delta[j] > 0) || out->delta[j] < delta_min * dmax)
			break;
		out->ident[out->n_ident] = j;
		double g = out->n_ident ? ema_ident_gamma(S, nq, k, out->ident, out->n_ident + 1) : 1;
		if (g <= EMA_IDENT_GAMMA_MAX) {
			out->n_ident++;
			out->ident_gamma = g;
		}
	}
	for (size_t a = out->n_ident; a < k; a++)
		out->ident[a] = -1;
out:
	free(all);
	free(c);
	if (rc)
		ema_ident_free(out);
	return rc;
}

void ema_ident_free(ema_ident *id)
{
	if (!id)
		return;
	free(id->delta);
	free(id->sv);
	free(id->gamma2);
	free(id->worst_gamma);
	free(id->worst_set);
	free(id->ident);
	memset(id, 0, sizeof *id);
}
