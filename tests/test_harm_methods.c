/* test_harm_methods.c - the two ways of evaluating the exact harmonics
 * (validation/run/ema_run.c): Gauss-Legendre quadrature of the dense output
 * ("dense") and quadrature components integrated with the state
 * ("quadrature"), on the paper case over t_settle = 0.25 s plus one
 * ball-passage period (layer 3 of STYLE.md).
 *
 *   - rk45 at rtol = 1e-13: both methods agree to METHODS_REL_RK45 = 5e-8
 *     relative on every harmonic (measured 1.3e-9 normal, 1.1e-9 faulty;
 *     each is within ~1e-8 of rk45 at 1e-14 there);
 *   - radau5 at rtol = 100 DBL_EPSILON: to METHODS_REL_RADAU5 = 1e-8
 *     (measured 1.9e-10 and 6.0e-11: for the velocity integrand the
 *     integral of the collocation polynomial and its Radau IIA quadrature
 *     at the collocation nodes differ only by the kernel's variation over
 *     a step);
 *   - the augmented rk45 run takes exactly the steps of the plain run:
 *     the same step, rejection and right-hand-side counts and bit-identical
 *     samples (the exact norm compensation of ema_run.c);
 *   - the fixed-step setup refuses "quadrature" and defaults to "dense".
 *
 * The memcheck case runs a short window (t_settle = 5 ms plus one
 * period, rtol = 1e-10) through both methods and both integrators and
 * checks the step identity and a loose agreement, SHORT_REL = 1e-3
 * (measured 1.8e-6 rk45, 1.3e-4 radau5 normal: radau5's steps are then
 * long enough for the kernel's variation over a step to separate the two
 * quadratures).  The whole suite takes about 2 s.  EMAREF_TEST_VERBOSE=1 prints the measured
 * values.
 */
#include "ema_test.h"
#include "ema_run.h"
#include "ema_error.h"

#include <float.h>
#include <string.h>

#define METHODS_SETTLE 0.25
#define METHODS_RTOL_RK45 1e-13
#define METHODS_RTOL_RADAU5 (100.0 * DBL_EPSILON)
#define METHODS_REL_RK45 5e-8
#define METHODS_REL_RADAU5 1e-8
#define SHORT_SETTLE 0.005
#define SHORT_RTOL 1e-10
#define SHORT_REL 1e-3

static void set(ema_params *p, const char *fmt, const char *s, double v)
{
	char buf[128];

	if (s)
		snprintf(buf, sizeof buf, fmt, s);
	else
		snprintf(buf, sizeof buf, fmt, v);
	ck_assert_msg(ema_params_set(p, buf, "test_harm_methods") == EMA_OK,
		      "%s: %s", buf, ema_error_message());
}

static int run_case(const char *method, double rtol, int fault, double settle,
		    int harm_method, int samples, ema_case *c)
{
	ema_params p;
	ema_derived d;
	ema_case_opts o = { .harmonics = 1, .keep_samples = samples,
			    .harm_method = harm_method };

	ema_params_default(&p);
	set(&p, "solver.method=%s", method, 0);
	set(&p, "model.fault=%s", fault ? "spall" : "none", 0);
	set(&p, "solver.rtol=%.17g", NULL, rtol);
	set(&p, "simulation.t_settle=%.17g", NULL, settle);
	ck_assert_int_eq(ema_params_derive(&p, &d), EMA_OK);
	o.t_end = settle + d.T_b;
	return ema_case_run(&p, &o, c);
}

static void run_ok(const char *method, double rtol, int fault, double settle,
		   int harm_method, int samples, ema_case *c)
{
	int rc = run_case(method, rtol, fault, settle, harm_method, samples, c);

	ck_assert_msg(rc == EMA_OK, "%s, %s: %s", method, fault ? "faulty" : "normal",
		      c->message);
	ck_assert_msg(c->harm_ok && c->harm_K == 1, "%s: no harmonics window", method);
	ck_assert_int_eq(c->harm_method, harm_method ? harm_method : EMA_HARM_QUADRATURE);
}

/* largest relative difference of the amplitudes of a and b */
static double max_rel(const ema_case *a, const ema_case *b, const char *what)
{
	double worst = 0;

	for (int ch = 0; ch < EMA_NDOF; ch++)
		for (int h = 0; h < EMA_NHARM; h++) {
			const double pa = a->P[ch][h], pb = b->P[ch][h];
			ck_assert_msg(pa > 0 && isfinite(pa) && isfinite(pb),
				      "%s %s P%d: %.17g, %.17g", what,
				      ema_channel_names[ch], h + 1, pa, pb);
			worst = fmax(worst, fabs(pa - pb) / pa);
		}
	if (getenv("EMAREF_TEST_VERBOSE"))
		fprintf(stderr, "%s: largest relative difference %.3g\n", what, worst);
	return worst;
}

/* the augmented run's steps are the plain run's (ema_run.c) */
static void same_steps(const ema_case *a, const ema_case *b, const char *what)
{
	ck_assert_msg(a->st.steps == b->st.steps && a->st.rejected == b->st.rejected &&
		      a->st.rhs_evals == b->st.rhs_evals && a->st.crossings == b->st.crossings,
		      "%s: dense %lu steps (%lu rejected, %lu rhs), quadrature %lu (%lu, %lu)",
		      what, a->st.steps, a->st.rejected, a->st.rhs_evals, b->st.steps,
		      b->st.rejected, b->st.rhs_evals);
	ck_assert_msg(a->ns == b->ns, "%s: %zu and %zu samples", what, a->ns, b->ns);
	if (a->ns) {
		ck_assert_msg(memcmp(a->q, b->q, 8 * a->ns * sizeof(double)) == 0 &&
			      memcmp(a->v, b->v, 8 * a->ns * sizeof(double)) == 0 &&
			      memcmp(a->a, b->a, 8 * a->ns * sizeof(double)) == 0,
			      "%s: the sampled states differ", what);
	}
}

static void methods_agree(const char *method, double rtol, double tol, int fault)
{
	ema_case a, b;
	char what[64];
	double rel;

	snprintf(what, sizeof what, "%s, %s case", method, fault ? "faulty" : "normal");
	run_ok(method, rtol, fault, METHODS_SETTLE, EMA_HARM_DENSE, 0, &a);
	run_ok(method, rtol, fault, METHODS_SETTLE, EMA_HARM_AUTO, 0, &b);
	same_steps(&a, &b, what);
	rel = max_rel(&a, &b, what);
	ck_assert_msg(rel <= tol, "%s: dense and quadrature differ by %.17g > %.3g",
		      what, rel, tol);
	ema_case_free(&a);
	ema_case_free(&b);
}

START_TEST(rk45_normal)
{
	methods_agree("rk45", METHODS_RTOL_RK45, METHODS_REL_RK45, 0);
}
END_TEST

START_TEST(rk45_faulty)
{
	methods_agree("rk45", METHODS_RTOL_RK45, METHODS_REL_RK45, 1);
}
END_TEST

START_TEST(radau5_normal)
{
	methods_agree("radau5", METHODS_RTOL_RADAU5, METHODS_REL_RADAU5, 0);
}
END_TEST

START_TEST(radau5_faulty)
{
	methods_agree("radau5", METHODS_RTOL_RADAU5, METHODS_REL_RADAU5, 1);
}
END_TEST

/* the fixed-step setup has no window stops: quadrature is refused, the
 * default falls back to dense */
START_TEST(fixed_step_dense)
{
	ema_case c;
	int rc;

	rc = run_case("rk45-fixed", 1e-6, 0, SHORT_SETTLE, EMA_HARM_QUADRATURE, 0, &c);
	ck_assert_int_eq(rc, EMA_ECONFIG);
	ck_assert_msg(strstr(c.message, "fixed-step") != NULL, "%s", c.message);
	ema_case_free(&c);
	ema_error_clear();
	rc = run_case("rk45-fixed", 1e-6, 0, SHORT_SETTLE, EMA_HARM_AUTO, 0, &c);
	ck_assert_msg(rc == EMA_OK, "%s", c.message);
	ck_assert_int_eq(c.harm_method, EMA_HARM_DENSE);
	ck_assert_str_eq(ema_harm_method_name(c.harm_method), "dense");
	ema_case_free(&c);
	rc = run_case("rk45", 1e-6, 0, SHORT_SETTLE, 7, 0, &c);
	ck_assert_int_eq(rc, EMA_ECONFIG);
	ema_case_free(&c);
	ema_error_clear();
}
END_TEST

START_TEST(short_window_memcheck)
{
	static const char *const integ[2] = { "rk45", "radau5" };

	for (int s = 0; s < 2; s++)
		for (int fault = 0; fault < 2; fault++) {
			ema_case a, b;
			char what[64];
			double rel;

			snprintf(what, sizeof what, "short %s, %s case", integ[s],
				 fault ? "faulty" : "normal");
			run_ok(integ[s], SHORT_RTOL, fault, SHORT_SETTLE, EMA_HARM_DENSE, 1, &a);
			run_ok(integ[s], SHORT_RTOL, fault, SHORT_SETTLE, EMA_HARM_QUADRATURE, 1, &b);
			same_steps(&a, &b, what);
			rel = max_rel(&a, &b, what);
			ck_assert_msg(rel <= SHORT_REL, "%s: dense and quadrature differ "
				      "by %.17g > %.3g", what, rel, SHORT_REL);
			ema_case_free(&a);
			ema_case_free(&b);
		}
}
END_TEST

Suite *make_suite(void)
{
	Suite *s = suite_create("harm_methods");
	TCase *tc = ema_tcase(s, "paper case", 0, 120);

	tcase_add_test(tc, rk45_normal);
	tcase_add_test(tc, rk45_faulty);
	tcase_add_test(tc, radau5_normal);
	tcase_add_test(tc, radau5_faulty);
	tcase_add_test(tc, fixed_step_dense);
	tc = ema_tcase(s, "memcheck", 1, 300);
	tcase_add_test(tc, short_window_memcheck);
	return s;
}

EMA_TEST_MAIN()
