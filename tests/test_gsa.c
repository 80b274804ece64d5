/* test_gsa.c - the uncertainty study's estimators on problems with known
 * answers (validation/uq/ema_gsa, ema_ident, ema_calib):
 *   - Sobol indices of the Ishigami function (a = 7, b = 0.1) against the
 *     analytic ones, within 0.02 at N = 2^12, and their bootstrap
 *     intervals holding the analytic value;
 *   - Morris on a linear function: mu* = |coefficient| x range, sigma 0;
 *   - QMC mean and variance of a linear function;
 *   - identifiability of a model with two collinear parameters;
 *   - the box-constrained minimiser on a shifted quadratic and at an edge.
 */
#include "ema_calib.h"
#include "ema_error.h"
#include "ema_gsa.h"
#include "ema_ident.h"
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

Suite *make_suite(void)
{
	Suite *s = suite_create("gsa");
	tcase_add_test(ema_tcase(s, "sobol_ishigami", 0, 60), sobol_ishigami);
	tcase_add_test(ema_tcase(s, "morris_linear", 1, 30), morris_linear);
	tcase_add_test(ema_tcase(s, "qmc_linear", 1, 30), qmc_linear);
	tcase_add_test(ema_tcase(s, "ident_collinear", 1, 30), ident_collinear);
	tcase_add_test(ema_tcase(s, "calib_box", 1, 30), calib_box);
	return s;
}

EMA_TEST_MAIN()
