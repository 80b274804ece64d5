/* test_gsa.c - the uncertainty study's estimators on problems with known
 * answers (validation/uq/ema_gsa, ema_ident, ema_calib):
 *   - Sobol indices of the Ishigami function (a = 7, b = 0.1) against the
 *     analytic ones, within 0.02 at N = 2^12, and their bootstrap
 *     intervals holding the analytic value;
 *   - Morris on a linear function: mu* = |coefficient| x range, sigma 0;
 *   - QMC mean and variance of a linear function;
 *   - identifiability of a model with two collinear parameters;
 *   - the box-constrained minimiser on a shifted quadratic and at an edge;
 *   - centred Sobol estimates of an Ishigami function shifted by 1e3 (the
 *     uncentred first-order estimator misses by far more than 0.02 there),
 *     and the sample-size loop that doubles N until the rule is met;
 *   - Morris levels that reach every value of a 5-value discrete input;
 *   - the adaptive refinement on a function with known sign changes and a
 *     known pattern region (every change found to the step);
 *   - the global calibration (scan, then bounded simplex from its best
 *     points) on a multi-modal target with a known optimum;
 *   - the Morris screening on a function with inert inputs (screened out)
 *     and an interacting pair (kept);
 *   - the growing Sobol N on Ishigami: stops when resolved, every row
 *     evaluated once (the rows of the design at the N reached), and at a
 *     cap reports unresolved with the N reached and the failing index;
 *   - identifiability over a region on a model whose parameter pair is
 *     collinear in 30 % of it (the fractions come out exactly).
 */
#include "ema_calib.h"
#include "ema_error.h"
#include "ema_gsa.h"
#include "ema_ident.h"
#include "ema_ranges.h"
#include "ema_refine.h"
#include "ema_test.h"

#include <string.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static double ishigami(const double *u)
{
	double x[3];
	for (int i = 0; i < 3; i++)
		x[i] = -M_PI + 2 * M_PI * u[i];
	return sin(x[0]) + 7 * sin(x[1]) * sin(x[1]) + 0.1 * pow(x[2], 4) * sin(x[0]);
}

START_TEST(sobol_ishigami)
{
	const size_t k = 3, N = 4096, rows = N * (k + 2);
	double *X = malloc(rows * k * sizeof *X), *Y = malloc(rows * sizeof *Y), var;
	ema_sobol_index idx[3];
	ck_assert_int_eq(ema_gsa_saltelli_design(k, N, X), 0);
	for (size_t r = 0; r < rows; r++)
		Y[r] = ishigami(X + r * k);
	ck_assert_int_eq(ema_gsa_sobol(k, N, 1, Y, 200, 1, idx, &var), 0);
	/* analytic: V = a^2/8 + b pi^4/5 + b^2 pi^8/18 + 1/2 */
	double a = 7, b = 0.1, pi4 = pow(M_PI, 4);
	double V = a * a / 8 + b * pi4 / 5 + b * b * pi4 * pi4 / 18 + 0.5;
	double V1 = 0.5 * pow(1 + b * pi4 / 5, 2), V2 = a * a / 8;
	double V13 = b * b * pi4 * pi4 * (1.0 / 18 - 1.0 / 50);
	double S1[3] = { V1 / V, V2 / V, 0 }, ST[3] = { (V1 + V13) / V, V2 / V, V13 / V };
	ck_assert_abs(var, V, 0.02 * V);
	for (int i = 0; i < 3; i++) {
		ck_assert_abs(idx[i].S1, S1[i], 0.02);
		ck_assert_abs(idx[i].ST, ST[i], 0.02);
		ck_assert(idx[i].S1_lo <= idx[i].S1 && idx[i].S1 <= idx[i].S1_hi);
		ck_assert(idx[i].ST_lo - 0.01 <= ST[i] && ST[i] <= idx[i].ST_hi + 0.01);
	}
	/* a failed point (NaN) leaves its base row out, nothing else */
	Y[5] = NAN;
	ck_assert_int_eq(ema_gsa_sobol(k, N, 1, Y, 0, 1, idx, &var), 0);
	ck_assert(isfinite(idx[0].S1) && isnan(idx[0].S1_lo));
	ck_assert_abs(idx[1].S1, S1[1], 0.02);
	free(X);
	free(Y);
}
END_TEST

START_TEST(morris_linear)
{
	const size_t k = 4, r = 20, rows = r * (k + 1);
	const double c[4] = { 3, -2, 0.5, 0 }, range[4] = { 2, 1, 10, 5 };
	double *X = malloc(rows * k * sizeof *X), *Y = malloc(rows * sizeof *Y);
	int *step = malloc(r * k * sizeof *step), *sign = malloc(r * k * sizeof *sign);
	ema_morris_index idx[4];
	ck_assert_int_eq(ema_gsa_morris_design(k, r, 4, 7, X, step, sign), 0);
	for (size_t q = 0; q < rows; q++) {
		Y[q] = 1;
		for (size_t i = 0; i < k; i++) {
			ck_assert(X[q * k + i] >= -1e-15 && X[q * k + i] <= 1 + 1e-15);
			Y[q] += c[i] * range[i] * X[q * k + i];	/* p_i = range_i u_i */
		}
	}
	ck_assert_int_eq(ema_gsa_morris(k, r, 4, 1, Y, step, sign, idx), 0);
	for (size_t i = 0; i < k; i++) {
		ck_assert_uint_eq(idx[i].n, r);
		ck_assert_abs(idx[i].mu_star, fabs(c[i]) * range[i], 1e-12);
		ck_assert_abs(idx[i].mu, c[i] * range[i], 1e-12);
		ck_assert_abs(idx[i].sigma, 0, 1e-12);
	}
	/* bad sizes are configuration errors */
	ck_assert_int_eq(ema_gsa_morris_design(k, r, 3, 7, X, step, sign), EMA_ECONFIG);
	free(X);
	free(Y);
	free(step);
	free(sign);
}
END_TEST

START_TEST(qmc_linear)
{
	const size_t k = 3, n = 1024;
	double *X = malloc(n * k * sizeof *X), *Y = malloc(n * sizeof *Y);
	ema_moments mo;
	ck_assert_int_eq(ema_gsa_qmc_design(k, n, X), 0);
	for (size_t q = 0; q < n; q++)
		Y[q] = 2 * X[q * k] - 3 * X[q * k + 1] + X[q * k + 2];
	ck_assert_int_eq(ema_gsa_moments(Y, n, 1, 0, &mo), 0);
	/* mean 0, variance (4 + 9 + 1)/12 */
	ck_assert_abs(mo.mean, 0, 5e-3);
	ck_assert_abs(mo.sd * mo.sd, 14.0 / 12, 5e-3);
	ck_assert_uint_eq(mo.n, n);
	ck_assert(mo.min >= -3 && mo.max <= 3 && mo.q025 < mo.q975);
	free(X);
	free(Y);
}
END_TEST

START_TEST(ident_collinear)
{
	/* y_i = a t_i + 2 b t_i + c t_i^2: a and b enter only as a + 2b */
	enum { NQ = 12, K = 3 };
	double S[NQ * K];
	for (int i = 0; i < NQ; i++) {
		double t = 0.1 + 0.1 * i;
		S[i * K + 0] = t;
		S[i * K + 1] = 2 * t;
		S[i * K + 2] = t * t;
	}
	ema_ident id;
	ck_assert_int_eq(ema_ident_analyse(S, NQ, K, 3, 0.01, &id), 0);
	ck_assert(!isfinite(id.gamma2[0 * K + 1]) || id.gamma2[0 * K + 1] > 1e6);
	ck_assert(id.gamma2[0 * K + 2] < EMA_IDENT_GAMMA_MAX);
	ck_assert(id.sv[K - 1] < 1e-8 && id.sv[0] > 1);
	/* the most important of a, b is kept; its collinear twin is not */
	ck_assert_uint_eq(id.n_ident, 2);
	ck_assert_int_eq(id.ident[0], 1);
	ck_assert_int_eq(id.ident[1], 2);
	ck_assert_abs(id.delta[1], 2 * id.delta[0], 1e-12);
	ema_ident_free(&id);
}
END_TEST

static double quad(void *ctx, const double *u)
{
	const double *t = ctx;
	if (u[0] > 0.95 && u[1] > 0.95)
		return NAN;	/* a failed model point */
	return pow(u[0] - t[0], 2) + 3 * pow(u[1] - t[1], 2);
}

START_TEST(calib_box)
{
	ema_calib_opts o = { .starts = 16, .refine = 2, .max_iter = 400, .size_tol = 1e-8, .step = 0.3 };
	ema_calib_result res;
	double t[2] = { 0.3, 0.7 }, u[2];
	ck_assert_int_eq(ema_calib_minimise(2, quad, t, &o, u, &res), 0);
	ck_assert_abs(u[0], 0.3, 1e-5);
	ck_assert_abs(u[1], 0.7, 1e-5);
	ck_assert(res.f < 1e-9 && res.evals > 16);
	/* the optimum outside the box: the edge */
	double t2[2] = { -0.5, 0.4 };
	ck_assert_int_eq(ema_calib_minimise(2, quad, t2, &o, u, &res), 0);
	ck_assert_abs(u[0], 0, 1e-4);
	ck_assert_abs(u[1], 0.4, 1e-4);
}
END_TEST


static double ishigami_shifted(const double *u)
{
	return 1e3 + ishigami(u);
}

/* the analytic Ishigami indices (a = 7, b = 0.1) */
static void ishigami_indices(double *S1, double *ST)
{
	double a = 7, b = 0.1, pi4 = pow(M_PI, 4);
	double V = a * a / 8 + b * pi4 / 5 + b * b * pi4 * pi4 / 18 + 0.5;
	double V1 = 0.5 * pow(1 + b * pi4 / 5, 2), V2 = a * a / 8;
	double V13 = b * b * pi4 * pi4 * (1.0 / 18 - 1.0 / 50);
	S1[0] = V1 / V;
	S1[1] = V2 / V;
	S1[2] = 0;
	ST[0] = (V1 + V13) / V;
	ST[1] = V2 / V;
	ST[2] = V13 / V;
}

START_TEST(sobol_centred)
{
	const size_t k = 3, N = 4096, rows = N * (k + 2);
	double *X = malloc(rows * k * sizeof *X), *Y = malloc(rows * sizeof *Y), var;
	double S1[3], ST[3];
	ema_sobol_index idx[3];
	ema_sobol_sum sum;
	ishigami_indices(S1, ST);
	ck_assert_int_eq(ema_gsa_saltelli_design(k, N, X), 0);
	for (size_t r = 0; r < rows; r++)
		Y[r] = ishigami_shifted(X + r * k);
	ck_assert_int_eq(ema_gsa_sobol_sum(k, N, 1, Y, 200, 1, idx, &var, &sum), 0);
	for (int i = 0; i < 3; i++) {
		ck_assert_msg(fabs(idx[i].S1 - S1[i]) < 0.02, "S1[%d] = %.17g, analytic %.17g",
			      i, idx[i].S1, S1[i]);
		ck_assert_abs(idx[i].ST, ST[i], 0.02);
	}
	ck_assert_abs(sum.S1, S1[0] + S1[1], 0.03);
	ck_assert(sum.lo <= sum.S1 && sum.S1 <= sum.hi && sum.hi - sum.lo < 0.2);
	free(X);
	free(Y);
}
END_TEST

START_TEST(sobol_resolve_loop)
{
	/* N doubles from 64 until every ST >= 0.1 is within +-0.05 and the
	 * first-order sum's interval meets [0, 1] within +-0.1 */
	const size_t k = 3;
	ema_sobol_rule rule = { 0 };
	char why[200] = "";
	size_t N;
	int resolved = 0, was_unresolved = 0;
	for (N = 64; N <= 8192 && !resolved; N *= 2) {
		size_t rows = N * (k + 2);
		double *X = malloc(rows * k * sizeof *X), *Y = malloc(rows * sizeof *Y), var;
		ema_sobol_index idx[3];
		ema_sobol_sum sum;
		ck_assert_int_eq(ema_gsa_saltelli_design(k, N, X), 0);
		for (size_t r = 0; r < rows; r++)
			Y[r] = ishigami_shifted(X + r * k);
		ck_assert_int_eq(ema_gsa_sobol_sum(k, N, 1, Y, 200, 3, idx, &var, &sum), 0);
		resolved = ema_gsa_sobol_resolved(idx, &sum, k, &rule, why, sizeof why);
		if (!resolved)
			was_unresolved = 1;
		else
			for (size_t i = 0; i < k; i++)
				if (idx[i].ST >= 0.1)
					ck_assert((idx[i].ST_hi - idx[i].ST_lo) / 2 <= 0.05);
		free(X);
		free(Y);
	}
	ck_assert_msg(resolved, "not resolved by N = 8192: %s", why);
	ck_assert_msg(was_unresolved, "resolved already at N = 64: the rule tests nothing");
}
END_TEST

START_TEST(morris_discrete_levels)
{
	/* spall.crossing's 0..4: 4 levels miss the nominal 2, the chosen
	 * number reaches every value in the design */
	ema_range cr = { .dist = EMA_DIST_DISCRETE, .nvalues = 5,
			 .values = { 0, 1, 2, 3, 4 } };
	size_t nv[3] = { 0, 5, 0 };
	int p = ema_gsa_morris_levels(3, nv, 4, 16);
	ck_assert_int_eq(p, 6);
	int seen4[5] = { 0 };
	for (int j = 0; j < 4; j++)
		seen4[(int)ema_range_value(&cr, (double)j / 3)] = 1;
	ck_assert(!seen4[2]);
	const size_t k = 3, r = 30, rows = r * (k + 1);
	double *X = malloc(rows * k * sizeof *X);
	int *step = malloc(r * k * sizeof *step), *sign = malloc(r * k * sizeof *sign);
	ck_assert_int_eq(ema_gsa_morris_design(k, r, p, 5, X, step, sign), 0);
	int seen[5] = { 0 };
	for (size_t q = 0; q < rows; q++) {
		double v = ema_range_value(&cr, X[q * k + 1]);
		ck_assert(v >= 0 && v <= 4 && v == floor(v));
		seen[(int)v] = 1;
	}
	for (int v = 0; v < 5; v++)
		ck_assert_msg(seen[v], "crossing %d never sampled at %d levels", v, p);
	/* no even count in range reaches 3 values at p <= 2 */
	size_t three = 3;
	ck_assert_int_eq(ema_gsa_morris_levels(1, &three, 2, 2), EMA_ECONFIG);
	free(X);
	free(step);
	free(sign);
}
END_TEST

/* features of g(x) = sin(3x) + 0.3 sin(7x) per slice (slice 1 shifted):
 * its sign, and the pattern 0.2 < g < 0.6 */
static double refine_g(size_t slice, double x)
{
	x += 0.37 * (double)slice;
	return sin(3 * x) + 0.3 * sin(7 * x);
}

static int refine_eval(void *ctx, const size_t *slice, const double *x, size_t n, int *feat)
{
	size_t *calls = ctx;
	(*calls) += n;
	for (size_t i = 0; i < n; i++) {
		double g = refine_g(slice[i], x[i]);
		feat[2 * i] = g > 0 ? 1 : -1;
		feat[2 * i + 1] = g > 0.2 && g < 0.6;
	}
	return 0;
}

START_TEST(refine_sign_changes)
{
	const double step = 0.25 * M_PI / 180;	/* 0.25 degrees */
	enum { NB = 41 };
	double x0[2 * NB];
	size_t off[3] = { 0, NB, 2 * NB }, calls = 0;
	for (int s = 0; s < 2; s++)
		for (int i = 0; i < NB; i++)
			x0[s * NB + i] = 4.0 * i / (NB - 1);	/* base step 0.1 */
	ema_refine R;
	ck_assert_int_eq(ema_refine_run(2, off, x0, 2, step, 40, refine_eval, &calls, &R), 0);
	ck_assert(R.complete);
	ck_assert_uint_eq(R.base_points, 2 * NB);
	ck_assert_uint_eq(calls, 2 * NB + R.added);
	ck_assert(R.finest <= step && R.finest > step / 2);
	/* every crossing of g through 0, 0.2 and 0.6 on a fine reference grid
	 * (of neighbours a base step apart, none hides two) is bracketed */
	size_t found = 0;
	for (size_t s = 0; s < 2; s++) {
		const double lv[3] = { 0, 0.2, 0.6 };
		for (int l = 0; l < 3; l++) {
			double xa = 0, ga = refine_g(s, 0) - lv[l];
			for (int i = 1; i <= 400000; i++) {
				double xb = 4.0 * i / 400000, gb = refine_g(s, xb) - lv[l];
				if ((ga > 0) != (gb > 0)) {
					int hit = 0;
					size_t feat = l == 0 ? 0 : 1;
					for (size_t c = 0; c < R.nch; c++)
						if (R.ch[c].slice == s && R.ch[c].feature == feat &&
						    R.ch[c].lo <= xb && R.ch[c].hi >= xa)
							hit = 1;
					ck_assert_msg(hit, "slice %zu: crossing of %g at %.17g not found",
						      s, lv[l], xb);
					found++;
				}
				xa = xb;
				ga = gb;
			}
		}
	}
	ck_assert_uint_eq(found, R.nch);
	for (size_t c = 0; c < R.nch; c++) {
		ck_assert(R.ch[c].resolved && R.ch[c].hi - R.ch[c].lo <= step);
		ck_assert_int_ne(R.ch[c].from, R.ch[c].to);
	}
	ema_refine_free(&R);
	/* an unsorted base grid is a configuration error */
	x0[3] = x0[2];
	ck_assert_int_eq(ema_refine_run(2, off, x0, 2, step, 40, refine_eval, &calls, &R),
			 EMA_ECONFIG);
	ema_refine_free(&R);
}
END_TEST

/* Rastrigin-type in the unit box, global minimum 0 at u = (0.62, 0.27),
 * local minima about every 0.1 */
static double rastrigin(void *ctx, const double *u)
{
	size_t *evals = ctx;
	(*evals)++;
	const double t[2] = { 0.62, 0.27 };
	double f = 0;
	for (int i = 0; i < 2; i++) {
		double x = 4 * (u[i] - t[i]) * M_PI / M_PI;
		f += x * x - 3 * cos(2 * M_PI * 2.5 * x) + 3;
	}
	return f;
}

START_TEST(calib_global_multimodal)
{
	/* the scan: an 11 x 11 grid; the 4 best points start the simplex */
	enum { G = 11 };
	double grid[G * G * 2];
	for (int i = 0; i < G; i++)
		for (int j = 0; j < G; j++) {
			grid[2 * (i * G + j)] = i / (G - 1.0);
			grid[2 * (i * G + j) + 1] = j / (G - 1.0);
		}
	size_t evals = 0;
	ema_calib_opts o = { .refine = 4, .max_iter = 500, .size_tol = 1e-7, .step = 0.05 };
	ema_calib_result res;
	double u[2];
	ck_assert_int_eq(ema_calib_minimise_from(2, rastrigin, &evals, &o, grid, G * G, u, &res), 0);
	ck_assert_msg(fabs(u[0] - 0.62) < 1e-6 && fabs(u[1] - 0.27) < 1e-6,
		      "found (%.17g, %.17g), f %.17g", u[0], u[1], res.f);
	ck_assert_msg(res.converged && res.size < 1e-7 && res.refined == 4, "conv %d size %g refined %zu iters %zu", res.converged, res.size, res.refined, res.iters);
	ck_assert(res.n_agree >= 1 && res.n_agree <= res.refined);
	ck_assert_uint_eq(res.evals, evals);
	/* a plain local simplex from the box centre ends in a local minimum */
	double centre[2] = { 0.5, 0.5 }, ul[2];
	o.refine = 1;
	ck_assert_int_eq(ema_calib_minimise_from(2, rastrigin, &evals, &o, centre, 1, ul, &res), 0);
	ck_assert(res.f > 0.5);
}
END_TEST

/* ---- issue 22 item 5: screening, the growing N, identifiability over a
 * region ----------------------------------------------------------------- */

/* 50 x0 + 2 (2 x1 - 1)(2 x2 - 1) + 1e-6 (x3 + x4): an active input, an
 * interacting pair, two inert inputs */
static double screen_fn(const double *u)
{
	return 50 * u[0] + 2 * (2 * u[1] - 1) * (2 * u[2] - 1) + 1e-6 * (u[3] + u[4]);
}

START_TEST(morris_screen_inert)
{
	const size_t k = 5, r = 20, n = r * (k + 1);
	const int levels = 6;
	double *X = malloc(n * k * sizeof *X), *Y = malloc(n * sizeof *Y), ratio[5];
	int step[20 * 5], sign[20 * 5], keep[5];
	ema_morris_index idx[5];
	ck_assert_int_eq(ema_gsa_morris_design(k, r, levels, 7, X, step, sign), 0);
	for (size_t i = 0; i < n; i++)
		Y[i] = screen_fn(X + i * k);
	ck_assert_int_eq(ema_gsa_morris(k, r, levels, 1, Y, step, sign, idx), 0);
	size_t out = 0;
	ck_assert_int_eq(ema_gsa_morris_screen(k, 1, idx, &out, 1, 0.01, keep, ratio), 3);
	const int want[5] = { 1, 1, 1, 0, 0 };
	for (size_t i = 0; i < k; i++)
		ck_assert_msg(keep[i] == want[i], "input %zu: kept %d (ratio %.17g, mu* %.17g, "
			      "sigma %.17g)", i, keep[i], ratio[i], idx[i].mu_star, idx[i].sigma);
	/* the active input sets the scale; the pair acts through sigma too */
	ck_assert_abs(ratio[0], 1, 1e-12);
	ck_assert(ratio[1] > 0.01 && ratio[2] > 0.01);
	ck_assert(ratio[3] < 1e-6 && ratio[4] < 1e-6);
	/* a bad fraction is refused */
	ck_assert_int_lt(ema_gsa_morris_screen(k, 1, idx, &out, 1, 1.5, keep, ratio), 0);
	ema_error_clear();
	free(X);
	free(Y);
}
END_TEST

typedef struct grow_ctx {
	size_t k, rows, calls;
	double *seen;		/* every row evaluated, in order */
} grow_ctx;

static int grow_eval(void *ctx, const double *U, size_t n, double *Y)
{
	grow_ctx *c = ctx;
	c->seen = realloc(c->seen, (c->rows + n) * c->k * sizeof *c->seen);
	memcpy(c->seen + c->rows * c->k, U, n * c->k * sizeof *U);
	for (size_t i = 0; i < n; i++)
		Y[i] = ishigami_shifted(U + i * c->k);
	c->rows += n;
	c->calls++;
	return 0;
}

START_TEST(sobol_grow_resolves)
{
	/* Ishigami from N = 64: N doubles until the rule holds; each row is
	 * evaluated once, and the rows are those of the design at the N reached */
	const size_t k = 3, judged = 0;
	grow_ctx c = { .k = k };
	ema_sobol_growth g = { .N0 = 64, .Nmax = 8192, .nboot = 200, .seed = 3,
			       .judged = &judged, .njudged = 1 };
	ema_sobol_run run;
	ema_sobol_index idx[3];
	ema_sobol_sum sum;
	double var;
	int res;
	char why[1][160];
	ck_assert_int_eq(ema_gsa_sobol_grow(k, 1, &g, grow_eval, &c, &run, idx, &var, &sum,
					    &res, why), 0);
	ck_assert_msg(run.all_resolved && res && !run.capped, "not resolved at N = %zu: %s",
		      run.N, why[0]);
	ck_assert_uint_gt(run.N, 64);
	ck_assert_uint_le(run.N, 8192);
	ck_assert_uint_eq(run.N, 64u << run.doublings);
	ck_assert_uint_eq(c.calls, run.doublings + 1);
	ck_assert_uint_eq(c.rows, run.N * (k + 2));
	double *X = malloc(run.N * (k + 2) * k * sizeof *X);
	ck_assert_int_eq(ema_gsa_saltelli_design(k, run.N, X), 0);
	ck_assert(memcmp(X, run.U, run.N * (k + 2) * k * sizeof *X) == 0);
	for (size_t r = 0; r < run.N * (k + 2); r++)
		ck_assert(run.Y[r] == ishigami_shifted(X + r * k));
	/* the indices at the N reached meet the rule */
	for (size_t i = 0; i < k; i++)
		if (idx[i].ST >= 0.1)
			ck_assert((idx[i].ST_hi - idx[i].ST_lo) / 2 <= 0.05);
	ck_assert((sum.hi - sum.lo) / 2 <= 0.1 && sum.hi >= 0 && sum.lo <= 1);
	free(X);
	free(run.U);
	free(run.Y);
	free(c.seen);
}
END_TEST

START_TEST(sobol_grow_capped)
{
	/* capped at 128: unresolved, with the N reached and the failing index */
	const size_t k = 3, judged = 0;
	const char *names[3] = { "x1", "x2", "x3" };
	grow_ctx c = { .k = k };
	ema_sobol_growth g = { .N0 = 64, .Nmax = 200, .nboot = 200, .seed = 3,
			       .judged = &judged, .njudged = 1, .names = names };
	ema_sobol_run run;
	ema_sobol_index idx[3];
	ema_sobol_sum sum;
	double var;
	int res = 1;
	char why[1][160];
	ck_assert_int_eq(ema_gsa_sobol_grow(k, 1, &g, grow_eval, &c, &run, idx, &var, &sum,
					    &res, why), 0);
	ck_assert(run.capped && !run.all_resolved && !res);
	ck_assert_uint_eq(run.N, 128);
	ck_assert_uint_eq(c.rows, 128 * (k + 2));
	ck_assert_msg(strstr(why[0], "interval") != NULL, "reason: %s", why[0]);
	ck_assert_msg(strstr(why[0], "input ") == NULL, "the reason names no input: %s", why[0]);
	free(run.U);
	free(run.Y);
	free(c.seen);
}
END_TEST

/* y1 = u0 + 0.9 u1, y2 = u0 +- 0.9 u1 (+ where u2 < 0.3: the pair is
 * collinear there, orthogonal elsewhere), y3 = u2, and u3 inert */
static void ident_model(const double *u, double *y)
{
	double gsign = u[2] < 0.3 ? 1 : -1;
	y[0] = u[0] + 0.9 * u[1] + 1e-6 * u[3];
	y[1] = u[0] + gsign * 0.9 * u[1];
	y[2] = u[2];
}

START_TEST(ident_global_partial)
{
	enum { K = 4, M = 100, NQ = 3 };
	double U0[M * K], X[M * (K + 1) * K], h[M * K], Y[M * (K + 1) * NQ];
	double S[M * NQ * K], scale[NQ] = { 0.01, 0.01, 0.01 };
	for (size_t m = 0; m < M; m++) {
		U0[m * K] = 0.4;
		U0[m * K + 1] = 0.6;
		U0[m * K + 2] = (m + 0.5) / M;
		U0[m * K + 3] = 0.5;
	}
	ck_assert_int_eq(ema_ident_fd_design(K, M, U0, 1e-3, X, h), 0);
	for (size_t r = 0; r < M * (K + 1); r++)
		ident_model(X + r * K, Y + r * NQ);
	ck_assert_int_eq(ema_ident_fd_matrix(K, M, NQ, Y, h, scale, S), 0);
	ema_ident_global g;
	ck_assert_int_eq(ema_ident_global_analyse(S, M, NQ, K, 1.0, NULL, &g), 0);
	ck_assert_uint_eq(g.nused, M);
	/* the pair (u0, u1) is identifiable at the 70 points with u2 >= 0.3 */
	ck_assert_msg(fabs(g.pair_frac[0 * K + 1] - 0.7) < 1e-12, "pair fraction %.17g",
		      g.pair_frac[0 * K + 1]);
	ck_assert(g.pair_max[0 * K + 1] > 1e6 && g.pair_med[0 * K + 1] < 10);
	ck_assert_abs(g.pair_frac[0 * K + 2], 1, 1e-12);
	/* u0 first by importance, u1 joins where it is not collinear */
	ck_assert_abs(g.frac_ident[0], 1, 1e-12);
	ck_assert_abs(g.frac_ident[1], 0.7, 1e-12);
	ck_assert_abs(g.frac_ident[2], 1, 1e-12);
	/* the inert u3: its change over the range is 1e-4 of the scale */
	ck_assert_abs(g.frac_ident[3], 0, 0);
	ck_assert(g.delta_max[3] < 1e-3);
	ck_assert_abs(g.delta_med[0], sqrt(2.0 / 3) * 100, 1e-6);
	ck_assert_uint_eq(g.nset, 3);
	ck_assert_abs(g.set_frac, 0.7, 1e-12);
	/* singular values: descending at the median */
	ck_assert(g.sv_med[0] >= g.sv_med[1] && g.sv_med[1] >= g.sv_med[2]);
	ema_ident_global_free(&g);
	/* a parameter known to be without influence is never identifiable */
	unsigned char elig[K] = { 1, 1, 0, 1 };
	ck_assert_int_eq(ema_ident_global_analyse(S, M, NQ, K, 1.0, elig, &g), 0);
	ck_assert_abs(g.frac_ident[2], 0, 0);
	ck_assert(g.delta_med[2] > 1);
	ema_ident_global_free(&g);
}
END_TEST

Suite *make_suite(void)
{
	Suite *s = suite_create("gsa");
	tcase_add_test(ema_tcase(s, "sobol_ishigami", 0, 60), sobol_ishigami);
	tcase_add_test(ema_tcase(s, "morris_linear", 1, 30), morris_linear);
	tcase_add_test(ema_tcase(s, "qmc_linear", 1, 30), qmc_linear);
	tcase_add_test(ema_tcase(s, "ident_collinear", 1, 30), ident_collinear);
	tcase_add_test(ema_tcase(s, "calib_box", 1, 30), calib_box);
	tcase_add_test(ema_tcase(s, "sobol_centred", 0, 60), sobol_centred);
	tcase_add_test(ema_tcase(s, "sobol_resolve_loop", 0, 60), sobol_resolve_loop);
	tcase_add_test(ema_tcase(s, "morris_discrete_levels", 1, 30), morris_discrete_levels);
	tcase_add_test(ema_tcase(s, "refine_sign_changes", 1, 30), refine_sign_changes);
	tcase_add_test(ema_tcase(s, "calib_global_multimodal", 1, 30), calib_global_multimodal);
	tcase_add_test(ema_tcase(s, "morris_screen_inert", 1, 30), morris_screen_inert);
	tcase_add_test(ema_tcase(s, "sobol_grow_resolves", 0, 60), sobol_grow_resolves);
	tcase_add_test(ema_tcase(s, "sobol_grow_capped", 1, 30), sobol_grow_capped);
	tcase_add_test(ema_tcase(s, "ident_global_partial", 1, 30), ident_global_partial);
	return s;
}

EMA_TEST_MAIN()
