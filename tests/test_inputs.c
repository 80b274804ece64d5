/* test_inputs.c - bad configuration and candidate files (issue 15).
 *
 * Layer 6 (error paths) and layer 7 (one regression per fixed defect):
 * every input of the "by hand" list gives EMA_ECONFIG / exit 2
 * with a message naming file, line, key and value (defect 12: inih's
 * 200-byte lines; 16: NUL bytes, a directory as --config, text after ']',
 * long config paths, duplicate JSON keys, one-row samples; and NaN, inf,
 * 1e400, hex floats, 1 MB values, repeated keys and sections, BOM, CRLF,
 * --set without '=').  Before the fixes each of these was accepted (exit
 * 0) or lost its line number.  Files are written to a temporary directory.
 */
#include "ema_test.h"

#include "ema_compare.h"
#include "ema_error.h"
#include "ema_params.h"

#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static char *tmp;

#define ck_assert_has(msg, sub) \
	ck_assert_msg(strstr((msg), (sub)) != NULL, "message \"%s\" lacks \"%s\"", \
		      (msg), (sub))

static const char *tpath(const char *name) { return ema_test_path(tmp, name); }

static void write_bytes(const char *name, const char *data, size_t n)
{
	FILE *f = fopen(tpath(name), "wb");
	ck_assert_ptr_nonnull(f);
	ck_assert_uint_eq(fwrite(data, 1, n, f), n);
	fclose(f);
}

static void write_text(const char *name, const char *text)
{
	write_bytes(name, text, strlen(text));
}

static void setup(void)
{
	tmp = ema_test_tmpdir();
	ck_assert_ptr_nonnull(tmp);
}

static void teardown(void)
{
	ema_test_rmdir(tmp);
	tmp = NULL;
}

/* Load name over the defaults: must fail with EMA_ECONFIG, leave p as it
 * was, and name each of the substrings. */
static void load_fails(const char *name, const char *s1, const char *s2,
		       const char *s3)
{
	ema_params p, before;
	int rc;

	ema_params_default(&p);
	before = p;
	ema_error_clear();
	rc = ema_params_load(&p, tpath(name));
	ck_assert_msg(rc == EMA_ECONFIG, "%s: status %d (%s), message \"%s\"", name, rc,
		      ema_strerror(rc), ema_error_message());
	ck_assert(memcmp(&p, &before, sizeof p) == 0);
	ck_assert_int_eq(ema_exit_code(rc), 2);
	if (s1)
		ck_assert_has(ema_error_message(), s1);
	if (s2)
		ck_assert_has(ema_error_message(), s2);
	if (s3)
		ck_assert_has(ema_error_message(), s3);
}

/* Defect 12: a comment of ~200 characters followed by a key on the same
 * line set the key (inih split the line at 199 characters), and every
 * later line number was off by one. */
START_TEST(test_long_comment_sets_no_key)
{
	char line[400];
	char text[1024];

	/* inih read "; " + 197 characters, then "ball_diameter = 0.004" as a
	 * line of its own: the key was set silently */
	memset(line, 'x', 197);
	line[197] = '\0';
	snprintf(text, sizeof text, "[geometry]\n; %sball_diameter = 0.004\n", line);
	write_text("long_comment.ini", text);
	load_fails("long_comment.ini", "long_comment.ini:2:", "220 characters",
		   "limit of 198");
	/* a line at the limit is read whole, and the next line number is right */
	memset(line, 'y', EMA_INI_MAX_LINE - 2);
	line[EMA_INI_MAX_LINE - 2] = '\0';
	snprintf(text, sizeof text, "[geometry]\n; %s\npitch_diameter = abc\n", line);
	write_text("at_limit.ini", text);
	load_fails("at_limit.ini", "at_limit.ini:3:", "pitch_diameter = abc", NULL);
}
END_TEST

/* By hand: a 1 MB value names file, line, key and the start of the value. */
START_TEST(test_megabyte_value)
{
	size_t n = 1000000;
	char *text = malloc(n + 64);

	ck_assert_ptr_nonnull(text);
	strcpy(text, "[spall]\nwidth = ");
	memset(text + strlen(text), '1', n);
	strcpy(text + 16 + n, "\n");
	write_text("mb.ini", text);
	free(text);
	load_fails("mb.ini", "mb.ini:2: width = 1111", "characters long", "inih");
}
END_TEST

static const struct {
	const char *name, *text;
	size_t len;		/* 0: strlen */
	const char *sub[3];
} bad[] = {
	{ "nan.ini", "[spall]\nwidth = nan\n", 0, { "nan.ini:2:", "width = nan", "NaN" } },
	{ "inf.ini", "[spall]\nwidth = inf\n", 0, { "inf.ini:2:", "width = inf", "finite" } },
	{ "minf.ini", "[spall]\nwidth = -inf\n", 0, { "minf.ini:2:", "width = -inf", "(0, inf)" } },
	{ "e400.ini", "[spall]\nwidth = 1e400\n", 0,
	  { "e400.ini:2:", "width = 1e400", "overflows a double" } },
	{ "e-400.ini", "[spall]\nwidth = 1e-400\n", 0,
	  { "e-400.ini:2:", "width = 1e-400", "smallest normal" } },
	{ "hex.ini", "[spall]\nwidth = 0x1p-10\n", 0,
	  { "hex.ini:2:", "width = 0x1p-10", "not a number" } },
	{ "hexint.ini", "[geometry]\nloaded_turns = 0x10\n", 0,
	  { "hexint.ini:2:", "loaded_turns = 0x10", "not a number" } },
	{ "dupkey.ini", "[spall]\nwidth = 0.001\nwidth = 0.002\n", 0,
	  { "dupkey.ini:3:", "width = 0.002", "already set on line 2" } },
	{ "dupsec.ini", "[spall]\nwidth = 0.001\n[geometry]\nloaded_turns = 4\n[spall]\nangle = 0\n", 0,
	  { "dupsec.ini:5:", "[spall]", "first on line 1" } },
	{ "bom.ini", "\xef\xbb\xbf[spall]\nwidth = 0.001\n", 0, { "bom.ini:1:", "byte-order mark", NULL } },
	{ "crlf.ini", "[spall]\r\nwidth = 0.001\r\n", 0, { "crlf.ini:1:", "carriage return", "CRLF" } },
	{ "crlf2.ini", "[spall]\nwidth = 0.001\r\n", 0,
	  { "crlf2.ini:2:", "width = 0.001", "carriage return" } },
	{ "nul.ini", "[spall]\nwidth = 0.001\0 junk\n", 27,
	  { "nul.ini:2:", "width = 0.001", "NUL byte at column 14" } },
	{ "after.ini", "[spall] junk\nwidth = 0.001\n", 0,
	  { "after.ini:1:", "[spall] junk", "after the ']'" } },
	{ "noclose.ini", "[spall\nwidth = 0.001\n", 0, { "noclose.ini:1:", "without ']'", NULL } },
	{ "indent.ini", "[spall]\nwidth = 0.001\n  angle = 1\n", 0,
	  { "indent.ini:3:", "angle = 1", "indented line" } },
};
#define NBAD (sizeof bad / sizeof bad[0])

START_TEST(test_bad_input)
{
	write_bytes(bad[_i].name, bad[_i].text, bad[_i].len ? bad[_i].len : strlen(bad[_i].text));
	load_fails(bad[_i].name, bad[_i].sub[0], bad[_i].sub[1], bad[_i].sub[2]);
}
END_TEST

/* A comment after a section header is allowed, and comments do not count
 * as settings. */
START_TEST(test_good_input_still_read)
{
	ema_params p;

	write_text("ok.ini", "; c\n[spall] ; the spall\nwidth = 0.0015 ; m\n# x = 1\n\n"
		   "[geometry]\nloaded_turns = 4\n");
	ema_params_default(&p);
	ck_assert_int_eq(ema_params_load(&p, tpath("ok.ini")), EMA_OK);
	ck_assert_rel(p.l_f, 0.0015, 0);
	ck_assert_rel(p.N_s, 4, 0);
}
END_TEST

/* Defect 16: a directory as --config was read as an empty file. */
START_TEST(test_directory_config)
{
	ema_params p;
	int rc;

	ema_params_default(&p);
	rc = ema_params_load(&p, tmp);
	ck_assert_int_eq(rc, EMA_ECONFIG);
	ck_assert_has(ema_error_message(), "is a directory");
}
END_TEST

/* Defect 16: a config path over 255 characters lost the ":line". */
START_TEST(test_long_config_path)
{
	char dir[1024], path[1100];
	ema_params p;
	int rc;

	snprintf(dir, sizeof dir, "%s/", tmp);
	for (int k = 0; k < 3; k++) {	/* three levels of 100 characters */
		size_t l = strlen(dir);
		memset(dir + l, 'd', 100);
		dir[l + 100] = '\0';
		ck_assert_int_eq(mkdir(dir, 0777), 0);
		strcat(dir, "/");
	}
	snprintf(path, sizeof path, "%sbad.ini", dir);
	ck_assert_uint_gt(strlen(path), 300);
	{
		FILE *f = fopen(path, "w");
		ck_assert_ptr_nonnull(f);
		fputs("[spall]\n\nwidth = -1\n", f);
		fclose(f);
	}
	ema_params_default(&p);
	rc = ema_params_load(&p, path);
	ck_assert_int_eq(rc, EMA_ECONFIG);
	ck_assert_has(ema_error_message(), "bad.ini:3: [spall] width = -1");
	ck_assert_has(ema_error_message(), path);
}
END_TEST

/* By hand, at the command line: --set without '=', a bad --config. */
START_TEST(test_cli_inputs)
{
	char cmd[8192], out[1 << 14];

	if (access(ema_test_bin(), X_OK) != 0)
		return;		/* the program is not built */
	snprintf(cmd, sizeof cmd, "%s params --set spall.width 2>&1", ema_test_bin());
	ck_assert_int_eq(ema_test_run(cmd, out, sizeof out), 2);
	ck_assert_has(out, "option '--set' needs section.key=value, got 'spall.width'");
	snprintf(cmd, sizeof cmd, "%s params --config '%s' 2>&1", ema_test_bin(), tmp);
	ck_assert_int_eq(ema_test_run(cmd, out, sizeof out), 2);
	ck_assert_has(out, "is a directory");
	/* every file of the by-hand list, through the program */
	for (size_t k = 0; k < NBAD; k++) {
		write_bytes(bad[k].name, bad[k].text,
			    bad[k].len ? bad[k].len : strlen(bad[k].text));
		snprintf(cmd, sizeof cmd, "%s params --config '%s' 2>&1", ema_test_bin(),
			 tpath(bad[k].name));
		ck_assert_msg(ema_test_run(cmd, out, sizeof out) == 2, "%s: not exit 2: %s",
			      bad[k].name, out);
		ck_assert_has(out, bad[k].sub[0]);
	}
	write_text("hex.ini", "[spall]\nwidth = 0x1p-10\n");
	snprintf(cmd, sizeof cmd, "%s simulate --config '%s' --out '%s/o' 2>&1",
		 ema_test_bin(), tpath("hex.ini"), tmp);
	ck_assert_int_eq(ema_test_run(cmd, out, sizeof out), 2);
	ck_assert_has(out, "hex.ini:2: [spall] width = 0x1p-10");
}
END_TEST

/* Defect 16: compare accepted duplicate JSON keys, a one-row samples
 * candidate and NUL bytes in a CSV row. */
START_TEST(test_compare_inputs)
{
	ema_cmp_opts o;
	ema_cmp_result *r = NULL;
	int rc;

	write_text("res.json", "{\"schema\": \"emaref-report/1\", \"fc\": {\"exact\": "
		   "{\"y_n\": 1.25, \"y_s\": 0.5}}}");
	ema_cmp_opts_default(&o);
	write_text("dup.json", "{\"y_n\": 1.25, \"y_n\": 9}");
	rc = ema_cmp_run(tpath("res.json"), tpath("dup.json"), &o, &r);
	ck_assert_int_eq(rc, EMA_EINPUT);
	ck_assert_ptr_null(r);
	ck_assert_has(ema_error_message(), "dup.json:1:");
	ck_assert_has(ema_error_message(), "duplicate");
	write_text("dupref.json", "{\"schema\": \"emaref-report/1\", \"fc\": {\"exact\": "
		   "{\"y_n\": 1.25, \"y_n\": 0.5}}}");
	write_text("fc.json", "{\"y_n\": 1.25}");
	rc = ema_cmp_run(tpath("dupref.json"), tpath("fc.json"), &o, &r);
	ck_assert_int_eq(rc, EMA_EINPUT);
	ck_assert_has(ema_error_message(), "duplicate");
	write_bytes("nul.csv", "channel,fc\ny_n,1.25\0junk\n", 25);
	rc = ema_cmp_run(tpath("res.json"), tpath("nul.csv"), &o, &r);
	ck_assert_int_eq(rc, EMA_EINPUT);
	ck_assert_has(ema_error_message(), "nul.csv:2: a NUL byte");
	/* the well-formed ones still compare (fc.json gives y_n only) */
	rc = ema_cmp_run(tpath("res.json"), tpath("fc.json"), &o, &r);
	ck_assert_int_eq(rc, EMA_EINPUT);
	ck_assert_has(ema_error_message(), "channel y_s of the reference is missing");
	o.subset = 1;
	rc = ema_cmp_run(tpath("res.json"), tpath("fc.json"), &o, &r);
	ck_assert_int_eq(rc, EMA_OK);
	ema_cmp_free(r);
	r = NULL;

	/* a one-row samples candidate against a 5 ms run */
	if (access(ema_test_bin(), X_OK) == 0) {
		char cmd[8192];
		snprintf(cmd, sizeof cmd, "%s simulate --quiet --t-end 0.005 --out '%s/run' && "
			 "head -2 '%s/run/samples.csv' > '%s/one.csv' && "
			 "head -3 '%s/run/samples.csv' > '%s/two.csv'", ema_test_bin(), tmp,
			 tmp, tmp, tmp, tmp);
		ck_assert_int_eq(ema_test_run(cmd, NULL, 0), 0);
		rc = ema_cmp_run(tpath("run"), tpath("one.csv"), &o, &r);
		ck_assert_int_eq(rc, EMA_EINPUT);
		ck_assert_has(ema_error_message(), "1 sample row; a samples comparison needs at least 2");
		/* two rows are a trajectory, but not the reference's (issue 23) */
		rc = ema_cmp_run(tpath("run"), tpath("two.csv"), &o, &r);
		ck_assert_int_eq(rc, EMA_EINPUT);
		ck_assert_has(ema_error_message(), "every reference sample is required");
	}
}
END_TEST

Suite *make_suite(void)
{
	Suite *s = suite_create("inputs");
	TCase *tc;

	tc = ema_tcase(s, "config", 1, 0);
	tcase_add_checked_fixture(tc, setup, teardown);
	tcase_add_test(tc, test_long_comment_sets_no_key);
	tcase_add_loop_test(tc, test_bad_input, 0, NBAD);
	tcase_add_test(tc, test_good_input_still_read);
	tcase_add_test(tc, test_directory_config);
	tcase_add_test(tc, test_long_config_path);
	tc = ema_tcase(s, "big", 0, 0);
	tcase_add_checked_fixture(tc, setup, teardown);
	tcase_add_test(tc, test_megabyte_value);
	tc = ema_tcase(s, "cli", 0, 0);
	tcase_add_checked_fixture(tc, setup, teardown);
	tcase_add_test(tc, test_cli_inputs);
	tcase_add_test(tc, test_compare_inputs);
	return s;
}

EMA_TEST_MAIN()
