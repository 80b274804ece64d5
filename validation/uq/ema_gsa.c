/* ema_gsa.c - Sobol indices, Morris screening and QMC propagation on the
 * unit cube (ema_gsa.h states the designs and the estimators). */
#include "ema_gsa.h"

#include "ema_error.h"

#include <gsl/gsl_qrng.h>
#include <gsl/gsl_rng.h>
#include <gsl/gsl_sort.h>
#include <gsl/gsl_statistics.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* n points of the Sobol sequence of dimension dim after the origin */
static int sobol_points(size_t dim, size_t n, double *P)
{
	if (dim < 1 || dim > 40)
		return EMA_ERROR(EMA_ECONFIG,
				 "a Sobol sequence of dimension %zu (GSL supports 1..40)", dim);
	gsl_qrng *q = gsl_qrng_alloc(gsl_qrng_sobol, (unsigned)dim);
	if (!q)
		return EMA_ERROR(EMA_ENOMEM, "Sobol sequence of dimension %zu", dim);
	double skip[40];
	gsl_qrng_get(q, skip);	/* the origin */
	for (size_t r = 0; r < n; r++)
		gsl_qrng_get(q, P + r * dim);
	gsl_qrng_free(q);
	return 0;
}

int ema_gsa_saltelli_design(size_t k, size_t N, double *X)
{
	if (k < 1 || k > 20 || N < 2)
		return EMA_ERROR(EMA_ECONFIG,
				 "Sobol indices need 1..20 inputs and N >= 2 (k = %zu, N = %zu)", k, N);
	double *P = malloc(2 * k * N * sizeof *P);
	if (!P)
		return EMA_ERROR(EMA_ENOMEM, "Saltelli design %zu x %zu", N, 2 * k);
	int rc = sobol_points(2 * k, N, P);
	if (rc) {
		free(P);
		return rc;
	}
	for (size_t r = 0; r < N; r++) {
		const double *a = P + r * 2 * k, *b = a + k;
		memcpy(X + r * k, a, k * sizeof *X);
		memcpy(X + (N + r) * k, b, k * sizeof *X);
		for (size_t i = 0; i < k; i++) {
			double *e = X + ((2 + i) * N + r) * k;
			memcpy(e, a, k * sizeof *X);
			e[i] = b[i];
		}
	}
	free(P);
	return 0;
}

/* S1 and ST of output j over the nr rows rows[] (indices into 0..N) */
static void sobol_estimate(size_t k, size_t N, size_t m, const double *Y,
			   size_t j, const size_t *rows, size_t nr, double *S1,
			   double *ST, double *var)
{
	double sum = 0, sum2 = 0;
	for (size_t n = 0; n < nr; n++) {
		double a = Y[rows[n] * m + j], b = Y[(N + rows[n]) * m + j];
		sum += a + b;
		sum2 += a * a + b * b;
	}
	double mean = sum / (2.0 * nr);
	/* the variance and the first-order products of the centred outputs
	 * f - mean: the estimator's value is unchanged by the shift in
	 * expectation, its variance is not (a mean large against the spread
	 * inflates it by about (mean/sd)^2) */
	double V = 0;
	for (size_t n = 0; n < nr; n++) {
		double a = Y[rows[n] * m + j] - mean, b = Y[(N + rows[n]) * m + j] - mean;
		V += a * a + b * b;
	}
	V /= 2.0 * nr;
	(void)sum2;
	*var = V;
	for (size_t i = 0; i < k; i++) {
		double v1 = 0, vt = 0;
		for (size_t n = 0; n < nr; n++) {
			double a = Y[rows[n] * m + j] - mean, b = Y[(N + rows[n]) * m + j] - mean;
			double e = Y[((2 + i) * N + rows[n]) * m + j] - mean;
			v1 += b * (e - a);
			vt += (a - e) * (a - e);
		}
		int ok = V > 0 && isfinite(V) && nr > 1;
		S1[i] = ok ? v1 / nr / V : NAN;
		ST[i] = ok ? vt / (2.0 * nr) / V : NAN;
	}
}

static double percentile(double *v, size_t n, double f)
{
	gsl_sort(v, 1, n);
	return gsl_stats_quantile_from_sorted_data(v, 1, n, f);
}

int ema_gsa_sobol(size_t k, size_t N, size_t m, const double *Y,
		  size_t nboot, unsigned long seed, ema_sobol_index *idx,
		  double *var)
{
	return ema_gsa_sobol_sum(k, N, m, Y, nboot, seed, idx, var, NULL);
}

static double sum_of(const double *v, size_t k)
{
	double t = 0;
	for (size_t i = 0; i < k; i++)
		t += v[i];
	return t;
}

int ema_gsa_sobol_sum(size_t k, size_t N, size_t m, const double *Y,
		      size_t nboot, unsigned long seed, ema_sobol_index *idx,
		      double *var, ema_sobol_sum *sum)
{
	if (k < 1 || N < 2 || m < 1)
		return EMA_ERROR(EMA_ECONFIG, "Sobol indices of %zu outputs, %zu inputs, N = %zu", m, k, N);
	size_t *rows = malloc(N * sizeof *rows), *valid = malloc(N * sizeof *valid);
	double *S1 = malloc(k * sizeof *S1), *ST = malloc(k * sizeof *ST);
	double *b1 = nboot ? malloc(nboot * k * sizeof *b1) : NULL;
	double *bt = nboot ? malloc(nboot * k * sizeof *bt) : NULL;
	double *col = nboot ? malloc(nboot * sizeof *col) : NULL;
	gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
	int rc = 0;
	if (!rows || !valid || !S1 || !ST || (nboot && (!b1 || !bt || !col)) || !rng) {
		rc = EMA_ERROR(EMA_ENOMEM, "Sobol estimator (N = %zu, %zu resamples)", N, nboot);
		goto out;
	}
	for (size_t j = 0; j < m; j++) {
		/* the base rows whose A, B and every E_i are finite (a failed
		 * model point leaves its row out, for this output only) */
		size_t nv = 0;
		for (size_t n = 0; n < N; n++) {
			int ok = 1;
			for (size_t q = 0; q < k + 2 && ok; q++)
				ok = isfinite(Y[(q * N + n) * m + j]);
			if (ok)
				valid[nv++] = n;
		}
		sobol_estimate(k, N, m, Y, j, valid, nv, S1, ST, &var[j]);
		gsl_rng_set(rng, seed + j);
		for (size_t b = 0; b < nboot && nv > 1; b++) {
			double v;
			for (size_t n = 0; n < nv; n++)
				rows[n] = valid[gsl_rng_uniform_int(rng, nv)];
			sobol_estimate(k, N, m, Y, j, rows, nv, b1 + b * k, bt + b * k, &v);
		}
		if (sum) {
			ema_sobol_sum *x = &sum[j];
			x->S1 = sum_of(S1, k);
			x->lo = x->hi = NAN;
			x->n = nv;
			size_t nb = 0;
			for (size_t b = 0; b < nboot && nv > 1; b++) {
				double t = sum_of(b1 + b * k, k);
				if (isfinite(t))
					col[nb++] = t;
			}
			if (nb > 1) {
				x->lo = percentile(col, nb, 0.025);
				x->hi = percentile(col, nb, 0.975);
			}
		}
		for (size_t i = 0; i < k; i++) {
			ema_sobol_index *x = &idx[j * k + i];
			x->S1 = S1[i];
			x->ST = ST[i];
			x->S1_lo = x->S1_hi = x->ST_lo = x->ST_hi = NAN;
			if (!nboot || nv < 2 || !isfinite(S1[i]))
				continue;
			size_t nb = 0;
			for (size_t b = 0; b < nboot; b++)
				if (isfinite(b1[b * k + i]))
					col[nb++] = b1[b * k + i];
			if (nb > 1) {
				x->S1_lo = percentile(col, nb, 0.025);
				x->S1_hi = percentile(col, nb, 0.975);
			}
			nb = 0;
			for (size_t b = 0; b < nboot; b++)
				if (isfinite(bt[b * k + i]))
					col[nb++] = bt[b * k + i];
			if (nb > 1) {
				x->ST_lo = percentile(col, nb, 0.025);
				x->ST_hi = percentile(col, nb, 0.975);
			}
		}
	}
out:
	gsl_rng_free(rng);
	free(rows);
	free(valid);
	free(S1);
	free(ST);
	free(b1);
	free(bt);
	free(col);
	return rc;
}

int ema_gsa_morris_design(size_t k, size_t r, int levels, unsigned long seed,
			  double *X, int *step, int *sign)
{
	if (k < 1 || k > 20 || r < 2 || levels < 2 || levels % 2)
		return EMA_ERROR(EMA_ECONFIG,
				 "Morris screening needs 1..20 inputs, r >= 2 and an even number of levels "
				 "(k = %zu, r = %zu, levels = %d)", k, r, levels);
	gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
	if (!rng)
		return EMA_ERROR(EMA_ENOMEM, "Morris design");
	gsl_rng_set(rng, seed);
	for (size_t t = 0; t < r; t++) {
		double *x = X + t * (k + 1) * k;
		int *st = step + t * k, *sg = sign + t * k;
		/* a random order of the inputs (Fisher-Yates) */
		for (size_t i = 0; i < k; i++)
			st[i] = (int)i;
		for (size_t i = k - 1; i > 0; i--) {
			size_t s = gsl_rng_uniform_int(rng, i + 1);
			int tmp = st[i];
			st[i] = st[s];
			st[s] = tmp;
		}
		/* base point on the grid with room for one step up; a
		 * downward step starts one step higher */
		/* levels are held as integers and mapped by j / (p - 1), so
		 * that each row lies exactly on a level (ema_gsa_morris_levels
		 * relies on it) */
		int lv[20 + 1];
		for (size_t i = 0; i < k; i++) {
			lv[i] = (int)gsl_rng_uniform_int(rng, (unsigned long)levels / 2);
			int up = gsl_rng_uniform_int(rng, 2) == 1;
			sg[i] = up ? 1 : -1;
		}
		for (size_t s = 0; s < k; s++)
			if (sg[s] < 0)
				lv[st[s]] += levels / 2;
		for (size_t i = 0; i < k; i++)
			x[i] = (double)lv[i] / (levels - 1);
		for (size_t s = 0; s < k; s++) {
			double *nx = x + (s + 1) * k;
			memcpy(nx, x + s * k, k * sizeof *nx);
			lv[st[s]] += sg[s] * levels / 2;
			nx[st[s]] = (double)lv[st[s]] / (levels - 1);
		}
	}
	gsl_rng_free(rng);
	return 0;
}

int ema_gsa_morris(size_t k, size_t r, int levels, size_t m, const double *Y,
		   const int *step, const int *sign, ema_morris_index *idx)
{
	double delta = levels / (2.0 * (levels - 1));
	for (size_t j = 0; j < m; j++)
		for (size_t i = 0; i < k; i++) {
			double s = 0, sa = 0, s2 = 0;
			size_t n = 0;
			for (size_t t = 0; t < r; t++)
				for (size_t q = 0; q < k; q++) {
					if ((size_t)step[t * k + q] != i)
						continue;
					const double *y0 = Y + (t * (k + 1) + q) * m;
					double ee = (y0[m + j] - y0[j]) / (sign[t * k + q] * delta);
					if (!isfinite(ee))
						continue;
					s += ee;
					sa += fabs(ee);
					s2 += ee * ee;
					n++;
				}
			ema_morris_index *x = &idx[j * k + i];
			x->n = n;
			x->mu = n ? s / n : NAN;
			x->mu_star = n ? sa / n : NAN;
			x->sigma = n > 1 ? sqrt(fmax(0, (s2 - s * s / n) / (n - 1))) : NAN;
		}
	return 0;
}

int ema_gsa_qmc_design(size_t k, size_t n, double *X)
{
	if (n < 1)
		return EMA_ERROR(EMA_ECONFIG, "a QMC design of %zu points", n);
	return sobol_points(k, n, X);
}

int ema_gsa_moments(const double *Y, size_t n, size_t m, size_t j,
		    ema_moments *out)
{
	double *v = malloc((n ? n : 1) * sizeof *v);
	if (!v)
		return EMA_ERROR(EMA_ENOMEM, "moments of %zu values", n);
	size_t c = 0;
	for (size_t r = 0; r < n; r++)
		if (isfinite(Y[r * m + j]))
			v[c++] = Y[r * m + j];
	out->n = c;
	if (c == 0) {
		out->mean = out->sd = out->q025 = out->q975 = out->min = out->max = NAN;
		free(v);
		return 0;
	}
	out->mean = gsl_stats_mean(v, 1, c);
	out->sd = c > 1 ? gsl_stats_sd_m(v, 1, c, out->mean) : 0;
	gsl_sort(v, 1, c);
	out->q025 = gsl_stats_quantile_from_sorted_data(v, 1, c, 0.025);
	out->q975 = gsl_stats_quantile_from_sorted_data(v, 1, c, 0.975);
	out->min = v[0];
	out->max = v[c - 1];
	free(v);
	return 0;
}

/* the value index of level j of p for an input of n discrete values, by
 * the mapping of the ranges (values[min(floor(u n), n - 1)]) */
static size_t level_value(int j, int p, size_t n)
{
	double u = (double)j / (p - 1);
	double f = floor(u * (double)n);
	return f >= (double)n ? n - 1 : (size_t)f;
}

int ema_gsa_morris_levels(size_t k, const size_t *nvalues, int pmin, int pmax)
{
	if (pmin < 2)
		pmin = 2;
	for (int p = pmin + (pmin % 2); p <= pmax; p += 2) {
		int ok = 1;
		for (size_t i = 0; i < k && ok; i++) {
			size_t n = nvalues[i];
			if (n < 2)
				continue;
			if (n > 64)
				return EMA_ERROR(EMA_ECONFIG, "Morris input %zu has %zu discrete values (<= 64)",
						 i, n);
			unsigned long long seen = 0;
			for (int j = 0; j < p; j++)
				seen |= 1ULL << level_value(j, p, n);
			ok = seen == (n == 64 ? ~0ULL : (1ULL << n) - 1);
		}
		if (ok)
			return p;
	}
	return EMA_ERROR(EMA_ECONFIG, "no even number of Morris levels in [%d, %d] reaches every "
			 "discrete value of the inputs", pmin, pmax);
}

int ema_gsa_sobol_resolved(const ema_sobol_index *idx, const ema_sobol_sum *sum,
			   size_t k, const ema_sobol_rule *rule, char *why, size_t nwhy)
{
	return ema_gsa_sobol_resolved_named(idx, sum, k, rule, NULL, why, nwhy);
}

int ema_gsa_sobol_resolved_named(const ema_sobol_index *idx, const ema_sobol_sum *sum,
				 size_t k, const ema_sobol_rule *rule,
				 const char *const *names, char *why, size_t nwhy)
{
	double st_min = rule->st_min > 0 ? rule->st_min : 0.1;
	double st_hw = rule->st_halfwidth > 0 ? rule->st_halfwidth : 0.05;
	double s1_hw = rule->sum_halfwidth > 0 ? rule->sum_halfwidth : 0.1;
	if (!(isfinite(sum->lo) && isfinite(sum->hi))) {
		snprintf(why, nwhy, "no bootstrap interval of the first-order sum");
		return 0;
	}
	if (sum->hi < 0 || sum->lo > 1) {
		snprintf(why, nwhy, "the first-order sum's 95 %% interval [%.3g, %.3g] misses [0, 1]",
			 sum->lo, sum->hi);
		return 0;
	}
	if ((sum->hi - sum->lo) / 2 > s1_hw) {
		snprintf(why, nwhy, "the first-order sum's 95 %% interval [%.3g, %.3g] is wider than "
			 "+-%g", sum->lo, sum->hi, s1_hw);
		return 0;
	}
	for (size_t i = 0; i < k; i++) {
		const ema_sobol_index *x = &idx[i];
		if (!(x->ST >= st_min))
			continue;
		if (!(isfinite(x->ST_lo) && isfinite(x->ST_hi)) || (x->ST_hi - x->ST_lo) / 2 > st_hw) {
			char in[32];
			if (!names)
				snprintf(in, sizeof in, "input %zu", i);
			snprintf(why, nwhy, "%s: total index %.3g, 95 %% interval [%.3g, %.3g] "
				 "wider than +-%g", names ? names[i] : in, x->ST, x->ST_lo, x->ST_hi, st_hw);
			return 0;
		}
	}
	snprintf(why, nwhy, "resolved");
	return 1;
}

/* the rows of N base rows (A, B, E_1..E_k) that the design at N_old < N
 * does not hold, in block order, into NU; their positions into pos */
static size_t new_rows(size_t k, size_t N_old, size_t N, const double *U, double *NU,
		       size_t *pos)
{
	size_t nn = 0;
	for (size_t bl = 0; bl < k + 2; bl++)
		for (size_t r = N_old; r < N; r++, nn++) {
			memcpy(NU + nn * k, U + (bl * N + r) * k, k * sizeof *U);
			pos[nn] = bl * N + r;
		}
	return nn;
}

int ema_gsa_sobol_grow(size_t k, size_t m, const ema_sobol_growth *g,
		       ema_gsa_eval_fn *eval, void *ctx, ema_sobol_run *run,
		       ema_sobol_index *idx, double *var, ema_sobol_sum *sum,
		       int *resolved, char (*why)[160])
{
	memset(run, 0, sizeof *run);
	if (g->N0 < 2 || m < 1)
		return EMA_ERROR(EMA_ECONFIG, "Sobol growth from N = %zu with %zu outputs", g->N0, m);
	size_t N = g->N0, N_old = 0;
	for (;;) {
		size_t n = N * (k + 2), nn = (N - N_old) * (k + 2);
		double *U = malloc(n * k * sizeof *U), *Y = malloc(n * m * sizeof *Y);
		double *NU = malloc(nn * k * sizeof *NU), *NY = malloc(nn * m * sizeof *NY);
		size_t *pos = malloc(nn * sizeof *pos);
		int rc = 0;
		if (!U || !Y || !NU || !NY || !pos)
			rc = EMA_ERROR(EMA_ENOMEM, "Sobol design of %zu points", n);
		if (!rc)
			rc = ema_gsa_saltelli_design(k, N, U);
		if (!rc) {
			/* the earlier rows: the sequence's prefix of each block */
			for (size_t bl = 0; bl < k + 2; bl++)
				for (size_t r = 0; r < N_old; r++)
					memcpy(Y + (bl * N + r) * m, run->Y + (bl * N_old + r) * m,
					       m * sizeof *Y);
			new_rows(k, N_old, N, U, NU, pos);
			rc = eval(ctx, NU, nn, NY);
		}
		if (!rc)
			for (size_t i = 0; i < nn; i++)
				memcpy(Y + pos[i] * m, NY + i * m, m * sizeof *Y);
		free(NU);
		free(NY);
		free(pos);
		if (rc) {
			free(U);
			free(Y);
			return rc;
		}
		free(run->U);
		free(run->Y);
		run->U = U;
		run->Y = Y;
		run->N = N;
		if ((rc = ema_gsa_sobol_sum(k, N, m, Y, g->nboot, g->seed, idx, var, sum)))
			return rc;
		int all = 1;
		for (size_t t = 0; t < g->njudged; t++) {
			size_t j = g->judged[t];
			resolved[t] = ema_gsa_sobol_resolved_named(idx + j * k, &sum[j], k, &g->rule,
								   g->names, why[t], sizeof why[t]);
			all &= resolved[t];
		}
		run->all_resolved = all;
		if (all)
			return 0;
		if (2 * N > g->Nmax) {
			run->capped = 1;
			return 0;
		}
		N_old = N;
		N *= 2;
		run->doublings++;
	}
}

int ema_gsa_morris_screen(size_t k, size_t m, const ema_morris_index *idx,
			  const size_t *out, size_t nout, double frac, int *keep,
			  double *ratio)
{
	if (k < 1 || !(frac >= 0 && frac < 1))
		return EMA_ERROR(EMA_ECONFIG, "Morris screening of %zu inputs at a fraction %g (0..1)",
				 k, frac);
	for (size_t i = 0; i < k; i++) {
		keep[i] = 0;
		ratio[i] = NAN;
	}
	size_t n = 0;
	for (size_t t = 0; t < nout; t++) {
		size_t j = out[t];
		if (j >= m)
			return EMA_ERROR(EMA_ECONFIG, "Morris screening on output %zu of %zu", j, m);
		double mu = 0, sg = 0;
		for (size_t i = 0; i < k; i++) {
			const ema_morris_index *x = &idx[j * k + i];
			if (isfinite(x->mu_star))
				mu = fmax(mu, x->mu_star);
			if (isfinite(x->sigma))
				sg = fmax(sg, x->sigma);
		}
		for (size_t i = 0; i < k; i++) {
			const ema_morris_index *x = &idx[j * k + i];
			double r = NAN;
			if (mu > 0 && isfinite(x->mu_star))
				r = x->mu_star / mu;
			if (sg > 0 && isfinite(x->sigma))
				r = isnan(r) ? x->sigma / sg : fmax(r, x->sigma / sg);
			if (isfinite(r)) {
				ratio[i] = isnan(ratio[i]) ? r : fmax(ratio[i], r);
				if (r >= frac)
					keep[i] = 1;
			}
		}
	}
	for (size_t i = 0; i < k; i++)
		n += (size_t)keep[i];
	return (int)n;
}
