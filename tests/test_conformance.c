/* test_conformance.c - the conformance suite (issue 23): the case reader
 * and its errors, `emaref simulate --case`, the runner's exit codes with
 * the repository's adapter (emaref itself with radau5 against references
 * made with dop853 and rk45), and the committed references reproduced.
 *
 * The fixture makes a two-case suite (normal and faulty at 600 rpm, the
 * shortest period) with `emaref conformance --make-case`; expected:
 *   the adapter passes both cases: exit 0;
 *   the adapter with y_n P2 of the faulty case 10 x its tolerance off:
 *     exit 1, that case failing in harmonics only;
 *   a candidate writing nothing: every case "not attempted", exit 1;
 *   the quick form of the mutation study (reference/suite/mutants.sh on
 *     this suite, the mutants t_f x 1.01 and k_n x (1 + 1e-4)): t_f caught
 *     by the faulty case's samples only, k_n by both, the unmutated passes;
 *   a failing case's diagnosis names the ingredients of a fixture
 *     mutants.json beside the suite, says so when there is none or it
 *     lacks the case, and refuses a malformed one (exit 2);
 *   a malformed output: "error", exit 2.
 */
#include "ema_test.h"
#include "ema_conformance.h"
#include "ema_error.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <jansson.h>

#define OUTSZ 65536

static char *tmp;
static char out[OUTSZ];

static const char *tpath(const char *name) { return ema_test_path(tmp, name); }

static int emaref(const char *args)
{
	char cmd[16384];

	snprintf(cmd, sizeof cmd, "cd '%s' && EMAREF='%s' '%s' %s 2>&1", tmp, ema_test_bin(),
		 ema_test_bin(), args);
	return ema_test_run(cmd, out, sizeof out);
}

static void expect(const char *args, int code, const char *msg)
{
	int rc = emaref(args);
	ck_assert_msg(rc == code, "%s: exit %d, want %d: %s", args, rc, code, out);
	if (msg)
		ck_assert_msg(strstr(out, msg) != NULL, "%s: output lacks '%s': %s", args, msg, out);
}

static void setup(void)
{
	tmp = ema_test_tmpdir();
	ck_assert_ptr_nonnull(tmp);
	expect("conformance --make-case --quiet --id n600 --description 'normal, 600 rpm' "
	       "--set operation.speed_rpm=600 --set simulation.t_settle=0.05 --out s", 0, NULL);
	expect("conformance --make-case --quiet --id f600 --description 'spall, 600 rpm' "
	       "--set operation.speed_rpm=600 --set simulation.t_settle=0.05 "
	       "--set model.fault=spall --companion n600 --out s", 0, NULL);
}

static void mp_setup(void)
{
	tmp = ema_test_tmpdir();
	ck_assert_ptr_nonnull(tmp);
}

static void teardown(void)
{
	ema_test_rmdir(tmp);
	tmp = NULL;
}

static json_t *load(const char *name)
{
	json_error_t je;
	json_t *j = json_load_file(tpath(name), 0, &je);
	ck_assert_msg(j != NULL, "%s: %s", name, je.text);
	return j;
}

/* the status of case id, quantity q in a conformance.json */
static const char *qstatus(json_t *j, const char *id, const char *q)
{
	size_t i, k;
	json_t *c, *x;
	json_array_foreach(json_object_get(j, "cases"), i, c) {
		if (strcmp(json_string_value(json_object_get(c, "id")), id))
			continue;
		if (!q)
			return json_string_value(json_object_get(c, "status"));
		json_array_foreach(json_object_get(c, "quantities"), k, x)
			if (!strcmp(json_string_value(json_object_get(x, "name")), q))
				return json_string_value(json_object_get(x, "status"));
	}
	return "(absent)";
}

#define ADAPTER "sh '%s/reference/suite/adapters/emaref-adapter.sh' {case} {out}"

START_TEST(adapter_passes)
{
	char a[8192], *txt;
	json_t *j;

	snprintf(a, sizeof a, "conformance --suite s --candidate-cmd \"" ADAPTER "\" --out r1 "
		 "--junit r1/junit.xml", ema_test_src());
	expect(a, 0, "conforms on 2 of 2 cases");
	j = load("r1/conformance.json");
	ck_assert_str_eq(json_string_value(json_object_get(j, "schema")), EMA_CONF_SCHEMA);
	ck_assert_int_eq(json_integer_value(json_object_get(json_object_get(j, "summary"),
							    "passed")), 2);
	ck_assert_str_eq(qstatus(j, "f600", "fc"), "pass");
	json_decref(j);
	txt = ema_test_slurp(tpath("r1/junit.xml"));
	ck_assert_msg(txt && strstr(txt, "tests=\"8\" failures=\"0\""), "junit: %s", txt);
	free(txt);
	txt = ema_test_slurp(tpath("r1/conformance.md"));
	ck_assert_msg(txt && strstr(txt, "**Verdict: conforms on 2 of 2 cases"), "md: %s", txt);
	free(txt);
}
END_TEST

/* one harmonic 10 x its tolerance off: exactly that case and quantity fail */
START_TEST(perturbed_harmonic_fails)
{
	char a[8192], *txt;
	json_t *j;

	snprintf(a, sizeof a, "conformance --suite s --candidate-cmd \"ADAPTER_PERTURB=f600:y_n:2:10 "
		 ADAPTER "\" --out r2", ema_test_src());
	expect(a, 1, "f600 harmonics fail");
	j = load("r2/conformance.json");
	ck_assert_str_eq(qstatus(j, "n600", NULL), "pass");
	ck_assert_str_eq(qstatus(j, "f600", NULL), "fail");
	ck_assert_str_eq(qstatus(j, "f600", "harmonics"), "fail");
	ck_assert_str_eq(qstatus(j, "f600", "samples"), "pass");
	ck_assert_str_eq(qstatus(j, "f600", "harmonics_fft"), "pass");
	ck_assert_str_eq(qstatus(j, "f600", "fc_fft"), "pass");
	json_decref(j);
	ck_assert_ptr_nonnull(strstr(out, "worst y_n P2"));
	ck_assert_ptr_nonnull(strstr(out, "f600 sensitive to: not known: this suite has no "
				       "mutation study"));
	txt = ema_test_slurp(tpath("r2/conformance.md"));
	ck_assert_msg(txt && strstr(txt, "### f600 (fail)") &&
		      strstr(txt, "| harmonics | fail | y_n P2 |") &&
		      strstr(txt, "Sensitive to: not known: this suite has no mutation study"),
		      "md: %s", txt);
	free(txt);
}
END_TEST

/* the quick form of the mutation study (reference/suite/mutants.sh) on the
 * two-case suite: the impact time t_f x 1.01, which moves the exact FC by
 * about 1e-8, is caught by the faulty case's samples and not by the normal
 * case; k_n x (1 + 1e-4) by both; the unmutated model passes both */
START_TEST(mutants_quick)
{
	char cmd[16384];
	json_t *j, *m, *u;
	size_t i;
	int seen = 0;

	snprintf(cmd, sizeof cmd, "cd '%s' && MUTANT_SUITE=\"$PWD/s\" MUTANT_NAMES=none,"
		 "impact-time,k_n MUTANT_CHECK_SOLVER= sh '%s/reference/suite/mutants.sh' '%s' "
		 "'%s' \"$PWD/mq\" 2>&1", tmp, ema_test_src(), ema_test_bin(), ema_test_src());
	ck_assert_msg(ema_test_run(cmd, out, sizeof out) == 0, "mutants.sh: %s", out);
	j = load("mq/mutants.json");
	ck_assert_str_eq(json_string_value(json_object_get(j, "schema")), EMA_MUTANTS_SCHEMA);
	ck_assert(json_is_true(json_object_get(j, "all_caught")));
	ck_assert(json_is_true(json_object_get(j, "unmutated_passes")));
	u = json_array_get(json_object_get(j, "unmutated"), 0);
	ck_assert_int_eq(json_integer_value(json_object_get(u, "passed")), 2);
	json_array_foreach(json_object_get(j, "mutants"), i, m) {
		const char *name = json_string_value(json_object_get(m, "name"));
		json_t *by = json_object_get(m, "caught_by"), *c0 = json_array_get(by, 0);
		if (!strcmp(name, "impact-time")) {
			ck_assert_int_eq(json_array_size(by), 1);
			ck_assert_str_eq(json_string_value(json_object_get(c0, "case")), "f600");
			ck_assert_str_eq(json_string_value(json_object_get(c0, "first")), "samples");
			ck_assert(json_number_value(json_object_get(c0, "margin")) > 1);
			seen++;
		} else if (!strcmp(name, "k_n")) {
			ck_assert_int_eq(json_array_size(by), 2);
			seen++;
		}
	}
	ck_assert_int_eq(seen, 2);
	json_decref(j);
}
END_TEST

/* A failing case's diagnosis from the suite's mutation study: a fixture
 * mutants.json beside a copy of the suite; the faulty case given the normal
 * case's samples fails, and its report names the two ingredients whose
 * mutants it catches (not the one it does not) and that the study was made
 * on another reference; a study without the case, and a malformed one */
START_TEST(sensitivity_from_study)
{
	static const char fixture[] =
		"{\"schema\": \"emaref-mutants/1\", \"revision\": \"fixture\", \"cases\": "
		"[\"n600\", \"f600\"], \"reference_sha256\": {\"f600\": \"00\"}, \"mutants\": ["
		"{\"name\": \"impact-time\", \"ingredient\": \"impact time t_f x 1.01\", "
		"\"caught_by\": [{\"case\": \"f600\", \"first\": \"samples\", \"margin\": 12.5}]},"
		"{\"name\": \"gravity\", \"ingredient\": \"gravity dropped\", \"caught_by\": ["
		"{\"case\": \"n600\", \"first\": \"harmonics\", \"margin\": 300},"
		"{\"case\": \"f600\", \"first\": \"harmonics_fft\", \"margin\": 250}]},"
		"{\"name\": \"depth-cap\", \"ingredient\": \"spall depth cap removed\", "
		"\"caught_by\": []}]}\n";
	char cmd[16384], *txt;
	json_t *j, *c, *sens;
	size_t i;
	FILE *f;

	snprintf(cmd, sizeof cmd, "cd '%s' && rm -rf sm cm && cp -r s sm && mkdir -p cm/n600 "
		 "cm/f600 && cp s/refs/n600/samples.csv cm/n600/ && cp s/refs/n600/samples.csv "
		 "cm/f600/", tmp);
	ck_assert_int_eq(ema_test_run(cmd, NULL, 0), 0);
	ck_assert_ptr_nonnull(f = fopen(tpath("sm/mutants.json"), "w"));
	fputs(fixture, f);
	fclose(f);
	expect("conformance --suite sm --candidate-dir cm --out rs", 1,
	       "f600 sensitive to: impact-time (samples), gravity (harmonics_fft)\n");
	ck_assert_ptr_null(strstr(out, "depth-cap"));
	j = load("rs/conformance.json");
	json_array_foreach(json_object_get(j, "cases"), i, c) {
		if (strcmp(json_string_value(json_object_get(c, "id")), "f600"))
			continue;
		sens = json_object_get(c, "sensitive_to");
		ck_assert_int_eq(json_array_size(sens), 2);
		ck_assert_str_eq(json_string_value(json_object_get(json_array_get(sens, 1),
								   "quantity")), "harmonics_fft");
		ck_assert_double_eq(json_number_value(json_object_get(json_array_get(sens, 0),
								      "margin")), 12.5);
	}
	json_decref(j);
	txt = ema_test_slurp(tpath("rs/conformance.md"));
	ck_assert_msg(txt && strstr(txt, "| impact-time | impact time t_f x 1.01 | samples | 12.5 |")
		      && strstr(txt, "| gravity | gravity dropped | harmonics_fft | 250 |") &&
		      !strstr(txt, "depth-cap") &&
		      strstr(txt, "its reference (a SHA-256 differs from the manifest's): make "
			     "conformance-mutants again"), "md: %s", txt);
	free(txt);
	txt = ema_test_slurp(tpath("rs/conformance.html"));
	ck_assert_msg(txt && strstr(txt, "<td>impact time t_f x 1.01</td>"), "html: %s", txt);
	free(txt);
	/* a study without the case: said, not guessed */
	snprintf(cmd, sizeof cmd, "cd '%s' && sed -i 's/\\[\"n600\", \"f600\"\\]/[\"n600\"]/' "
		 "sm/mutants.json", tmp);
	ck_assert_int_eq(ema_test_run(cmd, NULL, 0), 0);
	expect("conformance --suite sm --candidate-dir cm --out rs2", 1,
	       "f600 sensitive to: not known: case f600 is not in the mutation study");
	/* a malformed study: the file and the key named */
	snprintf(cmd, sizeof cmd, "cd '%s' && sed -i 's/\"harmonics_fft\"/\"bogus\"/' "
		 "sm/mutants.json", tmp);
	ck_assert_int_eq(ema_test_run(cmd, NULL, 0), 0);
	expect("conformance --suite sm --candidate-dir cm --out rs3", 2,
	       "mutants.json: mutants[1].caught_by[1].first = \"bogus\"");
}
END_TEST

START_TEST(nothing_written_not_attempted)
{
	json_t *j;

	expect("conformance --suite s --candidate-cmd 'true {case} {out}' --out r3", 1,
	       "not attempted: no output for any of the 2 cases");
	j = load("r3/conformance.json");
	ck_assert_str_eq(qstatus(j, "n600", NULL), "not attempted");
	ck_assert_str_eq(qstatus(j, "f600", NULL), "not attempted");
	ck_assert_int_eq(json_integer_value(json_object_get(json_object_get(j, "summary"),
							    "not_attempted")), 2);
	json_decref(j);
}
END_TEST

/* outputs computed elsewhere: a partial one passes unless --require; a
 * truncated or malformed one is unusable (exit 2); usage errors */
START_TEST(candidate_dir)
{
	char cmd[8192];

	snprintf(cmd, sizeof cmd, "cd '%s' && mkdir -p cd/n600 cd/f600 && "
		 "head -20 s/refs/n600/samples.csv > cd/f600/samples.csv && "
		 "cp s/refs/n600/samples.csv cd/n600/samples.csv", tmp);
	ck_assert_int_eq(ema_test_run(cmd, NULL, 0), 0);
	expect("conformance --suite s --candidate-dir cd --out r4", 2, "f600 samples error");
	ck_assert_ptr_nonnull(strstr(out, "every reference sample is required"));
	expect("conformance --suite s --candidate-dir cd --only n600 --out r5", 0,
	       "conforms on 1 of 1 cases");
	expect("conformance --suite s --candidate-dir cd --only n600 --require --out r6", 1,
	       "not written (--require)");
	expect("conformance --suite s --out r7", 2, "give one of --candidate-cmd and --candidate-dir");
	expect("conformance --suite s --candidate-cmd 'x {case}' --out r8", 2, "must contain {out}");
	expect("conformance --suite nosuch --candidate-dir cd --out r9", 2, "manifest.json");
}
END_TEST

/* simulate --case runs a case; its FFT harmonics are the reference's */
START_TEST(simulate_case)
{
	expect("simulate --case s/cases/n600.json --solver dop853 --rtol 1e-12 --quiet --out sim", 0,
	       NULL);
	expect("compare --reference s/refs/n600/reference.json --candidate sim/samples.csv", 0,
	       "PASS");
	expect("simulate --case s/cases/n600.json --config x.ini --out sim2", 2, "--case and --config");
}
END_TEST

/* the case reader: every field named on error */
START_TEST(case_reader_errors)
{
	ema_conf_case c;
	char cmd[8192];
	/* each a Python statement on the case j */
	static const struct { const char *py, *msg; } bad[] = {
		{ "j['schema'] = 'emaref-case/9'", "expected emaref-case/1" },
		{ "j['params']['derived']['f_b']['value'] = 1.5", "params.derived.f_b = 1.5" },
		{ "j['params']['parameters']['operation.preloadx'] = "
		  "j['params']['parameters'].pop('operation.preload')", "preloadx" },
		{ "j['tolerances']['samples']['rms'] = -1", "tolerances.samples.rms" },
		{ "j['expected_outcome'] = 'maybe'", "expected_outcome" },
		{ "j['params']['parameters']['operation.preload']['value'] = -3",
		  "preload = -3" },
		{ "j.pop('companion')", "ask.fc" },
	};

	ck_assert_int_eq(ema_conf_case_load(tpath("s/cases/f600.json"), &c), 0);
	ck_assert_str_eq(c.id, "f600");
	ck_assert_str_eq(c.companion, "n600");
	ck_assert(c.faulty && c.asks[EMA_CONF_FC] && !c.diverges);
	ema_conf_case_free(&c);
	for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
		snprintf(cmd, sizeof cmd, "cd '%s' && python3 -c \"import json; "
			 "j = json.load(open('s/cases/f600.json')); %s; "
			 "json.dump(j, open('bad.json', 'w'))\"", tmp, bad[i].py);
		ck_assert_int_eq(ema_test_run(cmd, NULL, 0), 0);
		ck_assert_msg(ema_conf_case_load(tpath("bad.json"), &c) != 0, "case %zu read", i);
		ck_assert_msg(strstr(ema_error_message(), bad[i].msg) != NULL, "case %zu: %s", i,
			      ema_error_message());
		ema_conf_case_free(&c);
	}
}
END_TEST

/* make suite reproduces a committed reference within its digits: the
 * 600 rpm normal case regenerated into a copy of the suite */
START_TEST(committed_reference_reproduced)
{
	char cmd[16384];

	snprintf(cmd, sizeof cmd, "cd '%s' && mkdir -p cs/cases && cp '%s/reference/suite/cases/"
		 "normal-600rpm.json' cs/cases/", tmp, ema_test_src());
	ck_assert_int_eq(ema_test_run(cmd, NULL, 0), 0);
	expect("conformance --make-reference --suite cs --quiet", 0, NULL);
	snprintf(cmd, sizeof cmd, "compare --reference '%s/reference/suite/refs/normal-600rpm/"
		 "reference.json' --candidate cs/refs/normal-600rpm/samples.csv --tol 1e-9",
		 ema_test_src());
	expect(cmd, 0, "PASS");
	snprintf(cmd, sizeof cmd, "compare --reference '%s/reference/suite/refs/normal-600rpm/"
		 "reference.json' --candidate cs/refs/normal-600rpm/reference.json --quantity "
		 "harmonics --tol 1e-9", ema_test_src());
	expect(cmd, 0, "PASS");
}
END_TEST

/* ---- MPFR samples (ema_conf_mpfr.c) ---- */

/* the rows of a samples.csv (header skipped) into v (ncol values each,
 * at most cap rows); the row count */
static size_t read_rows(const char *path, double *v, size_t ncol, size_t cap)
{
	FILE *f = fopen(path, "r");
	char line[8192];
	size_t n = 0;

	ck_assert_msg(f != NULL, "%s: cannot open", path);
	ck_assert_ptr_nonnull(fgets(line, sizeof line, f));
	while (n < cap && fgets(line, sizeof line, f)) {
		char *p = line, *e;
		for (size_t k = 0; k < ncol; k++) {
			v[n * ncol + k] = strtod(p, &e);
			ck_assert_msg(e != p, "%s: row %zu column %zu unreadable", path, n, k);
			p = *e == ',' ? e + 1 : e;
		}
		n++;
	}
	fclose(f);
	return n;
}

/* a case of 600 rpm with its samples window cut to t_end (so that the
 * MPFR runs take about a second), and its double references */
static void short_case(const char *suite, const char *id, double t_end)
{
	char a[1024], path[512];
	json_t *j;

	snprintf(a, sizeof a, "conformance --make-case --quiet --no-reference --id %s "
		 "--description 'normal, 600 rpm' --set operation.speed_rpm=600 "
		 "--set simulation.t_settle=0.05 --out %s", id, suite);
	expect(a, 0, NULL);
	snprintf(path, sizeof path, "%s/cases/%s.json", suite, id);
	j = load(path);
	json_object_set_new(json_object_get(json_object_get(j, "ask"), "samples"), "t_end",
			    json_real(t_end));
	ck_assert_int_eq(json_dump_file(j, tpath(path), JSON_INDENT(1)), 0);
	json_decref(j);
	snprintf(a, sizeof a, "conformance --make-reference --suite %s --only %s --quiet", suite,
		 id);
	expect(a, 0, NULL);
}

/* --mpfr-samples: the samples from two MPFR runs agreeing to >= 15
 * digits, recorded in reference.json and the manifest; the same files on
 * one rank and under mpirun on two (the cases shared among them) */
START_TEST(mpfr_samples_rank_independent)
{
	char cmd[16384];
	json_t *r, *m, *s, *e;
	size_t i;
	int seen = 0;

	short_case("m1", "na", 0.0006);
	short_case("m1", "nb", 0.0004);
	snprintf(cmd, sizeof cmd, "cd '%s' && cp -r m1 m2", tmp);
	ck_assert_int_eq(ema_test_run(cmd, NULL, 0), 0);
	expect("conformance --mpfr-samples --suite m1 --revision test", 0,
	       "rank 0 of 1: 2 cases with MPFR samples, 0 failed");
	r = load("m1/refs/na/reference.json");
	s = json_object_get(json_object_get(r, "samples"), "method");
	ck_assert_str_eq(json_string_value(json_object_get(s, "integrator")), "mpfr-gbs");
	ck_assert_int_eq(json_integer_value(json_object_get(s, "bits")), 120);
	ck_assert_msg(json_number_value(json_object_get(json_object_get(json_object_get(r,
		"uncertainty"), "samples"), "agreeing_digits")) >= 15, "agreeing digits");
	ck_assert_ptr_nonnull(json_object_get(json_object_get(r, "runs"), "samples_check"));
	json_decref(r);
	m = load("m1/manifest.json");
	json_array_foreach(json_object_get(m, "cases"), i, e) {
		ck_assert_ptr_nonnull(json_object_get(e, "samples_method"));
		ck_assert_ptr_nonnull(strstr(json_string_value(json_object_get(e, "command")),
					     "--mpfr-samples"));
		seen++;
	}
	ck_assert_int_eq(seen, 2);
	json_decref(m);
	snprintf(cmd, sizeof cmd, "cd '%s' && mpirun --allow-run-as-root --oversubscribe -np 2 "
		 "'%s' conformance --mpfr-samples --suite m2 --revision test > np2.txt 2>&1 && "
		 "cmp m1/refs/na/samples.csv m2/refs/na/samples.csv && "
		 "cmp m1/refs/nb/samples.csv m2/refs/nb/samples.csv && "
		 "grep -q 'rank 1 of 2: 1 case' np2.txt", tmp, ema_test_bin());
	ck_assert_msg(ema_test_run(cmd, out, sizeof out) == 0, "np 2: %s", out);
}
END_TEST

/* ema_conf_mp_references in process: two cases shared between two ranks,
 * the longer window to rank 0 and the other to rank 1, each rank making
 * only its own; a rank outside the communicator refused */
START_TEST(mpfr_references_shared)
{
	char suite[4200];
	int made = -1, failed = -1;
	json_t *r;

	short_case("m4", "na", 0.00012);
	short_case("m4", "nb", 0.00006);
	snprintf(suite, sizeof suite, "%s", tpath("m4"));
	ck_assert_int_eq(ema_conf_mp_references(suite, NULL, NULL, 1, 2, &made, &failed), 0);
	ck_assert_int_eq(made, 1);
	ck_assert_int_eq(failed, 0);
	r = load("m4/refs/nb/reference.json");
	ck_assert_ptr_nonnull(json_object_get(json_object_get(r, "samples"), "method"));
	json_decref(r);
	r = load("m4/refs/na/reference.json");
	ck_assert_ptr_null(json_object_get(json_object_get(r, "samples"), "method"));
	json_decref(r);
	ck_assert_int_eq(ema_conf_mp_references(suite, "na", NULL, 0, 2, &made, &failed), 0);
	ck_assert_int_eq(made, 1);
	r = load("m4/refs/na/reference.json");
	ck_assert_ptr_nonnull(json_object_get(json_object_get(r, "samples"), "method"));
	json_decref(r);
	ck_assert_int_eq(ema_conf_mp_references(suite, NULL, NULL, 2, 2, &made, &failed),
			 EMA_ECONFIG);
}
END_TEST

/* a case whose MPFR runs fall short of the digits asked: EMA_ETOL, and its
 * earlier references (samples.csv, reference.json) kept byte for byte,
 * no temporary left */
START_TEST(mpfr_short_keeps_earlier)
{
	char suite[4200], cmd[8192];
	ema_conf_mp_opts o;
	int made = -1, failed = -1;

	short_case("m5", "na", 0.00006);
	snprintf(cmd, sizeof cmd, "cd '%s' && cp m5/refs/na/samples.csv s.keep && "
		 "cp m5/refs/na/reference.json r.keep", tmp);
	ck_assert_int_eq(ema_test_run(cmd, NULL, 0), 0);
	snprintf(suite, sizeof suite, "%s", tpath("m5"));
	ema_conf_mp_opts_default(&o);
	o.min_digits = 40;	/* more than 120 bits can agree to */
	ck_assert_int_eq(ema_conf_mp_references(suite, NULL, &o, 0, 1, &made, &failed), EMA_ETOL);
	ck_assert_int_eq(failed, 1);
	snprintf(cmd, sizeof cmd, "cd '%s' && cmp s.keep m5/refs/na/samples.csv && "
		 "cmp r.keep m5/refs/na/reference.json && ! test -e m5/refs/na/.mpfr-check", tmp);
	ck_assert_msg(ema_test_run(cmd, out, sizeof out) == 0, "earlier references: %s", out);
}
END_TEST

/* --mpfr-samples on a case without its double references: refused, the
 * remedy named */
START_TEST(mpfr_samples_need_references)
{
	expect("conformance --make-case --quiet --no-reference --id nr --description x "
	       "--set operation.speed_rpm=600 --out m3", 0, NULL);
	expect("conformance --mpfr-samples --suite m3 --quiet", 2, "--make-reference");
}
END_TEST

/* the committed MPFR samples of normal-600rpm reproduced: its first 21
 * samples by emaref simulate --solver mpfr at the reference's precision
 * and tolerance, within 1e-14 of each column's RMS over the committed
 * window (the committed ones agree with their check run to >= 15 digits) */
START_TEST(committed_mpfr_samples_reproduced)
{
	enum { NC = 25, NR = 21, NFULL = 400 };
	static double a[NFULL * NC], b[NR * NC];
	char cmd[16384], ref[4200];
	double rms[NC] = { 0 };
	size_t na, nb;
	json_t *r;

	snprintf(ref, sizeof ref, "%s/reference/suite/refs/normal-600rpm/reference.json",
		 ema_test_src());
	r = json_load_file(ref, 0, NULL);
	ck_assert_ptr_nonnull(r);
	ck_assert_msg(json_object_get(json_object_get(r, "samples"), "method") != NULL,
		      "%s: its samples are not the MPFR integrator's", ref);
	json_decref(r);
	snprintf(cmd, sizeof cmd, "simulate --case '%s/reference/suite/cases/normal-600rpm.json' "
		 "--solver mpfr --bits 120 --rtol 1e-22 --set simulation.t_end=0.0008 --out sim "
		 "--quiet", ema_test_src());
	expect(cmd, 0, NULL);
	snprintf(ref, sizeof ref, "%s/reference/suite/refs/normal-600rpm/samples.csv",
		 ema_test_src());
	na = read_rows(ref, a, NC, NFULL);
	nb = read_rows(tpath("sim/samples.csv"), b, NC, NR);
	ck_assert_msg(na > NR && nb == NR, "rows: committed %zu, simulated %zu", na, nb);
	for (size_t k = 1; k < NC; k++) {
		for (size_t n = 0; n < na; n++)
			rms[k] += a[n * NC + k] * a[n * NC + k];
		rms[k] = sqrt(rms[k] / (double)na);
	}
	for (size_t n = 0; n < NR; n++)
		for (size_t k = 0; k < NC; k++) {
			double d = fabs(a[n * NC + k] - b[n * NC + k]);
			ck_assert_msg(d <= (k ? 1e-14 * rms[k] : 0), "sample %zu column %zu: "
				      "%.17g against the committed %.17g", n, k, b[n * NC + k],
				      a[n * NC + k]);
		}
}
END_TEST

Suite *make_suite(void)
{
	Suite *s = suite_create("conformance");
	TCase *tc = ema_tcase(s, "runner", 0, 300);

	tcase_add_unchecked_fixture(tc, setup, teardown);
	tcase_add_test(tc, adapter_passes);
	tcase_add_test(tc, perturbed_harmonic_fails);
	tcase_add_test(tc, nothing_written_not_attempted);
	tcase_add_test(tc, mutants_quick);
	tcase_add_test(tc, sensitivity_from_study);
	tcase_add_test(tc, candidate_dir);
	tcase_add_test(tc, simulate_case);
	tcase_add_test(tc, committed_reference_reproduced);
	tc = ema_tcase(s, "mpfr", 0, 120);
	tcase_add_checked_fixture(tc, mp_setup, teardown);
	tcase_add_test(tc, mpfr_samples_rank_independent);
	tcase_add_test(tc, mpfr_samples_need_references);
	tcase_add_test(tc, committed_mpfr_samples_reproduced);
	tc = ema_tcase(s, "mpfr-lib", 1, 300);
	tcase_add_checked_fixture(tc, mp_setup, teardown);
	tcase_add_test(tc, mpfr_references_shared);
	tcase_add_test(tc, mpfr_short_keeps_earlier);
	tc = ema_tcase(s, "case", 1, 120);
	tcase_add_unchecked_fixture(tc, setup, teardown);
	tcase_add_test(tc, case_reader_errors);
	return s;
}

EMA_TEST_MAIN()
