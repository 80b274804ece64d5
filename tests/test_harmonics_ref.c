/* test_harmonics_ref.c - the exact steady-state harmonics of the double
 * integrators against the shipped MPFR reference harmonics
 * (reference/solutions/harmonics-<case>.json: an independent
 * implementation of the model, >= 20 certified digits).  Issue 3's
 * criterion: rk45's exact harmonics agree to 1e-6 relative on every
 * channel.  The errors at each tolerance are printed.  The file's own
 * periodicity check (state change per period) is asserted. */
#include "ema_test.h"
#include "ema_error.h"
#include "ema_run.h"

#include <jansson.h>
#include <string.h>
#include <unistd.h>

static const char *const chans[8] = {
	"x_s", "x_n", "y_s", "y_n", "z_s", "z_n", "theta_s", "theta_m"
};

/* worst relative difference of run c from the reference object h */
static double worst(const ema_case *c, json_t *exact, char *where, size_t n)
{
	double w = 0;

	for (int ch = 0; ch < 8; ch++)
		for (int k = 0; k < 3; k++) {
			double ref = json_number_value(json_array_get(
				json_object_get(exact, chans[ch]), (size_t)k));
			double e = fabs(c->P[ch][k] - ref) / fabs(ref);
			if (!(e <= w)) {
				w = e;
				snprintf(where, n, "%s P%d: %.17g against %.17g", chans[ch],
					 k + 1, c->P[ch][k], ref);
			}
		}
	return w;
}

static void check_case(const char *name)
{
	char path[4096], b[128], where[256];
	json_error_t je;
	json_t *j, *h;
	double settle, T, err[3];
	static const double rtol[3] = { 1e-10, 1e-11, 1e-12 };
	int K;

	snprintf(path, sizeof path, "%s/reference/solutions/harmonics-%s.json",
		 ema_test_src(), name);
	if (access(path, R_OK) != 0) {
		fprintf(stderr, "harmonics reference %s is not shipped: the %s case is "
			"not compared (FAILS by design)\n", path, name);
		ck_abort_msg("missing %s", path);
	}
	j = json_load_file(path, 0, &je);
	ck_assert_msg(j != NULL, "%s: %s", path, je.text);
	h = json_object_get(j, "harmonics");
	settle = json_number_value(json_object_get(h, "t_settle_s"));
	K = (int)json_integer_value(json_object_get(h, "periods"));
	T = json_number_value(json_object_get(h, "T_b_s"));
	ck_assert(settle > 0 && K >= 1 && T > 0);
	{
		/* the reference is the periodic steady state: the state change over
		 * every period is at the MPFR runs' tolerance (measured 7.9e-32 ..
		 * 2.8e-31 of the scales), not the 1.2e-15 of a window off the
		 * period (README: the double T_b) */
		json_t *sc = json_object_get(json_object_get(h, "per_period"), "state_change");
		ck_assert_int_eq((int)json_array_size(sc), K);
		for (int k = 0; k < K; k++) {
			double x = json_number_value(json_array_get(sc, (size_t)k));
			ck_assert_msg(x <= 1e-29, "%s: state change over period %d: %.3g", name,
				      k + 1, x);
		}
	}
	for (int k = 0; k < 3; k++) {
		ema_params p;
		ema_case c;
		ema_case_opts o = { .harmonics = 1, .max_periods = K };
		ema_params_default(&p);
		snprintf(b, sizeof b, "model.fault=%s", strcmp(name, "faulty") ? "none" : "spall");
		ck_assert_int_eq(ema_params_set(&p, b, "test"), 0);
		snprintf(b, sizeof b, "simulation.t_settle=%.17g", settle);
		ck_assert_int_eq(ema_params_set(&p, b, "test"), 0);
		snprintf(b, sizeof b, "solver.rtol=%.17g", rtol[k]);
		ck_assert_int_eq(ema_params_set(&p, b, "test"), 0);
		o.t_end = settle + (K + 0.5) * T;
		ck_assert_msg(ema_case_run(&p, &o, &c) == 0, "%s", ema_error_message());
		ck_assert(c.harm_ok && c.harm_K == K);
		err[k] = worst(&c, json_object_get(h, "exact"), where, sizeof where);
		fprintf(stderr, "%s: rk45 rtol %.0e: exact harmonics within %.3g relative of "
			"the MPFR reference (worst %s)\n", name, rtol[k], err[k], where);
		ema_case_free(&c);
	}
	json_decref(j);
	ck_assert_msg(err[2] <= 1e-6, "%s: rk45 at rtol 1e-12 is %.3g off (> 1e-6)", name, err[2]);
	ck_assert_msg(err[2] < err[0], "%s: no convergence with rtol (%.3g, %.3g)", name,
		      err[0], err[2]);
}

START_TEST(normal) { check_case("normal"); }
END_TEST

START_TEST(faulty) { check_case("faulty"); }
END_TEST

Suite *make_suite(void)
{
	Suite *s = suite_create("harmonics_ref");
	TCase *tc = ema_tcase(s, "rk45", 0, 120);

	tcase_add_test(tc, normal);
	tcase_add_test(tc, faulty);
	return s;
}

EMA_TEST_MAIN()
