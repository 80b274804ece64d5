/* test_ref_generator.c - the reference generator as a library module
 * (validation/run/ema_reference.h), on a short window: the paper case,
 * normal, samples over [0, 2 ms) from a reference run at 64 bits and a
 * check run at 96 bits.  Asserted: the sample count, the certified digits
 * of every quantity (at least the floor measured when this test was
 * written), the claim itself (every sample of the check run lies within
 * the certified bound, max |reference - check| of its quantity, of the
 * shipped 192-bit reference reference/solutions/reference-normal-samples.csv),
 * and that the files it writes read back (the CSV's first samples equal
 * the record's nearest doubles).  Also the MPFR case runner
 * (validation/run/ema_mp_run.h) against the same shipped samples.
 */
#include "ema_test.h"

#include <mpfr.h>
#include <string.h>

#include "ema_error.h"
#include "ema_params.h"
#include "ema_reference.h"
#include "ema_mp_run.h"

#define WINDOW 0.002
#define MAXS 64
/* certified digits at 64/96 bits, rtol 1e-15/1e-19: measured 9 .. 16 */
#define DIGITS_FLOOR 9

/* The *_f64 columns of the first n rows of a samples CSV into v[row][q]. */
static int read_f64(const char *path, double v[][EMA_REF_NQ], int nmax)
{
	FILE *f = fopen(path, "r");
	char line[16384];
	int col[EMA_REF_NQ], n = 0;

	if (!f)
		return -1;
	for (int q = 0; q < EMA_REF_NQ; q++)
		col[q] = -1;
	while (fgets(line, sizeof line, f)) {
		char *save = NULL, *tok;
		int c = 0;
		if (line[0] == '#')
			continue;
		if (col[0] < 0) {	/* the header */
			for (tok = strtok_r(line, ",\n", &save); tok; tok = strtok_r(NULL, ",\n", &save), c++)
				for (int q = 0; q < EMA_REF_NQ; q++) {
					char name[64];
					ema_reference_quantity(q, name, sizeof name);
					strcat(name, "_f64");
					if (!strcmp(tok, name))
						col[q] = c;
				}
			continue;
		}
		if (n >= nmax)
			break;
		for (tok = strtok_r(line, ",\n", &save); tok; tok = strtok_r(NULL, ",\n", &save), c++)
			for (int q = 0; q < EMA_REF_NQ; q++)
				if (col[q] == c)
					v[n][q] = strtod(tok, NULL);
		n++;
	}
	fclose(f);
	return n;
}

START_TEST(short_window)
{
	ema_params p;
	ema_derived d;
	ema_reference r;
	ema_ref_spec s = { .window = WINDOW, .periods = 0, .t_settle = 0,
			   .set = EMA_MP_PARAMS_BINARY64, .bits = 64, .bits_check = 96,
			   .rtol = 1e-15, .rtol_check = 1e-19, .check = 1 };
	static double shipped[MAXS][EMA_REF_NQ], written[MAXS][EMA_REF_NQ];
	char path[4096], jpath[4300], name[64];
	char *dir = ema_test_tmpdir();
	int ns, nw;

	ema_params_default(&p);
	ck_assert_int_eq(ema_params_derive(&p, &d), 0);
	ck_assert_msg(ema_reference_compute(&p, &d, &s, &r) == 0, "%s", ema_error_message());
	ck_assert_int_eq((int)r.best->ns, 52);	/* t = n / 25.6 kHz < 2 ms */
	ck_assert_ptr_eq(r.best, &r.rb);
	for (int q = 0; q < EMA_REF_NQ; q++) {
		ema_reference_quantity(q, name, sizeof name);
		ck_assert_msg(r.digits[q] >= DIGITS_FLOOR && r.digits[q] <= r.cap,
			      "%s: %d certified digits", name, r.digits[q]);
	}
	snprintf(path, sizeof path, "%s/reference/solutions/reference-normal-samples.csv",
		 ema_test_src());
	ns = read_f64(path, shipped, MAXS);
	ck_assert_msg(ns >= 52, "%s: %d rows", path, ns);
	int dmin = 99, dmax = 0;
	double wmax = 0;
	for (int q = 0; q < EMA_REF_NQ; q++) {
		dmin = r.digits[q] < dmin ? r.digits[q] : dmin;
		dmax = r.digits[q] > dmax ? r.digits[q] : dmax;
	}
	for (int q = 0; q < EMA_REF_NQ; q++) {
		double worst = 0;
		for (size_t n = 0; n < r.best->ns; n++) {
			double v = mpfr_get_d(r.best->samp + EMA_REF_NQ * n + q, MPFR_RNDN);
			/* the shipped value is a double: allow its rounding */
			double tol = r.err[q] + 2 * DBL_EPSILON * fabs(shipped[n][q]);
			worst = fmax(worst, fabs(v - shipped[n][q]) / tol);
		}
		wmax = fmax(wmax, worst);
		ema_reference_quantity(q, name, sizeof name);
		ck_assert_msg(worst <= 1.0, "%s: |check - shipped| is %.17g of the certified bound %.3g",
			      name, worst, r.err[q]);
	}
	fprintf(stderr, "reference 2 ms, 64/96 bits: certified digits %d .. %d; "
		"|check - shipped 192-bit| at most %.3g of the certified bound\n", dmin, dmax, wmax);
	/* the files */
	ck_assert_msg(ema_reference_write(&r, &p, &d, dir, "ref", "normal", "test", 0.0,
					  jpath, sizeof jpath) == 0, "%s", ema_error_message());
	ck_assert_ptr_nonnull(strstr(jpath, "ref.json"));
	snprintf(path, sizeof path, "%s/ref-samples.csv", dir);
	nw = read_f64(path, written, MAXS);
	ck_assert_int_eq(nw, 52);
	for (int n = 0; n < nw; n++)
		for (int q = 0; q < EMA_REF_NQ; q++)
			ck_assert_msg(written[n][q] == mpfr_get_d(r.best->samp + EMA_REF_NQ * n + q, MPFR_RNDN),
				      "row %d column %d: %.17g", n, q, written[n][q]);
	ema_reference_free(&r);
	ema_reference_free(&r);	/* idempotent */
	ema_test_rmdir(dir);
}
END_TEST

/* The MPFR case runner (ema_mp_run.h, `simulate --solver mpfr`): 1 ms
 * at 64 bits, rtol 1e-14; its accelerations (frame-free) against the
 * shipped reference within 1e-9 of each channel's largest value (measured
 * 8.5e-11: the accelerations are about 1e-4 of the scale the tolerance
 * controls, README of reference/solutions) and its work counters in the
 * one ema_stats. */
START_TEST(mp_case_run)
{
	ema_params p;
	ema_derived d;
	ema_case c;
	static double shipped[MAXS][EMA_REF_NQ];
	char path[4096];
	double worst = 0;
	int ns;

	ema_params_default(&p);
	p.t_end = 1e-3;
	p.rtol = 1e-14;
	ck_assert_int_eq(ema_params_derive(&p, &d), 0);
	ck_assert_msg(ema_mp_case_run(&p, &d, 64, &c) == 0, "%s", ema_error_message());
	ck_assert_str_eq(c.method, ema_mp_steppers[0]->name);
	ck_assert_int_eq((int)c.ns, 26);	/* t = n / 25.6 kHz < 1 ms */
	ck_assert(c.st.steps > 0 && c.st.rhs_evals > c.st.steps && c.st.column_max >= c.st.column_min);
	ck_assert_int_eq(c.harm_ok, 0);
	snprintf(path, sizeof path, "%s/reference/solutions/reference-normal-samples.csv",
		 ema_test_src());
	ns = read_f64(path, shipped, MAXS);
	ck_assert(ns >= 26);
	for (int ch = 0; ch < 8; ch++) {
		double amax = 0, e = 0;
		for (size_t n = 0; n < c.ns; n++) {
			amax = fmax(amax, fabs(shipped[n][16 + ch]));
			e = fmax(e, fabs(c.a[8 * n + ch] - shipped[n][16 + ch]));
		}
		worst = fmax(worst, e / amax);
	}
	fprintf(stderr, "mpfr case runner, 1 ms at 64 bits, rtol 1e-14: accelerations within %.3g "
		"of their largest value of the shipped reference\n", worst);
	ck_assert_msg(worst <= 1e-9, "accelerations off by %.17g", worst);
	ema_case_free(&c);
}
END_TEST

START_TEST(bad_spec)
{
	ema_params p;
	ema_derived d;
	ema_reference r;
	ema_ref_spec s = { .window = 0, .periods = 0, .bits = 64, .bits_check = 96,
			   .rtol = 1e-15, .rtol_check = 1e-19, .check = 1 };

	ema_params_default(&p);
	ck_assert_int_eq(ema_params_derive(&p, &d), 0);
	ck_assert_int_eq(ema_reference_compute(&p, &d, &s, &r), EMA_ECONFIG);
	ck_assert_ptr_nonnull(strstr(ema_error_message(), "nothing to compute"));
	ema_reference_free(&r);
	s.window = WINDOW;
	s.bits_check = 64;	/* does not tighten */
	ck_assert_int_eq(ema_reference_compute(&p, &d, &s, &r), EMA_ECONFIG);
	ck_assert_ptr_nonnull(strstr(ema_error_message(), "tighten"));
	ema_reference_free(&r);
}
END_TEST

Suite *make_suite(void)
{
	Suite *s = suite_create("ref_generator");
	TCase *tc = ema_tcase(s, "short_window", 0, 120);

	tcase_add_test(tc, short_window);
	tc = ema_tcase(s, "mp_case_run", 0, 60);
	tcase_add_test(tc, mp_case_run);
	tc = ema_tcase(s, "bad_spec", 1, 10);
	tcase_add_test(tc, bad_spec);
	return s;
}

EMA_TEST_MAIN()
