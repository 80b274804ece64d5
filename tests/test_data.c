/* test_data.c - the data-path resolver (common/ema_data.h): the
 * environment override, the build tree found from the running binary, names
 * relative to the working directory when it is the root, and the installed
 * layout PREFIX/bin/emaref -> PREFIX/share/emaref (a copy of the program in
 * a temporary prefix, run from outside the tree). */
#define _XOPEN_SOURCE 700	/* realpath */
#include "ema_test.h"
#include "ema_data.h"

#include <limits.h>
#include <string.h>
#include <unistd.h>

static char root[PATH_MAX];	/* the source tree, resolved */

static void setup(void)
{
	ck_assert_ptr_nonnull(realpath(ema_test_src(), root));
	unsetenv("EMAREF_DATADIR");
}

START_TEST(env_override_is_taken_as_given)
{
	char buf[PATH_MAX];

	setenv("EMAREF_DATADIR", "/nonexistent/emaref-data", 1);
	ck_assert_str_eq(ema_data_root(buf, sizeof buf), "/nonexistent/emaref-data");
	ck_assert_str_eq(ema_data_origin(), "EMAREF_DATADIR");
	ck_assert_str_eq(ema_data_path("reference/paper.ini", buf, sizeof buf),
			 "/nonexistent/emaref-data/reference/paper.ini");
	/* empty: as if unset */
	setenv("EMAREF_DATADIR", "", 1);
	ck_assert_str_eq(ema_data_origin(), "build tree");
	unsetenv("EMAREF_DATADIR");
}
END_TEST

START_TEST(build_tree_from_the_binary)
{
	/* build/tests/test_data: the tree is two levels up, wherever the
	 * working directory is; names are relative only where it is the root */
	char buf[PATH_MAX], want[PATH_MAX + 32], cwd[PATH_MAX];

	ck_assert_ptr_nonnull(getcwd(cwd, sizeof cwd));
	ck_assert_int_eq(chdir("/"), 0);
	ck_assert_str_eq(ema_data_root(buf, sizeof buf), root);
	ck_assert_str_eq(ema_data_origin(), "build tree");
	snprintf(want, sizeof want, "%s/experimental_data", root);
	ck_assert_str_eq(ema_data_path("experimental_data", buf, sizeof buf), want);
	ck_assert_int_eq(access(ema_data_path("reference/paper.ini", buf, sizeof buf), R_OK), 0);
	ck_assert_int_eq(chdir(root), 0);
	ck_assert_str_eq(ema_data_path("experimental_data", buf, sizeof buf), "experimental_data");
	ck_assert_int_eq(chdir(cwd), 0);
}
END_TEST

START_TEST(installed_layout_beside_the_program)
{
	char *p = ema_test_tmpdir(), cmd[8192], out[4096];
	int st;

	ck_assert_ptr_nonnull(p);
	snprintf(cmd, sizeof cmd, "mkdir -p '%s/bin' '%s/share/emaref/reference' && "
		 "cp '%s' '%s/bin/emaref'", p, p, ema_test_bin(), p);
	ck_assert_int_eq(system(cmd), 0);
	/* no data in the prefix: the working directory (here /) */
	snprintf(cmd, sizeof cmd, "cd / && env -u EMAREF_DATADIR '%s/bin/emaref' --version", p);
	st = ema_test_run(cmd, out, sizeof out);
	ck_assert_msg(st == 0 && strstr(out, "\ndata . (working directory)\n"), "exit %d: %s",
		      st, out);
	/* the marker installed: PREFIX/share/emaref */
	snprintf(cmd, sizeof cmd, "cp '%s/reference/paper.ini' '%s/share/emaref/reference/'",
		 root, p);
	ck_assert_int_eq(system(cmd), 0);
	snprintf(cmd, sizeof cmd, "cd / && env -u EMAREF_DATADIR '%s/bin/emaref' --version", p);
	st = ema_test_run(cmd, out, sizeof out);
	{
		char want[PATH_MAX + 64], rp[PATH_MAX];
		ck_assert_ptr_nonnull(realpath(p, rp));
		snprintf(want, sizeof want, "\ndata %s/share/emaref (installed)\n", rp);
		ck_assert_msg(st == 0 && strstr(out, want), "exit %d: %s (expected%s)", st, out,
			      want);
	}
	/* the override still wins */
	snprintf(cmd, sizeof cmd, "cd / && EMAREF_DATADIR=/x '%s/bin/emaref' --version", p);
	st = ema_test_run(cmd, out, sizeof out);
	ck_assert_msg(st == 0 && strstr(out, "\ndata /x (EMAREF_DATADIR)\n"), "%s", out);
	ema_test_rmdir(p);
}
END_TEST

Suite *make_suite(void)
{
	Suite *s = suite_create("data");
	TCase *tc;

	tc = ema_tcase(s, "resolver", 1, 30);
	tcase_add_checked_fixture(tc, setup, NULL);
	tcase_add_test(tc, env_override_is_taken_as_given);
	tcase_add_test(tc, build_tree_from_the_binary);
	tc = ema_tcase(s, "installed", 0, 60);
	tcase_add_checked_fixture(tc, setup, NULL);
	tcase_add_test(tc, installed_layout_beside_the_program);
	return s;
}

EMA_TEST_MAIN()
