/* test_verify.c - `emaref verify --quick` end to end, with its checks
 * asserted here as well:
 *   observed order within +-0.3 of the formal order for every study where
 *   no event interferes (rk45 and the MPFR integrator on the toy problem
 *   and rk45 on the event-free window of the paper case; radau5 on the
 *   toy problem), STYLE.md's tolerance;
 *   tolerance proportionality monotone (each error at most 1.5 times the
 *   previous as rtol falls) for rk45 and radau5;
 *   the rk45-fixed study across events is reported, not asserted, and
 *   shows the order collapse (observed < 2);
 *   verification.{html,md,json} written; every summary entry has a value
 *   and a finite u_num;
 *   the agreement matrix states its rule (u_a + u_b), runs on the MPFR
 *   harmonics' window with MPFR as ground truth, pass == ratio <= 1;
 *   the GSL rk8pd work-precision line exists with finite errors;
 *   (issue 10) coverage: for each of the six double runs of the matrix,
 *   >= 95 % of the 56 quantities have |Q - Q_MPFR| <= u_num and none
 *   exceeds 3 u_num, recomputed here from the JSON's ratios; every pair of
 *   the agreement matrix passes; radau5's tolerance-proportionality row is
 *   monotone and within 10 times rk45's error at every rtol; u_num is
 *   GCI + the measured rounding floor in every section-4 entry.
 * Measured (this machine): 3 s; orders 5.06 (rk45 toy), 4.99 (radau5 toy),
 * 6.04 (GBS k = 3 toy), 4.81 (rk45 paper window), rk45-fixed 1.01.
 */
#include "ema_test.h"
#include "ema_error.h"
#include "ema_verify.h"

#include <math.h>
#include <string.h>
#include <unistd.h>

#include <jansson.h>

#define OUTSZ 65536

static char *tmp;
static char out[OUTSZ];
static json_t *doc;

static void setup(void)
{
	char cmd[8192], path[4096];
	json_error_t je;
	int rc;

	tmp = ema_test_tmpdir();
	ck_assert_ptr_nonnull(tmp);
	snprintf(cmd, sizeof cmd, "'%s' verify --quick --quiet --out '%s/v' "
		 "--reference '%s/reference/solutions/reference-normal.json' 2>&1",
		 ema_test_bin(), tmp, ema_test_src());
	rc = ema_test_run(cmd, out, sizeof out);
	ck_assert_msg(rc == 0, "verify --quick: exit %d: %s", rc, out);
	snprintf(path, sizeof path, "%s/v/verification.json", tmp);
	doc = json_load_file(path, 0, &je);
	ck_assert_msg(doc != NULL, "%s: %s", path, je.text);
}

static void teardown(void)
{
	json_decref(doc);
	doc = NULL;
	ema_test_rmdir(tmp);
	tmp = NULL;
}

START_TEST(orders)
{
	json_t *a = json_object_get(doc, "order"), *r;
	size_t i;
	int asserted = 0, across = 0, dop853 = 0;

	ck_assert_uint_ge(json_array_size(a), 6);
	json_array_foreach(a, i, r) {
		double p = json_number_value(json_object_get(r, "observed_order"));
		int formal = (int)json_integer_value(json_object_get(r, "formal_order"));
		const char *prob = json_string_value(json_object_get(r, "problem"));
		const char *m = json_string_value(json_object_get(r, "integrator"));
		if (json_is_true(json_object_get(r, "asserted"))) {
			ck_assert_uint_ge(json_array_size(json_object_get(r, "h")), 6);
			ck_assert_msg(fabs(p - formal) <= 0.3, "%s / %s: observed %.17g, formal %d",
				      m, prob, p, formal);
			asserted++;
			dop853 += !strcmp(m, "dop853") && formal == 8;
		}
		if (!strcmp(m, "rk45-fixed")) {
			ck_assert_msg(p < 2, "rk45-fixed across events: observed %.17g", p);
			across = 1;
		}
	}
	ck_assert_int_ge(asserted, 6);
	/* dop853: order 8 +- 0.3 on the toy problem and the event-free window */
	ck_assert_int_eq(dop853, 2);
	ck_assert(across);
}
END_TEST

START_TEST(proportionality)
{
	json_t *a = json_object_get(doc, "tolerance_proportionality"), *r;
	size_t i;

	/* rk45, radau5, dop853 */
	ck_assert_uint_eq(json_array_size(a), 3);
	json_array_foreach(a, i, r) {
		json_t *e = json_object_get(r, "error");
		ck_assert(json_is_true(json_object_get(r, "monotone")));
		for (size_t k = 1; k < json_array_size(e); k++)
			ck_assert_msg(json_number_value(json_array_get(e, k)) <=
				      1.5 * json_number_value(json_array_get(e, k - 1)),
				      "%s: error %zu = %.17g", json_string_value(json_object_get(r, "integrator")),
				      k, json_number_value(json_array_get(e, k)));
		/* and it does fall: three orders over rtol 1e-4 .. 1e-10 */
		ck_assert(json_number_value(json_array_get(e, json_array_size(e) - 1)) <
			  1e-3 * json_number_value(json_array_get(e, 0)));
	}
	ck_assert_int_eq(json_integer_value(json_object_get(doc, "checks_failed")), 0);
}
END_TEST

START_TEST(outputs)
{
	static const char *const files[] = { "verification.html", "verification.md",
					     "figures/order_toy.dat", "figures/tolerance.gp" };
	json_t *s = json_object_get(doc, "summary"), *r;
	char path[4096];
	size_t i;

	for (i = 0; i < sizeof files / sizeof files[0]; i++) {
		snprintf(path, sizeof path, "%s/v/%s", tmp, files[i]);
		ck_assert_msg(access(path, R_OK) == 0, "%s missing", path);
	}
	ck_assert_uint_eq(json_array_size(s), 56);
	json_array_foreach(s, i, r) {
		ck_assert(json_is_number(json_object_get(r, "value")));
		ck_assert(json_is_number(json_object_get(r, "u_num")));
	}
	ck_assert_uint_ge(json_array_size(json_object_get(doc, "paper_setup")), 56);
	ck_assert_uint_ge(json_array_size(json_object_get(doc, "agreement")), 1);
}
END_TEST

/* the agreement matrix states its rule, runs on the MPFR harmonics'
 * window, has the MPFR reference as ground truth (a row and column: with
 * 7 entries (MPFR, rk45, radau5 and dop853 at two tolerances each), 21
 * pairs, 6 of them against MPFR), and every pair has a
 * finite ratio |d| / (u_a + u_b + floor) whose pass flag is ratio <= 1 */
START_TEST(agreement_matrix)
{
	json_t *a = json_object_get(doc, "agreement"), *r;
	json_t *w = json_object_get(doc, "agreement_window");
	const char *rule = json_string_value(json_object_get(doc, "agreement_rule"));
	size_t i;
	int truth = 0;

	ck_assert_ptr_nonnull(rule);
	ck_assert_ptr_nonnull(strstr(rule, "u_a + u_b"));
	ck_assert(json_is_true(json_object_get(w, "mpfr")));
	ck_assert_double_eq_tol(json_number_value(json_object_get(w, "t_settle_s")), 0.25, 1e-12);
	ck_assert_int_eq(json_integer_value(json_object_get(w, "periods")), 2);
	ck_assert_uint_eq(json_array_size(a), 21);
	json_array_foreach(a, i, r) {
		double x = json_number_value(json_object_get(r, "ratio"));
		ck_assert_msg(isfinite(x) && x >= 0, "pair %zu: ratio %.17g", i, x);
		ck_assert(json_is_true(json_object_get(r, "pass")) == (x <= 1));
		truth += json_is_true(json_object_get(r, "ground_truth"));
	}
	ck_assert_int_eq(truth, 6);
}
END_TEST

/* issue 10: every pair of the matrix passes, asserted by verify itself
 * too (a check named "agreement matrix") */
START_TEST(agreement_all_pass)
{
	json_t *a = json_object_get(doc, "agreement"), *r, *c;
	size_t i;
	int found = 0;

	json_array_foreach(a, i, r)
		ck_assert_msg(json_is_true(json_object_get(r, "pass")), "%s | %s: ratio %.17g (%s)",
			      json_string_value(json_object_get(r, "a")),
			      json_string_value(json_object_get(r, "b")),
			      json_number_value(json_object_get(r, "ratio")),
			      json_string_value(json_object_get(r, "worst")));
	json_array_foreach(json_object_get(doc, "checks"), i, c)
		if (!strcmp(json_string_value(json_object_get(c, "name")), "agreement matrix")) {
			found = 1;
			ck_assert(json_is_true(json_object_get(c, "pass")));
		}
	ck_assert(found);
}
END_TEST

/* issue 10: coverage of u_num against the MPFR harmonics, per run */
START_TEST(coverage)
{
	json_t *a = json_object_get(doc, "coverage"), *r, *c;
	size_t i;
	int nchk = 0;

	ck_assert_uint_eq(json_array_size(a), 6);
	json_array_foreach(a, i, r) {
		int n = (int)json_integer_value(json_object_get(r, "quantities"));
		int in = (int)json_integer_value(json_object_get(r, "covered"));
		double w = json_number_value(json_object_get(r, "worst_ratio"));
		const char *run = json_string_value(json_object_get(r, "run"));
		ck_assert_int_eq(n, 56);
		ck_assert_msg(in >= 0.95 * n, "%s: %d of %d within u_num", run, in, n);
		ck_assert_msg(isfinite(w) && w <= 3, "%s: worst |Q - Q_MPFR| / u_num %.17g (%s)", run, w,
			      json_string_value(json_object_get(r, "worst")));
		ck_assert(json_is_true(json_object_get(r, "pass")));
	}
	json_array_foreach(json_object_get(doc, "checks"), i, c)
		if (!strncmp(json_string_value(json_object_get(c, "name")), "coverage of u_num", 17)) {
			nchk++;
			ck_assert(json_is_true(json_object_get(c, "pass")));
		}
	ck_assert_int_eq(nchk, 6);
	/* u_num = GCI + the measured rounding floor, and the floor is there */
	json_array_foreach(json_object_get(doc, "solution_verification"), i, r) {
		double u = json_number_value(json_object_get(r, "u_num"));
		double g = json_number_value(json_object_get(r, "gci"));
		double f = json_number_value(json_object_get(r, "rounding_floor"));
		ck_assert_msg(isfinite(u) && isfinite(g) && isfinite(f) && f >= 0 && u == g + f,
			      "%s: u %.17g gci %.17g floor %.17g",
			      json_string_value(json_object_get(r, "quantity")), u, g, f);
	}
}
END_TEST

/* issue 10: radau5 monotone and within 10x of rk45 at every rtol */
START_TEST(radau5_vs_rk45)
{
	json_t *a = json_object_get(doc, "tolerance_proportionality"), *r, *rk = NULL, *ra = NULL;
	size_t i;

	json_array_foreach(a, i, r) {
		const char *m = json_string_value(json_object_get(r, "integrator"));
		if (!strcmp(m, "rk45"))
			rk = json_object_get(r, "error");
		else if (!strcmp(m, "radau5")) {
			ra = json_object_get(r, "error");
			ck_assert(json_is_true(json_object_get(r, "monotone")));
		}
	}
	ck_assert(rk && ra);
	ck_assert_uint_eq(json_array_size(ra), 4);
	for (size_t k = 0; k < json_array_size(ra); k++) {
		double x = json_number_value(json_array_get(ra, k));
		double y = json_number_value(json_array_get(rk, k));
		ck_assert_msg(x <= 10 * y, "rtol index %zu: radau5 %.17g, rk45 %.17g", k, x, y);
		if (k)
			ck_assert(x < json_number_value(json_array_get(ra, k - 1)));
	}
}
END_TEST

/* the work-precision set has the third-party GSL rk8pd line on the same
 * reference, with finite errors, rhs counts and median times */
START_TEST(rk8pd_line)
{
	json_t *a = json_object_get(doc, "work_precision"), *r;
	size_t i;
	int found = 0;

	ck_assert_uint_eq(json_array_size(a), 4);	/* rk45, radau5, dop853, rk8pd */
	json_array_foreach(a, i, r) {
		json_t *e = json_object_get(r, "error");
		if (strcmp(json_string_value(json_object_get(r, "integrator")), "gsl-rk8pd"))
			continue;
		found = 1;
		ck_assert(json_is_true(json_object_get(r, "third_party")));
		ck_assert_uint_ge(json_array_size(e), 4);
		for (size_t k = 0; k < json_array_size(e); k++) {
			double x = json_number_value(json_array_get(e, k));
			double n = json_number_value(json_array_get(json_object_get(r, "rhs_evals"), k));
			double t = json_number_value(json_array_get(json_object_get(r, "wall_time_s_median"), k));
			ck_assert_msg(isfinite(x) && x > 0 && x < 1e-3, "rk8pd error %zu: %.17g", k, x);
			ck_assert(n > 0 && t > 0);
		}
	}
	ck_assert(found);
}
END_TEST

/* the library entry point in-process (this is the case `make memcheck`
 * runs under Valgrind): quick mode, every check passes, outputs written.
 * Under Valgrind only the order and tolerance sections: the published
 * quantities' section reruns every level three times for the rounding
 * floor (issue 10) and takes tens of minutes there; it runs natively in
 * the "quick" case above and in the CLI tests. */
START_TEST(library_quick)
{
	char *dir = ema_test_tmpdir(), ref[4096], path[4200];
	ema_verify_opts o = { .quick = 1, .out = dir, .repeats = 1,
			      .sections = ema_test_valgrind() ?
					  EMA_VERIFY_ORDER | EMA_VERIFY_TOLERANCE : 0 };
	ema_verify_summary sum;

	ck_assert_ptr_nonnull(dir);
	snprintf(ref, sizeof ref, "%s/reference/solutions/reference-normal.json",
		 ema_test_src());
	o.reference = ref;
	ck_assert_msg(ema_verify_run(&o, &sum) == 0, "%s", ema_error_message());
	ck_assert_msg(sum.failed == 0, "%d of %d checks failed: %s", sum.failed,
		      sum.checks, sum.first_failure);
	ck_assert(sum.checks >= (o.sections ? 4 : 6));
	snprintf(path, sizeof path, "%s/verification.json", dir);
	ck_assert_int_eq(access(path, R_OK), 0);
	ema_test_rmdir(dir);
}
END_TEST

Suite *make_suite(void)
{
	Suite *s = suite_create("verify");
	TCase *tc = ema_tcase(s, "quick", 0, 300);

	tcase_add_unchecked_fixture(tc, setup, teardown);
	tcase_add_test(tc, orders);
	tcase_add_test(tc, proportionality);
	tcase_add_test(tc, outputs);
	tcase_add_test(tc, agreement_matrix);
	tcase_add_test(tc, rk8pd_line);
	tcase_add_test(tc, agreement_all_pass);
	tcase_add_test(tc, coverage);
	tcase_add_test(tc, radau5_vs_rk45);
	tc = ema_tcase(s, "library", 1, 1800);
	tcase_add_test(tc, library_quick);
	return s;
}

EMA_TEST_MAIN()
