/* test_solvers.c - rk45's own properties on toy ODEs (no ball screw
 * here): fixed-step order and dense-output order against exact solutions
 * (layer 2 of STYLE.md), the PI controller and the error record.  The
 * stepper and driver contract (failed and rejected steps, reset, stops,
 * samples, divergence, underflow, switching zeros) is tests/test_steppers.c,
 * looped over every registered stepper; here only rk45's own accuracy
 * through the driver (adaptive, fixed, at a kink). */
#include "ema_test.h"
#include "ema_toys.h"
#include "ema_control.h"
#include "ema_error.h"
#include "ema_ode.h"
#include "ema_rk45.h"

#include <float.h>
#include <string.h>

/* y1' = y2, y2' = -y1 (harmonic oscillator), y(0) = (0, 1): (sin t, cos t) */
static int osc_rhs(void *p, double t, const double *y, double *f)
{
	(void)p; (void)t;
	f[0] = y[1];
	f[1] = -y[0];
	return 0;
}

/* y' = y cos t, a smooth non-autonomous problem: y = exp(sin t) */
static int rat_rhs(void *p, double t, const double *y, double *f)
{
	(void)p;
	f[0] = y[0] * cos(t);
	return 0;
}

static const double atol2[2] = { 1e-12, 1e-12 };

/* fixed steps of size h from 0 to T with the stepper itself */
static double fixed_error(const ema_stepper_type *T, const ema_system *sys,
			  double h, int nsteps, double (*exact)(double),
			  int dense_probe)
{
	void *st;
	ema_tol tol = { 1e-6, atol2 };
	ema_stats stats = { 0 };
	double y[2] = { 0.0, 1.0 }, yn[2], err, t = 0, worst = 0;

	if (sys->rhs == rat_rhs)
		y[0] = 1.0;
	ck_assert_int_eq(T->alloc(&st, sys->dim), 0);
	T->reset(st);
	for (int k = 0; k < nsteps; k++) {
		ck_assert_int_eq(T->step(st, sys, &tol, t, h, y, yn, &err, &stats), 0);
		ck_assert_int_eq(ema_step_accept(T, st, sys, &stats), 0);
		if (dense_probe) {	/* worst dense error over interior points */
			for (int j = 1; j < 4; j++) {
				double tt = t + h * j / 4.0, yd[2];
				T->dense(st, tt, yd);
				worst = fmax(worst, fabs(yd[0] - exact(tt)));
			}
		}
		memcpy(y, yn, sizeof y);
		t = (k + 1) * h;
	}
	T->free(st);
	return dense_probe ? worst : fabs(y[0] - exact(t));
}

static double ex_rat(double t) { return exp(sin(t)); }

START_TEST(rk45_order5)
{
	ema_system sys = { .dim = 1, .rhs = rat_rhs };
	double h[5], e[5];

	for (int i = 0; i < 5; i++) {
		int n = 16 << i;
		h[i] = 4.0 / n;
		e[i] = fixed_error(&ema_rk45_type, &sys, h[i], n, ex_rat, 0);
	}
	double p = ema_test_order(h, e, 5);
	ck_assert_msg(fabs(p - 5.0) <= 0.3, "observed order %.17g, want 5 +- 0.3 "
		      "(errors %.3g ... %.3g)", p, e[0], e[4]);
}
END_TEST

START_TEST(rk45_dense_order4)
{
	ema_system sys = { .dim = 1, .rhs = rat_rhs };
	double h[5], e[5];

	for (int i = 0; i < 5; i++) {
		int n = 16 << i;
		h[i] = 4.0 / n;
		e[i] = fixed_error(&ema_rk45_type, &sys, h[i], n, ex_rat, 1);
	}
	/* local dense error O(h^5) on one step, global O(h^4) at least */
	double p = ema_test_order(h, e, 5);
	ck_assert_msg(fabs(p - 4.0) <= 0.3 || p > 4.0, "dense-output order %.17g, "
		      "want >= 4 - 0.3 (errors %.3g ... %.3g)", p, e[0], e[4]);
}
END_TEST

/* rk45's own accuracy through the driver (the driver contract itself is
 * tests/test_steppers.c): the oscillator at rtol 1e-10, fixed steps, and
 * the kink located on its order-4 dense output */
START_TEST(rk45_adaptive_accuracy)
{
	ema_system sys = { .dim = 2, .rhs = osc_rhs };
	double atol[2] = { 1e-12, 1e-12 };
	ema_tol tol = { 1e-10, atol };
	ema_drive_opts o = { .t0 = 0, .t1 = 10 };
	ema_stats st;
	double y[2] = { 0, 1 };

	ck_assert_int_eq(ema_drive(&ema_rk45_type, &sys, &tol, &o, y, &st), 0);
	ck_assert_abs(y[0], sin(10.0), 1e-8);
	ck_assert_abs(y[1], cos(10.0), 1e-8);
	ck_assert(st.steps > 10 && st.rhs_evals >= 6 * st.steps);
}
END_TEST

START_TEST(rk45_fixed_accuracy)
{
	ema_system sys = { .dim = 2, .rhs = osc_rhs };
	ema_tol tol = { 1e-6, atol2 };
	ema_drive_opts o = { .t0 = 0, .t1 = 1, .fixed = 1, .fixed_h = 1.0 / 64 };
	ema_stats st;
	double y[2] = { 0, 1 };

	ck_assert_int_eq(ema_drive(&ema_rk45_type, &sys, &tol, &o, y, &st), 0);
	ck_assert_int_eq((int)st.steps, 64);
	ck_assert_int_eq((int)st.rejected, 0);
	ck_assert_abs(y[0], sin(1.0), 1e-10);
}
END_TEST

/* the kink problem: ema_toys.h */
typedef struct kink_log { double nearest; } kink_log;
static int kink_step(void *ctx, const ema_step_view *v)
{
	kink_log *k = ctx;
	if (fabs(v->t1 - 0.5) < fabs(k->nearest - 0.5))
		k->nearest = v->t1;
	return 0;
}

START_TEST(rk45_kink_accuracy)
{
	ema_system sys = { .dim = 1, .rhs = ema_toy_kink_rhs, .nswitch = 1,
			   .switches = ema_toy_kink_switch };
	double atol1 = 1e-12, err[2];
	ema_tol tol = { 1e-9, &atol1 };
	const double exact = EMA_TOY_KINK_Y2;

	for (int off = 0; off < 2; off++) {
		kink_log k = { 0 };
		ema_drive_opts o = { .t0 = 0, .t1 = 2, .on_step = kink_step, .ctx = &k,
				     .no_switches = off };
		ema_stats st;
		double y[1] = { 0 };
		ck_assert_int_eq(ema_drive(&ema_rk45_type, &sys, &tol, &o, y, &st), 0);
		err[off] = fabs(y[0] - exact) / exact;
		if (!off) {
			ck_assert_int_eq((int)st.crossings, 1);
			/* a step boundary on t*, to the accuracy of the dense
			 * output of the step that straddled it (about h^5 y'') */
			ck_assert_abs(k.nearest, 0.5, 1e-8);
		} else {
			ck_assert_int_eq((int)st.crossings, 0);
		}
	}
	/* stepping onto the kink restores the accuracy the tolerance asks for */
	ck_assert_msg(err[0] <= 10 * tol.rtol, "error with the zero located %.3g", err[0]);
	ck_assert_msg(err[0] < err[1], "located %.3g, not located %.3g", err[0], err[1]);
}
END_TEST

START_TEST(pi_controller)
{
	ema_control_pi c;

	ema_control_pi_init(&c, 4);
	/* err = 1 after the initial memory err_old = 1e-4: h 0.9 (1e-4)^0.04 */
	double h = ema_control_pi_propose(&c, 1.0, 1.0, 1);
	ck_assert_rel(h, 0.9 * pow(1e-4, 0.04), 1e-14);
	/* tiny error: growth clamped at facmax */
	ck_assert_rel(ema_control_pi_propose(&c, 1.0, 1e-30, 1), 10.0, 1e-14);
	/* rejection never grows, clamps at facmin */
	ck_assert(ema_control_pi_propose(&c, 1.0, 2.0, 0) < 1.0);
	ck_assert_rel(ema_control_pi_propose(&c, 1.0, 1e30, 0), 0.2, 1e-14);
	/* right after a rejection an accepted step does not grow */
	ck_assert(ema_control_pi_propose(&c, 1.0, 1e-6, 1) <= 1.0);
}
END_TEST

START_TEST(error_record)
{
	ema_error_clear();
	ck_assert_str_eq(ema_error_message(), "");
	ck_assert_int_eq(EMA_ERROR(EMA_ECONFIG, "key %s = %d", "a.b", 3), EMA_ECONFIG);
	ck_assert_str_eq(ema_error_message(), "key a.b = 3");
	ck_assert_ptr_nonnull(strstr(ema_error_where(), "test_solvers.c:"));
	ck_assert_int_eq(ema_exit_code(EMA_ECONFIG), 2);
	ck_assert_int_eq(ema_exit_code(EMA_EDIVERGE), 1);
	ck_assert_int_eq(ema_exit_code(EMA_OK), 0);
	ck_assert_str_eq(ema_strerror(EMA_ESTEP), "step size underflow");
}
END_TEST

Suite *make_suite(void)
{
	Suite *s = suite_create("solvers");
	TCase *tc = ema_tcase(s, "rk45", 1, 30);

	tcase_add_test(tc, rk45_order5);
	tcase_add_test(tc, rk45_dense_order4);
	tcase_add_test(tc, rk45_adaptive_accuracy);
	tcase_add_test(tc, rk45_fixed_accuracy);
	tcase_add_test(tc, rk45_kink_accuracy);
	tc = ema_tcase(s, "driver", 1, 30);
	tc = ema_tcase(s, "control", 1, 10);
	tcase_add_test(tc, pi_controller);
	tcase_add_test(tc, error_record);
	return s;
}

EMA_TEST_MAIN()
