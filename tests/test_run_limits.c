/* test_run_limits.c - values that pass their own range checks but not
 * together, and the outputs of a run (issue 15, defects 10, 11, 13, 15,
 * 16, 17 and the interrupted run).
 *
 * Layer 7 (one named regression per fixed bug):
 *  10  sample_rate = 2^61 overflowed the sample buffer (SIGSEGV),
 *      sample_rate = 1e300 a float-to-size_t cast: exit 2 naming the keys;
 *  11  hertz = 1e-300 aborted in gsl_linalg_LU_solve (SIGABRT): exit 2,
 *      and a GSL error reaches the error record instead of abort();
 *  13  gravity = 1e308 gave F_sy0 = inf with exit 0: exit 2 naming it;
 *  16  rk45-fixed with fixed_step = 1e-300 ran for minutes: exit 2 at once;
 *  15  run.json failing after samples.csv was renamed left a mismatched
 *      pair: both files stay the old ones;
 *  17  a read-only --out was reported after the computation: before it;
 *  an interrupted run (SIGTERM) leaves neither output nor temporaries.
 * The command-line cases run EMAREF_BIN; scripts/run check also runs this
 * suite against an ASan/UBSan build of the program (make sanitize-regress).
 */
#include "ema_test.h"

#include "ema_error.h"
#include "ema_limits.h"
#include "ema_params.h"

#include <dirent.h>
#include <fcntl.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <signal.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

static char *tmp;
static char out[1 << 15];

#define ck_assert_has(msg, sub) \
	ck_assert_msg(strstr((msg), (sub)) != NULL, "message \"%s\" lacks \"%s\"", \
		      (msg), (sub))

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

static int have_bin(void)
{
	return access(ema_test_bin(), X_OK) == 0;
}

/* Run `emaref <args>` (stderr into out); its exit status, -1 for a signal. */
static int emaref(const char *fmt, const char *arg)
{
	char a[8192], cmd[16384];

	snprintf(a, sizeof a, fmt, arg);
	snprintf(cmd, sizeof cmd, "%s %s 2>&1", ema_test_bin(), a);
	return ema_test_run(cmd, out, sizeof out);
}

/* Derive p after one --set; must fail with EMA_ECONFIG naming subs. */
static void derive_fails(const char *set, const char *s1, const char *s2)
{
	ema_params p;
	ema_derived d;
	int rc;

	ema_params_default(&p);
	ck_assert_int_eq(ema_params_set(&p, set, "--set"), EMA_OK);
	ema_error_clear();
	rc = ema_params_derive(&p, &d);
	ck_assert_msg(rc == EMA_ECONFIG, "%s: status %d, message \"%s\"", set, rc,
		      ema_error_message());
	ck_assert_has(ema_error_message(), s1);
	if (s2)
		ck_assert_has(ema_error_message(), s2);
}

START_TEST(test_defect10_sample_count)
{
	size_t n;

	derive_fails("simulation.sample_rate=2305843009213693952",
		     "simulation.t_end * simulation.sample_rate", "over the limit");
	derive_fails("simulation.sample_rate=1e300", "1e+301 samples", "EMAREF_MAX_SAMPLES");
	/* the helper every allocation site uses */
	ck_assert_int_eq(ema_sample_count(10, 25600, "x", &n), EMA_OK);
	ck_assert_uint_eq(n, 256002);
	ck_assert_int_eq(ema_sample_count(1, 0x1p61, "x", &n), EMA_ECONFIG);
	ck_assert_uint_eq(n, 0);
	ck_assert_int_eq(ema_sample_count(1, NAN, "x", &n), EMA_ECONFIG);
	ck_assert_int_eq(ema_sample_count(1e300, 1e300, "x", &n), EMA_ECONFIG);
	ck_assert_int_eq(ema_mul_size((size_t)1 << 62, 16, "x", &n), EMA_ENOMEM);
}
END_TEST

START_TEST(test_defect10_cli)
{
	if (!have_bin())
		return;
	ck_assert_int_eq(emaref("simulate --t-end 1 --set simulation.sample_rate=%s "
				"--out /nonexistent/x", "2305843009213693952"), 2);
	ck_assert_has(out, "over the limit");
	ck_assert_int_eq(emaref("simulate --t-end 1 --set simulation.sample_rate=%s "
				"--out /nonexistent/x", "1e300"), 2);
	ck_assert_has(out, "samples");
}
END_TEST

START_TEST(test_defect11_hertz)
{
	derive_fails("stiffness.hertz=1e-300", "stiffness.hertz = 1e-300",
		     "preload deflection delta_p");
	if (!have_bin())
		return;
	ck_assert_int_eq(emaref("simulate --t-end 0.01 --set stiffness.hertz=%s "
				"--out /nonexistent/x", "1e-300"), 2);
	ck_assert_has(out, "delta_p");
}
END_TEST

/* The GSL handler of common/ema_gsl.h: a singular LU solve returns its
 * error code and records it (GSL's default handler would abort here). */
START_TEST(test_defect11_gsl_handler)
{
	double a[4] = { 1, 2, 2, 4 }, b[2] = { 1, 1 }, x[2];
	gsl_matrix_view A = gsl_matrix_view_array(a, 2, 2);
	gsl_vector_view B = gsl_vector_view_array(b, 2), X = gsl_vector_view_array(x, 2);
	gsl_permutation *perm = gsl_permutation_alloc(2);
	int sgn, st;

	ema_error_clear();
	gsl_linalg_LU_decomp(&A.matrix, perm, &sgn);
	st = gsl_linalg_LU_solve(&A.matrix, perm, &B.vector, &X.vector);
	gsl_permutation_free(perm);
	ck_assert_int_ne(st, GSL_SUCCESS);
	ck_assert_int_eq(ema_error_status(), EMA_ENOCONV);
	ck_assert_has(ema_error_message(), "GSL error");
	ck_assert_has(ema_error_message(), "singular");
}
END_TEST

START_TEST(test_defect13_derived_finite)
{
	derive_fails("operation.gravity=1e308", "F_sy0 = inf", "operation.gravity = 1e+308");
	derive_fails("geometry.loaded_turns=1e181", "n_loaded", "geometry.loaded_turns");
	if (!have_bin())
		return;
	ck_assert_int_eq(emaref("params --set operation.gravity=%s", "1e308"), 2);
	ck_assert_has(out, "--set: the derived quantity F_sy0 = inf N is not finite");
}
END_TEST

START_TEST(test_defect16_fixed_step)
{
	ema_params p;
	ema_derived d;

	ema_params_default(&p);
	ck_assert_int_eq(ema_params_set(&p, "solver.method=rk45-fixed", NULL), EMA_OK);
	ck_assert_int_eq(ema_params_set(&p, "solver.fixed_step=1e-300", NULL), EMA_OK);
	ck_assert_int_eq(ema_params_derive(&p, &d), EMA_ECONFIG);
	ck_assert_has(ema_error_message(), "[solver] fixed_step = 1e-300 s");
	ck_assert_has(ema_error_message(), "steps of a fixed-step run");
	/* the same step with the adaptive method is not a step count */
	ck_assert_int_eq(ema_params_set(&p, "solver.method=rk45", NULL), EMA_OK);
	ck_assert_int_eq(ema_params_derive(&p, &d), EMA_OK);
	if (!have_bin())
		return;
	ck_assert_int_eq(emaref("simulate --t-end 1 --set solver.method=rk45-fixed "
				"--set solver.fixed_step=%s --out /nonexistent/x", "1e-300"), 2);
	ck_assert_has(out, "fixed_step");
}
END_TEST

static long file_size(const char *dir, const char *name)
{
	char p[8192];
	struct stat st;

	snprintf(p, sizeof p, "%s/%s", dir, name);
	return stat(p, &st) == 0 ? (long)st.st_size : -1;
}

/* Names in dir other than the given ones (temporaries, backups). */
static int stray_files(const char *dir, const char *a, const char *b)
{
	DIR *d = opendir(dir);
	struct dirent *e;
	int n = 0;

	if (!d)
		return 0;
	while ((e = readdir(d)))
		if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..") &&
		    (!a || strcmp(e->d_name, a)) && (!b || strcmp(e->d_name, b)) &&
		    /* the directory's lock and manifest (common/ema_outdir.h, ema_io.h) */
		    strcmp(e->d_name, ".emaref.lock") && strncmp(e->d_name, ".emaref-", 8))
			n++;
	closedir(d);
	return n;
}

/* Defect 15: run.json cannot be replaced (here: it is a directory) after
 * samples.csv was written: before the fix samples.csv was already the new
 * one.  Now neither is replaced. */
START_TEST(test_defect15_output_unit)
{
	char dir[1024], p[1100];
	long before;

	if (!have_bin())
		return;
	snprintf(dir, sizeof dir, "%s/run", tmp);
	ck_assert_int_eq(emaref("simulate --quiet --t-end 0.01 --out %s", dir), 0);
	before = file_size(dir, "samples.csv");
	ck_assert_int_gt(before, 0);
	snprintf(p, sizeof p, "%s/run.json", dir);
	ck_assert_int_eq(unlink(p), 0);
	ck_assert_int_eq(mkdir(p, 0777), 0);	/* run.json cannot be replaced */
	/* an output that cannot be written: the run could not complete (exit
	 * 1, issue 21), like a full disk */
	ck_assert_int_eq(emaref("simulate --quiet --t-end 0.02 --out %s", dir), 1);
	ck_assert_has(out, "run.json");
	ck_assert_has(out, "no file of the run was replaced");
	ck_assert_int_eq(file_size(dir, "samples.csv"), before);	/* the old one */
	ck_assert_int_eq(stray_files(dir, "samples.csv", "run.json"), 0);
	/* and a normal rerun replaces both */
	ck_assert_int_eq(rmdir(p), 0);
	ck_assert_int_eq(emaref("simulate --quiet --t-end 0.02 --out %s", dir), 0);
	ck_assert_int_gt(file_size(dir, "samples.csv"), before);
	ck_assert_int_gt(file_size(dir, "run.json"), 0);
	ck_assert_int_eq(stray_files(dir, "samples.csv", "run.json"), 0);
}
END_TEST

/* Defect 17 (and "unwritable or missing output directories"): refused
 * before the computation, whose 100 s run would take minutes. */
START_TEST(test_defect17_out_checked_first)
{
	char file[1024], dir[1100];
	FILE *f;
	time_t t0;

	if (!have_bin())
		return;
	snprintf(file, sizeof file, "%s/plain-file", tmp);
	f = fopen(file, "w");
	ck_assert_ptr_nonnull(f);
	fclose(f);
	snprintf(dir, sizeof dir, "%s/sub", file);	/* cannot be created */
	t0 = time(NULL);
	ck_assert_int_eq(emaref("simulate --t-end 100 --out %s", dir), 2);
	ck_assert_has(out, "cannot create");
	ck_assert_has(out, "plain-file/sub");
	ck_assert_int_le(time(NULL) - t0, 20);
	ck_assert_int_eq(emaref("report --quick --out %s", dir), 2);
	ck_assert_has(out, "plain-file/sub");
	ck_assert_int_eq(emaref("verify --quick --out %s", dir), 2);
	ck_assert_has(out, "plain-file/sub");
	/* the other writers: a reference of hours, the uq study, spectrum */
	t0 = time(NULL);
	ck_assert_int_eq(emaref("reference --window 1 --rtol 1e-40 --bits 256 --out %s", dir), 2);
	ck_assert_has(out, "plain-file/sub");
	ck_assert_int_eq(emaref("uq --out %s", dir), 2);
	ck_assert_has(out, "plain-file/sub");
	{
		char a[2400];
		snprintf(a, sizeof a, "--input %s/reference/solutions/reference-normal-samples.csv "
			 "--fb-search 20:60 --out %s", ema_test_src(), dir);
		ck_assert_int_eq(emaref("spectrum %s", a), 2);
	}
	ck_assert_has(out, "plain-file/sub");
	ck_assert_int_le(time(NULL) - t0, 20);
}
END_TEST

/* SIGINT and SIGTERM: the run dies of the signal and leaves no output
 * file, complete-looking or temporary, in --out. */
static void interrupted(int sig)
{
	char dir[1024];
	struct timespec wait = { 0, 700 * 1000 * 1000 };
	pid_t pid;
	int st;

	snprintf(dir, sizeof dir, "%s/sig%d", tmp, sig);
	pid = fork();
	ck_assert_int_ge(pid, 0);
	if (pid == 0) {
		int fd = open("/dev/null", O_WRONLY);
		dup2(fd, 1);
		dup2(fd, 2);
		execl(ema_test_bin(), "emaref", "simulate", "--quiet", "--t-end", "1000",
		      "--set", "simulation.sample_rate=1000", "--out", dir, (char *)0);
		_exit(127);
	}
	/* the run takes far longer than this: it is interrupted while solving
	 * or writing, wherever it is */
	nanosleep(&wait, NULL);
	kill(pid, sig);
	ck_assert_int_eq(waitpid(pid, &st, 0), pid);
	ck_assert_msg(WIFSIGNALED(st) && WTERMSIG(st) == sig,
		      "status %d: the run did not die of signal %d", st, sig);
	ck_assert_int_eq(file_size(dir, "samples.csv"), -1);
	ck_assert_int_eq(file_size(dir, "run.json"), -1);
	ck_assert_int_eq(stray_files(dir, NULL, NULL), 0);
}

START_TEST(test_interrupted_run)
{
	if (!have_bin())
		return;
	interrupted(SIGTERM);
	interrupted(SIGINT);
}
END_TEST

Suite *make_suite(void)
{
	Suite *s = suite_create("run_limits");
	TCase *tc;

	tc = ema_tcase(s, "derive", 1, 0);
	tcase_add_test(tc, test_defect10_sample_count);
	tcase_add_test(tc, test_defect11_gsl_handler);
	tcase_add_test(tc, test_defect13_derived_finite);
	tcase_add_test(tc, test_defect16_fixed_step);
	tc = ema_tcase(s, "cli", 0, 120);
	tcase_add_checked_fixture(tc, setup, teardown);
	tcase_add_test(tc, test_defect10_cli);
	tcase_add_test(tc, test_defect11_hertz);
	tcase_add_test(tc, test_defect15_output_unit);
	tcase_add_test(tc, test_defect17_out_checked_first);
	tcase_add_test(tc, test_interrupted_run);
	return s;
}

EMA_TEST_MAIN()
