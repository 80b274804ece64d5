/* test_steady.c - steady-state detection (validation/run/ema_steady.c):
 * on the paper case the detected steady state gives the exact harmonics
 * within 1e-8 relative of the shipped MPFR harmonics
 * (reference/solutions/harmonics-<case>.json, t_settle 0.25 s) with less
 * settling than those 0.25 s; a diverging case fails with its message;
 * the cap is a failure naming the change. */
#include "ema_test.h"
#include "ema_error.h"
#include "ema_steady.h"

#include <jansson.h>
#include <string.h>

static const char *const chans[8] = {
	"x_s", "x_n", "y_s", "y_n", "z_s", "z_n", "theta_s", "theta_m"
};

static void check_case(const char *name)
{
	char path[4096], b[128];
	json_error_t je;
	json_t *j, *exact;
	ema_params p;
	ema_steady s;
	double w = 0, settle_ref;

	snprintf(path, sizeof path, "%s/reference/solutions/harmonics-%s.json",
		 ema_test_src(), name);
	j = json_load_file(path, 0, &je);
	ck_assert_msg(j != NULL, "%s: %s", path, je.text);
	exact = json_object_get(json_object_get(j, "harmonics"), "exact");
	settle_ref = json_number_value(json_object_get(json_object_get(j, "harmonics"),
						       "t_settle_s"));
	ck_assert(exact && settle_ref == 0.25);
	ema_params_default(&p);
	snprintf(b, sizeof b, "model.fault=%s", strcmp(name, "faulty") ? "none" : "spall");
	ck_assert_int_eq(ema_params_set(&p, b, "test"), 0);
	/* rk45 at 1e-13: its own error on the smallest harmonic (z_s P1) is
	 * then below 1e-8 (tests/test_harmonics_ref.c prints it per rtol) */
	ck_assert_int_eq(ema_params_set(&p, "solver.rtol=1e-13", "test"), 0);
	ck_assert_msg(ema_steady_run(&p, NULL, &s) == 0, "%s", s.message);
	for (int ch = 0; ch < 8; ch++)
		for (int k = 0; k < 3; k++) {
			double ref = json_number_value(json_array_get(
				json_object_get(exact, chans[ch]), (size_t)k));
			double e = fabs(s.c.P[ch][k] - ref) / fabs(ref);
			ck_assert_msg(e <= 1e-8, "%s %s P%d: %.17g against the MPFR %.17g "
				      "(%.3g relative)", name, chans[ch], k + 1,
				      s.c.P[ch][k], ref, e);
			if (e > w)
				w = e;
		}
	fprintf(stderr, "%s: steady state after %d periods, settling %.6g s "
		"(change %.3g <= %.3g): harmonics within %.3g of the MPFR reference\n",
		name, s.periods, s.t_settle, s.change, s.tol, w);
	ck_assert(s.change <= s.tol && s.periods >= 2);
	ck_assert_msg(s.t_settle < settle_ref, "settling %.17g s", s.t_settle);
	ck_assert(s.t_phase > 0 && s.t_phase < s.c.d.T_b);
	ck_assert_double_eq_tol(s.t_settle, s.t_phase + (s.periods - 1) * s.c.d.T_b,
				1e-12 * s.periods);
	ema_case_free(&s.c);
	json_decref(j);
}

START_TEST(paper_normal) { check_case("normal"); }
END_TEST

START_TEST(paper_faulty) { check_case("faulty"); }
END_TEST

START_TEST(diverging)
{
	ema_params p;
	ema_steady s;

	ema_params_default(&p);
	ck_assert_int_eq(ema_params_set(&p, "model.profile=literal", "test"), 0);
	ck_assert_int_eq(ema_steady_run(&p, NULL, &s), EMA_EDIVERGE);
	ck_assert_int_eq(s.status, EMA_EDIVERGE);
	ck_assert_msg(strstr(s.message, "physical range") != NULL, "%s", s.message);
	ema_case_free(&s.c);
}
END_TEST

START_TEST(cap)
{
	ema_params p;
	ema_steady s;
	ema_steady_opts o = { .max_periods = 2 };

	ema_params_default(&p);
	ck_assert_int_eq(ema_steady_run(&p, &o, &s), EMA_ENOCONV);
	ck_assert_int_eq(s.periods, 2);
	ck_assert_msg(strstr(s.message, "within 2 periods") != NULL, "%s", s.message);
	ema_case_free(&s.c);
}
END_TEST

/* one period from a late start: (t0 + T) - t0 rounds below T_b there, and
 * the period must still carry its harmonics (a sweep at 240 rpm lost
 * points at t = 0.99 s to this before harm_one_period) */
START_TEST(late_periods)
{
	ema_params p;
	ema_case c0, c;
	ema_case_opts o0 = { .no_samples = 1, .t_end = 0.01 };
	ema_derived d;

	ema_params_default(&p);
	ck_assert_int_eq(ema_params_set(&p, "solver.rtol=1e-6", "test"), 0);
	ck_assert_int_eq(ema_params_set(&p, "operation.speed_rpm=240", "test"), 0);
	ck_assert_int_eq(ema_case_run(&p, &o0, &c0), 0);
	{
		ema_params q = p;
		ck_assert_int_eq(ema_params_derive(&q, &d), 0);
	}
	for (int k = 0; k < 12; k++) {
		ema_case_opts o = { .harmonics = 1, .max_periods = 1, .no_samples = 1,
				    .harm_one_period = 1, .y_start = c0.y_end };
		/* the first: a period start of the 240 rpm sweep that lost it */
		o.t_start = 0.98854550827025212 + 0.0173 * k;
		o.t_end = o.t_start + 1.0 / d.f_b;	/* what the option replaces */
		p.t_settle = o.t_start;
		ck_assert_msg(ema_case_run(&p, &o, &c) == 0, "%s", c.message);
		ck_assert_msg(c.harm_ok && c.harm_K == 1, "t0 = %.17g: no harmonics", o.t_start);
		ck_assert(c.harm_ta == o.t_start && c.t_end == o.t_start + 1.0 / c.d.f_b);
		ck_assert(c.harm_tb == c.t_end);
		ema_case_free(&c);
	}
	ema_case_free(&c0);
}
END_TEST

Suite *make_suite(void)
{
	Suite *s = suite_create("steady");
	TCase *tc = ema_tcase(s, "paper", 0, 120);
	TCase *tm = ema_tcase(s, "failures", 1, 60);

	tcase_add_test(tc, paper_normal);
	tcase_add_test(tc, paper_faulty);
	tcase_add_test(tc, late_periods);
	tcase_add_test(tm, diverging);
	tcase_add_test(tm, cap);
	return s;
}

EMA_TEST_MAIN()
