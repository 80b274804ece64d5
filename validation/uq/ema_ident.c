/* ema_ident.c - collinearity indices and SVD of the sensitivity matrix
 * (ema_ident.h). */
#include "ema_ident.h"

#include "ema_error.h"

#include <gsl/gsl_linalg.h>
#include <gsl/gsl_sort.h>
#include <gsl/gsl_statistics.h>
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

static int analyse(const double *S, size_t nq, size_t k, size_t kmax,
		   double delta_min, double delta_abs, const unsigned char *eligible,
		   ema_ident *out);

int ema_ident_analyse(const double *S, size_t nq, size_t k, size_t kmax,
		      double delta_min, ema_ident *out)
{
	return analyse(S, nq, k, kmax, delta_min, 0, NULL, out);
}

/* delta_min relative to the largest importance, delta_abs absolute; a
 * column not eligible (eligible[j] 0) is never in the identifiable set */
static int analyse(const double *S, size_t nq, size_t k, size_t kmax,
		   double delta_min, double delta_abs, const unsigned char *eligible,
		   ema_ident *out)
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
		if (!(out->delta[j] > 0) || out->delta[j] < delta_min * dmax ||
		    out->delta[j] < delta_abs)
			break;
		if (eligible && !eligible[j])
			continue;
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

int ema_ident_fd_design(size_t k, size_t M, const double *U0, double du,
			double *X, double *h)
{
	if (k < 1 || M < 1 || !(du > 0 && du < 0.5))
		return EMA_ERROR(EMA_ECONFIG, "identifiability design: %zu parameters, %zu points, "
				 "step %g (0..0.5 of the range)", k, M, du);
	for (size_t m = 0; m < M; m++) {
		const double *u = U0 + m * k;
		double *x = X + m * (k + 1) * k;
		memcpy(x, u, k * sizeof *x);
		for (size_t j = 0; j < k; j++) {
			double *y = x + (j + 1) * k;
			memcpy(y, u, k * sizeof *y);
			double step = u[j] + du <= 1 ? du : -du;
			y[j] = u[j] + step;
			h[m * k + j] = step;
		}
	}
	return 0;
}

int ema_ident_fd_matrix(size_t k, size_t M, size_t nq, const double *Y,
			const double *h, const double *scale, double *S)
{
	for (size_t i = 0; i < nq; i++)
		if (!(scale[i] > 0) || !isfinite(scale[i]))
			return EMA_ERROR(EMA_ECONFIG, "identifiability: quantity %zu has the scale %g "
					 "(> 0 needed)", i, scale[i]);
	for (size_t m = 0; m < M; m++) {
		const double *y0 = Y + m * (k + 1) * nq;
		double *s = S + m * nq * k;
		for (size_t i = 0; i < nq; i++) {
			int ok = isfinite(y0[i]);
			for (size_t j = 0; j < k && ok; j++)
				ok = isfinite(y0[(j + 1) * nq + i]);
			for (size_t j = 0; j < k; j++)
				s[i * k + j] = ok ? (y0[(j + 1) * nq + i] - y0[i]) / h[m * k + j] /
						    scale[i] : NAN;
		}
	}
	return 0;
}

void ema_ident_global_free(ema_ident_global *g)
{
	if (!g)
		return;
	free(g->delta_med);
	free(g->delta_max);
	free(g->frac_important);
	free(g->frac_ident);
	free(g->pair_frac);
	free(g->pair_med);
	free(g->pair_max);
	free(g->sv_med);
	free(g->sv_min);
	free(g->sv_max);
	free(g->set);
	memset(g, 0, sizeof *g);
}

/* median and largest of v[0..n) (sorted in place; NaN counted as inf) */
static void med_max(double *v, size_t n, double *med, double *max)
{
	if (!n) {
		*med = *max = NAN;
		return;
	}
	for (size_t i = 0; i < n; i++)
		if (isnan(v[i]))
			v[i] = INFINITY;
	gsl_sort(v, 1, n);
	*med = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
	*max = v[n - 1];
}

int ema_ident_global_analyse(const double *S, size_t M, size_t nq, size_t k,
			     double delta_min, const unsigned char *eligible,
			     ema_ident_global *g)
{
	memset(g, 0, sizeof *g);
	if (M < 1 || nq < 1 || k < 1 || k > 64)
		return EMA_ERROR(EMA_ECONFIG, "identifiability over %zu points of %zu quantities and %zu "
				 "parameters", M, nq, k);
	g->k = k;
	g->M = M;
	g->delta_min = delta_min;
	g->delta_med = calloc(k, sizeof *g->delta_med);
	g->delta_max = calloc(k, sizeof *g->delta_max);
	g->frac_important = calloc(k, sizeof *g->frac_important);
	g->frac_ident = calloc(k, sizeof *g->frac_ident);
	g->pair_frac = calloc(k * k, sizeof *g->pair_frac);
	g->pair_med = calloc(k * k, sizeof *g->pair_med);
	g->pair_max = calloc(k * k, sizeof *g->pair_max);
	g->sv_med = calloc(k, sizeof *g->sv_med);
	g->sv_min = calloc(k, sizeof *g->sv_min);
	g->sv_max = calloc(k, sizeof *g->sv_max);
	g->set = malloc(k * sizeof *g->set);
	double *A = malloc(nq * k * sizeof *A);
	double *dl = malloc(M * k * sizeof *dl), *sv = malloc(M * k * sizeof *sv);
	double *gp = malloc(M * k * k * sizeof *gp);
	unsigned char *in = calloc(M * k, 1);
	double *col = malloc(M * sizeof *col);
	int rc = 0;
	if (!g->delta_med || !g->delta_max || !g->frac_important || !g->frac_ident ||
	    !g->pair_frac || !g->pair_med || !g->pair_max || !g->sv_med || !g->sv_min ||
	    !g->sv_max || !g->set || !A || !dl || !sv || !gp || !in || !col) {
		rc = EMA_ERROR(EMA_ENOMEM, "identifiability over %zu points", M);
		goto out;
	}
	size_t n = 0;
	for (size_t m = 0; m < M; m++) {
		const double *s = S + m * nq * k;
		size_t r = 0;
		for (size_t i = 0; i < nq; i++) {
			int ok = 1;
			for (size_t j = 0; j < k && ok; j++)
				ok = isfinite(s[i * k + j]);
			if (ok)
				memcpy(A + r++ * k, s + i * k, k * sizeof *A);
		}
		if (!r)
			continue;
		ema_ident id;
		if ((rc = analyse(A, r, k, 2, 0, delta_min, eligible, &id)))
			goto out;
		memcpy(dl + n * k, id.delta, k * sizeof *dl);
		memcpy(sv + n * k, id.sv, k * sizeof *sv);
		memcpy(gp + n * k * k, id.gamma2, k * k * sizeof *gp);
		for (size_t j = 0; j < id.n_ident; j++)
			in[n * k + (size_t)id.ident[j]] = 1;
		ema_ident_free(&id);
		n++;
	}
	g->nused = n;
	for (size_t j = 0; j < k; j++) {
		size_t c = 0, imp = 0;
		for (size_t p = 0; p < n; p++) {
			col[p] = dl[p * k + j];
			imp += dl[p * k + j] >= delta_min;
			c += in[p * k + j];
		}
		med_max(col, n, &g->delta_med[j], &g->delta_max[j]);
		g->frac_important[j] = n ? (double)imp / n : NAN;
		g->frac_ident[j] = n ? (double)c / n : NAN;
		for (size_t p = 0; p < n; p++)
			col[p] = sv[p * k + j];
		med_max(col, n, &g->sv_med[j], &g->sv_max[j]);
		g->sv_min[j] = n ? col[0] : NAN;
		for (size_t b = 0; b < k; b++) {
			size_t ok = 0;
			for (size_t p = 0; p < n; p++) {
				col[p] = gp[p * k * k + j * k + b];
				ok += col[p] <= EMA_IDENT_GAMMA_MAX;
			}
			g->pair_frac[j * k + b] = n ? (double)ok / n : NAN;
			med_max(col, n, &g->pair_med[j * k + b], &g->pair_max[j * k + b]);
		}
	}
	/* the region's set: identifiable at at least half the points */
	g->nset = 0;
	for (size_t j = 0; j < k; j++)
		if (n && 2 * g->frac_ident[j] >= 1)
			g->set[g->nset++] = (int)j;
	for (size_t j = g->nset; j < k; j++)
		g->set[j] = -1;
	g->set_frac = g->set_med = g->set_max = NAN;
	if (g->nset && n) {
		size_t ok = 0, p = 0;
		for (size_t m = 0; m < M; m++) {
			const double *s = S + m * nq * k;
			size_t r = 0;
			for (size_t i = 0; i < nq; i++) {
				int fin = 1;
				for (size_t j = 0; j < k && fin; j++)
					fin = isfinite(s[i * k + j]);
				if (fin)
					memcpy(A + r++ * k, s + i * k, k * sizeof *A);
			}
			if (!r)
				continue;
			col[p] = g->nset > 1 ? ema_ident_gamma(A, r, k, g->set, g->nset) : 1;
			ok += col[p] <= EMA_IDENT_GAMMA_MAX;
			p++;
		}
		g->set_frac = (double)ok / p;
		med_max(col, p, &g->set_med, &g->set_max);
	}
out:
	free(A);
	free(dl);
	free(sv);
	free(gp);
	free(in);
	free(col);
	if (rc)
		ema_ident_global_free(g);
	return rc;
}
