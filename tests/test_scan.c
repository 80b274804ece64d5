/* test_scan.c - the spall's arc coordinate (validation/uq/ema_scan):
 *   - s_f -> (phi_f, k_f) -> the derived s_f of MODEL_SPEC §6 is the
 *     identity to rounding over the whole valid range and every return
 *     tube angle of the ranges, including points next to a multiple of
 *     2 pi (where phi_f - phi_en rounds across a turn);
 *   - every s_f of the valid range gives a configuration the parameter
 *     checks accept, and its ends are Delta_f/2 and Phi - Delta_f/2;
 *   - the nominal spall (phi_f = 0, k_f = 2) is s_f = 0.8 pi + 4 pi;
 *   - near either end, at any spall width, every point is accepted and
 *     lies on the range (issue 22).
 */
#include "ema_error.h"
#include "ema_scan.h"
#include "ema_test.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

START_TEST(arc_round_trip)
{
	ema_params p;
	ema_derived d;
	double lo, hi;
	ema_params_default(&p);
	ck_assert_int_eq(ema_spall_arc_range(&p, &lo, &hi), 0);
	ck_assert_int_eq(ema_params_derive(&p, &d), 0);
	ck_assert_abs(lo, d.span_f / 2, 1e-15);
	ck_assert_abs(hi, d.loaded_arc - d.span_f / 2, 1e-12);
	ck_assert_abs(d.s_f, 0.8 * M_PI + 4 * M_PI, 1e-12);
	double phi;
	int k;
	ema_spall_from_arc(d.s_f, p.theta_pr, &phi, &k);
	ck_assert_abs(phi, 0, 1e-12);
	ck_assert_int_eq(k, 2);
	const double th[3] = { 0.7 * M_PI, 0.8 * M_PI, 0.9 * M_PI };
	for (int t = 0; t < 3; t++) {
		for (int i = 0; i <= 2000; i++) {
			double s = lo + (hi - lo) * i / 2000.0;
			if (i % 7 == 3)	/* next to a multiple of 2 pi */
				s = fmin(hi, fmax(lo, 2 * M_PI * (i % 5) + (i % 2 ? 1e-15 : -1e-15)));
			ema_params q = p;
			ck_assert_int_eq(ema_params_set_number(&q, "geometry.return_tube_angle", th[t],
							       "test"), 0);
			ck_assert_msg(ema_spall_set_arc(&q, s, "test") == 0, "s_f %.17g: %s", s,
				      ema_error_message());
			ck_assert_int_eq(ema_params_derive(&q, &d), 0);
			ck_assert_msg(fabs(d.s_f - s) < 1e-12, "s_f %.17g derived %.17g", s, d.s_f);
			ck_assert(q.phi_f > -M_PI && q.phi_f <= M_PI && q.k_f >= 0 && q.k_f <= 4);
		}
	}
	/* outside the valid range the parameter checks refuse it */
	ema_params q = p;
	ck_assert_int_ne(ema_spall_set_arc(&q, hi + 0.05, "test"), 0);
}
END_TEST

/* Regression (issue 22): a scan near either end of the valid range, at
 * spall widths across (0, d_b) and theta_pr over [0.7 pi, 0.9 pi], gives
 * only points the parameter checks accept (the derived s_f could round
 * an ulp outside [Delta_f/2, Phi - Delta_f/2] and was refused), each on
 * the range, and at the end itself the spall's edge event is the arc's
 * (MODEL_SPEC §7 phases equal, one event time). */
START_TEST(arc_ends_accepted)
{
	for (int w = 0; w <= 10; w++)
		for (int t = 0; t <= 4; t++) {
			ema_params p;
			ema_derived d;
			double lo, hi;
			ema_params_default(&p);
			ck_assert_int_eq(ema_params_set_number(&p, "spall.width",
							       0.0003 + 0.00027 * w, "test"), 0);
			ck_assert_int_eq(ema_params_set_number(&p, "geometry.return_tube_angle",
							       M_PI * (0.7 + 0.05 * t), "test"), 0);
			ck_assert_int_eq(ema_spall_arc_range(&p, &lo, &hi), 0);
			for (int end = 0; end < 2; end++)
				for (int j = 0; j <= 8; j++) {
					double s = end ? hi : lo;
					ema_params q = p;
					for (int n = 0; n < j; n++)
						s = nextafter(s, end ? -INFINITY : INFINITY);
					ck_assert_msg(ema_spall_set_arc(&q, s, "test") == 0,
						      "width %.17g theta_pr %.17g s_f %.17g: %s", q.l_f,
						      q.theta_pr, s, ema_error_message());
					ck_assert_int_eq(ema_params_derive(&q, &d), 0);
					ck_assert_msg(d.s_f >= lo && d.s_f <= hi,
						      "s_f %.17g outside [%.17g, %.17g]", d.s_f, lo, hi);
					if (j == 0 && end == 0)
						ck_assert(d.ph_spall_in == d.ph_enter);
					if (j == 0 && end == 1)
						ck_assert(d.ph_spall_out == d.ph_leave);
				}
		}
}
END_TEST

Suite *make_suite(void)
{
	Suite *s = suite_create("scan");
	tcase_add_test(ema_tcase(s, "arc_round_trip", 1, 30), arc_round_trip);
	tcase_add_test(ema_tcase(s, "arc_ends", 1, 30), arc_ends_accepted);
	return s;
}

EMA_TEST_MAIN()
