/* test_spectrum_records.c - measured records as users have them (issue 15,
 * defects 1-9 and 14, the record reader's part of 16), the figures and
 * outputs of `emaref spectrum`, zero padding, and measured spectra as
 * input.  One named test per defect; each failed on the code before the
 * fix (run with EMAREF_BIN pointing at the older binary) and passes now.
 *
 * Synthetic records: "t,a,b" at fs = 2560 Hz, a = sum_h A_h sin(2 pi h f_b
 * t + h) (+ seeded Gaussian noise), b = -a/2.  Tolerances are stated where
 * used.  The CWRU case reads experimental_data/records/cwru/ and FAILS with
 * a message saying so when the record is unreadable.
 */
#include "ema_test.h"
#include "ema_error.h"
#include "ema_record.h"
#include "ema_spectrum.h"

#include <string.h>
#include <unistd.h>

#include <gsl/gsl_math.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <jansson.h>

#define OUTSZ 65536

static char *tmp;
static char out[OUTSZ];

static void setup(void) { tmp = ema_test_tmpdir(); ck_assert_ptr_nonnull(tmp); }
static void teardown(void) { ema_test_rmdir(tmp); tmp = NULL; }

static int run(const char *args)
{
	return ema_test_sub("spectrum", args, out, sizeof out);
}

static const char *tpath(const char *name) { return ema_test_path(tmp, name); }

/* The record above; tfmt prints the time (NULL: no time column), extra
 * adds a constant column "z" = 0. */
static void write_rec(const char *path, double fs, size_t n, double fb,
		      const double amp[3], double noise, const char *tfmt,
		      int zero_col, unsigned long seed)
{
	FILE *f = fopen(path, "w");
	gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
	size_t j;
	int h;

	ck_assert_ptr_nonnull(f);
	gsl_rng_set(r, seed);
	fprintf(f, "%sa,b%s\n", tfmt ? "t," : "", zero_col ? ",z" : "");
	for (j = 0; j < n; j++) {
		double t = (double)j / fs, a = 0;
		for (h = 1; h <= 3; h++)
			a += amp[h - 1] * sin(2 * M_PI * h * fb * t + h);
		a += noise > 0 ? gsl_ran_gaussian(r, noise) : 0;
		if (tfmt) {
			fprintf(f, tfmt, t);
			fputc(',', f);
		}
		fprintf(f, "%.17g,%.17g%s\n", a, -0.5 * a, zero_col ? ",0" : "");
	}
	gsl_rng_free(r);
	fclose(f);
}

static const double AMP[3] = { 1.0, 0.5, 0.25 };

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

static json_t *jget(json_t *root, const char *path)
{
	char buf[256], *tok, *save;
	json_t *v = root;

	snprintf(buf, sizeof buf, "%s", path);
	for (tok = strtok_r(buf, ".", &save); tok; tok = strtok_r(NULL, ".", &save)) {
		v = json_is_array(v) ? json_array_get(v, (size_t)atoi(tok))
				     : json_object_get(v, tok);
		ck_assert_msg(v != NULL, "JSON has no %s (at '%s')", path, tok);
	}
	return v;
}

static double jnum(json_t *root, const char *path)
{
	json_t *v = jget(root, path);

	ck_assert_msg(json_is_number(v), "JSON %s is not a number", path);
	return json_number_value(v);
}

static int has(const char *needle)
{
	return strstr(out, needle) != NULL;
}

#define EXPECT(cond) ck_assert_msg((cond), "%s; output:\n%s", #cond, out)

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

/* ---- defect 1: rounded time stamps ---- */

START_TEST(test_d1_rounded_time_stamps)
{
	char args[4096];
	json_t *j;

	/* 6 decimals at 2560 Hz: up to 5e-7 s = 0.0013 sample intervals */
	write_rec(tpath("t6.csv"), 2560, 10240, 41.37, AMP, 0.05, "%.6f", 0, 3);
	snprintf(args, sizeof args, "--input '%s' --fb-search 30:50 --window hann "
		 "--out '%s/t6'", tpath("t6.csv"), tmp);
	EXPECT(run(args) == 0);
	EXPECT(has("least-squares fit"));
	snprintf(args, sizeof args, "%s/t6", tmp);
	j = load_json(args);
	/* the fitted rate within the rounding over the span: 5e-7 s / 4 s */
	ck_assert_rel(jnum(j, "records.input.rate_hz"), 2560, 1e-6);
	ck_assert_abs(jnum(j, "records.input.f_b_hz"), 41.37, 0.05);
	json_decref(j);
	/* float32 stamps printed to 9 digits */
	{
		FILE *f = fopen(tpath("f32.csv"), "w");
		size_t i;
		ck_assert_ptr_nonnull(f);
		fputs("t,a\n", f);
		for (i = 0; i < 40960; i++) {
			double t = (double)i / 2560;
			fprintf(f, "%.9g,%.17g\n", (double)(float)t,
				sin(2 * M_PI * 40 * t));
		}
		fclose(f);
	}
	snprintf(args, sizeof args, "--input '%s' --fb 40 --rate 2560",
		 tpath("f32.csv"));
	EXPECT(run(args) == 0);
	/* still rejected: jitter of 0.05 sample intervals in exact stamps */
	{
		FILE *f = fopen(tpath("jit.csv"), "w");
		size_t i;
		ck_assert_ptr_nonnull(f);
		fputs("t,a\n", f);
		for (i = 0; i < 1000; i++)
			fprintf(f, "%.17g,%.17g\n", (i + (i == 500 ? 0.05 : 0)) / 1000.0,
				sin(0.3 * (double)i));
		fclose(f);
	}
	snprintf(args, sizeof args, "--input '%s' --fb 40", tpath("jit.csv"));
	EXPECT(run(args) == 2);
	EXPECT(has("jit.csv:502"));
}
END_TEST

START_TEST(test_d1_cwru_six_decimals)
{
	/* the reproducer: CWRU OR time written with 6 decimals gives
	 * the same line as the full-precision file (within 1e-6 Hz) */
	char args[4096], cmd[8192];
	double f6, ff;
	json_t *j;

	snprintf(cmd, sizeof cmd, "awk -F, 'NR==1{print;next}{printf \"%%.6f,%%s\\n\",$1,$2}' "
		 "'%s' > '%s'", cwru("cwru_12k_de_or007_6_0hp.csv"), tpath("t6.csv"));
	ck_assert_int_eq(system(cmd), 0);
	snprintf(args, sizeof args, "--input '%s' --fb-search 95:120 --out '%s/a'",
		 tpath("t6.csv"), tmp);
	EXPECT(run(args) == 0);
	snprintf(args, sizeof args, "--input '%s' --fb-search 95:120 --out '%s/b'",
		 cwru("cwru_12k_de_or007_6_0hp.csv"), tmp);
	EXPECT(run(args) == 0);
	snprintf(args, sizeof args, "%s/a", tmp);
	j = load_json(args);
	f6 = jnum(j, "records.input.f_b_hz");
	json_decref(j);
	snprintf(args, sizeof args, "%s/b", tmp);
	j = load_json(args);
	ff = jnum(j, "records.input.f_b_hz");
	json_decref(j);
	ck_assert_abs(f6, ff, 1e-6);
}
END_TEST

/* ---- defect 2: dead channel ---- */

START_TEST(test_d2_dead_channel)
{
	char args[4096];
	json_t *j;
	FILE *f;
	size_t i;

	f = fopen(tpath("dead1.csv"), "w");
	ck_assert_ptr_nonnull(f);
	fputs("t,a\n", f);
	for (i = 0; i < 2000; i++)
		fprintf(f, "%.17g,0\n", i / 1000.0);
	fclose(f);
	snprintf(args, sizeof args, "--input '%s' --fb-search 30:50", tpath("dead1.csv"));
	EXPECT(run(args) == 2);
	EXPECT(has("constant"));
	EXPECT(!has("inf"));
	/* with another channel: a named warning in stdout and the JSON, null
	 * values, never inf */
	write_rec(tpath("dead2.csv"), 2560, 10240, 41.37, AMP, 0.05, "%.17g", 1, 5);
	snprintf(args, sizeof args, "--input '%s' --fb-search 30:50 --window hann "
		 "--out '%s/d'", tpath("dead2.csv"), tmp);
	EXPECT(run(args) == 0);
	EXPECT(has("warning: input record: channel 'z' is constant"));
	EXPECT(!has("inf"));
	snprintf(args, sizeof args, "%s/d", tmp);
	j = load_json(args);
	ck_assert(json_is_true(jget(j, "records.input.channels.z.dead")));
	ck_assert(json_is_null(jget(j, "records.input.channels.z.harmonics.0.background_ratio")));
	ck_assert(json_is_null(jget(j, "records.input.channels.z.harmonics.0.amplitude")));
	ck_assert(strstr(json_string_value(jget(j, "warnings.0")), "'z'") != NULL);
	json_decref(j);
	/* f_b searched on the dead channel: an error */
	snprintf(args, sizeof args, "--input '%s' --fb-search 30:50 --fb-channel z",
		 tpath("dead2.csv"));
	EXPECT(run(args) == 2);
	EXPECT(has("'z'"));
}
END_TEST

/* ---- defect 3: maximum on the edge of the search band ---- */

START_TEST(test_d3_fb_at_band_edge)
{
	char args[4096];
	json_t *j;

	write_rec(tpath("e.csv"), 2560, 10240, 41.37, AMP, 0.01, "%.17g", 0, 7);
	/* 30:40.5 holds only the rising flank of the 41.37 Hz line */
	snprintf(args, sizeof args, "--input '%s' --fb-search 30:40.5 --window hann "
		 "--out '%s/e'", tpath("e.csv"), tmp);
	EXPECT(run(args) == 0);
	EXPECT(has("warning: f_b = "));
	EXPECT(has("upper edge of --fb-search 30:40.5 Hz"));
	EXPECT(has("widen"));
	snprintf(args, sizeof args, "%s/e", tmp);
	j = load_json(args);
	ck_assert_str_eq(json_string_value(jget(j, "records.input.f_b_at_band_edge")), "upper");
	ck_assert(strstr(json_string_value(jget(j, "warnings.0")), "edge") != NULL);
	json_decref(j);
	/* a line inside the band: no warning */
	snprintf(args, sizeof args, "--input '%s' --fb-search 30:50 --window hann",
		 tpath("e.csv"));
	EXPECT(run(args) == 0);
	EXPECT(!has("warning"));
}
END_TEST

/* ---- defect 4: the line of a gap ---- */

START_TEST(test_d4_gap_named_at_its_line)
{
	char args[4096], cmd[8192];

	write_rec(tpath("full.csv"), 2560, 10240, 41.37, AMP, 0.05, "%.17g", 0, 9);
	snprintf(cmd, sizeof cmd, "awk 'NR!=6000' '%s' > '%s'", tpath("full.csv"),
		 tpath("gap.csv"));
	ck_assert_int_eq(system(cmd), 0);
	snprintf(args, sizeof args, "--input '%s' --fb 41.37", tpath("gap.csv"));
	EXPECT(run(args) == 2);
	/* line 6000 of the new file follows line 5999 after two intervals */
	EXPECT(has("gap.csv:6000: time"));
	EXPECT(has("after 2 sample intervals"));
}
END_TEST

/* ---- defect 5: huge values ---- */

START_TEST(test_d5_huge_values)
{
	char args[4096], cmd[8192];
	const char *big[3] = { "1e306", "1e150", "2e6" };
	int k;

	write_rec(tpath("ok.csv"), 2560, 10240, 41.37, AMP, 0.05, "%.17g", 0, 11);
	for (k = 0; k < 3; k++) {
		snprintf(cmd, sizeof cmd, "awk -F, 'NR==500{print $1\",%s,0\";next}{print}' "
			 "'%s' > '%s'", big[k], tpath("ok.csv"), tpath("big.csv"));
		ck_assert_int_eq(system(cmd), 0);
		snprintf(args, sizeof args, "--input '%s' --fb-search 30:50", tpath("big.csv"));
		EXPECT(run(args) == 2);
		EXPECT(has("big.csv:500: column 2 ('a')"));
		EXPECT(has("--max-abs"));
	}
	/* the rule is overridable: 2e6 passes with --max-abs 1e7 */
	snprintf(args, sizeof args, "--input '%s' --fb-search 30:50 --max-abs 1e7",
		 tpath("big.csv"));
	EXPECT(run(args) == 0);
	snprintf(args, sizeof args, "--input '%s' --fb 40 --max-abs 1e300", tpath("big.csv"));
	EXPECT(run(args) == 2);
}
END_TEST

/* ---- defect 6: no header, BOM ---- */

START_TEST(test_d6_headerless_and_bom)
{
	char args[4096], cmd[8192];
	json_t *j;

	write_rec(tpath("h.csv"), 2560, 10240, 41.37, AMP, 0.05, "%.17g", 0, 13);
	snprintf(cmd, sizeof cmd, "tail -n +2 '%s' > '%s'", tpath("h.csv"), tpath("nh.csv"));
	ck_assert_int_eq(system(cmd), 0);
	/* without --rate: says what it found */
	snprintf(args, sizeof args, "--input '%s' --fb 41.37", tpath("nh.csv"));
	EXPECT(run(args) == 2);
	EXPECT(has("nh.csv:1: the first row holds numbers, not column names"));
	/* with --rate: line 1 is data, column 1 the time; every sample kept */
	snprintf(args, sizeof args, "--input '%s' --rate 2560 --fb-search 30:50 "
		 "--window hann --out '%s/nh'", tpath("nh.csv"), tmp);
	EXPECT(run(args) == 0);
	EXPECT(has("no header row"));
	snprintf(args, sizeof args, "%s/nh", tmp);
	j = load_json(args);
	ck_assert_abs(jnum(j, "records.input.samples"), 10240, 0);
	ck_assert(json_is_true(jget(j, "records.input.headerless")));
	ck_assert_abs(jnum(j, "records.input.f_b_hz"), 41.37, 0.05);
	ck_assert_abs(jnum(j, "records.input.channels.col2.harmonics.0.amplitude"),
		      jnum(j, "records.input.channels.col2.harmonics.0.amplitude"), 0);
	json_decref(j);
	/* a UTF-8 BOM before the header */
	snprintf(cmd, sizeof cmd, "printf '\\357\\273\\277' > '%s' && cat '%s' >> '%s'",
		 tpath("bom.csv"), tpath("h.csv"), tpath("bom.csv"));
	ck_assert_int_eq(system(cmd), 0);
	snprintf(args, sizeof args, "--input '%s' --fb-search 30:50", tpath("bom.csv"));
	EXPECT(run(args) == 0);
	EXPECT(has("byte-order mark was removed"));
	EXPECT(has("(time column)"));
}
END_TEST

/* ---- defect 7: FC at one frequency, one band ---- */

START_TEST(test_d7_fc_one_fb_and_band)
{
	static const double af[3] = { 0.8, 0.3, 0.4 };
	char args[4096];
	json_t *j;
	double fbn, fbf;

	/* normal: noise only (its own search would land on a noise bin) */
	write_rec(tpath("n.csv"), 2560, 10240, 41.37, (const double[3]){ 0, 0, 0 },
		  0.05, "%.17g", 0, 15);
	write_rec(tpath("f.csv"), 2560, 10240, 41.37, af, 0.05, "%.17g", 0, 16);
	snprintf(args, sizeof args, "--input '%s' --faulty '%s' --fb-search 30:50 "
		 "--window hann --channels a --out '%s/fc'", tpath("n.csv"),
		 tpath("f.csv"), tmp);
	EXPECT(run(args) == 0);
	snprintf(args, sizeof args, "%s/fc", tmp);
	j = load_json(args);
	fbn = jnum(j, "records.input.f_b_hz");
	fbf = jnum(j, "records.faulty.f_b_hz");
	ck_assert_abs(fbf, 41.37, 0.05);
	ck_assert_abs(fbn, fbf, 0);		/* one f_b for both */
	ck_assert_abs(jnum(j, "records.input.channels.a.harmonics.0.target_hz"), fbf, 0);
	ck_assert_abs(jnum(j, "fc.f_b_hz"), fbf, 0);
	json_decref(j);
	/* an envelope band above one record's Nyquist only: refused */
	write_rec(tpath("f2.csv"), 5120, 20480, 41.37, af, 0.05, "%.17g", 0, 17);
	snprintf(args, sizeof args, "--input '%s' --faulty '%s' --fb-search 30:50 "
		 "--envelope 200:2000", tpath("n.csv"), tpath("f2.csv"));
	EXPECT(run(args) == 2);
	EXPECT(has("FC must compare the same band"));
	/* one record alone: capped, loudly */
	snprintf(args, sizeof args, "--input '%s' --fb-search 30:50 --envelope 200:2000",
		 tpath("f.csv"));
	EXPECT(run(args) == 0);
	EXPECT(has("warning: input record: the envelope band's upper edge 2000 Hz"));
}
END_TEST

/* ---- defect 8: bounded input ---- */

START_TEST(test_d8_input_bounded)
{
	char args[4096], cmd[8192];

	EXPECT(run("--input /dev/zero --fb 40") == 2);
	EXPECT(has("NUL byte"));
	snprintf(cmd, sizeof cmd, "yes 1,2 | head -c 3000000 > '%s'", tpath("yes.csv"));
	ck_assert_int_eq(system(cmd), 0);
	snprintf(args, sizeof args, "--input '%s' --rate 1000 --fb 40 --max-input-mb 1",
		 tpath("yes.csv"));
	EXPECT(run(args) == 2);
	EXPECT(has("larger than the input limit of 1048576 bytes"));
	EXPECT(run("--input /dev/zero --fb 40 --max-input-mb 0") == 2);
}
END_TEST

/* ---- defect 9: refined f_b and the raw bin, both labelled ---- */

START_TEST(test_d9_fb_bin_and_refined)
{
	char args[4096];
	json_t *j;
	double fb, bin;

	write_rec(tpath("p.csv"), 2560, 10240, 41.37, AMP, 0.01, "%.17g", 0, 19);
	snprintf(args, sizeof args, "--input '%s' --fb-search 30:50 --window hann "
		 "--out '%s/p'", tpath("p.csv"), tmp);
	EXPECT(run(args) == 0);
	EXPECT(has("peak bin 41.25"));
	EXPECT(has("h*f_b_Hz"));
	EXPECT(has("peak_bin_Hz"));
	snprintf(args, sizeof args, "%s/p", tmp);
	j = load_json(args);
	fb = jnum(j, "records.input.f_b_hz");
	bin = jnum(j, "records.input.f_b_bin_hz");
	ck_assert_abs(bin, 41.25, 1e-12);	/* df = 0.25 Hz */
	ck_assert_abs(fb, 41.37, 0.05);		/* refined */
	ck_assert_abs(jnum(j, "records.input.channels.a.harmonics.0.peak_bin_hz"), 41.25, 1e-12);
	ck_assert_abs(jnum(j, "records.input.channels.a.harmonics.0.target_hz"), fb, 0);
	json_decref(j);
}
END_TEST

/* ---- defect 14: the record's own rate, float-to-size_t casts ---- */

START_TEST(test_d14_rate_span_and_casts)
{
	char args[4096];
	FILE *f = fopen(tpath("tiny.csv"), "w");

	ck_assert_ptr_nonnull(f);
	fputs("t,a\n0,1\n5e-324,2\n1e-323,3\n", f);
	fclose(f);
	snprintf(args, sizeof args, "--input '%s' --fb 1", tpath("tiny.csv"));
	EXPECT(run(args) == 2);
	EXPECT(has("beyond the plausible"));
	f = fopen(tpath("span.csv"), "w");
	ck_assert_ptr_nonnull(f);
	fputs("t,a\n-1e308,1\n0,2\n1e308,3\n", f);
	fclose(f);
	snprintf(args, sizeof args, "--input '%s' --fb 1", tpath("span.csv"));
	EXPECT(run(args) == 2);
	EXPECT(has("overflows"));
	write_rec(tpath("r.csv"), 2560, 10240, 41.37, AMP, 0.05, "%.17g", 0, 21);
	snprintf(args, sizeof args, "--input '%s' --fb 40 --t-start 1e300", tpath("r.csv"));
	EXPECT(run(args) == 2);
	EXPECT(has("outside the record"));
	snprintf(args, sizeof args, "--input '%s' --fb 1e300", tpath("r.csv"));
	EXPECT(run(args) == 2);
	EXPECT(has("beyond the spectrum's last point"));
	snprintf(args, sizeof args, "--input '%s' --fb 40 --t-end -1e300 --t-start -2e300",
		 tpath("r.csv"));
	EXPECT(run(args) == 2);
}
END_TEST

/* ---- defect 16 (record reader): BOM in the first name, '#' lines ---- */

START_TEST(test_d16_reader_bom_and_comments)
{
	static const char text[] =
		"\xEF\xBB\xBF# unit: g\n# amplitude: peak\nt,a\n# a comment row\n"
		"0,1\n0.001,2\n#\n0.002,3\n";
	ema_record *r;

	ck_assert_int_eq(ema_record_read_buffer(text, sizeof text - 1, "mem.csv",
						NULL, &r), 0);
	ck_assert_int_eq(r->has_time, 1);		/* "t" found after the BOM */
	ck_assert_int_eq(r->bom, 1);
	ck_assert_uint_eq(r->n, 3);
	ck_assert_str_eq(r->names[0], "a");
	ck_assert_abs(ema_record_channel(r, 0)[2], 3, 0);
	ck_assert_str_eq(ema_record_meta(r, "unit"), "g");
	ck_assert_str_eq(ema_record_meta(r, "AMPLITUDE"), "peak");
	ema_record_free(r);
	/* a NUL byte inside a buffer is an error naming the line */
	ck_assert_int_eq(ema_record_read_buffer("t,a\n0,1\n0.1,\0\n", 15, "nul.csv",
						NULL, &r), EMA_EINPUT);
	ck_assert_ptr_nonnull(strstr(ema_error_message(), "nul.csv:3"));
	ck_assert_ptr_null(r);
}
END_TEST

/* ---- figures, the spectrum.csv header, zero padding ---- */

START_TEST(test_figures_and_csv_header)
{
	static const char *files[] = { "envelope.gp", "envelope.dat", "envelope.svg",
				       "amplitude.gp", "amplitude.dat", "amplitude.svg",
				       "spectrum.csv", "spectrum_faulty.csv",
				       "spectrum.json" };
	char args[4096], p[1024];
	char *txt;
	size_t k;

	write_rec(tpath("n.csv"), 2560, 10240, 41.37, (const double[3]){ 0.1, 0.1, 0.1 },
		  0.05, "%.17g", 0, 23);
	write_rec(tpath("f.csv"), 2560, 10240, 41.37, AMP, 0.05, "%.17g", 0, 24);
	snprintf(args, sizeof args, "--input '%s' --faulty '%s' --fb-search 30:50 "
		 "--window hann --envelope 10:1000 --out '%s/fig'", tpath("n.csv"),
		 tpath("f.csv"), tmp);
	EXPECT(run(args) == 0);
	for (k = 0; k < sizeof files / sizeof *files; k++) {
		snprintf(p, sizeof p, "%s/fig/%s", tmp, files[k]);
		ck_assert_msg(access(p, R_OK) == 0, "%s missing; output: %s", p, out);
	}
	snprintf(p, sizeof p, "%s/fig/envelope.gp", tmp);
	txt = ema_test_slurp(p);
	ck_assert_ptr_nonnull(txt);
	/* h f_b marked, labelled with N and F amplitudes and ratios */
	ck_assert_ptr_nonnull(strstr(txt, "1f_b N "));
	ck_assert_ptr_nonnull(strstr(txt, " F "));
	ck_assert_ptr_nonnull(strstr(txt, "normal (N)"));
	ck_assert_ptr_nonnull(strstr(txt, "faulty (F)"));
	free(txt);
	snprintf(p, sizeof p, "%s/fig/envelope.svg", tmp);
	txt = ema_test_slurp(p);
	ck_assert_ptr_nonnull(txt);
	ck_assert_ptr_nonnull(strstr(txt, "</svg>"));
	free(txt);
	snprintf(p, sizeof p, "%s/fig/spectrum.csv", tmp);
	txt = ema_test_slurp(p);
	ck_assert_ptr_nonnull(txt);
	ck_assert_ptr_nonnull(strstr(txt, "# kind: envelope spectrum (band-pass 10:1000 Hz"));
	ck_assert_ptr_nonnull(strstr(txt, "# window: hann\n"));
	ck_assert_ptr_nonnull(strstr(txt, "# resolution_hz: 0.25 "));
	ck_assert_ptr_nonnull(strstr(txt, "# band_hz: 0:1280\n"));
	ck_assert_ptr_nonnull(strstr(txt, "# amplitude: one-sided peak\n"));
	free(txt);
	/* the plain amplitude spectrum says so */
	snprintf(args, sizeof args, "--input '%s' --fb 41.37 --out '%s/plain'",
		 tpath("f.csv"), tmp);
	EXPECT(run(args) == 0);
	snprintf(p, sizeof p, "%s/plain/spectrum.csv", tmp);
	txt = ema_test_slurp(p);
	ck_assert_ptr_nonnull(txt);
	ck_assert_ptr_nonnull(strstr(txt, "# kind: amplitude spectrum\n# window: rect\n"));
	free(txt);
	snprintf(p, sizeof p, "%s/plain/amplitude.svg", tmp);
	ck_assert_int_eq(access(p, R_OK), 0);
}
END_TEST

START_TEST(test_zero_pad_reads_between_bins)
{
	/* a tone of amplitude 1 exactly half-way between two bins (df = 0.25
	 * Hz, f = 40.125 Hz), Hann: unpadded the peak reads 8 / (3 pi) =
	 * 0.8488 (the Hann scalloping loss, 15.1 %); padded x8 the tone falls
	 * on a padded bin and reads 1 up to the leakage of its negative-
	 * frequency twin (measured 1.000000; asserted within 1e-4) */
	char args[4096];
	json_t *j;
	FILE *f = fopen(tpath("mid.csv"), "w");
	size_t i;
	double p1, p8;

	ck_assert_ptr_nonnull(f);
	fputs("t,a\n", f);
	for (i = 0; i < 10240; i++)
		fprintf(f, "%.17g,%.17g\n", i / 2560.0, sin(2 * M_PI * 40.125 * i / 2560.0));
	fclose(f);
	snprintf(args, sizeof args, "--input '%s' --fb 40.125 --harmonics 1 --window hann "
		 "--delta 0.5 --out '%s/z1'", tpath("mid.csv"), tmp);
	EXPECT(run(args) == 0);
	snprintf(args, sizeof args, "--input '%s' --fb 40.125 --harmonics 1 --window hann "
		 "--delta 0.5 --zero-pad 8 --out '%s/z8'", tpath("mid.csv"), tmp);
	EXPECT(run(args) == 0);
	snprintf(args, sizeof args, "%s/z1", tmp);
	j = load_json(args);
	p1 = jnum(j, "records.input.channels.a.harmonics.0.amplitude");
	json_decref(j);
	snprintf(args, sizeof args, "%s/z8", tmp);
	j = load_json(args);
	p8 = jnum(j, "records.input.channels.a.harmonics.0.amplitude");
	ck_assert_abs(jnum(j, "records.input.bin_spacing_hz"), 0.25 / 8, 1e-12);
	ck_assert_abs(jnum(j, "records.input.resolution_hz"), 0.25, 1e-12);
	json_decref(j);
	ck_assert_abs(p1, 8 / (3 * M_PI), 2e-3);
	ck_assert_abs(p8, 1.0, 1e-4);
}
END_TEST

/* ---- measured spectra as input ---- */

START_TEST(test_spectrum_input_roundtrip)
{
	/* the spectrum written for a time record, read back as a measured
	 * spectrum: the same f_b, peak bins, amplitudes and ratios (exactly:
	 * %.17g round-trips), and FC against a second spectrum equal to the
	 * time-record FC */
	static const double af[3] = { 0.8, 0.3, 0.4 };
	char args[4096], key[256];
	json_t *a, *b;
	int h;

	write_rec(tpath("n.csv"), 2560, 10240, 41.37, AMP, 0.05, "%.17g", 0, 25);
	write_rec(tpath("f.csv"), 2560, 10240, 41.37, af, 0.05, "%.17g", 0, 26);
	snprintf(args, sizeof args, "--input '%s' --faulty '%s' --fb-search 30:50 "
		 "--window hann --figures no --out '%s/t'", tpath("n.csv"),
		 tpath("f.csv"), tmp);
	EXPECT(run(args) == 0);
	snprintf(args, sizeof args, "--input '%s/t/spectrum.csv' --faulty "
		 "'%s/t/spectrum_faulty.csv' --input-type spectrum --fb-search 30:50 "
		 "--out '%s/s'", tmp, tmp, tmp);
	EXPECT(run(args) == 0);
	snprintf(args, sizeof args, "%s/t", tmp);
	a = load_json(args);
	snprintf(args, sizeof args, "%s/s", tmp);
	b = load_json(args);
	ck_assert_abs(jnum(b, "records.faulty.f_b_hz"), jnum(a, "records.faulty.f_b_hz"), 0);
	ck_assert(json_is_true(jget(b, "records.input.uniform")));
	for (h = 0; h < 3; h++) {
		static const char *const fld[3] = { "amplitude", "peak_bin_hz",
						    "background_ratio" };
		int k;
		for (k = 0; k < 3; k++) {
			snprintf(key, sizeof key, "records.faulty.channels.b.harmonics.%d.%s",
				 h, fld[k]);
			ck_assert_abs(jnum(b, key), jnum(a, key), 0);
			snprintf(key, sizeof key, "records.input.channels.a.harmonics.%d.%s",
				 h, fld[k]);
			ck_assert_abs(jnum(b, key), jnum(a, key), 0);
		}
	}
	ck_assert_abs(jnum(b, "fc.values.a"), jnum(a, "fc.values.a"), 0);
	json_decref(a);
	json_decref(b);
}
END_TEST

START_TEST(test_spectrum_input_checks)
{
	char args[4096];
	FILE *f;
	json_t *j;
	int i;

	/* RMS, unit by option, non-uniform frequencies */
	f = fopen(tpath("rms.csv"), "w");
	ck_assert_ptr_nonnull(f);
	fputs("frequency,x\n", f);
	for (i = 0; i <= 400; i++) {
		double fr = i * 0.5 + (i > 200 ? 0.1 * (i - 200) / 200.0 : 0);
		fprintf(f, "%.17g,%.17g\n", fr, fabs(fr - 50) < 0.01 ? 2.0 :
			fabs(fr - 100) < 0.01 ? 1.0 : 0.01);
	}
	fclose(f);
	snprintf(args, sizeof args, "--input '%s' --input-type spectrum --fb 50 "
		 "--harmonics 2 --out '%s/rms'", tpath("rms.csv"), tmp);
	EXPECT(run(args) == 2);
	EXPECT(has("--amplitude peak|rms"));
	snprintf(args, sizeof args, "--input '%s' --input-type spectrum --fb 50 "
		 "--harmonics 2 --amplitude rms", tpath("rms.csv"));
	EXPECT(run(args) == 2);
	EXPECT(has("--unit"));
	snprintf(args, sizeof args, "--input '%s' --input-type spectrum --fb-search 40:60 "
		 "--harmonics 2 --amplitude rms --unit 'm/s^2' --out '%s/rms'",
		 tpath("rms.csv"), tmp);
	EXPECT(run(args) == 0);
	EXPECT(has("not uniformly spaced"));
	snprintf(args, sizeof args, "%s/rms", tmp);
	j = load_json(args);
	ck_assert_abs(jnum(j, "records.input.channels.x.harmonics.0.amplitude"), 2 * M_SQRT2, 1e-12);
	ck_assert_abs(jnum(j, "records.input.f_b_hz"), 50, 1e-12);
	ck_assert(json_is_false(jget(j, "records.input.uniform")));
	json_decref(j);
	/* not increasing */
	f = fopen(tpath("mono.csv"), "w");
	ck_assert_ptr_nonnull(f);
	fputs("# amplitude: peak\n# unit: g\nf_hz,x\n0,1\n1,2\n1,3\n", f);
	fclose(f);
	snprintf(args, sizeof args, "--input '%s' --input-type spectrum --fb 1",
		 tpath("mono.csv"));
	EXPECT(run(args) == 2);
	EXPECT(has("mono.csv:6"));
	EXPECT(has("does not increase"));
	/* spacing coarser than 2 delta */
	f = fopen(tpath("coarse.csv"), "w");
	ck_assert_ptr_nonnull(f);
	fputs("# amplitude: peak\n# unit: g\nf,x\n", f);
	for (i = 0; i < 100; i++)
		fprintf(f, "%d,1\n", 5 * i);
	fclose(f);
	snprintf(args, sizeof args, "--input '%s' --input-type spectrum --fb 50",
		 tpath("coarse.csv"));
	EXPECT(run(args) == 2);
	EXPECT(has("coarser than the peak window 2 delta = 4 Hz"));
	/* time-record options are refused for spectra */
	snprintf(args, sizeof args, "--input '%s' --input-type spectrum --fb 50 --window hann",
		 tpath("coarse.csv"));
	EXPECT(run(args) == 2);
}
END_TEST

/* ---- the pipeline's peak rule = ema_spec's on the uniform grid ---- */

START_TEST(test_peak_rule_matches_spec)
{
	double f[201], a[201], p1, f1, p2, f2, m1, m2, fb1, fb2, fbin, abin;
	int k, edge;

	for (k = 0; k <= 200; k++) {
		f[k] = (double)k * 0.25;
		a[k] = 1.0 / (1.0 + (f[k] - 20.1) * (f[k] - 20.1)) + 1e-3 * (k % 7);
	}
	ck_assert_int_eq(ema_spec_harmonic_peak(a, 201, 0.25, 20.1, 1.0, &p1, &f1), 0);
	ck_assert_int_eq(ema_spectrum_peak(f, a, 201, 20.1, 1.0, &p2, &f2), 0);
	ck_assert_abs(p2, p1, 0);
	ck_assert_abs(f2, f1, 0);
	ck_assert_int_eq(ema_spec_background(a, 201, 0.25, 20.1, 5, &m1), 0);
	ck_assert_int_eq(ema_spectrum_background(f, a, 201, 20.1, 5, &m2), 0);
	ck_assert_abs(m2, m1, 0);
	ck_assert_int_eq(ema_spec_find_peak(a, 201, 0.25, 10, 30, 1, &fb1, NULL), 0);
	ck_assert_int_eq(ema_spectrum_find(f, a, 201, 10, 30, 1, &fb2, &fbin, &abin,
					   &edge), 0);
	ck_assert_abs(fb2, fb1, 1e-12);
	ck_assert_int_eq(edge, 0);
	ck_assert_int_eq(ema_spectrum_find(f, a, 201, 10, 19, 1, &fb2, &fbin, &abin,
					   &edge), 0);
	ck_assert_int_eq(edge, 1);
	ck_assert_abs(fbin, 19, 0);
}
END_TEST

/* ---- the pipeline on records in memory (what simulate could use) ---- */

static char *record_text(double fs, size_t n, double fb, const double amp[3],
			 const char *names)
{
	size_t cap = 64 + n * 64, len = 0, j;
	char *t = malloc(cap);
	int h;

	ck_assert_ptr_nonnull(t);
	len += (size_t)snprintf(t, cap, "t,%s\n", names);
	for (j = 0; j < n; j++) {
		double x = (double)j / fs, a = 0;
		for (h = 1; h <= 3; h++)
			a += amp[h - 1] * sin(2 * M_PI * h * fb * x + h);
		len += (size_t)snprintf(t + len, cap - len, "%.17g,%.17g,%.17g\n",
					x, a, 0.5 * a);
	}
	return t;
}

START_TEST(test_pipeline_in_memory)
{
	static const double af[3] = { 0.8, 0.3, 0.4 };
	char *tn = record_text(1000, 2000, 40, AMP, "a,b");
	char *tf = record_text(1000, 2000, 40, af, "a,b");
	char *tx = record_text(1000, 2000, 40, af, "b,a");
	ema_spectrum_opts o;
	ema_spectrum_result *r1, *r2;
	ema_record *rn, *rf;
	FILE *f;
	int h;

	ema_spectrum_opts_init(&o);
	o.fb_given = 1;
	o.fb = 40;
	ck_assert_int_eq(ema_record_read_buffer(tn, strlen(tn), "n", NULL, &rn), 0);
	ck_assert_int_eq(ema_record_read_buffer(tf, strlen(tf), "f", NULL, &rf), 0);
	ck_assert_int_eq(ema_spectrum_run_records(&o, rn, rf, &r1), 0);
	/* the same through files */
	f = fopen(tpath("n.csv"), "w");
	fputs(tn, f);
	fclose(f);
	f = fopen(tpath("f.csv"), "w");
	fputs(tf, f);
	fclose(f);
	o.input = tpath("n.csv");
	o.faulty = tpath("f.csv");
	ck_assert_int_eq(ema_spectrum_run(&o, &r2), 0);
	for (h = 0; h < 3; h++) {
		ck_assert_abs(r1->rec[0].harm[h].amp, r2->rec[0].harm[h].amp, 0);
		ck_assert_abs(r1->rec[1].harm[h].amp, af[h], 1e-12);	/* on-bin, rect */
	}
	ck_assert_abs(r1->fc[0], r2->fc[0], 0);
	ck_assert_abs(r1->fc[0], 0.2 + 0.4 + 0.6, 1e-9);
	ema_spectrum_free(r1);
	ema_spectrum_free(r2);
	/* channels in another order: refused, both records freed */
	ck_assert_int_eq(ema_record_read_buffer(tn, strlen(tn), "n", NULL, &rn), 0);
	ck_assert_int_eq(ema_record_read_buffer(tx, strlen(tx), "x", NULL, &rf), 0);
	ck_assert_int_eq(ema_spectrum_run_records(&o, rn, rf, &r1), EMA_ECONFIG);
	ck_assert_ptr_null(r1);
	ck_assert_ptr_nonnull(strstr(ema_error_message(), "same channels"));
	free(tn);
	free(tf);
	free(tx);
}
END_TEST

Suite *make_suite(void)
{
	Suite *s = suite_create("spectrum_records");
	TCase *tc;

	tc = ema_tcase(s, "defects", 1, 120);
	tcase_add_checked_fixture(tc, setup, teardown);
	tcase_add_test(tc, test_d1_rounded_time_stamps);
	tcase_add_test(tc, test_d2_dead_channel);
	tcase_add_test(tc, test_d3_fb_at_band_edge);
	tcase_add_test(tc, test_d4_gap_named_at_its_line);
	tcase_add_test(tc, test_d5_huge_values);
	tcase_add_test(tc, test_d6_headerless_and_bom);
	tcase_add_test(tc, test_d7_fc_one_fb_and_band);
	tcase_add_test(tc, test_d8_input_bounded);
	tcase_add_test(tc, test_d9_fb_bin_and_refined);
	tcase_add_test(tc, test_d14_rate_span_and_casts);
	tcase_add_test(tc, test_d16_reader_bom_and_comments);
	tcase_add_test(tc, test_peak_rule_matches_spec);
	tcase_add_test(tc, test_pipeline_in_memory);
	tc = ema_tcase(s, "outputs", 0, 120);
	tcase_add_checked_fixture(tc, setup, teardown);
	tcase_add_test(tc, test_figures_and_csv_header);
	tcase_add_test(tc, test_zero_pad_reads_between_bins);
	tcase_add_test(tc, test_spectrum_input_roundtrip);
	tcase_add_test(tc, test_spectrum_input_checks);
	tc = ema_tcase(s, "cwru", 0, 120);
	tcase_add_checked_fixture(tc, setup, teardown);
	tcase_add_test(tc, test_d1_cwru_six_decimals);
	return s;
}

EMA_TEST_MAIN()
