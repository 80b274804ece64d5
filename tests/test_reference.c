/* test_reference.c - the double-precision integrators against the shipped
 * certified MPFR references (reference/solutions/, issue 5).
 *
 * For each shipped case (normal; faulty when its file exists) rk45,
 * radau5 and dop853 run the paper case at rtol = 1e-12 over the reference window
 * (two ball-passage periods from the equilibrium, samples t = n/f_s); the
 * test prints, per acceleration channel, the largest difference from the
 * reference's nearest doubles (the a_*_f64 columns, >= 25 certified
 * digits) relative to the reference channel's RMS over the window, and
 * relative to what the tolerance promises (atol_v w: the velocity
 * tolerance of the channel, atol of ema_case = atol_scale rtol scale,
 * times w = sqrt(k_lin / m_n), the contact frequency that turns velocities
 * into accelerations), and asserts
 *     max_n |a(t_n) - a_ref(t_n)| / rms(a_ref) <= REF_FACTOR * rtol_eff,
 * rtol_eff = rtol for rk45 and dop853 and RADAU5's internal 0.1 rtol^(2/3) for
 * radau5 (ema_radau5.h).  REF_FACTOR = 2e5 = 1e4 x 20: the accelerations
 * of the paper case are about 1e-4 of the scale delta_p w^2 that the
 * tolerance controls (RMS 0.006-0.4 m/s^2 against about 80), and 20 is
 * the margin.  Measured (rk45): 2.8e4 rtol (normal) and 5.5e4-6.5e4 rtol
 * (faulty), the same at rtol 1e-11 ... 1e-14, i.e. exactly proportional
 * to the tolerance; the test also asserts that proportionality for rk45
 * (rtol / 10 must cut the worst error by at least REF_CONV), which shows
 * that the double integrator converges to the reference.  The double runs
 * take well under a second each.
 */
#include "ema_test.h"

#include <string.h>

#include "ema_error.h"
#include "ema_params.h"
#include "ema_radau5.h"
#include "ema_run.h"

#ifndef REF_RTOL
#define REF_RTOL 1e-11
#endif
#define REF_FACTOR 2e5		/* allowed: max error / RMS <= 2e5 rtol_eff */
#define REF_CONV 5.0		/* rk45: rtol / 10 cuts the worst error >= 5 x */
#define REF_MAXS 4096
#define NQ 24

typedef struct ref_data {
	size_t ns;
	double t[REF_MAXS];
	double a[REF_MAXS][EMA_NDOF];	/* accelerations, nearest doubles */
} ref_data;

/* Reads DIR/reference/solutions/reference-<case>-samples.csv; returns 0
 * when the file does not exist, 1 when read. */
static int ref_read(const char *name, ref_data *r)
{
	char path[4096], *text, *line, *save = NULL;
	int header = 1;

	snprintf(path, sizeof path, "%s/reference/solutions/reference-%s-samples.csv",
		 ema_test_src(), name);
	text = ema_test_slurp(path);
	if (!text)
		return 0;
	r->ns = 0;
	for (line = strtok_r(text, "\n", &save); line; line = strtok_r(NULL, "\n", &save)) {
		char *f, *s2 = NULL;
		int col = 0;
		if (line[0] == '#')
			continue;
		if (header) {
			header = 0;
			continue;
		}
		ck_assert_msg(r->ns < REF_MAXS, "%s: too many rows", path);
		for (f = strtok_r(line, ",", &s2); f; f = strtok_r(NULL, ",", &s2), col++) {
			/* n, t, 24 certified decimals, 24 nearest doubles */
			if (col == 1)
				r->t[r->ns] = strtod(f, NULL);
			else if (col >= 2 + NQ + 16 && col < 2 + 2 * NQ)
				r->a[r->ns][col - (2 + NQ + 16)] = strtod(f, NULL);
		}
		ck_assert_msg(col == 2 + 2 * NQ, "%s: row %zu has %d columns", path, r->ns, col);
		r->ns++;
	}
	free(text);
	return 1;
}

/* Run method at rtol over the reference window, print the errors, return
 * the worst max error / RMS over the channels. */
static double run_against(const ref_data *r, const double *rms, const char *name,
			  int fault, const char *method, double rtol, int quiet)
{
	ema_params p;
	ema_derived d;
	ema_case c;
	ema_case_opts o = { .keep_samples = 1 };
	char buf[64];
	double worst = 0, worst_p = 0, err[EMA_NDOF], prom[EMA_NDOF], w, reff;
	int rc, radau = !strcmp(method, "radau5");

	ema_params_default(&p);
	snprintf(buf, sizeof buf, "solver.method=%s", method);
	ck_assert_int_eq(ema_params_set(&p, buf, "test_reference"), EMA_OK);
	ck_assert_int_eq(ema_params_set(&p, fault ? "model.fault=spall" : "model.fault=none",
					"test_reference"), EMA_OK);
	snprintf(buf, sizeof buf, "solver.rtol=%.17g", rtol);
	ck_assert_int_eq(ema_params_set(&p, buf, "test_reference"), EMA_OK);
	ck_assert_int_eq(ema_params_derive(&p, &d), EMA_OK);
	w = sqrt(d.k_lin / p.m_n);
	/* RADAU5's convention: its error control works at the internal
	 * tolerance 0.1 rtol^(2/3) (ema_radau5.h) */
	reff = radau ? ema_radau_internal_rtol(rtol) : rtol;
	/* the reference window: samples t_n = n/f_s < 2 T_b */
	o.t_end = r->t[r->ns - 1] + 0.5 / p.sample_rate;
	rc = ema_case_run(&p, &o, &c);
	ck_assert_msg(rc == EMA_OK, "%s %s: %s", method, name, c.message);
	ck_assert_msg(c.ns == r->ns, "%s %s: %zu samples, reference %zu", method, name,
		      c.ns, r->ns);
	for (int ch = 0; ch < EMA_NDOF; ch++) {
		double e = 0;
		for (size_t n = 0; n < r->ns; n++) {
			ck_assert_abs(c.t[n], r->t[n], 1e-15);
			e = fmax(e, fabs(c.a[EMA_NDOF * n + ch] - r->a[n][ch]));
		}
		prom[ch] = e / (w * c.atol[EMA_NDOF + ch] * reff / rtol);
		worst_p = fmax(worst_p, prom[ch]);
		err[ch] = e / rms[ch];
		worst = fmax(worst, err[ch]);
	}
	if (!quiet) {
		fprintf(stderr, "%s, %s, rtol %.0e (%lu steps, %lu crossings located): "
			"max |a - a_ref| / rms(a_ref):", name, method, rtol, c.st.steps,
			c.st.crossings);
		for (int ch = 0; ch < EMA_NDOF; ch++)
			fprintf(stderr, " %s %.2e", ema_channel_names[ch], err[ch]);
		fprintf(stderr, "\n    / (atol_v w):");
		for (int ch = 0; ch < EMA_NDOF; ch++)
			fprintf(stderr, " %s %.2f", ema_channel_names[ch], prom[ch]);
		fprintf(stderr, "\n    worst %.2e of the RMS = %.0f rtol_eff (rtol_eff %.2g; "
			"allowed %.0e)\n", worst, worst / reff, reff, REF_FACTOR);
	}
	for (int ch = 0; ch < EMA_NDOF; ch++)
		ck_assert_msg(err[ch] <= REF_FACTOR * reff,
			      "%s %s, %s: max error / RMS %.17g > %g x rtol_eff %g", name, method,
			      ema_channel_names[ch], err[ch], REF_FACTOR, reff);
	ema_case_free(&c);
	return worst;
}

static void against_reference(const char *name, int fault)
{
	static ref_data r;
	double rms[EMA_NDOF], e1, e2;

	if (!ref_read(name, &r)) {
		fprintf(stderr, "reference-%s-samples.csv not shipped: skipped\n", name);
		return;
	}
	ck_assert(r.ns > 100);
	for (int ch = 0; ch < EMA_NDOF; ch++) {
		double s = 0;
		for (size_t n = 0; n < r.ns; n++)
			s += r.a[n][ch] * r.a[n][ch];
		rms[ch] = sqrt(s / (double)r.ns);
		ck_assert_msg(rms[ch] > 0, "%s %s: zero RMS", name, ema_channel_names[ch]);
	}
	e1 = run_against(&r, rms, name, fault, "rk45", REF_RTOL, 0);
	run_against(&r, rms, name, fault, "radau5", REF_RTOL, 0);
	run_against(&r, rms, name, fault, "dop853", REF_RTOL, 0);
	/* convergence to the reference: rk45 at rtol / 10 */
	e2 = run_against(&r, rms, name, fault, "rk45", REF_RTOL / 10, 1);
	fprintf(stderr, "%s, rk45: worst error %.3e at rtol %.0e, %.3e at %.0e (ratio %.2f)\n",
		name, e1, REF_RTOL, e2, REF_RTOL / 10, e1 / e2);
	ck_assert_msg(e1 >= REF_CONV * e2, "%s rk45: rtol / 10 cut the error only from "
		      "%.17g to %.17g", name, e1, e2);
}

START_TEST(test_normal)
{
	against_reference("normal", 0);
}
END_TEST

START_TEST(test_faulty)
{
	against_reference("faulty", 1);
}
END_TEST

Suite *make_suite(void)
{
	Suite *s = suite_create("reference");
	TCase *tc;

	tc = ema_tcase(s, "normal", 0, 60);
	tcase_add_test(tc, test_normal);
	tc = ema_tcase(s, "faulty", 0, 60);
	tcase_add_test(tc, test_faulty);
	return s;
}

EMA_TEST_MAIN()
