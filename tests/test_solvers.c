/* test_solvers.c - the stepper interface, rk45 and the driver on toy ODEs
 * (no ball screw here).  Layers 2 and 6 of STYLE.md: single steps and
 * fixed-step order against exact solutions, the driver's stops, samples,
 * divergence and underflow, and the failure contract. */
#include "ema_test.h"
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
		T->accept(st);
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

/* a step whose right-hand side fails leaves y untouched */
static int fail_count;
static int failing_rhs(void *p, double t, const double *y, double *f)
{
	(void)p;
	if (++fail_count == 4)
		return EMA_ERROR(EMA_ERETRY, "forced failure at t = %g", t);
	return osc_rhs(NULL, t, y, f);
}

START_TEST(failed_step_keeps_state)
{
	ema_system sys = { .dim = 2, .rhs = failing_rhs };
	ema_tol tol = { 1e-6, atol2 };
	ema_stats st = { 0 };
	double y[2] = { 0.25, -0.75 }, y0[2], yn[2] = { 7, 7 }, err = -1;
	void *s;

	memcpy(y0, y, sizeof y);
	fail_count = 0;
	ck_assert_int_eq(ema_rk45_type.alloc(&s, 2), 0);
	ema_rk45_type.reset(s);
	ck_assert_int_eq(ema_rk45_type.step(s, &sys, &tol, 0.0, 0.1, y, yn, &err, &st),
			 EMA_ERETRY);
	ck_assert(memcmp(y, y0, sizeof y) == 0);
	ema_rk45_type.free(s);
	ema_rk45_type.free(NULL);
}
END_TEST

/* ---- the driver ----------------------------------------------------- */

/* y' = s(t) with a switch s = +1 / -1 at known times k * 0.1 + 0.03 */
typedef struct sw { double seg_mid; int nseg; int bad_stage; } sw;
static double sw_event(void *p, double t)
{
	(void)p;
	double k = floor((t - 0.03) / 0.1) - 1;
	double e = 0.03 + k * 0.1;
	while (e <= t) { k += 1; e = 0.03 + k * 0.1; }
	return e;
}
static int sw_sign_at(double t) { return ((long)floor((t - 0.03) / 0.1)) % 2 == 0 ? 1 : -1; }
static int sw_segment(void *p, double t0, double t1)
{
	sw *s = p;
	s->seg_mid = 0.5 * (t0 + t1);
	s->nseg++;
	return 0;
}
static int sw_rhs(void *p, double t, const double *y, double *f)
{
	sw *s = p;
	(void)y;
	/* a stage outside the current segment would straddle an event */
	if (fabs(t - s->seg_mid) > 0.05 + 1e-12)
		s->bad_stage = 1;
	f[0] = sw_sign_at(s->seg_mid);
	return 0;
}

typedef struct samp { int n; double t[64]; double y[64]; } samp;
static int sw_sample(void *ctx, double t, const double *y, const double *f)
{
	samp *s = ctx;
	(void)f;
	if (s->n < 64) { s->t[s->n] = t; s->y[s->n] = y[0]; }
	s->n++;
	return 0;
}

static double sw_exact(double t)
{	/* integral of the sign from 0 */
	double y = 0, a = 0;
	while (a < t) {
		double b = fmin(sw_event(NULL, a), t);
		y += sw_sign_at(0.5 * (a + b)) * (b - a);
		a = b;
	}
	return y;
}

START_TEST(drive_steps_onto_events)
{
	sw s = { 0 };
	samp sm = { 0 };
	ema_system sys = { .dim = 1, .params = &s, .rhs = sw_rhs,
			   .segment = sw_segment, .next_event = sw_event };
	double atol1 = 1e-10, y[1] = { 0 };
	ema_tol tol = { 1e-8, &atol1 };
	ema_drive_opts o = { .t0 = 0, .t1 = 0.5, .sample_rate = 40,
			     .on_sample = sw_sample, .ctx = &sm };
	ema_stats st;

	ck_assert_int_eq(ema_drive(&ema_rk45_type, &sys, &tol, &o, y, &st), 0);
	ck_assert_int_eq(s.bad_stage, 0);
	ck_assert_int_eq(s.nseg, 6);		/* stops at .03 .13 .23 .33 .43 */
	ck_assert_int_eq((int)st.events, 5);
	/* the solution is piecewise linear: exact to rounding when every
	 * event is a step boundary */
	ck_assert_abs(y[0], sw_exact(0.5), 64 * DBL_EPSILON);
	ck_assert_int_eq(sm.n, 20);		/* t = n/40 < 0.5 */
	for (int k = 0; k < sm.n; k++) {
		ck_assert_abs(sm.t[k], k / 40.0, 0.0);
		ck_assert_abs(sm.y[k], sw_exact(k / 40.0), 64 * DBL_EPSILON);
	}
}
END_TEST

START_TEST(drive_adaptive_accuracy)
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

START_TEST(drive_fixed_mode)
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

/* y' = y^2, y(0) = 1 blows up at t = 1 */
static int blow_rhs(void *p, double t, const double *y, double *f)
{
	(void)p; (void)t;
	f[0] = y[0] * y[0];
	return 0;
}

START_TEST(drive_underflow_and_divergence)
{
	ema_system sys = { .dim = 1, .rhs = blow_rhs };
	double atol1 = 1e-10, y[1] = { 1 };
	ema_tol tol = { 1e-8, &atol1 };
	ema_drive_opts o = { .t0 = 0, .t1 = 2 };
	ema_stats st;
	int rc = ema_drive(&ema_rk45_type, &sys, &tol, &o, y, &st);

	ck_assert_msg(rc == EMA_ESTEP || rc == EMA_EDIVERGE, "rc = %d (%s)", rc,
		      ema_error_message());
	ck_assert_ptr_nonnull(strstr(ema_error_message(), "t = "));
	ck_assert_int_eq(ema_exit_code(rc), 1);
	/* fixed steps run into infinity: a non-finite state */
	y[0] = 1;
	o.fixed = 1;
	o.fixed_h = 0.25;
	rc = ema_drive(&ema_rk45_type, &sys, &tol, &o, y, &st);
	ck_assert_int_eq(rc, EMA_EDIVERGE);
	ck_assert_ptr_nonnull(strstr(ema_error_message(), "not finite") ?
			      strstr(ema_error_message(), "not finite") :
			      strstr(ema_error_message(), "diverged"));
}
END_TEST

/* y' = 1 + 2 max(y - 1/2, 0), y(0) = 0: a kink (f only C^0 in y) when y
 * reaches 1/2 at t* = 1/2; after it y = 1/2 + (exp(2 (t - t*)) - 1)/2. */
static int kink_rhs(void *p, double t, const double *y, double *f)
{
	(void)p; (void)t;
	f[0] = 1.0 + 2.0 * fmax(y[0] - 0.5, 0.0);
	return 0;
}
static int kink_switch(void *p, double t, const double *y, double *g)
{
	(void)p; (void)t;
	g[0] = y[0] - 0.5;
	return 0;
}
typedef struct kink_log { double nearest; } kink_log;
static int kink_step(void *ctx, const ema_step_view *v)
{
	kink_log *k = ctx;
	if (fabs(v->t1 - 0.5) < fabs(k->nearest - 0.5))
		k->nearest = v->t1;
	return 0;
}

START_TEST(drive_locates_switching_zero)
{
	ema_system sys = { .dim = 1, .rhs = kink_rhs, .nswitch = 1,
			   .switches = kink_switch };
	double atol1 = 1e-12, err[2];
	ema_tol tol = { 1e-9, &atol1 };
	const double exact = 0.5 + 0.5 * (exp(2.0 * 1.5) - 1.0);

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

START_TEST(registry)
{
	ck_assert_ptr_eq(ema_stepper_lookup("rk45"), &ema_rk45_type);
	ck_assert_ptr_null(ema_stepper_lookup("no-such"));
	for (size_t i = 0; ema_steppers[i]; i++)
		ck_assert_ptr_eq(ema_stepper_lookup(ema_steppers[i]->name), ema_steppers[i]);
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
	tcase_add_test(tc, failed_step_keeps_state);
	tc = ema_tcase(s, "driver", 1, 30);
	tcase_add_test(tc, drive_steps_onto_events);
	tcase_add_test(tc, drive_adaptive_accuracy);
	tcase_add_test(tc, drive_fixed_mode);
	tcase_add_test(tc, drive_underflow_and_divergence);
	tcase_add_test(tc, drive_locates_switching_zero);
	tc = ema_tcase(s, "control", 1, 10);
	tcase_add_test(tc, pi_controller);
	tcase_add_test(tc, registry);
	tcase_add_test(tc, error_record);
	return s;
}

EMA_TEST_MAIN()
