/* test_agreement.c - rk45 and radau5 on the paper case (issue 4, layer 3
 * of STYLE.md: cross-method agreement on the model itself).
 *
 * The criterion of issue 4: over t_settle = 0.25 s plus one ball-passage
 * period, normal and faulty, the exact harmonics (MODEL_SPEC §10) of the
 * two integrators agree to AGREE_REL = 1e-7 relative on every channel and
 * harmonic whose amplitude exceeds AGREE_FLOOR = 1e-6 of the largest.
 *
 * The tolerances are those of the report's agreement table
 * (EMA_AGREE_RTOL_RK45, EMA_AGREE_RTOL_RADAU5 in validation/report/ema_report.c;
 * keep both in step): rk45 at rtol 1e-12 and radau5 at 1e-11, with the
 * per-coordinate absolute tolerances of ema_model_scales().  At a common
 * rtol the two differ by 5.4e-7 (normal) and 7.0e-7 (faulty) at 1e-10 and
 * 8.1e-8 / 1.5e-7 at 1e-11 (the smallest harmonics above the floor, x_s
 * and z_s, are 2e-5 .. 5e-5 of the largest), so issue 4's criterion does
 * not hold at rtol 1e-10.  Against the MPFR per-period harmonics
 * (reference/solutions/harmonics-*.json) rk45 converges with rtol, while
 * radau5 is most accurate near 1e-11 and not better when tightened
 * (faulty z_s P1 at 1e-12: 2e-7 off).  Measured here: 7.95e-8 (normal,
 * x_s P2) and 3.6e-8 (faulty): the normal case passes with a margin of
 * only 1.26.
 * Since issue 10 radau5 holds its error estimate to rtol itself (no
 * 0.1 rtol^(2/3)), and the smallest harmonics are erratic at the 1e-7
 * level against the MPFR values: normal x_s P2 2.5e-7 off at 1e-11 and
 * 2.7e-7 at 1e-12, 1.3e-8 at 1e-10; faulty z_s P1 1.1e-7 at 1e-9 and
 * 2.6e-7 at 1e-10 (`emaref simulate --solver radau5 [--fault spall]
 * --set simulation.t_settle=0.25 --t-end 0.2748`), while rk45 at 1e-12 is
 * within 2e-8.  Issue 4's criterion is therefore checked at the tolerance
 * radau5 was validated at: 0.1 (1e-11)^(2/3), the internal tolerance of
 * the old radau5 at 1e-11 to 1e-15 relative (report --quick: 24783 steps
 * against 24784 before, normal).  The
 * erratic 1e-7 level of radau5 on harmonics 3e-5 of the largest is an
 * open finding (issue 10 report); `emaref verify` bounds it by u_num.
 * Both drivers locate the contact crossings over the spall (C^1 points).
 *
 * The memcheck case runs the first 10 ms of the same model (both cases; the
 * faulty one crosses the spall and its impact) and compares the sampled
 * accelerations channel by channel relative to their RMS.  Samples come
 * from the dense output (radau5's collocation polynomial is of order 3
 * inside a step) and the model turns a state error into an acceleration
 * error multiplied by the contact stiffness over the mass (~5e8 s^-2), so
 * they agree far less well than the step-end values: measured 5.1e-5
 * (normal, z_n) and 1.7e-7 (faulty, whose RMS is larger); SHORT_REL =
 * 1e-4.  That amplification is why the exact harmonics integrate the
 * velocities by parts (validation/run/ema_run.c).  EMAREF_TEST_VERBOSE=1
 * prints the measured values.
 */
#include "ema_test.h"
#include "ema_run.h"
#include "ema_error.h"

#include <float.h>
#include <string.h>

#define AGREE_SETTLE 0.25
#define AGREE_RTOL_RK45 1e-12
/* = 0.1 (1e-11)^(2/3): the internal tolerance of the old radau5 at 1e-11 */
#define AGREE_RTOL_RADAU5 4.641588833612779e-09
#define AGREE_REL 1e-7
#define AGREE_FLOOR 1e-6

/* memcheck variant: run length and the agreement of the samples (see the
 * top) */
#define SHORT_T_END 0.010
#define SHORT_REL 1e-4

static void set(ema_params *p, const char *fmt, double v)
{
	char buf[128];

	snprintf(buf, sizeof buf, fmt, v);
	ck_assert_msg(ema_params_set(p, buf, "test_agreement") == EMA_OK,
		      "%s: %s", buf, ema_error_message());
}

static void run_case(const char *method, double rtol, int fault, double t_end,
		     int samples, ema_case *c)
{
	ema_params p;
	ema_derived d;
	ema_case_opts o = { .harmonics = !samples, .keep_samples = samples };
	char buf[64];
	int rc;

	ema_params_default(&p);
	snprintf(buf, sizeof buf, "solver.method=%s", method);
	ck_assert_int_eq(ema_params_set(&p, buf, "test_agreement"), EMA_OK);
	ck_assert_int_eq(ema_params_set(&p, fault ? "model.fault=spall" :
					"model.fault=none", "test_agreement"), EMA_OK);
	set(&p, "solver.rtol=%.17g", rtol);
	set(&p, "simulation.t_settle=%.17g", AGREE_SETTLE);
	ck_assert_int_eq(ema_params_derive(&p, &d), EMA_OK);
	o.t_end = t_end > 0 ? t_end : AGREE_SETTLE + d.T_b;
	rc = ema_case_run(&p, &o, c);
	ck_assert_msg(rc == EMA_OK, "%s, %s: %s", method, fault ? "faulty" : "normal",
		      c->message);
	ck_assert_msg(samples || c->harm_ok, "%s: no harmonics window", method);
}

static void harmonics_agree(int fault)
{
	ema_case a, b;
	double big = 0, worst = 0;
	int nchk = 0;

	run_case("rk45", AGREE_RTOL_RK45, fault, 0, 0, &a);
	run_case("radau5", AGREE_RTOL_RADAU5, fault, 0, 0, &b);
	ck_assert_int_eq(a.harm_K, 1);
	ck_assert_int_eq(b.harm_K, 1);
	for (int ch = 0; ch < EMA_NDOF; ch++)
		for (int h = 0; h < EMA_NHARM; h++)
			big = fmax(big, a.P[ch][h]);
	ck_assert_msg(big > 0 && isfinite(big), "largest amplitude %.17g", big);
	for (int ch = 0; ch < EMA_NDOF; ch++)
		for (int h = 0; h < EMA_NHARM; h++) {
			const double pa = a.P[ch][h], pb = b.P[ch][h];
			double rel;

			if (!(pa > AGREE_FLOOR * big))
				continue;
			nchk++;
			rel = fabs(pa - pb) / pa;
			worst = fmax(worst, rel);
			ck_assert_msg(rel <= AGREE_REL,
				      "%s case, %s P%d: rk45 %.17g, radau5 %.17g, "
				      "relative difference %.17g > %.3g (amplitude %.3g "
				      "of the largest)", fault ? "faulty" : "normal",
				      ema_channel_names[ch], h + 1, pa, pb, rel, AGREE_REL, pa / big);
		}
	/* every harmonic of the paper case is above the floor */
	ck_assert_int_eq(nchk, EMA_NDOF * EMA_NHARM);
	if (getenv("EMAREF_TEST_VERBOSE"))
		fprintf(stderr, "%s: largest relative difference %.3g\n",
			fault ? "faulty" : "normal", worst);
	ema_case_free(&a);
	ema_case_free(&b);
}

START_TEST(paper_case_normal)
{
	harmonics_agree(0);
}
END_TEST

START_TEST(paper_case_faulty)
{
	harmonics_agree(1);
}
END_TEST

/* A few milliseconds of the paper case: the sampled accelerations of both
 * integrators agree channel by channel to SHORT_REL of the channel's RMS. */
START_TEST(short_samples_memcheck)
{
	for (int fault = 0; fault < 2; fault++) {
		ema_case a, b;

		run_case("rk45", AGREE_RTOL_RK45, fault, SHORT_T_END, 1, &a);
		run_case("radau5", AGREE_RTOL_RADAU5, fault, SHORT_T_END, 1, &b);
		ck_assert_msg(a.ns == b.ns && a.ns > 50, "sample counts %zu, %zu",
			      a.ns, b.ns);
		for (int ch = 0; ch < EMA_NDOF; ch++) {
			double ss = 0, dmax = 0, rms;

			for (size_t k = 0; k < a.ns; k++) {
				const double x = a.a[8 * k + ch];
				ss += x * x;
				dmax = fmax(dmax, fabs(x - b.a[8 * k + ch]));
			}
			rms = sqrt(ss / (double)a.ns);
			if (getenv("EMAREF_TEST_VERBOSE"))
				fprintf(stderr, "%s a_%s: %.3g of the RMS\n", fault ?
					"faulty" : "normal", ema_channel_names[ch], dmax / rms);
			ck_assert_msg(rms > 0 && dmax <= SHORT_REL * rms,
				      "%s case, a_%s: largest difference %.17g, RMS %.17g, "
				      "ratio %.17g > %.3g", fault ? "faulty" : "normal",
				      ema_channel_names[ch], dmax, rms, dmax / rms, SHORT_REL);
		}
		ema_case_free(&a);
		ema_case_free(&b);
	}
}
END_TEST

Suite *make_suite(void)
{
	Suite *s = suite_create("agreement");
	TCase *tc = ema_tcase(s, "paper case", 0, 120);

	tcase_add_test(tc, paper_case_normal);
	tcase_add_test(tc, paper_case_faulty);
	tc = ema_tcase(s, "memcheck", 1, 300);
	tcase_add_test(tc, short_samples_memcheck);
	return s;
}

EMA_TEST_MAIN()
