/* test_cli.c - the command-line table of the subcommands (validation/cli/
 * cli_table.h, parsed by cli_options.c with getopt_long): the common
 * options behave alike in every subcommand, bad usage names the option in
 * one wording and exits 2 (with "did you mean" for a misspelt option or
 * configuration key), every kind of value is checked by the one number
 * reader (no hex floats), `emaref help CMD` is `emaref CMD --help`, every
 * --help lists each option of the table, and simulate's shorthands set
 * their parameter in command-line order with provenance "user" and
 * messages that name the shorthand.  The table itself is read through
 * cli_command_get() (the test links the front end's objects). */
#include "ema_test.h"
#include "cli.h"
#include "ema_number.h"
#include "ema_suggest.h"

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

#define has(s) ck_assert_msg(strstr(out, s) != NULL, "'%s' not in output:\n%.3000s", s, out)

START_TEST(usage_errors_name_the_option)
{
	static const struct {
		const char *args, *msg;
	} bad[] = {
		{ "params --bogus", "emaref params: unknown option '--bogus'" },
		{ "params extra", "emaref params: unexpected argument 'extra'" },
		{ "params --set", "option '--set' needs section.key=value" },
		{ "params --config=", "option '--config' needs a file name, got ''" },
		{ "params --json=1", "option '--json' takes no value" },
		{ "simulate --quiet=yes", "option '--quiet' takes no value" },
		{ "simulate --out", "option '--out' needs a directory" },
		{ "simulate --bits", "option '--bits' needs an integer" },
		{ "simulate --bits 32", "option '--bits' needs an integer in [64, 4096], got '32'" },
		{ "simulate --quiet --bogus", "unknown option '--bogus'" },
		{ "report --expdata", "option '--expdata' needs a directory" },
		{ "report --out", "option '--out' needs a directory" },
		{ "verify --repeats 0", "option '--repeats' needs an integer in [1, 15], got '0'" },
		{ "verify --set a.b=1", "unknown option '--set'" },
		{ "compare --tol", "option '--tol' needs a number" },
		{ "compare --tol-rms x --reference a --candidate b",
		  "option '--tol-rms' needs a number, got 'x'" },
		{ "compare --case odd", "option '--case' needs normal or faulty, got 'odd'" },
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

/* the nine subcommands, in the table */
static const char *const names[] = { "params", "simulate", "spectrum", "report", "reference",
				     "verify", "compare", "sweep", "uq" };
#define NNAMES (sizeof names / sizeof names[0])

static char out2[sizeof out];

START_TEST(help_of_every_subcommand)
{
	const cli_command *c;
	size_t n = 0;

	/* the nine subcommands are rows of the table (a new one is added by a
	 * row: everything below loops over the table) */
	for (size_t i = 0; i < NNAMES; i++)
		ck_assert_msg(cli_command_find(names[i]) != NULL, "%s is not in the table", names[i]);
	for (; (c = cli_command_get(n)); n++)
		ck_assert_ptr_eq(cli_command_find(c->name), c);
	ck_assert_uint_ge(n, NNAMES);
	/* emaref help = emaref --help: every subcommand with its summary */
	ck_assert_int_eq(emaref("help"), 0);
	memcpy(out2, out, sizeof out);
	ck_assert_int_eq(emaref("--help"), 0);
	ck_assert_str_eq(out, out2);
	for (size_t i = 0; (c = cli_command_get(i)); i++) {
		char line[256];
		snprintf(line, sizeof line, "  %-10s %s\n", c->name, c->summary);
		has(line);
	}
	for (size_t i = 0; (c = cli_command_get(i)); i++) {
		char head[64];
		ck_assert_int_eq(emaref("%s --help", c->name), 0);
		snprintf(head, sizeof head, "usage: emaref %s ", c->name);
		ck_assert_msg(strncmp(out, head, strlen(head)) == 0, "%s --help:\n%.3000s", c->name,
			      out);
		memcpy(out2, out, sizeof out);
		/* emaref help CMD: the same output, exit 0 */
		ck_assert_int_eq(emaref("help %s", c->name), 0);
		ck_assert_msg(!strcmp(out, out2), "help %s differs from %s --help", c->name, c->name);
		ck_assert_int_eq(emaref("%s -h", c->name), 0);
		ck_assert_msg(!strcmp(out, out2), "%s -h differs from %s --help", c->name, c->name);
	}
	ck_assert_int_eq(emaref("help simulat"), 2);
	has("emaref: unknown command 'simulat'; did you mean 'simulate'?");
	ck_assert_int_eq(emaref("simulat"), 2);
	has("emaref: unknown command 'simulat'; did you mean 'simulate'?");
}
END_TEST

/* "--name META" (then a blank or a new line) and the first line of the
 * help text of row o in out */
static void has_row(const char *cmd, const cli_opt *o)
{
	char want[256], first[256];
	const char *at = out, *p;

	snprintf(want, sizeof want, "\n  --%s%s%s", o->name, o->metavar ? " " : "",
		 o->metavar ? o->metavar : "");
	while ((p = strstr(at, want)) && p[strlen(want)] != ' ' && p[strlen(want)] != '\n')
		at = p + 1;
	ck_assert_msg(p != NULL, "%s --help lacks '%s':\n%.3000s", cmd, want + 1, out);
	snprintf(first, sizeof first, "%s", o->help);
	first[strcspn(first, "\n")] = '\0';
	ck_assert_msg(strstr(p, first) != NULL,
		      "%s --help lacks the help of --%s ('%s'):\n%.3000s", cmd, o->name, first, out);
}

START_TEST(help_lists_every_table_option)
{
	const cli_command *c;
	const cli_opt *common;
	size_t ncommon;

	common = cli_common_opts(&ncommon);
	for (size_t i = 0; (c = cli_command_get(i)); i++) {
		ck_assert_int_eq(emaref("%s --help", c->name), 0);
		for (const cli_opt *o = c->opts; o->name; o++)
			has_row(c->name, o);
		for (size_t k = 0; k < ncommon; k++) {
			const cli_opt *o = &common[k];
			char want[64];
			snprintf(want, sizeof want, "\n  --%s ", o->name);
			if (cli_takes(c, o))
				has_row(c->name, o);
			else	/* an option it does not take is not listed */
				ck_assert_msg(strstr(out, want) == NULL, "%s --help lists --%s",
					      c->name, o->name);
		}
		has("\n  -h, --help ");
		if (c->out_default) {
			char want[128];
			snprintf(want, sizeof want, "(default %s)", c->out_default);
			has(want);
		}
	}
}
END_TEST

START_TEST(unknown_options_and_did_you_mean)
{
	static const struct {
		const char *args, *msg;
	} bad[] = {
		{ "simulate --t-edn 1", "emaref simulate: unknown option '--t-edn'; "
		  "did you mean '--t-end'?" },
		{ "simulate --rtoll 1e-9", "unknown option '--rtoll'; did you mean '--rtol'?" },
		{ "spectrum --harmnics 3", "unknown option '--harmnics'; did you mean '--harmonics'?" },
		{ "sweep --gird a=1", "emaref sweep: unknown option '--gird'; did you mean '--grid'?" },
		{ "reference --bits-chek 256", "unknown option '--bits-chek'; "
		  "did you mean '--bits-check'?" },
		{ "uq --sampels 4", "unknown option '--sampels'; did you mean '--samples'?" },
		{ "compare --tol_rel 1", "unknown option '--tol_rel'; did you mean '--tol-rel'?" },
		{ "report --quik", "unknown option '--quik'; did you mean '--quick'?" },
		{ "verify --repets=2", "unknown option '--repets=2'; did you mean '--repeats'?" },
		{ "params --jsn", "unknown option '--jsn'; did you mean '--json'?" },
		/* nothing near: no suggestion */
		{ "simulate --zzzzzz", "emaref simulate: unknown option '--zzzzzz'\n" },
		/* an abbreviation of two options */
		{ "spectrum --t 1", "option '--t' is ambiguous: '--t-start', '--t-end'" },
		/* a non-repeatable option twice */
		{ "simulate --out a --out b", "option '--out' given twice ('a', then 'b')" },
		{ "report --quick --quick", "option '--quick' given twice" },
		{ "spectrum --input a extra", "emaref spectrum: unexpected argument 'extra'" },
	};

	for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
		ck_assert_msg(emaref("%s", bad[i].args) == 2, "emaref %s: exit not 2:\n%s",
			      bad[i].args, out);
		has(bad[i].msg);
	}
	/* every subcommand: the same wording */
	for (size_t i = 0; i < NNAMES; i++) {
		char want[128];
		ck_assert_int_eq(emaref("%s --no-such-option", names[i]), 2);
		snprintf(want, sizeof want, "emaref %s: unknown option '--no-such-option'\n"
			 "Try 'emaref %s --help'.\n", names[i], names[i]);
		has(want);
	}
	/* --set is repeatable */
	ck_assert_int_eq(emaref("params --set solver.rtol=1e-9 --set solver.rtol=1e-8 --json"), 0);
}
END_TEST

START_TEST(bad_value_of_every_kind)
{
	static const struct {
		const char *args, *msg;
	} bad[] = {
		/* NUMBER */
		{ "simulate --t-end 4mm", "emaref simulate: option '--t-end' needs a number, got '4mm'" },
		{ "simulate --t-end ''", "option '--t-end' needs a number, got ''" },
		{ "sweep --steady-tol 1e-6x --grid operation.speed_rpm=90",
		  "option '--steady-tol' needs a number, got '1e-6x'" },
		{ "reference --window 1s", "option '--window' needs a number, got '1s'" },
		{ "spectrum --input x --fb 40Hz", "option '--fb' needs a number, got '40Hz'" },
		{ "compare --tol-abs 1,5", "option '--tol-abs' needs a number, got '1,5'" },
		{ "simulate --rtol 1e-400", "option '--rtol' needs a number not below the smallest "
		  "normal double, got '1e-400'" },
		/* INT */
		{ "simulate --bits 12.5", "option '--bits' needs an integer, got '12.5'" },
		{ "simulate --bits 128b", "option '--bits' needs an integer, got '128b'" },
		{ "uq --samples 99999999999999999999", "option '--samples' needs an integer within "
		  "64 bits, got '99999999999999999999'" },
		{ "uq --seed -1", "option '--seed' needs an integer in [0, " },
		{ "verify --repeats 3x", "option '--repeats' needs an integer, got '3x'" },
		{ "sweep --max-periods 1 --grid operation.speed_rpm=90",
		  "option '--max-periods' needs an integer in [2, 1000000], got '1'" },
		{ "spectrum --input x --fb 40 --wavelet-member 5",
		  "option '--wavelet-member' needs an even integer in [4, 20], got '5'" },
		/* PATH */
		{ "simulate --out=", "option '--out' needs a directory, got ''" },
		{ "compare --reference= --candidate b", "option '--reference' needs a file name, got ''" },
		/* KEYVAL */
		{ "params --set solver.rtol", "option '--set' needs section.key=value, got 'solver.rtol'" },
		{ "params --set =1", "option '--set' needs section.key=value, got '=1'" },
		{ "sweep --grid operation.speed_rpm", "option '--grid' needs KEY=VALUES, "
		  "got 'operation.speed_rpm'" },
		/* RANGE */
		{ "spectrum --input x --fb-search 40", "option '--fb-search' needs LO:HI (two finite "
		  "numbers), got '40'" },
		{ "spectrum --input x --fb 40 --envelope 1k:5k", "option '--envelope' needs LO:HI" },
		{ "spectrum --input x --fb-search 50:40", "option '--fb-search' needs LO:HI with "
		  "0 <= LO < HI (Hz), got '50:40'" },
		/* STRING with choices */
		{ "reference --case odd", "option '--case' needs normal or faulty, got 'odd'" },
		{ "sweep --cases both", "option '--cases' needs normal, faulty or normal,faulty, "
		  "got 'both'" },
		{ "spectrum --input x --fb 40 --window hamming",
		  "option '--window' needs rect, hann or flattop, got 'hamming'" },
		/* FLAG */
		{ "reference --no-check=1", "option '--no-check' takes no value" },
	};

	for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
		ck_assert_msg(emaref("%s", bad[i].args) == 2, "emaref %s: exit not 2:\n%s",
			      bad[i].args, out);
		has(bad[i].msg);
		has("--help");
	}
}
END_TEST

START_TEST(hex_floats_and_non_finite_refused)
{
	static const char *const bad[] = {
		"simulate --t-end 0x1p-3", "simulate --rtol 0x1p-20", "sweep --rtol 0x1p-20",
		"reference --window 0x1", "spectrum --input x --fb 0x28",
		"spectrum --input x --fb-search 0x10:0x20", "compare --tol 0x1p-10",
		"uq --samples 0x10", "simulate --bits 0x80",
	};

	for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
		const char *v = strrchr(bad[i], ' ') + 1;
		char want[128];
		ck_assert_msg(emaref("%s", bad[i]) == 2, "emaref %s: exit not 2:\n%s", bad[i], out);
		snprintf(want, sizeof want, "got '%s'", v);
		has(want);
		has("needs");
	}
	/* infinity and NaN are numbers, not finite ones */
	ck_assert_int_eq(emaref("simulate --t-end inf"), 2);
	has("option '--t-end' needs a finite number, got 'inf'");
	ck_assert_int_eq(emaref("compare --tol nan"), 2);
	has("option '--tol' needs a finite number, got 'nan'");
	/* the configuration reader applies the same rule */
	ck_assert_int_eq(emaref("params --set solver.rtol=0x1p-20"), 2);
	has("--set: [solver] rtol = 0x1p-20: not a number (a decimal one)");
}
END_TEST

START_TEST(unknown_configuration_keys_suggested)
{
	char *dir = ema_test_tmpdir(), path[512];
	FILE *f;

	ck_assert_int_eq(emaref("params --set solver.rtl=1e-9"), 2);
	has("[solver] rtl = 1e-9: unknown key rtl in [solver] (known: ");
	has("; did you mean 'rtol'?");
	ck_assert_int_eq(emaref("params --set solvr.rtol=1e-9"), 2);
	has("unknown section [solvr]");
	has("; did you mean '[solver]'?");
	ck_assert_int_eq(emaref("params --set solver.t_end=1"), 2);
	has("; did you mean '[simulation] t_end'?");
	ck_assert_int_eq(emaref("sweep --grid operation.sped_rpm=90,180"), 2);
	has("unknown key sped_rpm in [operation]");
	has("did you mean 'speed_rpm'?");
	/* a file: its line, and the nearest key */
	snprintf(path, sizeof path, "%s/c.ini", dir);
	f = fopen(path, "w");
	ck_assert_ptr_nonnull(f);
	fputs("[solver]\nrtol = 1e-9\natol_scal = 1\n", f);
	fclose(f);
	ck_assert_int_eq(emaref("params --config %s", path), 2);
	has("c.ini:3: [solver] atol_scal = 1: unknown key atol_scal");
	has("; did you mean 'atol_scale'?");
	/* nothing near: no suggestion */
	ck_assert_int_eq(emaref("params --set solver.qqqqqqqqq=1"), 2);
	ck_assert_msg(strstr(out, "did you mean") == NULL, "%s", out);
	ema_test_rmdir(dir);
}
END_TEST

START_TEST(number_reader)
{
	static const struct {
		const char *s;
		enum ema_number_class c;
	} cases[] = {
		{ "1", EMA_NUMBER_OK }, { "-1.5e-3", EMA_NUMBER_OK }, { "+.5", EMA_NUMBER_OK },
		{ "0", EMA_NUMBER_OK }, { "", EMA_NUMBER_SYNTAX }, { " 1", EMA_NUMBER_SYNTAX },
		{ "1 ", EMA_NUMBER_SYNTAX }, { "4mm", EMA_NUMBER_SYNTAX },
		{ "0x1p3", EMA_NUMBER_SYNTAX }, { "0X10", EMA_NUMBER_SYNTAX },
		{ "1e-400", EMA_NUMBER_UNDERFLOW }, { "1e400", EMA_NUMBER_OVERFLOW },
		{ "nan", EMA_NUMBER_NAN }, { "-inf", EMA_NUMBER_INF },
		{ "Infinity", EMA_NUMBER_INF }, { "infx", EMA_NUMBER_SYNTAX },
	};
	double v;

	for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++)
		ck_assert_msg(ema_number_parse(cases[i].s, &v) == cases[i].c, "'%s': class %d, "
			      "want %d", cases[i].s, ema_number_parse(cases[i].s, &v), cases[i].c);
	ck_assert_int_eq(ema_number_parse("-1.5e-3", &v), EMA_NUMBER_OK);
	ck_assert_msg(v == -1.5e-3, "%.17g", v);
	ck_assert_int_eq(ema_number_parse(NULL, &v), EMA_NUMBER_SYNTAX);
}
END_TEST

START_TEST(nearest_name)
{
	static const char *const cand[] = { "t-start", "t-end", "rtol", "bits", "bits-check" };
	static const struct {
		const char *word, *best;	/* best NULL: no suggestion */
	} cases[] = {
		{ "t-edn", "t-end" },		/* a transposition: 1 */
		{ "t-ennd", "t-end" }, { "tend", "t-end" }, { "rtl", "rtol" },
		{ "bits-chek", "bits-check" }, { "bit", "bits" },
		{ "x", NULL }, { "zzzzzz", NULL }, { "", NULL },
		{ "verbose", NULL },
	};
	ema_suggest sg;

	for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
		const char *b;
		ema_suggest_init(&sg, cases[i].word);
		for (size_t k = 0; k < sizeof cand / sizeof cand[0]; k++)
			ema_suggest_add(&sg, cand[k]);
		b = ema_suggest_best(&sg);
		if (cases[i].best)
			ck_assert_msg(b && !strcmp(b, cases[i].best), "'%s': '%s', want '%s'",
				      cases[i].word, b ? b : "(none)", cases[i].best);
		else
			ck_assert_msg(!b, "'%s': '%s', want none", cases[i].word, b);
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
	tcase_add_test(tc, help_lists_every_table_option);
	tcase_add_test(tc, unknown_options_and_did_you_mean);
	tcase_add_test(tc, bad_value_of_every_kind);
	tcase_add_test(tc, hex_floats_and_non_finite_refused);
	tcase_add_test(tc, unknown_configuration_keys_suggested);
	tcase_add_test(tc, shorthands_in_order_with_set);
	tc = ema_tcase(s, "parts", 1, 0);
	tcase_add_test(tc, number_reader);
	tcase_add_test(tc, nearest_name);
	return s;
}

EMA_TEST_MAIN()
