/* test_model.c - the double-precision model of MODEL_SPEC §4-§9 against
 * the specification: layer 1 (values), layer 4-style oracles computed here
 * independently (MPFR for the deformation, long double for the force sums),
 * the segment rule, the equilibrium and the Jacobian; the spall at either
 * end of the loaded arc (events, ball sets, runs of every double method). */
#include "ema_test.h"
#include "ema_error.h"
#include "ema_model.h"
#include "ema_run.h"

#include <float.h>
#include <mpfr.h>
#include <string.h>

static ema_model *make(const char *set1, const char *set2)
{
	ema_params p;
	ema_model *m = NULL;

	ema_params_default(&p);
	if (set1)
		ck_assert_int_eq(ema_params_set(&p, set1, "test"), 0);
	if (set2)
		ck_assert_int_eq(ema_params_set(&p, set2, "test"), 0);
	ck_assert_msg(ema_model_create(&m, &p) == 0, "%s", ema_error_message());
	return m;
}

/* a time well inside the segment after the first entry */
static double mid_time(const ema_model *m, double frac)
{
	return frac * ema_model_derived(m)->T_b;
}

START_TEST(zero_deformation_gives_preload_share)
{
	ema_model *m = make(NULL, NULL);
	const ema_derived *d = ema_model_derived(m);
	const ema_params *p = ema_model_params(m);
	double q[8] = { 0 }, t = mid_time(m, 0.3);
	ema_ballset bs;
	ema_forces f;

	ema_model_segment(m, t, t);
	ema_ballset_at(d, EMA_FAULT_NONE, t, &bs);
	ema_model_forces(m, t, q, &f);
	/* every loaded ball carries F_p/N axially (Eq. 19 read backwards) */
	ck_assert_rel(f.F_nz, bs.M * p->F_p / d->n_loaded, 1e-13);
	ck_assert_int_eq(bs.M, 119);
	ema_model_free(m);
}
END_TEST

START_TEST(deformation_is_cancellation_free)
{
	ema_model *m = make(NULL, NULL);
	const ema_derived *d = ema_model_derived(m);
	const ema_params *p = ema_model_params(m);
	mpfr_t A, B, D, e, r;
	double worst = 0;

	mpfr_inits2(256, A, B, D, e, r, (mpfr_ptr)0);
	for (int k = 0; k <= 1000; k++) {
		double dd = -d->delta_p + 11.0 * d->delta_p * k / 1000.0;
		double got = ema_model_delta(m, dd);
		/* delta = sqrt((l_p sa + d cb)^2 + (l_p ca)^2) - l_p + delta_p,
		 * with every binary64 input taken exactly */
		/* sin and cos of the binary64 angles at 256 bits, so that
		 * sin^2 + cos^2 = 1 holds as in the mathematics */
		mpfr_set_d(r, p->beta, MPFR_RNDN);
		mpfr_cos(r, r, MPFR_RNDN);
		mpfr_mul_d(e, r, dd, MPFR_RNDN);
		mpfr_set_d(r, p->alpha, MPFR_RNDN);
		mpfr_sin_cos(A, B, r, MPFR_RNDN);
		mpfr_mul_d(A, A, d->l_p, MPFR_RNDN);
		mpfr_add(A, A, e, MPFR_RNDN);
		mpfr_sqr(A, A, MPFR_RNDN);
		mpfr_mul_d(B, B, d->l_p, MPFR_RNDN);
		mpfr_sqr(B, B, MPFR_RNDN);
		mpfr_add(D, A, B, MPFR_RNDN);
		mpfr_sqrt(D, D, MPFR_RNDN);
		mpfr_sub_d(r, D, d->l_p, MPFR_RNDN);
		mpfr_add_d(r, r, d->delta_p, MPFR_RNDN);
		double want = mpfr_get_d(r, MPFR_RNDN);
		double err = fabs(got - want) / fmax(d->delta_p, fabs(want));
		if (err > worst)
			worst = err;
	}
	mpfr_clears(A, B, D, e, r, (mpfr_ptr)0);
	mpfr_free_cache();
	/* a few ulps of max(delta_p, |delta|); the naive D - l_p + delta_p
	 * loses log10(l_p/delta_p) ~ 3.3 digits (~1e-13) */
	ck_assert_msg(worst <= 4 * DBL_EPSILON, "max |delta - ref| / max(delta_p, |ref|) = %.17g", worst);
	ema_model_free(m);
}
END_TEST

/* force totals summed independently in long double with direct sin/cos */
static void ref_forces(const ema_model *m, double t, const double *q,
		       int spall, long double *F)
{
	const ema_derived *d = ema_model_derived(m);
	const ema_params *p = ema_model_params(m);
	ema_ballset bs;
	long double sa = sinl(p->alpha), ca = cosl(p->alpha), sb = sinl(p->beta),
		    cb = cosl(p->beta);
	long double dx = q[1] - q[0], dy = q[3] - q[2];
	long double dz = (long double)q[5] - q[4] - (long double)d->eta * q[6];

	ema_ballset_at(d, spall ? EMA_FAULT_SPALL : EMA_FAULT_NONE, t, &bs);
	F[0] = F[1] = F[2] = 0;
	for (int i = 0; i < bs.M; i++) {
		long double s = (long double)d->omega_bs * (t - bs.t_ref) + i * (long double)d->theta;
		long double phi = d->phi_en + s;
		long double u = dx * sinl(phi) + dy * cosl(phi);
		long double df = 0;
		if (i == bs.spall_ball) {
			long double xi = 0.5L * p->d_s * (s - d->s_f);
			long double a = 0.5L * p->l_f - fabsl(xi);
			if (a > 0)
				df = 0.5L * p->d_b - sqrtl(0.25L * p->d_b * p->d_b - a * a);
		}
		long double proj[2] = { u * sb + dz * cb - df, u * cb + dz * sb - df };
		long double k[2] = { d->k_n * sa * cb, d->k_n * ca * cb }, Fb[2];
		for (int j = 0; j < 2; j++) {
			long double A = d->l_p * sa + proj[j] * cb;
			long double D = sqrtl(A * A + d->l_p * ca * d->l_p * ca);
			long double del = (D - d->l_p) + d->delta_p;
			Fb[j] = del > 0 ? k[j] * d->l_p / D * del * sqrtl(del) : 0;
		}
		F[2] += Fb[0];
		F[0] += Fb[1] * sinl(phi);
		F[1] += Fb[1] * cosl(phi);
	}
	if (bs.impact) {
		F[2] += d->F_f * sa;
		F[0] += d->F_f * ca * sinl(p->phi_f);
		F[1] += d->F_f * ca * cosl(p->phi_f);
	}
}

START_TEST(force_sums_against_long_double)
{
	ema_model *mm[2] = { make(NULL, NULL), make("model.fault=spall", NULL) };
	unsigned seed = 12345;
	double worst = 0;

	for (int w = 0; w < 2; w++) {
		ema_model *m = mm[w];
		const ema_derived *d = ema_model_derived(m);
		for (int k = 0; k < 400; k++) {
			double q[8], t;
			long double F[3];
			ema_forces f;
			seed = seed * 1103515245u + 12345u;
			t = (seed % 100000) / 100000.0 * 3 * d->T_b;
			for (int i = 0; i < 8; i++) {
				seed = seed * 1103515245u + 12345u;
				q[i] = ((seed % 20001) / 10000.0 - 1.0) * 2 * d->delta_p;
			}
			q[6] /= d->eta;
			ema_model_segment(m, NAN, NAN);
			ema_model_forces(m, t, q, &f);
			ref_forces(m, t, q, w, F);
			double scale = ema_model_params(m)->F_p;
			double e = fmax(fabs(f.F_nz - (double)F[2]),
					fmax(fabs(f.F_nx - (double)F[0]), fabs(f.F_ny - (double)F[1]))) / scale;
			if (e > worst)
				worst = e;
		}
	}
	ck_assert_msg(worst < 1e-13, "max force difference / F_p = %.17g", worst);
	ema_model_free(mm[0]);
	ema_model_free(mm[1]);
}
END_TEST

START_TEST(event_sequence)
{
	ema_model *m = make("model.fault=spall", NULL);
	const ema_derived *d = ema_model_derived(m);
	/* the fractions of T_b of MODEL_SPEC §7, in time order */
	const struct { int kind; double frac; } want[] = {
		{ EMA_EV_SPALL_IN, 0.2111997529 }, { EMA_EV_IMPACT, 0.3686800678 },
		{ EMA_EV_IMPACT_END, 0.3698907446 }, { EMA_EV_SPALL_OUT, 0.5261603828 },
		{ EMA_EV_LEAVE, 0.7373601357 }, { EMA_EV_ENTER, 1.0 },
	};
	double t = 0;

	for (int per = 0; per < 3; per++)
		for (int k = 0; k < 6; k++) {
			enum ema_event_kind kind;
			t = ema_event_next(d, EMA_FAULT_SPALL, t, &kind);
			ck_assert_int_eq(kind, want[k].kind);
			ck_assert_abs(t / d->T_b, per + want[k].frac, 1e-9 * (per + 1));
		}
	/* strictly after: asking at an event time gives the next one */
	double t1 = ema_event_next(d, EMA_FAULT_NONE, 0.0, NULL);
	ck_assert(ema_event_next(d, EMA_FAULT_NONE, t1, NULL) > t1);
	ema_model_free(m);
}
END_TEST

START_TEST(segment_end_is_left_limit)
{
	ema_model *m = make(NULL, NULL);
	const ema_derived *d = ema_model_derived(m);
	double t_leave = ema_event_next(d, EMA_FAULT_NONE, 0.0, NULL);
	double t_next = ema_event_next(d, EMA_FAULT_NONE, t_leave, NULL);
	double y[16] = { 0 }, f_end[16], f_left[16], f_right[16];

	ck_assert_int_eq(ema_model_initial(m, y), 0);
	/* segment [0, t_leave]: at its end point the leaving ball still counts */
	ema_model_segment(m, 0.0, t_leave);
	ema_model_rhs(m, t_leave, y, f_end);
	ema_model_rhs(m, t_leave * (1 - 1e-9), y, f_left);
	ema_model_segment(m, t_leave, t_next);
	ema_model_rhs(m, t_leave, y, f_right);
	for (int i = 8; i < 16; i++)
		ck_assert_abs(f_end[i], f_left[i], 1e-5 * fabs(f_left[i]) + 1e-12);
	/* the next segment has one ball fewer: a jump in the z_n acceleration */
	ck_assert_msg(fabs(f_right[8 + EMA_ZN] - f_end[8 + EMA_ZN]) >
		      1e3 * fabs(f_end[8 + EMA_ZN] - f_left[8 + EMA_ZN]),
		      "no jump across the leave event: %.17g vs %.17g",
		      f_right[8 + EMA_ZN], f_end[8 + EMA_ZN]);
	ema_model_free(m);
}
END_TEST

START_TEST(equilibrium_residual)
{
	const char *profiles[] = { "model.profile=paper", "model.profile=consistent" };

	for (int k = 0; k < 2; k++) {
		for (int fault = 0; fault < 2; fault++) {
			ema_model *m = make(profiles[k], fault ? "model.fault=spall" : NULL);
			const ema_params *p = ema_model_params(m);
			double y[16], f[16], rf, rt;
			ck_assert_int_eq(ema_model_initial(m, y), 0);
			ema_model_residual(m, &rf, &rt);
			ck_assert_msg(rf < 1e-12 * p->F_p, "force residual %.17g N", rf);
			ck_assert_msg(rt < 1e-12 * ema_model_derived(m)->eta * p->F_p,
				      "torque residual %.17g N m", rt);
			ck_assert_abs(y[EMA_THM], 0.0, 0.0);
			/* at rest in equilibrium every acceleration vanishes */
			ema_model_rhs(m, 0.0, y, f);
			for (int i = 8; i < 16; i++)
				ck_assert_abs(f[i], 0.0, 1e-9 * p->F_p / p->m_n);
			ema_model_free(m);
		}
	}
}
END_TEST

START_TEST(jacobian_against_differences)
{
	ema_model *m = make("model.fault=spall", NULL);
	const ema_derived *d = ema_model_derived(m);
	double y[16], J[256], f1[16], f2[16], scale[16];
	double t = 0.3686800678 * d->T_b + 0.5 * (0.2111997529 - 0.3686800678) * 0;

	ema_model_initial(m, y);
	ema_model_scales(m, scale);
	y[EMA_XN] += 0.3 * d->delta_p;
	y[EMA_YN] -= 0.2 * d->delta_p;
	t = 0.45 * d->T_b;	/* a ball is over the spall */
	ema_model_segment(m, t, t);
	ema_model_jacobian(m, t, y, J);
	for (int j = 0; j < 16; j++) {
		double h = 1e-4 * scale[j], yy[16];
		memcpy(yy, y, sizeof yy);
		yy[j] += h;
		ema_model_rhs(m, t, yy, f1);
		yy[j] -= 2 * h;
		ema_model_rhs(m, t, yy, f2);
		for (int i = 0; i < 16; i++) {
			double fd = (f1[i] - f2[i]) / (2 * h);
			/* truncation 1e-5 relative; rounding of f over 2h */
			double tol = 1e-5 * (fabs(fd) + fabs(J[i * 16 + j])) +
				     1e3 * DBL_EPSILON * (fabs(f1[i]) + fabs(f2[i])) / (2 * h);
			ck_assert_msg(fabs(J[i * 16 + j] - fd) <= tol,
				      "J[%d][%d] = %.17g, differences %.17g", i, j,
				      J[i * 16 + j], fd);
		}
	}
	ema_model_free(m);
}
END_TEST

/* The spall centre at an end of the loaded arc (§6's closed range): end
 * 0 is s_f = Delta_f/2, end 1 is s_f = Phi - Delta_f/2, at theta_pr =
 * 0.7 pi (th 0) or 0.9 pi (th 1), spall.angle and spall.crossing as
 * validation/uq's ema_spall_from_arc gives them.  Issue 22's failing
 * point is th 0, end 0. */
static void arc_end_params(ema_params *p, int th, int end, double inward)
{
	ema_test_arc_end(p, (th ? 0.9 : 0.7) * 3.14159265358979323846, end, inward);
}

/* Regression (issue 22): at an end of the arc the spall's edge event is
 * the arc's, one event time (the spall was reached 3.4e-18 s after each
 * entry, a step-size underflow at t = T_b); the ball that enters at s_f
 * = Delta_f/2 is over the spall in the segment that starts there, the
 * ball that leaves at s_f = Phi - Delta_f/2 is over it until it leaves,
 * and no segment is shorter than 1e-3 T_b. */
START_TEST(spall_at_arc_end_events)
{
	for (int th = 0; th < 2; th++)
		for (int end = 0; end < 2; end++) {
			ema_params p;
			ema_model *m = NULL;
			double t = 0.5, prev = 0;	/* past the first entry */
			int n = 0;

			arc_end_params(&p, th, end, 0);
			ck_assert_msg(ema_model_create(&m, &p) == 0, "%s", ema_error_message());
			const ema_derived *d = ema_model_derived(m);
			t = 0.5 * d->T_b;
			prev = t;
			for (int k = 0; k < 3 * 5; k++) {
				enum ema_event_kind kind;
				double tn = ema_event_next(d, EMA_FAULT_SPALL, t, &kind);
				ema_ballset before, after;

				ck_assert_msg(tn - prev > 1e-3 * d->T_b, "th %d end %d: events "
					      "%.17g and %.17g s", th, end, prev, tn);
				ema_ballset_at(d, EMA_FAULT_SPALL, 0.5 * (prev + tn), &before);
				ema_ballset_at(d, EMA_FAULT_SPALL,
					       tn + 1e-6 * d->T_b, &after);
				if (end == 0 && kind == EMA_EV_ENTER)
					ck_assert_int_eq(after.spall_ball, 0);
				if (end == 1 && kind == EMA_EV_LEAVE) {
					ck_assert_int_eq(before.spall_ball, before.M - 1);
					ck_assert_int_eq(after.spall_ball, -1);
				}
				ck_assert(kind != (end ? EMA_EV_SPALL_OUT : EMA_EV_SPALL_IN));
				prev = t = tn;
				n++;
			}
			ck_assert_int_eq(n, 15);	/* five distinct events a period */
			ema_model_free(m);
		}
}
END_TEST

/* Regression (issue 22): at both ends of the arc, at both ends of
 * theta_pr's range, every double method runs over 4.5 ball passages
 * (through the entries at T_b .. 4 T_b, where the underflow was).  On the
 * final state, in units of each component's error scale atol + rtol |y|
 * (rtol 1e-8): dop853 and radau5 agree with rk45 within 100 (measured
 * at most 12), the fixed-step rk45 of the paper (h = 1/f_s, no error
 * control) within 1e5 (measured 1.4e4), and the end is the limit of the
 * inside: rk45 with the spall 1e-9 rad inside the arc (its edge event
 * 1e-10 s from the arc's) agrees within 100 (measured 21).  A ball set
 * wrong at the end, e.g. the entering ball not released over the first
 * half of the spall, moves the state by far more. */
START_TEST(spall_at_arc_end_runs)
{
	static const struct { const char *set; double inward, tol; } run[5] = {
		{ "solver.method=rk45", 0, 0 }, { "solver.method=dop853", 0, 100 },
		{ "solver.method=radau5", 0, 100 }, { "solver.method=rk45-fixed", 0, 1e5 },
		{ "solver.method=rk45", 1e-9, 100 },
	};
	for (int th = 0; th < 2; th++)
		for (int end = 0; end < 2; end++) {
			ema_case c[5];

			for (int k = 0; k < 5; k++) {
				ema_params p;
				ema_derived d;
				ema_case_opts o = { 0 };

				arc_end_params(&p, th, end, run[k].inward);
				ck_assert_int_eq(ema_params_set(&p, run[k].set, "test"), 0);
				ck_assert_int_eq(ema_params_derive(&p, &d), 0);
				o.t_end = 4.5 * d.T_b;
				o.no_samples = 1;
				ck_assert_msg(ema_case_run(&p, &o, &c[k]) == 0, "th %d end %d %s: %s",
					      th, end, run[k].set, c[k].message);
			}
			for (int k = 1; k < 5; k++)
				for (int i = 0; i < EMA_NSTATE; i++) {
					double sc = c[0].atol[i] + c[0].rtol * fabs(c[0].y_end[i]);
					double e = fabs(c[k].y_end[i] - c[0].y_end[i]) / sc;
					ck_assert_msg(e <= run[k].tol, "th %d end %d, %s (inward %g) "
						      "against rk45: y[%d] %.17g against %.17g, %.17g "
						      "error scales", th, end, run[k].set, run[k].inward,
						      i, c[k].y_end[i], c[0].y_end[i], e);
				}
			for (int k = 0; k < 5; k++)
				ema_case_free(&c[k]);
		}
}
END_TEST

START_TEST(literal_profile_diverges_cleanly)
{
	ema_params p;
	ema_case c;
	ema_case_opts o = { .t_end = 0.1 };

	ema_params_default(&p);
	ck_assert_int_eq(ema_params_set(&p, "model.profile=literal", "test"), 0);
	int rc = ema_case_run(&p, &o, &c);
	ck_assert_int_eq(rc, EMA_EDIVERGE);
	ck_assert_int_eq(ema_exit_code(rc), 1);
	ck_assert_ptr_nonnull(strstr(c.message, "exceeds the clearance"));
	ck_assert_ptr_nonnull(strstr(c.message, "E2"));
	ema_case_free(&c);
}
END_TEST

START_TEST(rk45_runs_paper_case_briefly)
{
	ema_params p;
	ema_case c;
	ema_case_opts o = { .t_end = 0.02, .keep_samples = 1 };

	ema_params_default(&p);
	ck_assert_int_eq(ema_case_run(&p, &o, &c), 0);
	ck_assert_int_eq((int)c.ns, 512);	/* t = n/25600 < 0.02 */
	ck_assert_abs(c.t[0], 0.0, 0.0);
	ck_assert_abs(c.t[511], 511 / 25600.0, 0.0);
	/* the first sample is the equilibrium: accelerations ~ 0 */
	for (int ch = 0; ch < 8; ch++)
		ck_assert_abs(c.a[ch], 0.0, 1e-9 * p.F_p / p.m_n);
	ck_assert(c.st.steps > 50 && c.st.events >= 1);
	ema_case_free(&c);
}
END_TEST

Suite *make_suite(void)
{
	Suite *s = suite_create("model");
	TCase *tc = ema_tcase(s, "values", 1, 30);

	tcase_add_test(tc, zero_deformation_gives_preload_share);
	tcase_add_test(tc, deformation_is_cancellation_free);
	tcase_add_test(tc, event_sequence);
	tcase_add_test(tc, segment_end_is_left_limit);
	tcase_add_test(tc, equilibrium_residual);
	tc = ema_tcase(s, "oracles", 0, 60);
	tcase_add_test(tc, force_sums_against_long_double);
	tcase_add_test(tc, jacobian_against_differences);
	tc = ema_tcase(s, "runs", 1, 60);
	tcase_add_test(tc, literal_profile_diverges_cleanly);
	tcase_add_test(tc, rk45_runs_paper_case_briefly);
	tc = ema_tcase(s, "arc_ends", 1, 60);
	tcase_add_test(tc, spall_at_arc_end_events);
	tcase_add_test(tc, spall_at_arc_end_runs);
	return s;
}

EMA_TEST_MAIN()
