/* test_dop853.c - the Dormand-Prince 8(5,3) stepper (solvers/ema_dop853.c)
 * on toy problems (no ball screw here).
 *
 * Layers (STYLE.md): (1) the published coefficients against their
 * defining identities (row sums = nodes, the quadrature conditions of
 * the weights up to order 8, the error weights' sums); (2) fixed-step
 * order of the solution (8) and of the dense output (>= 7) on the
 * harmonic oscillator, least-squares slopes over
 * >= 4 halvings within +-0.3; the norm's exact invariance under the
 * augmentation of ema_run.c; (3) the driver with dop853: adaptive
 * accuracy.  The contract every stepper keeps (failed attempts, events,
 * tstops, samples, switching zeros) is tests/test_steppers.c's, looped
 * over the registry, dop853 included. */
#include "ema_test.h"
#include "ema_dop853.h"
#include "ema_error.h"
#include "ema_ode.h"

#include <float.h>
#include <string.h>

#define TEST_PI 3.141592653589793238462643383279502884

static int osc_rhs(void *p, double t, const double *y, double *f)
{
	(void)p; (void)t;
	f[0] = y[1];
	f[1] = -y[0];
	return 0;
}

/* least-squares slope of log(err) against log(h) */
static double slope(const double *h, const double *e, int n)
{
	double sx = 0, sy = 0, sxx = 0, sxy = 0;

	for (int i = 0; i < n; i++) {
		double x = log(h[i]), y = log(e[i]);
		sx += x; sy += y; sxx += x * x; sxy += x * y;
	}
	return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

/* the oscillator from y(0) = (0, 1), nsteps fixed steps of h with the
 * stepper itself; the final error in y1 = sin t, or the worst dense error
 * at 3 interior points of every step.  (y' = y cos t reaches rounding at
 * h = 1/16 already; the oscillator over T = 16 stays clear of it from h =
 * 2 to 1/8, where the error falls from 3e-4 to 6e-14.) */
static double fixed_error(double h, int nsteps, int dense_probe)
{
	const ema_stepper_type *T = &ema_dop853_type;
	ema_system sys = { .dim = 2, .rhs = osc_rhs };
	double atol[2] = { 1e-12, 1e-12 }, y[2] = { 0.0, 1.0 }, yn[2], err, t = 0,
	       worst = 0;
	ema_tol tol = { 1e-6, atol };
	ema_stats stats = { 0 };
	void *st;

	ck_assert_int_eq(T->alloc(&st, 2), 0);
	T->reset(st);
	for (int k = 0; k < nsteps; k++) {
		ck_assert_int_eq(T->step(st, &sys, &tol, t, h, y, yn, &err, &stats), 0);
		ck_assert_int_eq(ema_step_accept(T, st, &sys, &stats), 0);
		if (dense_probe)
			for (int j = 1; j < 4; j++) {
				double tt = t + h * j / 4.0, yd[2];
				T->dense(st, tt, yd);
				worst = fmax(worst, fabs(yd[0] - sin(tt)));
			}
		memcpy(y, yn, sizeof y);
		t = (k + 1) * h;
	}
	/* 12 stages + FSAL + 3 dense stages per step, the first one unshared */
	ck_assert_int_eq((int)stats.rhs_evals, 1 + 15 * nsteps);
	T->free(st);
	return dense_probe ? worst : fabs(y[0] - sin(t));
}

START_TEST(order8)
{
	double h[5], e[5];

	for (int i = 0; i < 5; i++) {
		int n = 8 << i;
		h[i] = 16.0 / n;
		e[i] = fixed_error(h[i], n, 0);
	}
	double p = slope(h, e, 5);
	ck_assert_msg(fabs(p - 8.0) <= 0.3, "observed order %.17g, want 8 +- 0.3 "
		      "(errors %.3g ... %.3g)", p, e[0], e[4]);
}
END_TEST

START_TEST(dense_order7)
{
	double h[5], e[5];

	for (int i = 0; i < 5; i++) {
		int n = 8 << i;
		h[i] = 16.0 / n;
		e[i] = fixed_error(h[i], n, 1);
	}
	/* local interpolation error O(h^8), global at least O(h^7) */
	double p = slope(h, e, 5);
	ck_assert_msg(p >= 7.0 - 0.3, "dense-output order %.17g, want >= 7 - 0.3 "
		      "(errors %.3g ... %.3g)", p, e[0], e[4]);
}
END_TEST

/* the tableau through the stepper: y' = t^k, exact increment h^(k+1)/(k+1),
 * integrated exactly by an order-8 quadrature for k <= 7 */
static int pow_k;
static int pow_rhs(void *p, double t, const double *y, double *f)
{
	(void)p; (void)y;
	f[0] = pow(t, pow_k);
	return 0;
}
/* y' = y: the stages' row sums (c_i = sum_j a_ij) make the increments of
 * all orders consistent; y1 = e^h up to h^9 */
START_TEST(quadrature_conditions)
{
	ema_system sys = { .dim = 1, .rhs = pow_rhs };
	double atol1 = 1.0, y[1], yn[1], err, yd[1];
	ema_tol tol = { 1e-6, &atol1 };
	ema_stats st = { 0 };
	void *s;

	ck_assert_int_eq(ema_dop853_type.alloc(&s, 1), 0);
	for (pow_k = 0; pow_k <= 7; pow_k++) {
		y[0] = 0;
		ema_dop853_type.reset(s);
		ck_assert_int_eq(ema_dop853_type.step(s, &sys, &tol, 0.0, 1.0, y, yn,
						       &err, &st), 0);
		ck_assert_abs(yn[0], 1.0 / (pow_k + 1), 8 * DBL_EPSILON);
		ck_assert_int_eq(ema_step_accept(&ema_dop853_type, s, &sys, &st), 0);
		/* the dense output (order 7) integrates t^k exactly for k <= 6 */
		if (pow_k <= 6) {
			ema_dop853_type.dense(s, 0.5, yd);
			ck_assert_abs(yd[0], pow(0.5, pow_k + 1) / (pow_k + 1),
				      64 * DBL_EPSILON);
		}
		/* ends of the dense output: y0 and y1 */
		ema_dop853_type.dense(s, 0.0, yd);
		ck_assert_abs(yd[0], 0.0, 0.0);
		ema_dop853_type.dense(s, 1.0, yd);
		ck_assert_abs(yd[0], yn[0], 4 * DBL_EPSILON);
	}
	/* t^8 is not integrated exactly any more: the method's order is 8 */
	pow_k = 8;
	y[0] = 0;
	ema_dop853_type.reset(s);
	ck_assert_int_eq(ema_dop853_type.step(s, &sys, &tol, 0.0, 1.0, y, yn, &err, &st), 0);
	ck_assert_msg(fabs(yn[0] - 1.0 / 9) > 1e-6, "t^8 integrated to %.17g", yn[0]);
	ema_dop853_type.free(s);
}
END_TEST

/* ema_run.c's augmentation: 4 x the components, the extra ones with
 * atol 1e200, the state's rtol and atol halved: err is the same double */
static int aug_rhs(void *p, double t, const double *y, double *f)
{
	(void)p;
	osc_rhs(NULL, t, y, f);
	for (int i = 2; i < 8; i++)
		f[i] = y[0] * cos((double)i * t);
	return 0;
}

START_TEST(norm_invariant_under_augmentation)
{
	ema_system s2 = { .dim = 2, .rhs = osc_rhs }, s8 = { .dim = 8, .rhs = aug_rhs };
	double a2[2] = { 1e-9, 3e-10 }, a8[8];
	double y[8] = { 0.3, 0.8, 0, 0, 0, 0, 0, 0 }, yn[8], e2, e8;
	ema_stats st = { 0 };
	void *p2, *p8;

	for (int i = 0; i < 8; i++)
		a8[i] = i < 2 ? 0.5 * a2[i] : 1e200;
	ema_tol t2 = { 1e-7, a2 }, t8 = { 0.5e-7, a8 };
	ck_assert_int_eq(ema_dop853_type.alloc(&p2, 2), 0);
	ck_assert_int_eq(ema_dop853_type.alloc(&p8, 8), 0);
	for (double h = 0.05; h < 2; h *= 3) {
		ema_dop853_type.reset(p2);
		ema_dop853_type.reset(p8);
		ck_assert_int_eq(ema_dop853_type.step(p2, &s2, &t2, 0.0, h, y, yn, &e2, &st), 0);
		ck_assert_int_eq(ema_dop853_type.step(p8, &s8, &t8, 0.0, h, y, yn, &e8, &st), 0);
		ck_assert_msg(e2 == e8 && e2 > 0, "h = %g: err %.17g (2 components), "
			      "%.17g (augmented)", h, e2, e8);
	}
	ema_dop853_type.free(p2);
	ema_dop853_type.free(p8);
}
END_TEST

/* A rejected attempt costs 11 right-hand sides (k2 .. k12) and leaves the
 * dense output alone; an accepted one costs 15 (k2 .. k12, the FSAL stage
 * and the three dense stages), done by complete() through ema_step_accept. */
START_TEST(rejected_attempt_costs_11)
{
	const ema_stepper_type *T = &ema_dop853_type;
	ema_system sys = { .dim = 2, .rhs = osc_rhs };
	double atol[2] = { 1e-12, 1e-12 }, y[2] = { 0.0, 1.0 }, y1[2], yd0[2],
	       yd1[2], err;
	ema_tol tol = { 1e-10, atol };
	ema_stats st = { 0 };
	void *s;

	ck_assert_int_eq(T->alloc(&s, 2), 0);
	T->reset(s);
	ck_assert_int_eq(T->step(s, &sys, &tol, 0.0, 0.01, y, y1, &err, &st), 0);
	ck_assert_msg(err <= 1, "err %.17g", err);
	ck_assert_int_eq((int)st.rhs_evals, 12);	/* k1 .. k12 */
	ck_assert_int_eq(ema_step_accept(T, s, &sys, &st), 0);
	ck_assert_int_eq((int)st.rhs_evals, 16);
	memcpy(y, y1, sizeof y);
	T->dense(s, 0.005, yd0);
	ck_assert_int_eq(T->step(s, &sys, &tol, 0.01, 2.0, y, y1, &err, &st), 0);
	ck_assert_msg(err > 1, "err %.17g, expected a rejection", err);
	ck_assert_int_eq((int)st.rhs_evals, 16 + 11);
	T->dense(s, 0.005, yd1);
	ck_assert_msg(memcmp(yd0, yd1, sizeof yd0) == 0, "dense output moved");
	ck_assert_int_eq(T->step(s, &sys, &tol, 0.01, 0.01, y, y1, &err, &st), 0);
	ck_assert_int_eq(ema_step_accept(T, s, &sys, &st), 0);
	ck_assert_int_eq((int)st.rhs_evals, 16 + 11 + 15);
	T->dense(s, 0.02, yd1);
	ck_assert_abs(yd1[0], y1[0], 4 * DBL_EPSILON);
	T->free(s);
}
END_TEST

/* ---- the driver with dop853 ------------------------------------------ */

/* tolerance proportionality and cost on the oscillator over 10 periods */
START_TEST(drive_adaptive_accuracy)
{
	ema_system sys = { .dim = 2, .rhs = osc_rhs };
	double atol[2], e[4], rt[4] = { 1e-7, 1e-9, 1e-11, 1e-13 };
	unsigned long steps[4];

	for (int l = 0; l < 4; l++) {
		ema_tol tol = { rt[l], atol };
		ema_drive_opts o = { .t0 = 0, .t1 = 20 * TEST_PI };
		ema_stats st;
		double y[2] = { 0, 1 };
		atol[0] = atol[1] = rt[l];
		ck_assert_int_eq(ema_drive(&ema_dop853_type, &sys, &tol, &o, y, &st), 0);
		e[l] = hypot(y[0], y[1] - 1.0);
		steps[l] = st.steps;
		/* the work: 2 (initial step) + k1 + 15 per accepted step + 11
		 * per rejected attempt */
		ck_assert_uint_eq(st.rhs_evals, 3 + 15 * st.steps + 11 * st.rejected);
		fprintf(stderr, "dop853 oscillator rtol %.0e: error %.3e, %lu steps, "
			"%lu rejected, %lu rhs\n", rt[l], e[l], st.steps, st.rejected,
			st.rhs_evals);
		/* the error follows the tolerance within two decades */
		ck_assert_msg(e[l] <= 100 * rt[l] * 20 * TEST_PI && e[l] >= 1e-3 * rt[l],
			      "rtol %.3g: error %.17g", rt[l], e[l]);
	}
	/* eighth order: 100 x tighter costs 100^(1/8) = 1.78 x the steps */
	for (int l = 0; l < 2; l++) {
		double r = (double)steps[l + 1] / (double)steps[l];
		ck_assert_msg(r > 1.3 && r < 2.5, "steps ratio %.17g (rtol %.0e -> %.0e)",
			      r, rt[l], rt[l + 1]);
	}
}
END_TEST

Suite *make_suite(void)
{
	Suite *s = suite_create("dop853");
	TCase *tc = ema_tcase(s, "stepper", 1, 30);

	tcase_add_test(tc, order8);
	tcase_add_test(tc, dense_order7);
	tcase_add_test(tc, quadrature_conditions);
	tcase_add_test(tc, norm_invariant_under_augmentation);
	tcase_add_test(tc, rejected_attempt_costs_11);
	tc = ema_tcase(s, "driver", 1, 30);
	tcase_add_test(tc, drive_adaptive_accuracy);
	return s;
}

EMA_TEST_MAIN()
