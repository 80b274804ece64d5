/* test_jitter.c - the rounding-floor measurement of ema_jitter.h on a
 * problem whose floor is known.
 *
 * The problem: a preloaded oscillator x' = v, v' = (P - k x) / m with
 * k = m = 1 and P = 1e6, from x = P/k + A, v = 0, A = 1e-3: x carries the
 * static deflection 1e6 while the vibration is 1e-3, so every stored
 * position is rounded to ulp(1e6) = 1.2e-10, 1e-7 of the amplitude.  The
 * exact solution is x = P/k + A cos t, v = -A sin t.  Over T = 10 with
 * rk45 at the fixed step h = 1e-3 the truncation error is about h^5 A
 * = 1e-18, so the error of v(T) is rounding: it must be far above
 * DBL_EPSILON |v(T)| (a floor scaled by |Q| misses it) and of the order
 * of ulp(P/k) sqrt(N) (a random walk of one rounding per step).
 * Asserted:
 *   - the plain run's error is above 1e3 DBL_EPSILON |v(T)| (the known
 *     floor is there);
 *   - the measured floor R (EMA_JITTER_RUNS reruns with the state seen by
 *     the rhs jittered, ema_jitter.h, ema_jitter_floor) covers the plain
 *     run's error, and is no more than 30 times it (a floor, not a
 *     blanket); both lie between ulp(P/k) and ulp(P/k) N;
 *   - without the preload (P = 0, same vibration) R falls by more than
 *     1e5: the floor scales with the terms that cancel, not with |Q|;
 *   - the wrapper forwards the optional callbacks and rejects bad input.
 */
#include "ema_test.h"
#include "ema_error.h"
#include "ema_jitter.h"
#include "ema_ode.h"

#include <float.h>
#include <math.h>
#include <string.h>

#define AMP 1e-3
#define T_END 10.0
#define NSTEP 10000ul

typedef struct osc {
	double P;
} osc;

static int osc_rhs(void *p, double t, const double *y, double *f)
{
	const osc *o = p;
	(void)t;
	f[0] = y[1];
	f[1] = o->P - y[0];
	return 0;
}

/* v(T) of the fixed-step rk45 run of the system (jittered when seed > 0) */
static double run(osc *o, unsigned long seed)
{
	ema_system sys = { .dim = 2, .params = o, .rhs = osc_rhs };
	ema_jitter j;
	ema_drive_opts d = { 0 };
	double atol[2] = { 1e-20, 1e-20 };
	ema_tol tol = { 1e-13, atol };
	ema_stats st;
	double y[2] = { o->P + AMP, 0 };
	const ema_system *s = &sys;

	if (seed) {
		ck_assert_int_eq(ema_jitter_init(&j, &sys, EMA_JITTER_ULPS, seed), 0);
		s = &j.sys;
	}
	d.t0 = 0;
	d.t1 = T_END;
	d.fixed = 1;
	d.fixed_h = T_END / (double)NSTEP;
	ck_assert_msg(ema_drive(ema_stepper_lookup("rk45"), s, &tol, &d, y, &st) == 0, "%s",
		      ema_error_message());
	if (seed)
		ema_jitter_free(&j);
	return y[1];
}

static double floor_of(osc *o, double *err)
{
	double q[EMA_JITTER_RUNS], q0 = run(o, 0);

	for (int k = 0; k < EMA_JITTER_RUNS; k++)
		q[k] = run(o, (unsigned long)k + 1);
	*err = fabs(q0 - (-AMP * sin(T_END)));
	return ema_jitter_floor(q0, q, EMA_JITTER_RUNS);
}

START_TEST(known_floor)
{
	osc pre = { 1e6 }, free_ = { 0 };
	double e, e0, ulp = nextafter(pre.P, INFINITY) - pre.P;
	double R = floor_of(&pre, &e), R0 = floor_of(&free_, &e0);

	fprintf(stderr, "jitter: preloaded error %.3e, floor %.3e (ulp %.3e); free error %.3e, floor %.3e\n",
		e, R, ulp, e0, R0);
	ck_assert_msg(e > 1e3 * DBL_EPSILON * AMP * fabs(sin(T_END)), "error %.17g", e);
	ck_assert_msg(R >= e, "floor %.17g below the error %.17g", R, e);
	ck_assert_msg(R <= 30 * e, "floor %.17g, error %.17g", R, e);
	ck_assert_msg(e >= ulp && R <= ulp * (double)NSTEP, "floor %.17g, error %.17g, ulp %.17g", R, e, ulp);
	ck_assert_msg(R0 < 1e-5 * R, "free floor %.17g, preloaded %.17g", R0, R);
}
END_TEST

static int cb_calls;
static int cb_segment(void *p, double a, double b) { (void)p; (void)a; (void)b; cb_calls++; return 0; }
static double cb_next(void *p, double t) { (void)p; cb_calls++; return t + 1; }

START_TEST(wrapper)
{
	osc o = { 0 };
	ema_system sys = { .dim = 2, .params = &o, .rhs = osc_rhs, .segment = cb_segment,
			   .next_event = cb_next };
	ema_system big = sys;
	ema_jitter j;
	double y[2] = { 1, 2 }, f[2];

	ck_assert_int_eq(ema_jitter_init(&j, &sys, 4, 1), 0);
	ck_assert_ptr_null(j.sys.jac);
	ck_assert_ptr_null(j.sys.check);
	ck_assert_int_eq(j.sys.segment(j.sys.params, 0, 1), 0);
	ck_assert(j.sys.next_event(j.sys.params, 2) == 3);
	ck_assert_int_eq(cb_calls, 2);
	ck_assert_int_eq(j.sys.rhs(j.sys.params, 0, y, f), 0);
	ck_assert(fabs(f[1] + 1) <= 4 * DBL_EPSILON);
	ck_assert(fabs(f[0] - 2) <= 8 * DBL_EPSILON);
	ck_assert(j.d[0] != 0 && j.d[1] != 0);	/* the walk has begun */
	ck_assert(y[0] == 1 && y[1] == 2);	/* the caller's state untouched */
	ema_jitter_free(&j);
	ema_jitter_free(&j);	/* twice is harmless */
	big.dim = EMA_JITTER_MAXDIM + 1;
	ck_assert_int_eq(ema_jitter_init(&j, &big, 4, 1), EMA_ECONFIG);
	ck_assert_int_eq(ema_jitter_init(&j, &sys, 0, 1), EMA_ECONFIG);
	ck_assert_int_eq(ema_jitter_init(&j, &sys, NAN, 1), EMA_ECONFIG);
	ema_error_clear();
	{
		double q[2] = { 1, NAN };
		ck_assert(isnan(ema_jitter_floor(0, q, 2)));
		q[1] = -2;
		ck_assert(ema_jitter_floor(0, q, 2) == 2 * EMA_JITTER_FS);
	}
}
END_TEST

Suite *make_suite(void)
{
	Suite *s = suite_create("jitter");
	TCase *tc = ema_tcase(s, "jitter", 1, 120);

	tcase_add_test(tc, known_floor);
	tcase_add_test(tc, wrapper);
	return s;
}

EMA_TEST_MAIN()
