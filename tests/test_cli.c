/* test_cli.c - the option table of the subcommands (validation/cli/
 * cli_options.c, getopt_long): the common options behave alike in every
 * subcommand, bad usage names the option and exits 2, and simulate's
 * shorthands set their parameter in command-line order with provenance
 * "user" and messages that name the shorthand. */
#include "ema_test.h"

#include <jansson.h>
#include <stdarg.h>
#include <string.h>
#include <strings.h>

static char out[1 << 16];

/* Run `emaref ARGS 2>&1`; return the exit status (output in out). */
static int emaref(const char *fmt, ...)
	__attribute__((format(printf, 1, 2)));
static int emaref(const char *fmt, ...)
{
	char args[2048], cmd[4096];
	va_list ap;

	va_start(ap, fmt);
	vsnprintf(args, sizeof args, fmt, ap);
	va_end(ap);
	snprintf(cmd, sizeof cmd, "%s %s 2>&1", ema_test_bin(), args);
	return ema_test_run(cmd, out, sizeof out);
}

#define has(s) ck_assert_msg(strstr(out, s) != NULL, "'%s' not in output:\n%s", s, out)

START_TEST(usage_errors_name_the_option)
{
	static const struct {
		const char *args, *msg;
	} bad[] = {
		{ "params --bogus", "unknown argument '--bogus'" },
		{ "params extra", "unknown argument 'extra'" },
		{ "params --set", "--set needs section.key=value" },
		{ "params --config=", "--config needs a file name" },
		{ "params --json=1", "--json takes no value" },
		{ "simulate --quiet=yes", "--quiet takes no value" },
		{ "simulate --out", "--out needs a directory" },
		{ "simulate --bits", "--bits needs a value" },
		{ "simulate --bits 32", "--bits must be a whole number in [64, 4096]" },
		{ "simulate --quiet --bogus", "unknown argument '--bogus'" },
		{ "report --expdata", "--expdata needs a directory" },
		{ "report --out", "--out needs a directory" },
		{ "verify --repeats 0", "--repeats 0: must be 1..15" },
		{ "verify --set a.b=1", "unknown argument '--set'" },
		{ "compare --tol", "--tol needs a value" },
		{ "compare --tol-rms x --reference a --candidate b", "--tol-rms x: must be a finite number >= 0" },
		{ "compare --case odd", "--case odd: must be normal or faulty" },
		{ "compare --reference a", "--reference and --candidate are required" },
	};

	for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
		ck_assert_msg(emaref("%s", bad[i].args) == 2, "emaref %s: exit not 2:\n%s",
			      bad[i].args, out);
		has(bad[i].msg);
		has("--help");
	}
	/* configuration errors of a shorthand name it, exit 2 */
	ck_assert_int_eq(emaref("simulate --rtol 2 --out /nonexistent/x"), 2);
	has("--rtol: [solver] rtol = 2: must be in (0, 1)");
	ck_assert_int_eq(emaref("simulate --fault cracked --out /nonexistent/x"), 2);
	has("--fault: [model] fault = cracked");
}
END_TEST

START_TEST(help_of_every_subcommand)
{
	static const char *const cmd[] = { "params", "simulate", "report", "verify", "compare" };

	for (size_t i = 0; i < sizeof cmd / sizeof cmd[0]; i++) {
		ck_assert_int_eq(emaref("%s --help", cmd[i]), 0);
		ck_assert_msg(strncasecmp(out, "usage: emaref ", 14) == 0, "%s --help:\n%s", cmd[i], out);
		ck_assert_int_eq(emaref("%s -h", cmd[i]), 0);
		ck_assert_msg(strncasecmp(out, "usage: emaref ", 14) == 0, "%s -h:\n%s", cmd[i], out);
	}
}
END_TEST

/* solver.rtol of DIR/run.json and its provenance */
static double run_rtol(const char *dir, const char **prov)
{
	char path[512];
	json_t *j, *e;
	double v;
	static char pv[32];

	snprintf(path, sizeof path, "%s/run.json", dir);
	j = json_load_file(path, 0, NULL);
	ck_assert_msg(j != NULL, "cannot read %s", path);
	e = json_object_get(json_object_get(j, "parameters"), "solver.rtol");
	v = json_number_value(json_object_get(e, "value"));
	snprintf(pv, sizeof pv, "%s", json_string_value(json_object_get(e, "provenance")));
	*prov = pv;
	json_decref(j);
	return v;
}

START_TEST(shorthands_in_order_with_set)
{
	char *dir = ema_test_tmpdir();
	const char *prov;
	double v;

	/* --out=DIR as well as --out DIR; the later of --rtol and --set wins */
	ck_assert_int_eq(emaref("simulate --quiet --t-end 0.002 --rtol 1e-7 "
				"--set solver.rtol=1e-9 --out=%s", dir), 0);
	v = run_rtol(dir, &prov);
	ck_assert_msg(v == 1e-9, "rtol %.17g", v);
	ck_assert_str_eq(prov, "user");
	ck_assert_int_eq(emaref("simulate --quiet --t-end 0.002 --set solver.rtol=1e-9 "
				"--rtol 1e-7 --out %s", dir), 0);
	v = run_rtol(dir, &prov);
	ck_assert_msg(v == 1e-7, "rtol %.17g", v);
	ck_assert_str_eq(prov, "user");
	ema_test_rmdir(dir);
}
END_TEST

Suite *make_suite(void)
{
	Suite *s = suite_create("cli");
	TCase *tc = ema_tcase(s, "options", 0, 0);

	tcase_add_test(tc, usage_errors_name_the_option);
	tcase_add_test(tc, help_of_every_subcommand);
	tcase_add_test(tc, shorthands_in_order_with_set);
	return s;
}

EMA_TEST_MAIN()
