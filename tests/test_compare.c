/* test_compare.c - `emaref compare` end to end.
 *
 * Runs (all over the shipped reference's window [0, 2 T_b), with the
 * exact harmonics over one period after t_settle = 0.02 s so that one run
 * gives samples and harmonics):
 *   rk45 at rtol 1e-12, radau5 at rtol 1e-12 (the same tolerance: radau5
 *   maps it to 0.1 rtol^(2/3) as RADAU5 does), and rk45 at 1e-12 with
 *   geometry.ball_spacing_angle changed by 1e-3 relative.
 * Expected with the default tolerances (tol-rel 1e-6, tol-rms 1e-5):
 *   a run against itself: exit 0 and 17 digits everywhere;
 *   rk45 against the shipped MPFR reference and against radau5: exit 0
 *   (measured: 3e-8 and 4e-6 of RMS in the samples); radau5's harmonics
 *   over this transient window differ from rk45's by up to 2e-5 of RMS
 *   (its dense output, the collocation polynomial, is of lower order than
 *   its steps), so that comparison uses --tol-rms 1e-4;
 *   the perturbed run: exit 1 (measured: several times the RMS, since
 *   the ball set changes at other times);
 *   every malformed input: exit 2 with a message naming file, line and
 *   column.
 */
#include "ema_test.h"
#include "ema_compare.h"
#include "ema_error.h"

#include <string.h>

#include <jansson.h>

#define OUTSZ 65536
#define WINDOW "0.0495590578607437"

static char *tmp;
static char out[OUTSZ];

static const char *tpath(const char *name) { return ema_test_path(tmp, name); }

static int emaref(const char *args)
{
	char cmd[8192];

	snprintf(cmd, sizeof cmd, "cd '%s' && '%s' %s 2>&1", tmp, ema_test_bin(), args);
	return ema_test_run(cmd, out, sizeof out);
}

static void simulate(const char *dir, const char *extra)
{
	char a[2048];
	int rc;

	snprintf(a, sizeof a, "simulate --quiet --t-end " WINDOW " --set simulation.t_settle=0.02 "
		 "--rtol 1e-12 %s --out %s", extra, dir);
	rc = emaref(a);
	ck_assert_msg(rc == 0, "simulate %s: exit %d: %s", extra, rc, out);
}

static void write_file(const char *name, const char *text)
{
	FILE *f = fopen(tpath(name), "w");
	ck_assert_ptr_nonnull(f);
	fputs(text, f);
	fclose(f);
}

/* the first n lines of src, columns t, a_y_n (cut -d, -f1,21) */
static void head_cols(const char *src, const char *dst, int n)
{
	char cmd[4096];
	snprintf(cmd, sizeof cmd, "cd '%s' && head -%d %s | cut -d, -f1,21 > %s", tmp, n, src, dst);
	ck_assert_int_eq(ema_test_run(cmd, NULL, 0), 0);
}

static void setup(void)
{
	tmp = ema_test_tmpdir();
	ck_assert_ptr_nonnull(tmp);
	simulate("rk", "");
	simulate("ra", "--solver radau5");
	simulate("pert", "--set geometry.ball_spacing_angle=0.254254");
	simulate("flt", "--fault spall");
}

static void teardown(void)
{
	ema_test_rmdir(tmp);
	tmp = NULL;
}

static void expect(const char *args, int code, const char *msg)
{
	int rc = emaref(args);
	ck_assert_msg(rc == code, "compare %s: exit %d, want %d: %s", args, rc, code, out);
	if (msg)
		ck_assert_msg(strstr(out, msg) != NULL, "compare %s: message lacks '%s': %s",
			      args, msg, out);
}

START_TEST(self_passes)
{
	json_t *j;
	json_error_t je;

	expect("compare --reference rk --candidate rk --json self.json", 0, "PASS");
	j = json_load_file(tpath("self.json"), 0, &je);
	ck_assert_ptr_nonnull(j);
	ck_assert(json_is_true(json_object_get(j, "all_pass")));
	ck_assert_rel(json_number_value(json_object_get(j, "min_digits")), 17.0, 0);
	ck_assert_int_eq(json_array_size(json_object_get(j, "items")), 24);
	json_decref(j);
	expect("compare --reference rk/run.json --candidate rk/run.json", 0, "theta_m P3");
	expect("compare --reference rk --candidate rk --quantity harmonics", 0, "PASS");
}
END_TEST

START_TEST(other_integrator_passes)
{
	char a[2048];

	expect("compare --reference rk --candidate ra/samples.csv", 0, "PASS");
	/* radau5's harmonics come from its collocation polynomial (dense
	 * output of lower order than the step): measured 2e-5 of RMS */
	expect("compare --reference rk --candidate ra/run.json --tol-rms 1e-4", 0, "PASS");
	snprintf(a, sizeof a, "compare --reference '%s/reference/solutions/reference-normal.json' "
		 "--candidate rk/samples.csv", ema_test_src());
	expect(a, 0, "1269 samples compared");
}
END_TEST

START_TEST(perturbed_fails)
{
	char a[2048];

	/* a run of other parameters is another problem: refused, naming it */
	expect("compare --reference rk --candidate pert", 2,
	       "geometry.ball_spacing_angle = 0.254254 in the candidate");
	expect("compare --reference rk --candidate pert/run.json", 2, "different problems");
	/* its samples carry no parameters: compared, and they fail */
	expect("compare --reference rk --candidate pert/samples.csv", 1, "FAIL");
	snprintf(a, sizeof a, "compare --reference '%s/reference/solutions/reference-normal.json' "
		 "--candidate pert/samples.csv --quiet", ema_test_src());
	expect(a, 1, "out of tolerance");
	/* a generous tolerance lets it pass: the exit code follows --tol */
	expect("compare --reference rk --candidate pert/samples.csv --tol 100", 0, "PASS");
}
END_TEST

START_TEST(subset_and_formats)
{
	head_cols("rk/samples.csv", "sub.csv", 100000);
	expect("compare --reference rk --candidate sub.csv --subset", 0, "1269 samples compared");
	/* harmonics as a bare object, as CSV; FC against a results.json */
	write_file("res.json", "{\"schema\": \"emaref-report/1\", \"fc\": {\"exact\": "
		   "{\"y_n\": 1.25, \"y_s\": 0.5, \"theta_m\": -0.75}}}");
	write_file("fc.json", "{\"y_n\": 1.25, \"theta_m\": -0.75000000001}");
	write_file("fc.csv", "channel,fc\ny_n,1.25\ny_s,0.51\n");
	expect("compare --reference res.json --candidate fc.json --subset", 0, "PASS");
	expect("compare --reference res.json --candidate fc.csv --subset", 1, "FAIL");
	expect("compare --reference res.json --candidate fc.csv --subset --tol-rel 0.05", 0, "PASS");
}
END_TEST

START_TEST(malformed_inputs)
{
	head_cols("rk/samples.csv", "good.csv", 100000);
	write_file("badcol.csv", "t,bogus\n0,1\n");
	write_file("dupcol.csv", "t,a_y_n,a_y_n\n0,1,1\n");
	write_file("notime.csv", "a_y_n\n1\n");
	write_file("badtime.csv", "t,a_y_n\n0,1\n0.5,1\n");
	write_file("nan.csv", "t,a_y_n\n0,1\n3.90625e-05,abc\n");
	write_file("ragged.csv", "t,a_y_n\n0,1\n3.90625e-05\n");
	write_file("empty.csv", "");
	write_file("hdr.csv", "t,a_y_n\n");
	write_file("h_bad.csv", "channel,P1,P2,P3\ny_n,1,2,x\n");
	write_file("h_hdr.csv", "chan,P1,P2,P3\ny_n,1,2,3\n");
	write_file("h_ch.csv", "channel,P1,P2,P3\nfoo,1,2,3\n");
	write_file("h_short.json", "{\"y_n\": [1, 2]}");
	write_file("h_str.json", "{\"harmonics\": {\"exact\": {\"y_n\": [1, \"2\", 3]}}}");
	write_file("h_trunc.json", "{\"y_n\": [1, 2,");
	write_file("notref.json", "{\"schema\": \"other/1\"}");

	expect("compare --reference rk --candidate good.csv --subset", 0, NULL);
	expect("compare --reference rk --candidate badcol.csv", 2, "badcol.csv:1: column 2: unknown column 'bogus'");
	expect("compare --reference rk --candidate dupcol.csv", 2, "appears twice");
	expect("compare --reference rk --candidate notime.csv", 2, "no time column");
	expect("compare --reference rk --candidate badtime.csv", 2, "badtime.csv:3: column 1 (t): t = 0.5");
	expect("compare --reference rk --candidate nan.csv", 2, "nan.csv:3: column 2 (a_y_n): 'abc' is not a finite number");
	expect("compare --reference rk --candidate ragged.csv", 2, "ragged.csv:3: 1 fields, but the header has 2");
	expect("compare --reference rk --candidate empty.csv", 2, "empty file");
	expect("compare --reference rk --candidate hdr.csv", 2, "no sample rows");
	expect("compare --reference rk --candidate h_bad.csv", 2, "h_bad.csv:2: column 4 (P3): 'x' is not a finite number");
	expect("compare --reference rk --candidate h_hdr.csv --quantity harmonics", 2, "header must be 'channel,P1,P2,P3'");
	expect("compare --reference rk --candidate h_ch.csv", 2, "unknown channel 'foo'");
	expect("compare --reference rk --candidate h_short.json", 2, "expected an array [P1, P2, P3]");
	expect("compare --reference rk --candidate h_str.json", 2, "harmonics.exact.y_n[1]: expected a finite number");
	expect("compare --reference rk --candidate h_trunc.json", 2, "h_trunc.json:1:14: not valid JSON");
	expect("compare --reference notref.json --candidate good.csv", 2, "not an emaref reference");
	expect("compare --reference rk --candidate missing.csv", 2, "cannot open");
	expect("compare --reference rk --candidate rk --quantity fc", 2, "has no FC");
	expect("compare --reference rk", 2, "required");
	expect("compare --reference rk --candidate rk --tol -1", 2, "option '--tol' needs a number >= 0, got '-1'");
}
END_TEST

/* the library in-process (run under Valgrind by `make memcheck`): a run
 * against itself, its samples against the shipped MPFR reference, and a
 * perturbed run failing */
START_TEST(library_in_process)
{
	ema_cmp_opts o;
	ema_cmp_result *r = NULL;
	char ref[4096];

	ema_cmp_opts_default(&o);
	ck_assert_int_eq(ema_cmp_run(tpath("rk"), tpath("rk/samples.csv"), &o, &r), 0);
	ck_assert(r->all_pass && r->n == 24);
	ema_cmp_free(r);
	snprintf(ref, sizeof ref, "%s/reference/solutions/reference-normal.json",
		 ema_test_src());
	ck_assert_msg(ema_cmp_run(ref, tpath("rk/samples.csv"), &o, &r) == 0, "%s",
		      ema_error_message());
	ck_assert_msg(r->all_pass, "rk45 at rtol 1e-12 against the reference: %zu fail",
		      r->n_fail);
	ema_cmp_free(r);
	ck_assert_int_eq(ema_cmp_run(tpath("rk"), tpath("pert/samples.csv"), &o, &r), 0);
	ck_assert(!r->all_pass);
	ema_cmp_free(r);
	ema_cmp_free(NULL);
}
END_TEST

/* one reference opened once, several candidates: the same results as
 * ema_cmp_run, errors that leave the reference usable, and inputs no
 * reader may take (a directory as the samples file, an endless file) */
START_TEST(reference_handle)
{
	ema_cmp_opts o;
	ema_cmp_result *r = NULL, *r1 = NULL;
	ema_cmp_ref *ref = NULL;

	ema_cmp_opts_default(&o);
	ck_assert_int_eq(ema_cmp_ref_open(tpath("rk"), &o, &ref), 0);
	ck_assert_int_eq(ema_cmp_run_ref(ref, tpath("pert/samples.csv"), &o, &r), 0);
	ck_assert_int_eq(ema_cmp_run(tpath("rk"), tpath("pert/samples.csv"), &o, &r1), 0);
	ck_assert(!r->all_pass && r->n == r1->n && r->n_fail == r1->n_fail);
	for (size_t i = 0; i < r->n; i++)
		ck_assert(r->items[i].abs_err == r1->items[i].abs_err &&
			  r->items[i].rms_err == r1->items[i].rms_err);
	ema_cmp_free(r);
	ema_cmp_free(r1);
	ck_assert_int_eq(ema_cmp_run_ref(ref, tpath("nan.csv"), &o, &r), EMA_EINPUT);
	ck_assert(r == NULL);
	ck_assert_int_eq(ema_cmp_run_ref(ref, "/dev/zero", &o, &r), EMA_EINPUT);
	ck_assert_msg(strstr(ema_error_message(), "NUL byte"), "%s", ema_error_message());
	ck_assert_int_eq(ema_cmp_run_ref(ref, tpath("rk/samples.csv"), &o, &r), 0);
	ck_assert(r->all_pass && r->n == 24);
	ema_cmp_free(r);
	ema_cmp_ref_close(ref);
	ema_cmp_ref_close(NULL);
	ck_assert_int_eq(ema_cmp_ref_open(tpath("nan.csv/x"), &o, &ref), EMA_EIO);
	ck_assert(ref == NULL);
}
END_TEST


/* ---- issue 23 item 6: compare's traps, each test failing before ---- */

/* a truncated candidate, three rows, one column: never a pass */
START_TEST(trap_every_sample_required)
{
	char cmd[4096], a[2048];

	snprintf(cmd, sizeof cmd, "cd '%s' && head -101 rk/samples.csv > trunc.csv && "
		 "head -4 rk/samples.csv > three.csv", tmp);
	ck_assert_int_eq(ema_test_run(cmd, NULL, 0), 0);
	expect("compare --reference rk --candidate trunc.csv", 2, "every reference sample is required");
	expect("compare --reference rk --candidate three.csv", 2, "3 sample rows");
	/* a window named explicitly: every reference sample before it */
	expect("compare --reference rk --candidate trunc.csv --window 0.00390625", 0,
	       "100 samples compared");
	expect("compare --reference rk --candidate trunc.csv --window 0.0040", 2,
	       "before --window");
	snprintf(a, sizeof a, "compare --reference '%s/reference/solutions/reference-normal.json' "
		 "--candidate trunc.csv", ema_test_src());
	expect(a, 2, "has 1269");
	head_cols("rk/samples.csv", "one_col.csv", 100000);
	expect("compare --reference rk --candidate one_col.csv", 2,
	       "23 columns of the reference missing");
	write_file("fc2.json", "{\"y_n\": 1.25}");
	write_file("res2.json", "{\"schema\": \"emaref-report/1\", \"fc\": {\"exact\": "
		   "{\"y_n\": 1.25, \"y_s\": 0.5}}}");
	expect("compare --reference res2.json --candidate fc2.json", 2, "channel y_s of the reference is missing");
	/* a results.json candidate without the case asked for */
	write_file("nocase.json", "{\"schema\": \"emaref-report/1\", \"cases\": {\"normal\": "
		   "{\"harmonics\": {\"exact\": {\"y_n\": [1, 2, 3]}}}}}");
	expect("compare --reference rk --candidate nocase.json --case faulty --subset", 2, NULL);
}
END_TEST

/* FC of a candidate against the shipped MPFR harmonics of both cases */
START_TEST(trap_fc_against_shipped_harmonics)
{
	char a[2048];
	json_t *j, *items, *cand;
	json_error_t je;
	size_t i;

	snprintf(a, sizeof a, "compare --reference '%s/reference/solutions/harmonics-normal.json' "
		 "--candidate zero.json --subset --json fc1.json", ema_test_src());
	write_file("zero.json", "{\"y_n\": 0.5}");
	expect(a, 1, "case: normal");
	j = json_load_file(tpath("fc1.json"), 0, &je);
	ck_assert_ptr_nonnull(j);
	items = json_object_get(j, "items");
	ck_assert_int_eq(json_array_size(items), 1);
	cand = json_object();
	/* the reference's own FC written back as the candidate passes */
	for (i = 0; i < json_array_size(items); i++) {
		json_t *it = json_array_get(items, i);
		json_object_set(cand, json_string_value(json_object_get(it, "name")),
				json_object_get(it, "reference"));
	}
	ck_assert_int_eq(json_dump_file(cand, tpath("fc_ok.json"), JSON_REAL_PRECISION(17)), 0);
	json_decref(cand);
	json_decref(j);
	snprintf(a, sizeof a, "compare --reference '%s/reference/solutions/harmonics-faulty.json' "
		 "--candidate fc_ok.json --subset --quantity fc", ema_test_src());
	expect(a, 0, "PASS");
	/* the reference solutions hold no harmonics: the hint names the file that does */
	snprintf(a, sizeof a, "compare --reference '%s/reference/solutions/reference-normal.json' "
		 "--candidate fc_ok.json --quantity fc", ema_test_src());
	expect(a, 2, "harmonics-normal.json");
}
END_TEST

/* the case is named; another case or other parameters are refused */
START_TEST(trap_case_and_parameters)
{
	expect("compare --reference rk --candidate ra", 0, "case: normal; candidate: same case and "
	       "parameters (checked)");
	expect("compare --reference rk --candidate rk/samples.csv", 0, "carries no parameters");
	expect("compare --reference rk --candidate flt", 2, "is the faulty case");
	expect("compare --reference rk --candidate pert --quantity harmonics", 2,
	       "different problems");
}
END_TEST

/* the tolerance that decided each pass is printed; the README's trap:
 * a y_n P2 2e-6 relative off passes --tol-rel 1e-7 because tol-rms does */
START_TEST(trap_tolerance_named)
{
	json_t *j, *h;
	json_error_t je;
	double P[3];
	char txt[512];

	j = json_load_file(tpath("rk/run.json"), 0, &je);
	ck_assert_ptr_nonnull(j);
	h = json_object_get(json_object_get(json_object_get(j, "harmonics"), "exact"), "y_n");
	for (int k = 0; k < 3; k++)
		P[k] = json_number_value(json_array_get(h, (size_t)k));
	json_decref(j);
	snprintf(txt, sizeof txt, "{\"y_n\": [%.17g, %.17g, %.17g]}", P[0], P[1] * (1 + 2e-6), P[2]);
	write_file("p2.json", txt);
	expect("compare --reference rk --candidate p2.json --subset --tol-rel 1e-7", 0, "PASS");
	ck_assert_msg(strstr(out, " rms ") != NULL, "no deciding tolerance: %s", out);
	expect("compare --reference rk --candidate p2.json --subset --tol 1e-7", 1, "FAIL");
	ck_assert_msg(strstr(out, "worst: y_n P2") != NULL, "worst harmonic not named: %s", out);
}
END_TEST

/* numbers, headers and frames of other writers */
START_TEST(trap_formats)
{
	char cmd[4096];

	snprintf(cmd, sizeof cmd, "cd '%s' && sed '2s/^0,/0x0p+0,/' rk/samples.csv > hex.csv && "
		 "(echo '# t,a_y_n'; tail -n +2 rk/samples.csv | cut -d, -f1,21) > np.csv && "
		 "tail -n +2 np.csv > nohdr.csv && "
		 "awk -F, 'NR==1{print \"t,z_n,theta_s\"; next}"
		 "{printf \"%%.17g,%%.17g,%%.17g\\n\",$1,$7-0.0007957724352770347*18.84955592153876*$1,"
		 "$8-18.84955592153876*$1}' rk/samples.csv > co.csv", tmp);
	ck_assert_int_eq(ema_test_run(cmd, out, sizeof out), 0);
	expect("compare --reference rk --candidate hex.csv", 2, "hexadecimal floats are not accepted");
	expect("compare --reference rk --candidate np.csv --subset", 0, "PASS");
	expect("compare --reference rk --candidate nohdr.csv --subset", 2, "the header row");
	expect("compare --reference rk --candidate co.csv --subset", 1, "look co-moving");
	ck_assert_msg(strstr(out, "worst: z_n at t = ") || strstr(out, "worst: theta_s at t = "),
		      "no time of the worst error: %s", out);
}
END_TEST

Suite *make_suite(void)
{
	Suite *s = suite_create("compare");
	TCase *tc = ema_tcase(s, "runs", 0, 120);

	tcase_add_unchecked_fixture(tc, setup, teardown);
	tcase_add_test(tc, self_passes);
	tcase_add_test(tc, other_integrator_passes);
	tcase_add_test(tc, perturbed_fails);
	tcase_add_test(tc, subset_and_formats);
	tc = ema_tcase(s, "inputs", 1, 120);
	tcase_add_unchecked_fixture(tc, setup, teardown);
	tcase_add_test(tc, malformed_inputs);
	tcase_add_test(tc, library_in_process);
	tcase_add_test(tc, reference_handle);
	tc = ema_tcase(s, "traps", 1, 120);
	tcase_add_unchecked_fixture(tc, setup, teardown);
	tcase_add_test(tc, trap_every_sample_required);
	tcase_add_test(tc, trap_fc_against_shipped_harmonics);
	tcase_add_test(tc, trap_case_and_parameters);
	tcase_add_test(tc, trap_tolerance_named);
	tcase_add_test(tc, trap_formats);
	return s;
}

EMA_TEST_MAIN()
