/* ema_test.h - shared scaffolding of the Check suites.
 *
 * Each tests/test_<module>.c defines `Suite *make_suite(void)` and ends
 * with EMA_TEST_MAIN().  Test cases that must also run under Valgrind
 * (`make memcheck`) are tagged "memcheck": keep them short.
 * Failure messages print numbers with %.17g.
 */
#ifndef EMA_TEST_H
#define EMA_TEST_H

#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

/* |got - want| <= tol * max(|want|, floor); floor guards want = 0 */
#define ck_assert_rel(got, want, tol) do { \
	double g_ = (got), w_ = (want), t_ = (tol); \
	double s_ = fabs(w_) > 0 ? fabs(w_) : 1.0; \
	ck_assert_msg(isfinite(g_) && fabs(g_ - w_) <= t_ * s_, \
		"%s = %.17g, want %.17g (rel. tol %.3g, rel. err %.3g)", \
		#got, g_, w_, t_, fabs(g_ - w_) / s_); \
} while (0)

#define ck_assert_abs(got, want, tol) do { \
	double g_ = (got), w_ = (want), t_ = (tol); \
	ck_assert_msg(isfinite(g_) && fabs(g_ - w_) <= t_, \
		"%s = %.17g, want %.17g (abs. tol %.3g, err %.3g)", \
		#got, g_, w_, t_, fabs(g_ - w_)); \
} while (0)

/* Add a test case to s, optionally tagged for memcheck. */
TCase *ema_tcase(Suite *s, const char *name, int memcheck, double timeout);

/* Paths from the environment set by `make check` (EMAREF_BIN, EMAREF_SRC),
 * with fallbacks for running a test binary by hand from the source tree. */
const char *ema_test_bin(void);
const char *ema_test_src(void);
/* 1 when running under Valgrind (EMAREF_VALGRIND set). */
int ema_test_valgrind(void);

/* Run a shell command, return its exit status (or -1); its stdout and
 * stderr go to out/err files when non-NULL. */
int ema_test_run(const char *cmd, char *out, size_t nout);

/* Run `emaref SUB ARGS` (ARGS as shell words) with stderr folded into
 * out; its exit status as ema_test_run. */
int ema_test_sub(const char *sub, const char *args, char *out, size_t nout);

/* dir/name in one of 8 rotating static buffers (so up to 8 paths can be
 * live in one expression). */
const char *ema_test_path(const char *dir, const char *name);

/* A fresh temporary directory (mkdtemp), removed by ema_test_rmdir(). */
char *ema_test_tmpdir(void);
void ema_test_rmdir(char *dir);

/* Read a whole file (malloc'ed, NUL-terminated) or NULL. */
char *ema_test_slurp(const char *path);

/* The observed order of a convergence study: the least-squares slope
 * (gsl_fit_linear) of log e[i] against log h[i], i < n. */
double ema_test_order(const double *h, const double *e, int n);

/* The spall centre at an end of the loaded arc (MODEL_SPEC §6's closed
 * range), moved inward by `inward` rad: end 0 s_f = Delta_f/2 + inward,
 * end 1 s_f = Phi - Delta_f/2 - inward, at return-tube angle theta_pr
 * (spall.crossing and spall.angle for that s_f); p from the defaults
 * with the spall, not derived. */
struct ema_params;
void ema_test_arc_end(struct ema_params *p, double theta_pr, int end, double inward);

Suite *make_suite(void);

#define EMA_TEST_MAIN() \
int main(void) \
{ \
	SRunner *sr = srunner_create(make_suite()); \
	int nf; \
	srunner_run_all(sr, CK_NORMAL); \
	nf = srunner_ntests_failed(sr); \
	srunner_free(sr); \
	return nf == 0 ? EXIT_SUCCESS : EXIT_FAILURE; \
}

#endif
