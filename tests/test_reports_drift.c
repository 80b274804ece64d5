/* test_reports_drift.c - the committed reports of record (reports/, issue
 * 11) cannot drift from the code silently: fresh runs must reproduce
 * their numbers within the numbers' stated u_num.
 *
 *   reports/paper-case/results.json: `emaref report` is rerun with the
 *     full settings (cheap: ~25 s of CPU).  Every exact harmonic P_h of
 *     both cases and every exact FC must satisfy
 *       |committed - fresh| <= u_committed + u_fresh + 8 eps |committed|
 *     (u: the report's u_num_exact; the eps term only covers u = 0); f_b,
 *     a closed form, to 1e-13 relative.
 *   reports/verification/verification.json: `emaref verify --quick` (the
 *     full verify takes ~6 min of wall time on the CI machine) against
 *     the committed full run: every quantity of the summary, with its
 *     u_num, by the same inequality.  This checks that the committed
 *     u_num bound the quick variant's values, not the full run itself.
 * Not checked: FFT values, the errata and solver-agreement tables, work
 * statistics and wall times (no stated u_num; README says so). */
#include "ema_test.h"

#include <float.h>
#include <jansson.h>
#include <string.h>

static const char *const chans[8] = {
	"x_s", "x_n", "y_s", "y_n", "z_s", "z_n", "theta_s", "theta_m"
};

static json_t *load(const char *path)
{
	json_error_t err;
	json_t *j = json_load_file(path, 0, &err);

	ck_assert_msg(j != NULL, "%s: %s (line %d)", path, err.text, err.line);
	return j;
}

static json_t *committed(const char *rel)
{
	char p[2048];

	snprintf(p, sizeof p, "%s/reports/%s", ema_test_src(), rel);
	return load(p);
}

static double num(json_t *j, const char *what)
{
	ck_assert_msg(json_is_number(j), "%s is not a number", what);
	return json_number_value(j);
}

/* one comparison; returns 1 when it fails (and prints it) */
static int within(const char *what, double c, double uc, double f, double uf)
{
	double d = fabs(c - f), lim = uc + uf + 8 * DBL_EPSILON * fabs(c);

	if (isfinite(d) && d <= lim)
		return 0;
	fprintf(stderr, "drift: %s committed %.17g +- %.3g, fresh %.17g +- %.3g: |d| = %.3g > %.3g\n",
		what, c, uc, f, uf, d, lim);
	return 1;
}

START_TEST(paper_case_report_reproduces_its_numbers)
{
	char *dir = ema_test_tmpdir(), cmd[4096], out[8192], p[2048];
	json_t *jc = committed("paper-case/results.json"), *jf;
	int bad = 0, n = 0;

	ck_assert_ptr_nonnull(dir);
	ck_assert_msg(json_is_false(json_object_get(jc, "quick")),
		      "reports/paper-case was generated with --quick: `make reports` uses the full settings");
	snprintf(cmd, sizeof cmd, "%s report --quiet --out %s 2>&1", ema_test_bin(), dir);
	ck_assert_msg(ema_test_run(cmd, out, sizeof out) == 0, "%s: %s", cmd, out);
	snprintf(p, sizeof p, "%s/results.json", dir);
	jf = load(p);
	for (int fault = 0; fault < 2; fault++) {
		const char *cs = fault ? "faulty" : "normal";
		json_t *hc = json_object_get(json_object_get(json_object_get(jc, "cases"), cs), "harmonics");
		json_t *hf = json_object_get(json_object_get(json_object_get(jf, "cases"), cs), "harmonics");
		for (int ch = 0; ch < 8; ch++)
			for (size_t h = 0; h < 3; h++) {
				char what[96];
				snprintf(what, sizeof what, "%s %s P_%zu", cs, chans[ch], h + 1);
				bad += within(what,
					num(json_array_get(json_object_get(json_object_get(hc, "exact"), chans[ch]), h), what),
					num(json_array_get(json_object_get(json_object_get(hc, "u_num_exact"), chans[ch]), h), what),
					num(json_array_get(json_object_get(json_object_get(hf, "exact"), chans[ch]), h), what),
					num(json_array_get(json_object_get(json_object_get(hf, "u_num_exact"), chans[ch]), h), what));
				n++;
			}
	}
	for (int ch = 0; ch < 8; ch++) {
		json_t *fc = json_object_get(jc, "fc"), *ff = json_object_get(jf, "fc");
		char what[64];
		snprintf(what, sizeof what, "FC %s", chans[ch]);
		bad += within(what, num(json_object_get(json_object_get(fc, "exact"), chans[ch]), what),
			      num(json_object_get(json_object_get(fc, "u_num_exact"), chans[ch]), what),
			      num(json_object_get(json_object_get(ff, "exact"), chans[ch]), what),
			      num(json_object_get(json_object_get(ff, "u_num_exact"), chans[ch]), what));
		n++;
	}
	ck_assert_rel(num(json_object_get(json_object_get(json_object_get(jf, "fb"), "model"), "value"), "fb"),
		      num(json_object_get(json_object_get(json_object_get(jc, "fb"), "model"), "value"), "fb"),
		      1e-13);
	ck_assert_int_eq(n, 56);
	ck_assert_msg(bad == 0, "%d of %d numbers of reports/paper-case/results.json drifted beyond "
		      "their u_num (listed above): regenerate with `make reports` if the change is "
		      "intended", bad, n);
	json_decref(jc);
	json_decref(jf);
	ema_test_rmdir(dir);
}
END_TEST

START_TEST(verification_summary_bounds_a_fresh_quick_run)
{
	char *dir = ema_test_tmpdir(), cmd[4096], out[8192], p[2048];
	json_t *jc = committed("verification/verification.json"), *jf, *e;
	json_t *sc = json_object_get(jc, "summary"), *sf;
	int bad = 0, n = 0;
	size_t i;

	ck_assert_ptr_nonnull(dir);
	ck_assert_msg(json_is_false(json_object_get(jc, "quick")),
		      "reports/verification was generated with --quick: `make reports` uses the full settings");
	snprintf(cmd, sizeof cmd, "%s verify --quick --quiet --out %s 2>&1", ema_test_bin(), dir);
	ck_assert_msg(ema_test_run(cmd, out, sizeof out) == 0, "%s: %s", cmd, out);
	snprintf(p, sizeof p, "%s/verification.json", dir);
	jf = load(p);
	sf = json_object_get(jf, "summary");
	ck_assert(json_array_size(sc) > 0);
	json_array_foreach(sc, i, e) {
		const char *q = json_string_value(json_object_get(e, "quantity"));
		json_t *g = NULL, *x;
		size_t k;
		ck_assert_ptr_nonnull(q);
		json_array_foreach(sf, k, x)
			if (!strcmp(json_string_value(json_object_get(x, "quantity")), q))
				g = x;
		ck_assert_msg(g != NULL, "quantity %s of the committed summary is missing from a fresh run", q);
		bad += within(q, num(json_object_get(e, "value"), q), num(json_object_get(e, "u_num"), q),
			      num(json_object_get(g, "value"), q), num(json_object_get(g, "u_num"), q));
		n++;
	}
	ck_assert_int_eq(n, (int)json_array_size(sf));
	ck_assert_msg(bad == 0, "%d of %d quantities of reports/verification/verification.json are "
		      "not bounded by their u_num in a fresh quick run (listed above)", bad, n);
	json_decref(jc);
	json_decref(jf);
	ema_test_rmdir(dir);
}
END_TEST

Suite *make_suite(void)
{
	Suite *s = suite_create("reports_drift");
	TCase *tc = ema_tcase(s, "reports of record", 0, 1200);

	tcase_add_test(tc, paper_case_report_reproduces_its_numbers);
	tcase_add_test(tc, verification_summary_bounds_a_fresh_quick_run);
	return s;
}

EMA_TEST_MAIN()
