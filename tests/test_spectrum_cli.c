/* test_spectrum_cli.c - `emaref spectrum` end to end: synthetic records with
 * known answers and the CWRU bearing records (real, measured).
 *
 * Tolerances:
 *   f_b found by --fb-search (Hann, parabolic refinement)  0.05 Hz = 0.2 bin
 *   P_h of an off-bin tone with Hann                       within the 15.2 %
 *                                                          scalloping bound
 *   FC of on-bin synthetic records at 2 and 3 kHz (rect)   1e-9
 *   CWRU outer-race line: within 1 Hz of the measured 107.64 Hz (README) and
 *     within 1 Hz of 3.5848 f_r (f_r = 1796/60 Hz, BPFO 107.31 Hz)
 *   CWRU background ratios: faulty lines h = 1..3 above BG_THRESHOLD, the
 *     healthy records below it at the fault frequency.
 *
 * BG_THRESHOLD = 10.  The background ratio is the peak within +-2 Hz over
 * the median within +-25 Hz.  Where there is no line, envelope-spectrum
 * bins of broadband noise are close to Rayleigh distributed; with median m
 * the chance that one bin exceeds r m is exp(-r^2 ln 2), so the largest of
 * the ~9 bins within +-2 Hz (2 s records: 0.5 Hz bins) exceeds 10 m with
 * probability ~9 e^{-69}, i.e. never, while r = 4 would already fire about
 * once in 7000 records.  The measured values on the 2 s excerpts leave a
 * wide margin both ways: 139..248 for the faulty record's three lines,
 * 1.3..2.3 for the healthy records (on the full records: 318..665, 1.9..4).
 *
 * The CWRU records are the excerpts in experimental_data/records/cwru/
 * (their README: source, citation, how they were cut).  When one is
 * unreadable the cases FAIL, with a message saying so: a validation suite
 * that silently passes without its data proves nothing.
 */
#include "ema_test.h"

#include <string.h>
#include <unistd.h>

#include <gsl/gsl_math.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <jansson.h>

#define BG_THRESHOLD 10.0
#define OUTSZ 65536

static char *tmp;
static char out[OUTSZ];

static void setup(void) { tmp = ema_test_tmpdir(); ck_assert_ptr_nonnull(tmp); }
static void teardown(void) { ema_test_rmdir(tmp); tmp = NULL; }

/* Run `emaref spectrum ARGS` with stderr folded into out. */
static int run(const char *args)
{
	return ema_test_sub("spectrum", args, out, sizeof out);
}

static const char *tpath(const char *name) { return ema_test_path(tmp, name); }

/* CSV "t,a,b": a = sum_h amp[h] sin(2 pi h fb t + h), b = -a/2, plus
 * Gaussian noise of sd noise (seeded), n samples at fs. */
static void write_record(const char *path, double fs, size_t n, double fb,
			 const double amp[3], double noise, int with_time,
			 unsigned long seed)
{
	FILE *f = fopen(path, "w");
	gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
	size_t j;
	int h;

	ck_assert_ptr_nonnull(f);
	gsl_rng_set(r, seed);
	fputs(with_time ? "t,a,b\n" : "a,b\n", f);
	for (j = 0; j < n; j++) {
		double t = (double)j / fs, a = 0;
		for (h = 1; h <= 3; h++)
			a += amp[h - 1] * sin(2 * M_PI * h * fb * t + h);
		a += noise > 0 ? gsl_ran_gaussian(r, noise) : 0;
		if (with_time)
			fprintf(f, "%.17g,", t);
		fprintf(f, "%.17g,%.17g\n", a, -0.5 * a);
	}
	gsl_rng_free(r);
	fclose(f);
}

static json_t *load_json(const char *dir)
{
	char p[1024];
	json_error_t err;
	json_t *j;

	snprintf(p, sizeof p, "%s/spectrum.json", dir);
	j = json_load_file(p, 0, &err);
	ck_assert_msg(j != NULL, "%s does not parse: %s (line %d)", p, err.text, err.line);
	return j;
}

static double jnum(json_t *root, const char *path)
{
	json_t *v;
	char buf[256], *tok, *save;

	snprintf(buf, sizeof buf, "%s", path);
	v = root;
	for (tok = strtok_r(buf, ".", &save); tok; tok = strtok_r(NULL, ".", &save)) {
		if (json_is_array(v))
			v = json_array_get(v, (size_t)atoi(tok));
		else
			v = json_object_get(v, tok);
		ck_assert_msg(v != NULL, "JSON has no %s (at '%s')", path, tok);
	}
	ck_assert_msg(json_is_number(v), "JSON %s is not a number", path);
	return json_number_value(v);
}

static const char *jstr(json_t *root, const char *path)
{
	char buf[256], *tok, *save;
	json_t *v = root;

	snprintf(buf, sizeof buf, "%s", path);
	for (tok = strtok_r(buf, ".", &save); tok; tok = strtok_r(NULL, ".", &save)) {
		v = json_object_get(v, tok);
		ck_assert_msg(v != NULL, "JSON has no %s", path);
	}
	ck_assert_msg(json_is_string(v), "JSON %s is not a string", path);
	return json_string_value(v);
}

START_TEST(test_help_and_usage)
{
	char args[2048];

	ck_assert_int_eq(run("--help"), 0);
	ck_assert_ptr_nonnull(strstr(out, "--fb-search LO:HI"));
	ck_assert_ptr_nonnull(strstr(out, "--envelope LO:HI"));
	ck_assert_int_eq(run("--fb 40"), 2);
	ck_assert_ptr_nonnull(strstr(out, "--input FILE.csv is required"));
	ck_assert_int_eq(run("--input x.csv"), 2);
	ck_assert_ptr_nonnull(strstr(out, "exactly one of --fb HZ and --fb-search"));
	ck_assert_int_eq(run("--input x.csv --fb 40 --fb-search 1:2"), 2);
	ck_assert_int_eq(run("--input x.csv --fb 40 --window hamming"), 2);
	ck_assert_ptr_nonnull(strstr(out, "needs rect, hann or flattop, got 'hamming'"));
	ck_assert_int_eq(run("--input x.csv --fb-search 50:40"), 2);
	ck_assert_ptr_nonnull(strstr(out, "LO:HI with 0 <= LO < HI"));
	ck_assert_int_eq(run("--input x.csv --fb 40 --envelope 3"), 2);
	ck_assert_int_eq(run("--input x.csv --fb 40 --bogus"), 2);
	ck_assert_ptr_nonnull(strstr(out, "unknown option '--bogus'"));
	/* the table's kinds and suggestions (validation/cli/cli_table.h) */
	ck_assert_int_eq(run("--input x.csv --fb 0x28"), 2);
	ck_assert_ptr_nonnull(strstr(out, "option '--fb' needs a number, got '0x28'"));
	ck_assert_int_eq(run("--input x.csv --fb 40 --harmonics 2.5"), 2);
	ck_assert_ptr_nonnull(strstr(out, "option '--harmonics' needs an integer, got '2.5'"));
	ck_assert_int_eq(run("--input x.csv --fb-serch 1:2"), 2);
	ck_assert_ptr_nonnull(strstr(out, "unknown option '--fb-serch'; did you mean "
				     "'--fb-search'?"));
	ck_assert_int_eq(run("--input x.csv --fb 40 --envelope 5"), 2);
	ck_assert_ptr_nonnull(strstr(out, "option '--envelope' needs LO:HI (two finite numbers), "
				     "got '5'"));
	ck_assert_int_eq(run("--input x.csv --fb 40 --faulty y.csv --harmonics 2"), 2);
	ck_assert_int_eq(run("--input x.csv --fb 40 --denoise median"), 2);
	/* a missing file: exit 2, the path named */
	snprintf(args, sizeof args, "--input '%s' --fb 40", tpath("missing.csv"));
	ck_assert_int_eq(run(args), 2);
	ck_assert_ptr_nonnull(strstr(out, "missing.csv"));
}
END_TEST

START_TEST(test_csv_errors)
{
	FILE *f = fopen(tpath("bad.csv"), "w");
	char args[2048];

	fputs("t,a\n0,1\n0.001,x1\n", f);
	fclose(f);
	snprintf(args, sizeof args, "--input '%s' --fb 40", tpath("bad.csv"));
	ck_assert_int_eq(run(args), 2);
	ck_assert_msg(strstr(out, "bad.csv:3: column 2 ('a'): 'x1' is not a number") != NULL,
		      "output: %s", out);
	f = fopen(tpath("rag.csv"), "w");
	fputs("t,a\n0,1\n0.001\n", f);
	fclose(f);
	snprintf(args, sizeof args, "--input '%s' --fb 40", tpath("rag.csv"));
	ck_assert_int_eq(run(args), 2);
	ck_assert_ptr_nonnull(strstr(out, "rag.csv:3: 1 fields, the header has 2"));
	/* a channel that is not there */
	write_record(tpath("ok.csv"), 1000, 1000, 40, (const double[3]){ 1, 1, 1 }, 0, 1, 1);
	snprintf(args, sizeof args, "--input '%s' --fb 40 --channels a,zz", tpath("ok.csv"));
	ck_assert_int_eq(run(args), 2);
	ck_assert_ptr_nonnull(strstr(out, "no column 'zz'"));
	/* an envelope band above Nyquist */
	snprintf(args, sizeof args, "--input '%s' --fb 40 --envelope 600:900", tpath("ok.csv"));
	ck_assert_int_eq(run(args), 2);
	ck_assert_ptr_nonnull(strstr(out, "above the Nyquist"));
	/* a band narrower than 4 unpadded bins (1 Hz here) is refused (issue 21) */
	snprintf(args, sizeof args, "--input '%s' --fb 40 --envelope 100:102", tpath("ok.csv"));
	ck_assert_int_eq(run(args), 2);
	ck_assert_msg(strstr(out, "--envelope 100:102 Hz is 2 Hz wide, narrower than 4 bins of 1 Hz"),
		      "%s", out);
	/* a search band beyond the spectrum */
	snprintf(args, sizeof args, "--input '%s' --fb-search 700:800", tpath("ok.csv"));
	ck_assert_int_eq(run(args), 2);
	ck_assert_ptr_nonnull(strstr(out, "holds no bin"));
}
END_TEST

START_TEST(test_search_synthetic)
{
	/* f_b = 41.37 Hz, off-bin (df = 0.25 Hz), harmonics 1, 0.5, 0.25,
	 * noise sd 0.05; search 30:50 with Hann */
	static const double amp[3] = { 1.0, 0.5, 0.25 };
	char args[4096];
	json_t *j;
	int h;
	char *csv;
	size_t lines = 0;
	const char *p;

	write_record(tpath("syn.csv"), 2560, 10240, 41.37, amp, 0.05, 1, 7);
	snprintf(args, sizeof args, "--input '%s' --fb-search 30:50 --window hann --out '%s/o'",
		 tpath("syn.csv"), tmp);
	ck_assert_msg(run(args) == 0, "emaref spectrum failed: %s", out);
	ck_assert_ptr_nonnull(strstr(out, "f_b = 41.3"));
	snprintf(args, sizeof args, "%s/o", tmp);
	j = load_json(args);
	ck_assert_abs(jnum(j, "schema_version"), 2, 0);
	ck_assert_str_eq(jstr(j, "schema"), "emaref-spectrum");
	ck_assert_str_eq(jstr(j, "options.window"), "hann");
	ck_assert_abs(jnum(j, "options.delta_hz"), 2.0, 0);
	ck_assert_str_eq(jstr(j, "options.fb.mode"), "search");
	ck_assert_str_eq(jstr(j, "units.frequency"), "Hz");
	ck_assert_abs(jnum(j, "records.input.rate_hz"), 2560, 1e-9);
	ck_assert_abs(jnum(j, "records.input.samples"), 10240, 0);
	ck_assert_abs(jnum(j, "records.input.resolution_hz"), 0.25, 1e-12);
	ck_assert_abs(jnum(j, "records.input.f_b_hz"), 41.37, 0.05);
	for (h = 0; h < 3; h++) {
		char key[256];
		double P, r;
		snprintf(key, sizeof key, "records.input.channels.a.harmonics.%d.amplitude", h);
		P = jnum(j, key);
		ck_assert_msg(P <= amp[h] * 1.01 && P >= amp[h] * (1 - 0.152),
			      "P_%d = %.17g outside Hann scalloping of %.17g", h + 1, P, amp[h]);
		snprintf(key, sizeof key, "records.input.channels.b.harmonics.%d.amplitude", h);
		ck_assert_rel(jnum(j, key), 0.5 * P, 1e-6);
		snprintf(key, sizeof key, "records.input.channels.a.harmonics.%d.background_ratio", h);
		r = jnum(j, key);
		ck_assert_msg(r > BG_THRESHOLD, "synthetic line %d: ratio %.3g", h + 1, r);
	}
	ck_assert(json_is_null(json_object_get(j, "fc")));
	json_decref(j);
	snprintf(args, sizeof args, "%s/o/spectrum.csv", tmp);
	csv = ema_test_slurp(args);
	ck_assert_ptr_nonnull(csv);
	ck_assert_ptr_nonnull(strstr(csv, "\nf_hz,a,b\n"));
	for (p = csv; *p; p++)	/* lines not starting with '#' */
		lines += (p == csv || p[-1] == '\n') && *p != '#';
	/* the column names and one row per bin */
	ck_assert_uint_eq(lines, 1 + 10240 / 2 + 1);
	free(csv);
}
END_TEST

START_TEST(test_fc_two_rates)
{
	/* normal at 2 kHz, faulty at 3 kHz, both 2 s (df = 0.5 Hz), f_b = 40
	 * Hz on-bin, rect: P exact, FC = (1-0.8)/1 + (0.5-0.3)/0.5 +
	 * (0.4-0.25)/0.25 = 0.2 + 0.4 + 0.6 = 1.2 */
	static const double an[3] = { 1.0, 0.5, 0.25 }, af[3] = { 0.8, 0.3, 0.4 };
	char args[4096];
	json_t *j;

	write_record(tpath("n.csv"), 2000, 4000, 40, an, 0, 1, 1);
	write_record(tpath("f.csv"), 3000, 6000, 40, af, 0, 1, 2);
	snprintf(args, sizeof args, "--input '%s' --faulty '%s' --fb 40 --channels a --out '%s/fc'",
		 tpath("n.csv"), tpath("f.csv"), tmp);
	ck_assert_msg(run(args) == 0, "emaref spectrum failed: %s", out);
	ck_assert_ptr_nonnull(strstr(out, "FC (Eq. 34"));
	snprintf(args, sizeof args, "%s/fc", tmp);
	j = load_json(args);
	ck_assert_abs(jnum(j, "records.input.rate_hz"), 2000, 1e-9);
	ck_assert_abs(jnum(j, "records.faulty.rate_hz"), 3000, 1e-9);
	ck_assert_abs(jnum(j, "records.faulty.channels.a.harmonics.2.amplitude"), 0.4, 1e-12);
	ck_assert_abs(jnum(j, "fc.values.a"), 1.2, 1e-9);
	ck_assert_uint_eq(json_object_size(json_object_get(json_object_get(
		json_object_get(j, "records"), "input"), "channels")), 1);	/* only a */
	json_decref(j);
	/* --t-start keeps t >= 1 s: 2000 samples */
	snprintf(args, sizeof args, "--input '%s' --fb 40 --t-start 1 --out '%s/ts'",
		 tpath("n.csv"), tmp);
	ck_assert_msg(run(args) == 0, "emaref spectrum failed: %s", out);
	snprintf(args, sizeof args, "%s/ts", tmp);
	j = load_json(args);
	ck_assert_abs(jnum(j, "records.input.samples"), 2000, 0);
	ck_assert_abs(jnum(j, "records.input.t_first_s"), 1.0, 1e-12);
	ck_assert_abs(jnum(j, "records.input.channels.a.harmonics.0.amplitude"), 1.0, 1e-12);
	json_decref(j);
	/* no time column: --rate */
	write_record(tpath("r.csv"), 2000, 4000, 40, an, 0, 0, 1);
	snprintf(args, sizeof args, "--input '%s' --rate 2000 --fb 40 --out '%s/r'",
		 tpath("r.csv"), tmp);
	ck_assert_msg(run(args) == 0, "emaref spectrum failed: %s", out);
	snprintf(args, sizeof args, "%s/r", tmp);
	j = load_json(args);
	ck_assert_str_eq(jstr(j, "records.input.rate_source"), "--rate");
	ck_assert_abs(jnum(j, "records.input.channels.a.harmonics.1.amplitude"), 0.5, 1e-12);
	json_decref(j);
	snprintf(args, sizeof args, "--input '%s' --fb 40", tpath("r.csv"));
	ck_assert_int_eq(run(args), 2);
	ck_assert_ptr_nonnull(strstr(out, "state the sample rate"));
}
END_TEST

/* ---- CWRU ---- */

static const char *cwru(const char *file)
{
	static char p[2][1024];
	static int k;

	k = !k;
	snprintf(p[k], sizeof p[k], "%s/experimental_data/records/cwru/%s", ema_test_src(),
		 file);
	if (access(p[k], R_OK) != 0) {
		fprintf(stderr, "CWRU record absent: %s is not readable.  This test FAILS by "
			"design when the record is missing (EMAREF_SRC: the source tree).\n",
			p[k]);
		ck_abort_msg("CWRU record absent: %s", p[k]);
	}
	return p[k];
}

/* Envelope band 1000:5000 Hz: above the shaft harmonics and rig lines
 * (< 1 kHz) that would otherwise modulate the envelope, below the
 * 5.5 kHz anti-alias low-pass of the decimated healthy baseline, and
 * around the structural resonances the outer-race impacts excite; the
 * same band for every record, so healthy and faulty are analysed alike.
 * (The CWRU README used the full band; the line is as clear either way.) */
#define CWRU_OPTS "--window hann --envelope 1000:5000 --harmonics 3"

START_TEST(test_cwru_faulty)
{
	const double f_r = 1796.0 / 60, bpfo = 3.5848 * f_r;
	char args[4096];
	json_t *j;
	double fb;
	int h;

	snprintf(args, sizeof args, "--input '%s' --fb-search 95:120 " CWRU_OPTS " --out '%s/or'",
		 cwru("cwru_12k_de_or007_6_0hp.csv"), tmp);
	ck_assert_msg(run(args) == 0, "emaref spectrum failed: %s", out);
	printf("%s", out);
	snprintf(args, sizeof args, "%s/or", tmp);
	j = load_json(args);
	fb = jnum(j, "records.input.f_b_hz");
	ck_assert_abs(fb, 107.64, 1.0);		/* the measured line (README) */
	ck_assert_abs(fb, bpfo, 1.0);		/* 3.5848 f_r = 107.31 Hz */
	for (h = 0; h < 3; h++) {
		char key[256];
		double r;
		snprintf(key, sizeof key,
			 "records.input.channels.de_accel.harmonics.%d.background_ratio", h);
		r = jnum(j, key);
		ck_assert_msg(r > BG_THRESHOLD,
			      "outer-race harmonic %d: background ratio %.6g <= %g", h + 1, r,
			      BG_THRESHOLD);
		snprintf(key, sizeof key, "records.input.channels.de_accel.harmonics.%d.peak_bin_hz", h);
		ck_assert_abs(jnum(j, key), (h + 1) * fb, 2.0);
	}
	json_decref(j);
}
END_TEST

START_TEST(test_cwru_healthy)
{
	/* at the faulty record's line (given), both healthy records (12 kHz
	 * decimated, 48 kHz as stored) show no line at h = 1..3, and the
	 * search band 100:115 around BPFO (excluding the 4 f_r = 119.7 Hz
	 * shaft harmonic) finds nothing above the threshold either */
	static const char *files[2] = { "cwru_12k_de_normal_0hp_decimated.csv",
					"cwru_48k_de_normal_0hp.csv" };
	static const char *fbopt[2] = { "--fb 107.64", "--fb-search 100:115" };
	char args[4096];
	int f, m, h;

	for (f = 0; f < 2; f++)
		for (m = 0; m < 2; m++) {
			json_t *j;
			snprintf(args, sizeof args, "--input '%s' %s " CWRU_OPTS " --out '%s/h%d%d'",
				 cwru(files[f]), fbopt[m], tmp, f, m);
			ck_assert_msg(run(args) == 0, "emaref spectrum failed: %s", out);
			printf("%s", out);
			snprintf(args, sizeof args, "%s/h%d%d", tmp, f, m);
			j = load_json(args);
			for (h = 0; h < 3; h++) {
				char key[256];
				double r;
				snprintf(key, sizeof key,
					 "records.input.channels.de_accel.harmonics.%d.background_ratio", h);
				r = jnum(j, key);
				ck_assert_msg(r < BG_THRESHOLD,
					      "%s (%s): harmonic %d background ratio %.6g >= %g",
					      files[f], fbopt[m], h + 1, r, BG_THRESHOLD);
			}
			json_decref(j);
		}
}
END_TEST

Suite *make_suite(void)
{
	Suite *s = suite_create("spectrum_cli");
	TCase *tc;

	tc = ema_tcase(s, "usage", 1, 60);
	tcase_add_checked_fixture(tc, setup, teardown);
	tcase_add_test(tc, test_help_and_usage);
	tcase_add_test(tc, test_csv_errors);
	tc = ema_tcase(s, "synthetic", 1, 60);
	tcase_add_checked_fixture(tc, setup, teardown);
	tcase_add_test(tc, test_search_synthetic);
	tcase_add_test(tc, test_fc_two_rates);
	tc = ema_tcase(s, "cwru", 0, 120);
	tcase_add_checked_fixture(tc, setup, teardown);
	tcase_add_test(tc, test_cwru_faulty);
	tcase_add_test(tc, test_cwru_healthy);
	return s;
}

EMA_TEST_MAIN()
