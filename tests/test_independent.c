/* test_independent.c - issue 2's acceptance check: a 0.2 s paper-case run
 * (normal and faulty) of rk45, and of dop853 (issue 14), at rtol 1e-10 matches an independent
 * implementation of the specification (the MPFR model of
 * reference/ema_mp_model.c with its own integrator, shipped as
 * reference/solutions/reference-<case>-0.2s.json, >= 10 certified digits)
 * to 1e-6 of each acceleration channel's RMS.  The measured worst ratio
 * is printed. */
#include "ema_test.h"
#include "ema_compare.h"
#include "ema_error.h"
#include "ema_results.h"

#include <string.h>
#include <unistd.h>

#define IND_RTOL 1e-10
#define IND_T_END 0.2
#define IND_TOL_RMS 1e-6

static void check_case(const char *name, const char *fault, const char *method)
{
	char ref[4096], cand[4200], b[64];
	char *dir = ema_test_tmpdir();
	ema_params p;
	ema_case c;
	ema_case_opts o = { .t_end = IND_T_END, .keep_samples = 1 };
	ema_fft_opts fo = { EMA_SPEC_RECT, 2.0, 0.5 };
	ema_cmp_opts co;
	ema_cmp_result *r = NULL;
	double worst = 0;
	const char *wname = "";
	int n = 0;

	snprintf(ref, sizeof ref, "%s/reference/solutions/reference-%s-0.2s.json",
		 ema_test_src(), name);
	ck_assert_msg(access(ref, R_OK) == 0, "%s is not shipped", ref);
	ema_params_default(&p);
	snprintf(b, sizeof b, "model.fault=%s", fault);
	ck_assert_int_eq(ema_params_set(&p, b, "test"), 0);
	snprintf(b, sizeof b, "solver.rtol=%.17g", IND_RTOL);
	ck_assert_int_eq(ema_params_set(&p, b, "test"), 0);
	snprintf(b, sizeof b, "solver.method=%s", method);
	ck_assert_int_eq(ema_params_set(&p, b, "test"), 0);
	ck_assert_msg(ema_case_run(&p, &o, &c) == 0, "%s", c.message);
	ck_assert_int_eq(ema_case_write(&c, &fo, dir), 0);
	ema_case_free(&c);
	snprintf(cand, sizeof cand, "%s/samples.csv", dir);
	ema_cmp_opts_default(&co);
	co.tol_rel = 0;
	co.tol_abs = 0;
	co.tol_rms = IND_TOL_RMS;
	/* the 0.2 s references hold t = 0 .. 0.2 (5121 samples), the run
	 * t < 0.2: compare requires every reference sample of the window */
	co.window = IND_T_END;
	ck_assert_msg(ema_cmp_run(ref, cand, &co, &r) == 0, "%s", ema_error_message());
	for (size_t i = 0; i < r->n; i++) {
		const ema_cmp_item *it = &r->items[i];
		if (strncmp(it->name, "a_", 2) != 0)
			continue;
		n++;
		if (it->rms_err > worst) {
			worst = it->rms_err;
			wname = it->name;
		}
		ck_assert_msg(it->pass, "%s %s %s: max |a - a_ref| = %.17g = %.17g of its RMS > %g",
			      name, method, it->name, it->abs_err, it->rms_err, IND_TOL_RMS);
	}
	fprintf(stderr, "%s, 0.2 s, %s rtol %g against the MPFR implementation: worst "
		"%s %.3g of its RMS over %zu samples\n", name, method, IND_RTOL, wname, worst,
		r->n_rows);
	ck_assert_int_eq(n, 8);
	ck_assert(r->n_rows >= 5000);
	ema_cmp_free(r);
	ema_test_rmdir(dir);
}

START_TEST(normal) { check_case("normal", "none", "rk45"); }
END_TEST

START_TEST(faulty) { check_case("faulty", "spall", "rk45"); }
END_TEST

START_TEST(normal_dop853) { check_case("normal", "none", "dop853"); }
END_TEST

START_TEST(faulty_dop853) { check_case("faulty", "spall", "dop853"); }
END_TEST

Suite *make_suite(void)
{
	Suite *s = suite_create("independent");
	TCase *tc = ema_tcase(s, "0.2 s", 0, 120);

	tcase_add_test(tc, normal);
	tcase_add_test(tc, faulty);
	tcase_add_test(tc, normal_dop853);
	tcase_add_test(tc, faulty_dop853);
	return s;
}

EMA_TEST_MAIN()
