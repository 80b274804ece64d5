/* test_steppers.c - the stepper contract, written once and looped over
 * every registered integrator: the double steppers of ema_steppers[]
 * (solvers/ema_ode.h) and the MPFR steppers of ema_mp_steppers[]
 * (solvers/ema_mp_ode.h), on toy ODEs (no ball screw).  STYLE.md: "the
 * driver, event stepping, statistics and the tests are written once and
 * looped over every integrator" (as MPFR's tests/tgeneric.c).
 *
 * The contract of a type object:
 *  - a failed attempt (the right-hand side fails) and a rejected attempt
 *    (err > 1) leave y, and the last accepted step's dense output, bit for
 *    bit; propose() after either returns a smaller step;
 *  - reset() forgets: a used stepper reproduces a fresh one bit for bit,
 *    work counters included;
 *  - its natural quadrature (type->nodes), if any, has nodes in (0, 1],
 *    weights summing to 1 and is exact for polynomials of degree 2n - 2;
 *  - the registry finds it by its name.
 * The contract of the drivers with each stepper: events are step
 * boundaries (no stage straddles one), tstops too (both counted in
 * events), samples at t = n / f_s exact on a piecewise-linear solution,
 * adaptive accuracy on the oscillator, a switching zero located and
 * stepped onto, step-size underflow or divergence reported with the time,
 * a stop a rounding after another stepped onto (not an underflow).
 * Method-specific tests (orders, dense order, Van der Pol, RADAU5's
 * Newton) stay in test_solvers.c, test_radau5.c and test_mp_gbs.c.
 */
#include "ema_test.h"
#include "ema_toys.h"

#include <float.h>
#include <mpfr.h>
#include <string.h>

#include "ema_error.h"
#include "ema_mp_ode.h"
#include "ema_ode.h"

#define MP_PREC 128

/* ---- toy problems, double ---------------------------------------------- */

/* y1' = y2, y2' = -y1, y(0) = (0, 1): (sin t, cos t); fails (EMA_ERETRY)
 * on call fail_at when fail_at > 0 */
typedef struct osc { int calls, fail_at; } osc;
static int osc_rhs(void *p, double t, const double *y, double *f)
{
	osc *o = p;
	if (o && o->fail_at > 0 && ++o->calls == o->fail_at)
		return EMA_ERROR(EMA_ERETRY, "forced failure at t = %g", t);
	f[0] = y[1];
	f[1] = -y[0];
	return 0;
}

static const double atol2[2] = { 1e-12, 1e-12 };

/* y' = s(t) with s = +1 / -1 switching at the events k * 0.1 + 0.03 */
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
	if (fabs(t - s->seg_mid) > 0.05 + 1e-12)	/* a stage across an event */
		s->bad_stage = 1;
	f[0] = sw_sign_at(s->seg_mid);
	return 0;
}
static double sw_exact(double t)
{
	double y = 0, a = 0;
	while (a < t) {
		double b = fmin(sw_event(NULL, a), t);
		y += sw_sign_at(0.5 * (a + b)) * (b - a);
		a = b;
	}
	return y;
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

/* y' = y^2, y(0) = 1 blows up at t = 1 */
static int blow_rhs(void *p, double t, const double *y, double *f)
{
	(void)p; (void)t;
	f[0] = y[0] * y[0];
	return 0;
}

/* the kink problem: ema_toys.h */
static int kink_step(void *ctx, const ema_step_view *v)
{
	double *nearest = ctx;
	if (fabs(v->t1 - 0.5) < fabs(*nearest - 0.5))
		*nearest = v->t1;
	return 0;
}

/* ---- the double contract ------------------------------------------------ */

START_TEST(failed_and_rejected_attempts_keep_state)
{
	for (size_t k = 0; ema_steppers[k]; k++) {
		const ema_stepper_type *T = ema_steppers[k];
		osc o = { 0, 0 };
		ema_system sys = { .dim = 2, .params = &o, .rhs = osc_rhs };
		ema_tol tol = { 1e-10, atol2 };
		ema_stats st = { 0 };
		double y[2] = { 0, 1 }, y1[2], ycopy[2], yd0[2], yd1[2], err;
		void *s;
		int rc;

		ck_assert_int_eq(T->alloc(&s, 2), 0);
		T->reset(s);
		/* one accepted step, so that there is dense output to protect */
		ck_assert_int_eq(T->step(s, &sys, &tol, 0.0, 0.01, y, y1, &err, &st), 0);
		ck_assert_msg(err <= 1, "%s: err %.17g", T->name, err);
		ck_assert_int_eq(ema_step_accept(T, s, &sys, &st), 0);
		memcpy(y, y1, sizeof y);
		T->dense(s, 0.005, yd0);
		memcpy(ycopy, y, sizeof y);
		/* a failed attempt: the right-hand side fails on its next call */
		o.calls = 0;
		o.fail_at = 1;
		rc = T->step(s, &sys, &tol, 0.01, 0.01, y, y1, &err, &st);
		ck_assert_msg(rc < 0, "%s: a failing rhs gave %d", T->name, rc);
		ck_assert_msg(memcmp(y, ycopy, sizeof y) == 0, "%s: y changed by a failed step", T->name);
		T->dense(s, 0.005, yd1);
		ck_assert_msg(memcmp(yd0, yd1, sizeof yd0) == 0,
			      "%s: dense output changed by a failed step: %.17g vs %.17g",
			      T->name, yd1[0], yd0[0]);
		ck_assert_msg(T->propose(s, 0.01, INFINITY, 0) < 0.01, "%s: propose after failure", T->name);
		/* a rejected attempt: far too large a step at this tolerance */
		o.fail_at = 0;
		T->reset(s);
		rc = T->step(s, &sys, &tol, 0.01, 2.0, y, y1, &err, &st);
		ck_assert_msg(rc == 0 || rc == EMA_ERETRY, "%s: rc %d", T->name, rc);
		if (rc == 0)
			ck_assert_msg(err > 1, "%s: err %.17g, expected a rejection", T->name, err);
		ck_assert_msg(memcmp(y, ycopy, sizeof y) == 0, "%s: y changed by a rejected step", T->name);
		ck_assert_msg(T->propose(s, 2.0, rc ? INFINITY : err, 0) < 2.0,
			      "%s: propose after rejection", T->name);
		T->free(s);
		T->free(NULL);
	}
}
END_TEST

START_TEST(reset_forgets)
{
	for (size_t k = 0; ema_steppers[k]; k++) {
		const ema_stepper_type *T = ema_steppers[k];
		ema_system sys = { .dim = 2, .rhs = osc_rhs };
		ema_tol tol = { 1e-8, atol2 };
		double y[2] = { 0, 1 }, y1[2], ya[2], yb[2], ea, eb;
		ema_stats st = { 0 }, sa = { 0 }, sb = { 0 };
		void *s, *f;

		ck_assert_int_eq(T->alloc(&s, 2), 0);
		T->reset(s);
		for (int i = 0; i < 5; i++) {
			ck_assert_int_eq(T->step(s, &sys, &tol, 0.1 * i, 0.1, y, y1, &ea, &st), 0);
			ck_assert_int_eq(ema_step_accept(T, s, &sys, &st), 0);
			memcpy(y, y1, sizeof y);
		}
		T->reset(s);
		ck_assert_int_eq(T->step(s, &sys, &tol, 0.5, 0.1, y, ya, &ea, &sa), 0);
		ck_assert_int_eq(T->alloc(&f, 2), 0);
		T->reset(f);
		ck_assert_int_eq(T->step(f, &sys, &tol, 0.5, 0.1, y, yb, &eb, &sb), 0);
		ck_assert_msg(memcmp(ya, yb, sizeof ya) == 0 && ea == eb,
			      "%s: a reset stepper differs from a fresh one", T->name);
		ck_assert_msg(memcmp(&sa, &sb, sizeof sa) == 0, "%s: work counters differ", T->name);
		T->free(s);
		T->free(f);
	}
}
END_TEST

/* nodes in (0, 1], sum b = 1, exact for t^j, j <= 2n - 2 */
static void check_nodes(const char *name, const ema_quad_nodes *q)
{
	if (!q)
		return;
	ck_assert_msg(q->n >= 1 && q->c && q->b, "%s: empty quadrature", name);
	for (int i = 0; i < q->n; i++)
		ck_assert_msg(q->c[i] > 0 && q->c[i] <= 1, "%s: node %.17g", name, q->c[i]);
	for (int j = 0; j <= 2 * q->n - 2; j++) {
		double s = 0;
		for (int i = 0; i < q->n; i++)
			s += q->b[i] * pow(q->c[i], j);
		ck_assert_msg(fabs(s - 1.0 / (j + 1)) <= 8 * DBL_EPSILON,
			      "%s: quadrature of t^%d = %.17g, want %.17g", name, j, s, 1.0 / (j + 1));
	}
}

START_TEST(registry_and_nodes)
{
	ck_assert_ptr_null(ema_stepper_lookup("no-such"));
	ck_assert_ptr_null(ema_mp_stepper_lookup("no-such"));
	ck_assert_ptr_nonnull(ema_steppers[0]);
	ck_assert_ptr_nonnull(ema_mp_steppers[0]);
	for (size_t k = 0; ema_steppers[k]; k++) {
		ck_assert_ptr_eq(ema_stepper_lookup(ema_steppers[k]->name), ema_steppers[k]);
		check_nodes(ema_steppers[k]->name, ema_steppers[k]->nodes);
	}
	for (size_t k = 0; ema_mp_steppers[k]; k++) {
		ck_assert_ptr_eq(ema_mp_stepper_lookup(ema_mp_steppers[k]->name), ema_mp_steppers[k]);
		check_nodes(ema_mp_steppers[k]->name, ema_mp_steppers[k]->nodes);
	}
}
END_TEST

START_TEST(drive_events_tstops_samples)
{
	static const double stops[2] = { 0.21, 0.37 };
	for (size_t k = 0; ema_steppers[k]; k++) {
		const ema_stepper_type *T = ema_steppers[k];
		sw s = { 0 };
		samp sm = { 0 };
		ema_system sys = { .dim = 1, .params = &s, .rhs = sw_rhs,
				   .segment = sw_segment, .next_event = sw_event };
		double atol1 = 1e-10, y[1] = { 0 };
		ema_tol tol = { 1e-8, &atol1 };
		ema_drive_opts o = { .t0 = 0, .t1 = 0.5, .sample_rate = 40,
				     .on_sample = sw_sample, .ctx = &sm,
				     .tstops = stops, .n_tstops = 2 };
		ema_stats st;

		ck_assert_msg(ema_drive(T, &sys, &tol, &o, y, &st) == 0, "%s: %s", T->name,
			      ema_error_message());
		ck_assert_msg(s.bad_stage == 0, "%s: a stage straddled an event", T->name);
		/* segments end at .03 .13 .21 .23 .33 .37 .43 .5 */
		ck_assert_msg(s.nseg == 8, "%s: %d segments", T->name, s.nseg);
		/* the 5 events and the 2 tstops stepped onto */
		ck_assert_msg(st.events == 7, "%s: %lu events", T->name, st.events);
		ck_assert_abs(y[0], sw_exact(0.5), 64 * DBL_EPSILON);
		ck_assert_int_eq(sm.n, 20);
		for (int i = 0; i < sm.n; i++) {
			ck_assert_abs(sm.t[i], i / 40.0, 0.0);
			ck_assert_abs(sm.y[i], sw_exact(i / 40.0), 64 * DBL_EPSILON);
		}
	}
}
END_TEST

START_TEST(drive_accuracy_fixed_and_failure)
{
	for (size_t k = 0; ema_steppers[k]; k++) {
		const ema_stepper_type *T = ema_steppers[k];
		ema_system sys = { .dim = 2, .rhs = osc_rhs };
		ema_system blow = { .dim = 1, .rhs = blow_rhs };
		double atol[2] = { 1e-12, 1e-12 }, atol1 = 1e-10, yb[1] = { 1 };
		ema_tol tol = { 1e-10, atol }, tb = { 1e-8, &atol1 };
		ema_drive_opts o = { .t0 = 0, .t1 = 10 };
		ema_drive_opts of = { .t0 = 0, .t1 = 1, .fixed = 1, .fixed_h = 1.0 / 64 };
		ema_drive_opts ob = { .t0 = 0, .t1 = 2 };
		ema_stats st;
		double y[2] = { 0, 1 };
		int rc;

		/* adaptive: the error follows the tolerance */
		ck_assert_int_eq(ema_drive(T, &sys, &tol, &o, y, &st), 0);
		ck_assert_msg(fabs(y[0] - sin(10.0)) < 1e-7 && fabs(y[1] - cos(10.0)) < 1e-7,
			      "%s: %.17g %.17g", T->name, y[0] - sin(10.0), y[1] - cos(10.0));
		ck_assert(st.steps > 10 && st.rhs_evals > st.steps);
		/* fixed steps: exactly 64, none rejected */
		y[0] = 0;
		y[1] = 1;
		ck_assert_int_eq(ema_drive(T, &sys, &tol, &of, y, &st), 0);
		ck_assert_int_eq((int)st.steps, 64);
		ck_assert_int_eq((int)st.rejected, 0);
		ck_assert_abs(y[0], sin(1.0), 1e-8);
		/* a blow-up: underflow or divergence, with the time */
		rc = ema_drive(T, &blow, &tb, &ob, yb, &st);
		ck_assert_msg(rc == EMA_ESTEP || rc == EMA_EDIVERGE, "%s: rc = %d (%s)", T->name,
			      rc, ema_error_message());
		ck_assert_ptr_nonnull(strstr(ema_error_message(), "t = "));
		ck_assert_int_eq(ema_exit_code(rc), 1);
	}
}
END_TEST

/* Regression (issue 22's spall scan: a spall at an end of the loaded arc
 * put two events 3.4e-18 s apart): a stop closer to the previous one than
 * the step floor 16 eps t is stepped onto, not an underflow, and the step
 * size goes on as before it, so the run costs the sliver steps only. */
START_TEST(drive_steps_onto_sliver_stops)
{
	const double near1 = 1.0 + 4 * DBL_EPSILON, near2 = nextafter(2.0, 3.0);
	const double plain[2] = { 1.0, 2.0 }, sliver[4] = { 1.0, near1, 2.0, near2 };
	for (size_t k = 0; ema_steppers[k]; k++) {
		const ema_stepper_type *T = ema_steppers[k];
		ema_system sys = { .dim = 2, .rhs = osc_rhs };
		ema_tol tol = { 1e-10, atol2 };
		ema_drive_opts o = { .t0 = 0, .t1 = 3, .tstops = plain, .n_tstops = 2 };
		ema_stats st0, st;
		double y0[2] = { 0, 1 }, y[2] = { 0, 1 };

		ck_assert_int_eq(ema_drive(T, &sys, &tol, &o, y0, &st0), 0);
		o.tstops = sliver;
		o.n_tstops = 4;
		ck_assert_msg(ema_drive(T, &sys, &tol, &o, y, &st) == 0, "%s: %s", T->name,
			      ema_error_message());
		ck_assert_msg(st.events == 4, "%s: %lu stops stepped onto", T->name, st.events);
		ck_assert_msg(st.h_min_used <= 4 * DBL_EPSILON, "%s: h_min %.17g", T->name,
			      st.h_min_used);
		ck_assert_msg(st.steps <= st0.steps + 4, "%s: %lu steps, %lu without the slivers",
			      T->name, st.steps, st0.steps);
		ck_assert_msg(fabs(y[0] - y0[0]) < 1e-9 && fabs(y[1] - y0[1]) < 1e-9,
			      "%s: %.17g %.17g against %.17g %.17g", T->name, y[0], y[1], y0[0],
			      y0[1]);
	}
}
END_TEST

START_TEST(drive_locates_switching_zero)
{
	ema_system sys = { .dim = 1, .rhs = ema_toy_kink_rhs, .nswitch = 1, .switches = ema_toy_kink_switch };
	const double exact = EMA_TOY_KINK_Y2;

	for (size_t k = 0; ema_steppers[k]; k++) {
		const ema_stepper_type *T = ema_steppers[k];
		double atol1 = 1e-12, err[2];
		ema_tol tol = { 1e-9, &atol1 };
		for (int off = 0; off < 2; off++) {
			double nearest = 0, y[1] = { 0 };
			ema_drive_opts o = { .t0 = 0, .t1 = 2, .on_step = kink_step,
					     .ctx = &nearest, .no_switches = off };
			ema_stats st;
			ck_assert_int_eq(ema_drive(T, &sys, &tol, &o, y, &st), 0);
			err[off] = fabs(y[0] - exact) / exact;
			/* located at least once (a dense output of low order may land
			 * just before t* and locate the rest of the way again) */
			ck_assert_msg(off ? st.crossings == 0 : st.crossings >= 1,
				      "%s: %lu crossings", T->name, st.crossings);
			if (!off)	/* a step boundary on t*, to the dense output's accuracy */
				ck_assert_msg(fabs(nearest - 0.5) < 1e-8, "%s: nearest stop %.17g",
					      T->name, nearest);
		}
		/* stepping onto the kink restores the accuracy the tolerance asks for */
		ck_assert_msg(err[0] <= 10 * tol.rtol, "%s: error with the zero located %.3g",
			      T->name, err[0]);
		ck_assert_msg(err[0] < err[1], "%s: located %.3g, not located %.3g",
			      T->name, err[0], err[1]);
	}
}
END_TEST

/* ---- toy problems, MPFR ------------------------------------------------- */

typedef struct mosc { int calls, fail_at; } mosc;
static int mosc_rhs(void *p, mpfr_srcptr t, mpfr_srcptr y, mpfr_ptr f)
{
	mosc *o = p;
	if (o && o->fail_at > 0 && ++o->calls == o->fail_at)
		return EMA_ERROR(EMA_ERETRY, "forced failure at t = %g", mpfr_get_d(t, MPFR_RNDN));
	mpfr_set(f + 0, y + 1, MPFR_RNDN);
	mpfr_neg(f + 1, y + 0, MPFR_RNDN);
	return 0;
}

/* the switching toy in MPFR: events at k 0.1 + 0.03 */
typedef struct msw { double seg_mid; int nseg; int bad_stage; } msw;
static int msw_event(void *p, mpfr_srcptr t, mpfr_ptr tn)
{
	(void)p;
	mpfr_set_d(tn, sw_event(NULL, mpfr_get_d(t, MPFR_RNDN)), MPFR_RNDN);
	return 0;
}
static int msw_segment(void *p, mpfr_srcptr t0, mpfr_srcptr t1)
{
	msw *s = p;
	s->seg_mid = 0.5 * (mpfr_get_d(t0, MPFR_RNDN) + mpfr_get_d(t1, MPFR_RNDN));
	s->nseg++;
	return 0;
}
static int msw_rhs(void *p, mpfr_srcptr t, mpfr_srcptr y, mpfr_ptr f)
{
	msw *s = p;
	(void)y;
	if (fabs(mpfr_get_d(t, MPFR_RNDN) - s->seg_mid) > 0.05 + 1e-12)
		s->bad_stage = 1;
	mpfr_set_si(f, sw_sign_at(s->seg_mid), MPFR_RNDN);
	return 0;
}
static int msw_sample(void *ctx, mpfr_srcptr t, mpfr_srcptr y, mpfr_srcptr f)
{
	samp *s = ctx;
	(void)f;
	if (s->n < 64) {
		s->t[s->n] = mpfr_get_d(t, MPFR_RNDN);
		s->y[s->n] = mpfr_get_d(y, MPFR_RNDN);
	}
	s->n++;
	return 0;
}
typedef struct mstops { int n; double t1[256]; } mstops;
static int mstep_log(void *ctx, const ema_mp_step_view *v)
{
	mstops *l = ctx;
	if (l->n < 256)
		l->t1[l->n] = mpfr_get_d(v->t1, MPFR_RNDN);
	l->n++;
	return 0;
}

static int mkink_rhs(void *p, mpfr_srcptr t, mpfr_srcptr y, mpfr_ptr f)
{
	(void)p; (void)t;
	mpfr_sub_d(f, y, 0.5, MPFR_RNDN);
	if (mpfr_sgn(f) < 0)
		mpfr_set_zero(f, 1);
	mpfr_mul_2ui(f, f, 1, MPFR_RNDN);
	mpfr_add_ui(f, f, 1, MPFR_RNDN);
	return 0;
}
static int mkink_switch(void *p, mpfr_srcptr t, mpfr_srcptr y, mpfr_ptr g)
{
	(void)p; (void)t;
	mpfr_sub_d(g, y, 0.5, MPFR_RNDN);
	return 0;
}
typedef struct mnear { mpfr_t best, d1, d2, half, ymid; double dense_err; } mnear;
static int mkink_step(void *ctx, const ema_mp_step_view *v)
{
	mnear *k = ctx;
	mpfr_sub(k->d1, v->t1, k->half, MPFR_RNDN);
	mpfr_sub(k->d2, k->best, k->half, MPFR_RNDN);
	if (mpfr_cmpabs(k->d1, k->d2) < 0)
		mpfr_set(k->best, v->t1, MPFR_RNDN);
	/* the dense output at the step's end reproduces its end state (the
	 * kink side y < 1/2 only: y = t there) */
	if (mpfr_cmp_d(v->t1, 0.5) <= 0) {
		int rc = ema_mp_step_eval(v, v->t1, k->ymid);
		if (rc)
			return rc;
		mpfr_sub(k->d1, k->ymid, v->t1, MPFR_RNDN);
		k->dense_err = fmax(k->dense_err, fabs(mpfr_get_d(k->d1, MPFR_RNDN)));
	}
	return 0;
}

/* ---- the MPFR contract -------------------------------------------------- */

START_TEST(mp_failed_and_rejected_attempts_keep_state)
{
	for (size_t k = 0; ema_mp_steppers[k]; k++) {
		const ema_mp_stepper_type *T = ema_mp_steppers[k];
		mosc o = { 0, 0 };
		ema_mp_system sys = { .dim = 2, .params = &o, .rhs = mosc_rhs };
		double atol[2] = { 1e-30, 1e-30 }, err;
		ema_tol tol = { 1e-30, atol };
		ema_stats st = { 0 };
		mpfr_ptr y = ema_mp_vec_new(2, MP_PREC), y1 = ema_mp_vec_new(2, MP_PREC);
		mpfr_ptr yc = ema_mp_vec_new(2, MP_PREC);
		mpfr_t t, h;
		void *s;
		int rc;

		mpfr_inits2(MP_PREC, t, h, (mpfr_ptr)0);
		mpfr_set_ui(y + 1, 1, MPFR_RNDN);
		for (int i = 0; i < 2; i++)
			mpfr_set(yc + i, y + i, MPFR_RNDN);
		ck_assert_int_eq(T->alloc(&s, 2, MP_PREC), 0);
		T->reset(s);
		mpfr_set_zero(t, 1);
		/* a failed attempt */
		o.fail_at = 2;
		mpfr_set_d(h, 0.01, MPFR_RNDN);
		rc = T->step(s, &sys, &tol, t, h, 0.01, y, y1, &err, &st);
		ck_assert_msg(rc < 0, "%s: a failing rhs gave %d", T->name, rc);
		for (int i = 0; i < 2; i++)
			ck_assert_msg(mpfr_equal_p(y + i, yc + i), "%s: y changed by a failed step", T->name);
		/* a rejected attempt: h = 3 at rtol 1e-30 */
		o.fail_at = 0;
		T->reset(s);
		mpfr_set_ui(h, 3, MPFR_RNDN);
		rc = T->step(s, &sys, &tol, t, h, 3.0, y, y1, &err, &st);
		ck_assert_int_eq(rc, 0);
		ck_assert_msg(err > 1, "%s: err %.17g, expected a rejection", T->name, err);
		for (int i = 0; i < 2; i++)
			ck_assert_msg(mpfr_equal_p(y + i, yc + i), "%s: y changed by a rejected step", T->name);
		ck_assert_msg(T->propose(s, 3.0, err, 0) < 3.0, "%s: propose after rejection", T->name);
		T->free(s);
		T->free(NULL);
		mpfr_clears(t, h, (mpfr_ptr)0);
		ema_mp_vec_free(y, 2);
		ema_mp_vec_free(y1, 2);
		ema_mp_vec_free(yc, 2);
	}
}
END_TEST

START_TEST(mp_drive_events_tstops_samples)
{
	for (size_t k = 0; ema_mp_steppers[k]; k++) {
		const ema_mp_stepper_type *T = ema_mp_steppers[k];
		msw s = { 0 };
		samp sm = { 0 };
		mstops lg = { 0 };
		ema_mp_system sys = { .dim = 1, .params = &s, .rhs = msw_rhs,
				      .segment = msw_segment, .next_event = msw_event };
		double atol1 = 1e-25;
		ema_tol tol = { 1e-25, &atol1 };
		mpfr_ptr y = ema_mp_vec_new(1, MP_PREC), stops = ema_mp_vec_new(2, MP_PREC);
		mpfr_t t0, t1;
		ema_stats st;
		int hit[2] = { 0, 0 };

		mpfr_inits2(MP_PREC, t0, t1, (mpfr_ptr)0);
		mpfr_set_zero(t0, 1);
		mpfr_set_d(t1, 0.5, MPFR_RNDN);
		mpfr_set_d(stops + 0, 0.21, MPFR_RNDN);
		mpfr_set_d(stops + 1, 0.37, MPFR_RNDN);
		{
			ema_mp_drive_opts o = { .t0 = t0, .t1 = t1, .sample_rate = 40,
						.on_sample = msw_sample, .ctx = &sm,
						.tstops = stops, .n_tstops = 2 };
			ck_assert_msg(ema_mp_drive(T, &sys, &tol, &o, y, &st) == 0, "%s: %s",
				      T->name, ema_error_message());
		}
		ck_assert_msg(s.bad_stage == 0, "%s: a stage straddled an event", T->name);
		ck_assert_msg(s.nseg == 8, "%s: %d segments", T->name, s.nseg);
		ck_assert_msg(st.events == 7, "%s: %lu events", T->name, st.events);
		ck_assert_abs(mpfr_get_d(y, MPFR_RNDN), sw_exact(0.5), 1e-15);
		ck_assert_int_eq(sm.n, 20);
		for (int i = 0; i < sm.n; i++) {
			ck_assert_abs(sm.t[i], i / 40.0, 1e-17);
			ck_assert_abs(sm.y[i], sw_exact(i / 40.0), 1e-15);
		}
		/* on_step: the tstops are step ends */
		{
			ema_mp_drive_opts o = { .t0 = t0, .t1 = t1, .on_step = mstep_log,
						.ctx = &lg, .tstops = stops, .n_tstops = 2 };
			s.nseg = 0;
			mpfr_set_zero(y, 1);
			ck_assert_int_eq(ema_mp_drive(T, &sys, &tol, &o, y, &st), 0);
		}
		ck_assert_int_eq(lg.n, (int)st.steps);
		for (int i = 0; i < lg.n && i < 256; i++)
			for (int j = 0; j < 2; j++)
				if (fabs(lg.t1[i] - (j ? 0.37 : 0.21)) < 1e-17)
					hit[j] = 1;
		ck_assert_msg(hit[0] && hit[1], "%s: tstops not step ends", T->name);
		mpfr_clears(t0, t1, (mpfr_ptr)0);
		ema_mp_vec_free(y, 1);
		ema_mp_vec_free(stops, 2);
	}
}
END_TEST

START_TEST(mp_drive_accuracy_and_zero)
{
	for (size_t k = 0; ema_mp_steppers[k]; k++) {
		const ema_mp_stepper_type *T = ema_mp_steppers[k];
		ema_mp_system osys = { .dim = 2, .rhs = mosc_rhs };
		ema_mp_system ksys = { .dim = 1, .rhs = mkink_rhs, .nswitch = 1,
				       .switches = mkink_switch };
		double atol[2] = { 1e-25, 1e-25 }, err[2];
		ema_tol tol = { 1e-25, atol };
		mpfr_ptr y = ema_mp_vec_new(2, MP_PREC);
		mpfr_t t0, t1, ex;
		ema_stats st;

		mpfr_inits2(MP_PREC, t0, t1, ex, (mpfr_ptr)0);
		mpfr_set_zero(t0, 1);
		mpfr_set_ui(t1, 10, MPFR_RNDN);
		mpfr_set_ui(y + 1, 1, MPFR_RNDN);
		{
			ema_mp_drive_opts o = { .t0 = t0, .t1 = t1 };
			ck_assert_int_eq(ema_mp_drive(T, &osys, &tol, &o, y, &st), 0);
		}
		mpfr_sin(ex, t1, MPFR_RNDN);
		mpfr_sub(ex, ex, y, MPFR_RNDN);
		ck_assert_msg(fabs(mpfr_get_d(ex, MPFR_RNDN)) < 1e-22, "%s: error %.3g", T->name,
			      mpfr_get_d(ex, MPFR_RNDN));
		ck_assert(st.steps > 1 && st.rhs_evals > st.steps);
		/* the kink: located to working precision, the error restored */
		mpfr_set_ui(t1, 2, MPFR_RNDN);
		for (int off = 0; off < 2; off++) {
			mnear nr;
			ema_mp_drive_opts o = { .t0 = t0, .t1 = t1, .on_step = mkink_step,
						.ctx = &nr, .no_switches = off };
			mpfr_inits2(MP_PREC, nr.best, nr.d1, nr.d2, nr.half, nr.ymid, (mpfr_ptr)0);
			mpfr_set_zero(nr.best, 1);
			mpfr_set_d(nr.half, 0.5, MPFR_RNDN);
			nr.dense_err = 0;
			mpfr_set_zero(y, 1);
			ck_assert_int_eq(ema_mp_drive(T, &ksys, &tol, &o, y, &st), 0);
			/* exact 1/2 + (e^3 - 1)/2 */
			mpfr_set_ui(ex, 3, MPFR_RNDN);
			mpfr_exp(ex, ex, MPFR_RNDN);
			mpfr_div_2ui(ex, ex, 1, MPFR_RNDN);
			mpfr_sub(ex, y, ex, MPFR_RNDN);
			err[off] = fabs(mpfr_get_d(ex, MPFR_RNDN));
			ck_assert_msg((int)st.crossings == (off ? 0 : 1), "%s: %lu crossings",
				      T->name, st.crossings);
			if (!off) {
				mpfr_sub(nr.d1, nr.best, nr.half, MPFR_RNDN);
				ck_assert_msg(fabs(mpfr_get_d(nr.d1, MPFR_RNDN)) < 1e-22,
					      "%s: nearest stop off t* by %.3g", T->name,
					      mpfr_get_d(nr.d1, MPFR_RNDN));
			}
			ck_assert_msg(nr.dense_err < 1e-22, "%s: dense output at the step end off by %.3g",
				      T->name, nr.dense_err);
			mpfr_clears(nr.best, nr.d1, nr.d2, nr.half, nr.ymid, (mpfr_ptr)0);
		}
		ck_assert_msg(err[0] < 1e-3 * err[1], "%s: located %.3g, not located %.3g",
			      T->name, err[0], err[1]);
		mpfr_clears(t0, t1, ex, (mpfr_ptr)0);
		ema_mp_vec_free(y, 2);
	}
}
END_TEST

Suite *make_suite(void)
{
	Suite *s = suite_create("steppers");
	TCase *tc = ema_tcase(s, "double", 1, 60);

	tcase_add_test(tc, failed_and_rejected_attempts_keep_state);
	tcase_add_test(tc, reset_forgets);
	tcase_add_test(tc, registry_and_nodes);
	tcase_add_test(tc, drive_events_tstops_samples);
	tcase_add_test(tc, drive_accuracy_fixed_and_failure);
	tcase_add_test(tc, drive_locates_switching_zero);
	tcase_add_test(tc, drive_steps_onto_sliver_stops);
	tc = ema_tcase(s, "mpfr", 1, 60);
	tcase_add_test(tc, mp_failed_and_rejected_attempts_keep_state);
	tcase_add_test(tc, mp_drive_events_tstops_samples);
	tcase_add_test(tc, mp_drive_accuracy_and_zero);
	return s;
}

EMA_TEST_MAIN()
