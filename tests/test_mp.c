/* test_mp.c - the MPFR model (reference/ema_mp_model.h) against the
 * double model (reference/ema_model.h) and against itself at two
 * precisions.
 *
 *  - event times and ball sets: MPFR (from the definitions) against
 *    ema_event_next()/ema_ballset_at(), relative 8 DBL_EPSILON;
 *  - Eq. (19) read backwards: at zero deformation every loaded ball
 *    carries F_p/N (relative 1e-15);
 *  - the equilibrium of §9 in MPFR: residual below 2^-(prec-40) F_p, and
 *    the double equilibrium agrees to 1e-9 of the state scales;
 *  - 1000 random states and times over every profile, with and without
 *    the spall: ball force totals and accelerations of the double model
 *    within 1e-13 of their scale (the largest magnitude of that quantity
 *    over the sample) of the MPFR values at 192 bits;
 *  - precision ladder: GBS runs at 128 and 192 bits (rtol 1e-33) over
 *    1 ms from a slightly perturbed equilibrium (no ball loses contact)
 *    agree to >= 30 digits of the state scales;
 *  - the decimal parameter set: derived quantities against the double
 *    derive and MODEL_SPEC §3, K and E by the AGM against GSL, the
 *    decimal and binary64 problems over 2 ms (different, within the
 *    inputs' double rounding), the decimal precision ladder;
 *  - the binary64 set's T_b is the problem's period theta/omega_bs in
 *    MPFR (the event sequence repeats after it to working precision).
 * Seed: EMA_TEST_SEED (default 20220805), printed when overridden. */
#include "ema_test.h"

#include <float.h>
#include <gsl/gsl_sf_ellint.h>
#include <mpfr.h>
#include <string.h>

#include "ema_error.h"
#include "ema_model.h"
#include "ema_dop853.h"
#include "ema_mp_gbs.h"
#include "ema_scales.h"
#include "ema_mp_model.h"

static unsigned long long rng_state;

static void rng_seed(void)
{
	const char *s = getenv("EMA_TEST_SEED");
	rng_state = s ? strtoull(s, NULL, 10) : 20220805ULL;
	if (s)
		fprintf(stderr, "test_mp: EMA_TEST_SEED = %llu\n", rng_state);
}

/* uniform in [-1, 1) (splitmix64) */
static double rng_sym(void)
{
	unsigned long long z = (rng_state += 0x9E3779B97F4A7C15ULL);
	z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
	z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
	z ^= z >> 31;
	return (double)(z >> 11) * 0x1p-52 - 1.0;
}

static void make_params(ema_params *p, ema_derived *d, const char *profile,
			int spall)
{
	char buf[64];

	ema_params_default(p);
	snprintf(buf, sizeof buf, "model.profile=%s", profile);
	ck_assert_int_eq(ema_params_set(p, buf, "test"), 0);
	if (spall)
		ck_assert_int_eq(ema_params_set(p, "model.fault=spall", "test"), 0);
	ck_assert_msg(ema_params_derive(p, d) == 0, "derive: %s", ema_error_message());
}

/* The MPFR model's ball set of the segment [t, tn] (double times td, te)
 * is the double one's at its mid point (§4, §6). */
static void check_segment(ema_mp_model *m, const ema_params *p, const ema_derived *d,
			  mpfr_srcptr t, mpfr_srcptr tn, double td, double te)
{
	ema_ballset bsd;
	ema_mp_ballset bsm;

	ck_assert_int_eq(ema_mp_model_segment(m, t, tn), 0);
	ema_mp_model_ballset(m, &bsm);
	ema_ballset_at(d, p->fault, 0.5 * (td + te), &bsd);
	ck_assert_int_eq(bsm.M, bsd.M);
	ck_assert_int_eq(bsm.spall_i, bsd.spall_ball);
	ck_assert_int_eq(bsm.impact, bsd.impact);
}

/* _i = 0: the paper's spall; 1: capped at 0.1 um (h_f < delta_fmax),
 * whose two cap events (§7) both sets give in the same order */
START_TEST(test_events_ballsets)
{
	ema_params p;
	ema_derived d;
	ema_mp_model *m;
	mpfr_t t, tn, tm;
	double td = 0;
	int n = 0, ncap = 0;

	make_params(&p, &d, "paper", 1);
	if (_i) {
		ck_assert_int_eq(ema_params_set(&p, "spall.depth=1e-7", "test"), 0);
		ck_assert_int_eq(ema_params_derive(&p, &d), 0);
	}
	ck_assert_int_eq(ema_mp_model_create(&m, &p, &d, 128, EMA_MP_PARAMS_BINARY64), 0);
	mpfr_inits2(128, t, tn, tm, (mpfr_ptr)0);
	mpfr_set_zero(t, 1);
	while (td < 0.2) {
		enum ema_event_kind kd;
		int km;
		double te = ema_event_next(&d, p.fault, td, &kd);
		ck_assert_int_eq(ema_mp_model_next_event(m, t, tn, &km), 0);
		ck_assert_int_eq(km, (int)kd);
		ncap += kd == EMA_EV_CAP_IN || kd == EMA_EV_CAP_OUT;
		/* the double phases carry an absolute rounding error of about
		 * ulp(s_f + Phi): compare times to that over omega_bs */
		ck_assert_abs(mpfr_get_d(tn, MPFR_RNDN), te,
			      8 * DBL_EPSILON * (te + (d.s_f + d.loaded_arc) / d.omega_bs));
		check_segment(m, &p, &d, t, tn, td, te);
		mpfr_set(t, tn, MPFR_RNDN);
		td = te;
		n++;
	}
	ck_assert_int_ge(n, 40);
	if (_i)
		ck_assert_int_ge(ncap, 2 * (int)floor(0.2 / d.T_b));
	else
		ck_assert_int_eq(ncap, 0);
	mpfr_clears(t, tn, tm, (mpfr_ptr)0);
	ema_mp_model_free(m);
	ema_mp_model_free(NULL);
}
END_TEST

START_TEST(test_preload)
{
	ema_params p;
	ema_derived d;
	ema_mp_model *m;
	ema_mp_ballset bs;
	mpfr_ptr q = ema_mp_vec_new(8, 192), F = ema_mp_vec_new(3, 192);
	mpfr_t t;

	make_params(&p, &d, "paper", 0);
	ck_assert_int_eq(ema_mp_model_create(&m, &p, &d, 192, EMA_MP_PARAMS_BINARY64), 0);
	mpfr_init2(t, 192);
	mpfr_set_d(t, 0.3 * d.T_b, MPFR_RNDN);
	ema_mp_model_ballset(m, &bs);
	ck_assert_int_eq(ema_mp_model_forces(m, t, q, F), 0);
	/* Eq. (19): F_nz = M F_p / N at zero deformation */
	ck_assert_rel(mpfr_get_d(F + 2, MPFR_RNDN), bs.M * p.F_p / d.n_loaded, 1e-15);
	mpfr_clear(t);
	ema_mp_vec_free(q, 8);
	ema_mp_vec_free(F, 3);
	ema_mp_model_free(m);
}
END_TEST

START_TEST(test_equilibrium)
{
	const char *profiles[] = { "paper", "consistent" };
	for (int pi = 0; pi < 2; pi++) {
		ema_params p;
		ema_derived d;
		ema_mp_model *m;
		ema_model *md;
		mpfr_ptr y = ema_mp_vec_new(16, 192);
		double y0[16], scale[16], rf, rt;
		int it;
		make_params(&p, &d, profiles[pi], 1);
		ck_assert_int_eq(ema_mp_model_create(&m, &p, &d, 192, EMA_MP_PARAMS_BINARY64), 0);
		ck_assert_msg(ema_mp_model_initial(m, y) == 0, "%s", ema_error_message());
		ema_mp_model_residual(m, &rf, &rt, &it);
		fprintf(stderr, "mp equilibrium (%s): residual %.3g N, %.3g N m, %d Newton iterations\n",
			profiles[pi], rf, rt, it);
		ck_assert_msg(rf <= ldexp(p.F_p, -(192 - 40)), "force residual %.17g", rf);
		ck_assert_msg(rt <= ldexp(d.eta * p.F_p, -(192 - 40)), "torque residual %.17g", rt);
		ck_assert_int_eq(ema_model_create(&md, &p), 0);
		ck_assert_int_eq(ema_model_initial(md, y0), 0);
		ema_mp_model_scales(m, scale);
		for (int i = 0; i < 16; i++)
			ck_assert_abs(y0[i] / scale[i], mpfr_get_d(y + i, MPFR_RNDN) / scale[i], 1e-9);
		ema_model_free(md);
		ema_mp_model_free(m);
		ema_mp_vec_free(y, 16);
	}
}
END_TEST

/* 1000 random states and times: 6 configurations x 167 */
START_TEST(test_vs_double)
{
	const char *profiles[] = { "literal", "paper", "consistent" };
	const int per = 167;
	const mpfr_prec_t prec = 192;
	double worst_f = 0, worst_a = 0;

	rng_seed();
	for (int cfg = 0; cfg < 6; cfg++) {
		ema_params p;
		ema_derived d;
		ema_mp_model *m;
		ema_model *md;
		mpfr_ptr y = ema_mp_vec_new(16, prec), f = ema_mp_vec_new(16, prec);
		mpfr_ptr F = ema_mp_vec_new(3, prec), y0m = ema_mp_vec_new(16, prec);
		mpfr_t t, t0, t1;
		double (*fd)[3] = malloc(sizeof(double[3]) * per);
		double (*fm)[3] = malloc(sizeof(double[3]) * per);
		double (*ad)[8] = malloc(sizeof(double[8]) * per);
		double (*am)[8] = malloc(sizeof(double[8]) * per);
		double fscale[3] = { 0 }, ascale[8] = { 0 }, scale[16], yeq[16];
		double ef = 0, ea = 0;
		int nspall = 0, nimpact = 0;

		make_params(&p, &d, profiles[cfg / 2], cfg % 2);
		ck_assert_int_eq(ema_mp_model_create(&m, &p, &d, prec, EMA_MP_PARAMS_BINARY64), 0);
		ck_assert_int_eq(ema_model_create(&md, &p), 0);
		ck_assert_int_eq(ema_model_initial(md, yeq), 0);
		ema_mp_model_scales(m, scale);
		mpfr_inits2(prec, t, t0, t1, (mpfr_ptr)0);
		for (int n = 0; n < per; n++) {
			double tau = 0.3 * (rng_sym() + 1), s0, s1, tt, yd[16], dyd[16];
			ema_forces fo;
			ema_mp_ballset bs;
			s0 = ema_event_next(&d, p.fault, tau, NULL);
			s1 = ema_event_next(&d, p.fault, s0, NULL);
			tt = s0 + (0.5 + 0.5 * rng_sym()) * (s1 - s0);
			if (n % 5 == 0)	/* the segment's end points: left limits */
				tt = n % 10 == 0 ? s0 : s1;
			for (int i = 0; i < 16; i++) {
				/* equilibrium plus up to 2 scales (balls unload) */
				yd[i] = yeq[i] + 2 * scale[i] * rng_sym();
				mpfr_set_d(y + i, yd[i], MPFR_RNDN);
			}
			ck_assert_int_eq(ema_model_segment(md, s0, s1), 0);
			ck_assert_int_eq(ema_model_rhs(md, tt, yd, dyd), 0);
			ck_assert_int_eq(ema_model_forces(md, tt, yd, &fo), 0);
			mpfr_set_d(t0, s0, MPFR_RNDN);
			mpfr_set_d(t1, s1, MPFR_RNDN);
			mpfr_set_d(t, tt, MPFR_RNDN);
			ck_assert_int_eq(ema_mp_model_segment(m, t0, t1), 0);
			ema_mp_model_ballset(m, &bs);
			nspall += bs.spall_i >= 0;
			nimpact += bs.impact;
			ck_assert_int_eq(ema_mp_model_rhs(m, t, y, f), 0);
			ck_assert_int_eq(ema_mp_model_forces(m, t, y, F), 0);
			fd[n][0] = fo.F_nx; fd[n][1] = fo.F_ny; fd[n][2] = fo.F_nz;
			for (int k = 0; k < 3; k++) {
				fm[n][k] = mpfr_get_d(F + k, MPFR_RNDN);
				fscale[k] = fmax(fscale[k], fabs(fm[n][k]));
			}
			for (int k = 0; k < 8; k++) {
				ad[n][k] = dyd[8 + k];
				am[n][k] = mpfr_get_d(f + 8 + k, MPFR_RNDN);
				ascale[k] = fmax(ascale[k], fabs(am[n][k]));
				ck_assert_abs(mpfr_get_d(f + k, MPFR_RNDN), yd[8 + k], 0);
			}
		}
		for (int n = 0; n < per; n++) {
			for (int k = 0; k < 3; k++)
				ef = fmax(ef, fabs(fd[n][k] - fm[n][k]) / fscale[k]);
			for (int k = 0; k < 8; k++)
				ea = fmax(ea, fabs(ad[n][k] - am[n][k]) / ascale[k]);
		}
		fprintf(stderr, "mp vs double (%s, %s): max rel. diff forces %.3g, "
			"accelerations %.3g (%d samples over the spall, %d in an impact)\n",
			profiles[cfg / 2], cfg % 2 ? "spall" : "normal", ef, ea, nspall, nimpact);
		ck_assert_msg(ef < 1e-13, "forces: max rel. diff %.17g", ef);
		ck_assert_msg(ea < 1e-13, "accelerations: max rel. diff %.17g", ea);
		if (cfg % 2)
			ck_assert_int_gt(nspall, 0);
		worst_f = fmax(worst_f, ef);
		worst_a = fmax(worst_a, ea);
		mpfr_clears(t, t0, t1, (mpfr_ptr)0);
		free(fd); free(fm); free(ad); free(am);
		ema_mp_vec_free(y, 16);
		ema_mp_vec_free(f, 16);
		ema_mp_vec_free(F, 3);
		ema_mp_vec_free(y0m, 16);
		ema_model_free(md);
		ema_mp_model_free(m);
	}
	fprintf(stderr, "mp vs double: worst forces %.3g, accelerations %.3g\n", worst_f, worst_a);
}
END_TEST

/* Run the model from its equilibrium, kicked slightly, over [0, T] at
 * prec bits; the final state divided by the scales into yk (256 bits). */
static void run_window_set(mpfr_prec_t prec, double rtol, double T, int spall,
			   enum ema_mp_paramset set, mpfr_ptr yk, mpfr_ptr ak,
			   ema_stats *st)
{
	ema_params p;
	ema_derived d;
	ema_mp_model *m;
	ema_mp_gbs *w;
	mpfr_ptr y = ema_mp_vec_new(16, prec);
	double scale[16], atol[16];
	mpfr_t t0, t1;

	make_params(&p, &d, "paper", spall);
	ck_assert_int_eq(ema_mp_model_create(&m, &p, &d, prec, set), 0);
	ck_assert_int_eq(ema_mp_model_initial(m, y), 0);
	ema_mp_model_scales(m, atol);
	for (int i = 0; i < 16; i++)
		atol[i] *= rtol;
	/* kicks and results in the uniform delta_p scales (the units this
	 * test's bounds were set in; ema_scales.h without an equilibrium) */
	ema_tol_scales(&p, &d, NULL, scale);
	/* kick the state off equilibrium so the window is not trivial, but
	 * by so little that no ball loses contact (the force is only C^1
	 * there and no integrator without root finding keeps its order) */
	mpfr_set_d(y + 9, 0.01 * scale[9], MPFR_RNDN);
	mpfr_set_d(y + 11, -0.006 * scale[11], MPFR_RNDN);
	mpfr_inits2(prec, t0, t1, (mpfr_ptr)0);
	mpfr_set_zero(t0, 1);
	mpfr_set_d(t1, T, MPFR_RNDN);
	{
		ema_tol tol = { rtol, atol };
		ema_mp_drive_opts o = { .t0 = t0, .t1 = t1 };
		ck_assert_int_eq(ema_mp_gbs_create(&w, 16, prec, NULL), 0);
		ck_assert_msg(ema_mp_drive(&ema_mp_gbs_type, ema_mp_model_system(m), &tol, &o, y, st) == 0,
			      "%s", ema_error_message());
	}
	for (int i = 0; i < 16; i++) {
		mpfr_set(yk + i, y + i, MPFR_RNDN);
		mpfr_div_d(yk + i, yk + i, scale[i], MPFR_RNDN);
	}
	if (ak) {	/* accelerations at t1 over their scale (velocity scale x omega) */
		mpfr_ptr f = ema_mp_vec_new(16, prec);
		double om = sqrt(d.k_lin / p.m_n);
		ck_assert_int_eq(ema_mp_model_rhs(m, t1, y, f), 0);
		for (int i = 0; i < 8; i++)
			mpfr_div_d(ak + i, f + 8 + i, scale[8 + i] * om, MPFR_RNDN);
		ema_mp_vec_free(f, 16);
	}
	mpfr_clears(t0, t1, (mpfr_ptr)0);
	ema_mp_vec_free(y, 16);
	ema_mp_gbs_free(w);
	ema_mp_model_free(m);
}

static void run_window_mp(mpfr_prec_t prec, double rtol, double T, int spall,
			  mpfr_ptr yk, ema_stats *st)
{
	run_window_set(prec, rtol, T, spall, EMA_MP_PARAMS_BINARY64, yk, NULL, st);
}

/* As run_window_mp, the state rounded to doubles into yout. */
static void run_window(mpfr_prec_t prec, double rtol, double T, int spall,
		       double *yout, ema_stats *st)
{
	mpfr_ptr yk = ema_mp_vec_new(16, 256);

	run_window_mp(prec, rtol, T, spall, yk, st);
	for (int i = 0; i < 16; i++)
		yout[i] = mpfr_get_d(yk + i, MPFR_RNDN);
	ema_mp_vec_free(yk, 16);
}

START_TEST(test_precision_ladder)
{
	const double T = 1e-3;
	mpfr_ptr a = ema_mp_vec_new(16, 256), b = ema_mp_vec_new(16, 256);
	mpfr_t dd;
	ema_stats sa, sb;
	double worst = 0;

	mpfr_init2(dd, 256);
	run_window_mp(128, 1e-33, T, 1, a, &sa);
	run_window_mp(192, 1e-33, T, 1, b, &sb);
	for (int i = 0; i < 16; i++) {
		mpfr_sub(dd, a + i, b + i, MPFR_RNDN);
		worst = fmax(worst, fabs(mpfr_get_d(dd, MPFR_RNDN)));
	}
	fprintf(stderr, "mp ladder over %.3g s (spall): 128 vs 192 bits differ by %.3g scales "
		"(%.1f digits); %lu/%lu steps, %lu/%lu f, mean column %.2f/%.2f, %lu events\n",
		T, worst, -log10(worst), sa.steps, sb.steps, sa.rhs_evals, sb.rhs_evals,
		sa.column_mean, sb.column_mean, sb.events);
	ck_assert_msg(worst <= 1e-30, "128 vs 192 bits: %.17g scales", worst);
	mpfr_clear(dd);
	ema_mp_vec_free(a, 16);
	ema_mp_vec_free(b, 16);
}
END_TEST

START_TEST(test_vs_double_trajectory)
{
	/* the double model's rk45 is not needed: the MPFR run at rtol 1e-12
	 * and at 1e-30 agree to about the tolerance (a sanity check of the
	 * error control on the model) */
	double y1[16], y2[16], worst = 0;
	ema_stats s1, s2;

	run_window(128, 1e-12, 2e-3, 0, y1, &s1);
	run_window(128, 1e-30, 2e-3, 0, y2, &s2);
	for (int i = 0; i < 16; i++)
		worst = fmax(worst, fabs(y1[i] - y2[i]));
	fprintf(stderr, "mp rtol 1e-12 vs 1e-30 over 2 ms: %.3g scales (%lu vs %lu steps, "
		"mean column %.2f vs %.2f)\n", worst, s1.steps, s2.steps, s1.column_mean, s2.column_mean);
	ck_assert_msg(worst <= 1e-9, "%.17g", worst);
	ck_assert_msg(s2.column_mean > s1.column_mean, "order did not rise: %.17g <= %.17g",
		      s2.column_mean, s1.column_mean);
}
END_TEST

/* The spall centre at an end of the loaded arc (MODEL_SPEC §6's closed
 * range): end 0 is s_f = Delta_f/2 at theta_pr = 0.7 pi (issue 22's
 * failing point), end 1 is s_f = Phi - Delta_f/2 at 0.9 pi. */
static void arc_end_params(ema_params *p, ema_derived *d, int end)
{
	ema_test_arc_end(p, (end ? 0.9 : 0.7) * 3.14159265358979323846, end, 0);
	ck_assert_msg(ema_params_derive(p, d) == 0, "derive: %s", ema_error_message());
}

/* At both ends of the arc the double model's events are the MPFR model's
 * (binary64 parameters, so the same s_f): where the double merged the
 * spall's edge event into the arc's (equal phases within rounding), the
 * MPFR model has it a rounding later (3.4e-18 s at end 0) or earlier,
 * a segment of that width, which the MPFR driver steps; on every other
 * segment the ball sets agree. */
START_TEST(test_arc_end_events)
{
	for (int end = 0; end < 2; end++) {
		ema_params p;
		ema_derived d;
		ema_mp_model *m;
		mpfr_t t, tn;
		double td = 0;
		int n = 0, slivers = 0;

		arc_end_params(&p, &d, end);
		ck_assert_int_eq(ema_mp_model_create(&m, &p, &d, 128, EMA_MP_PARAMS_BINARY64), 0);
		mpfr_inits2(128, t, tn, (mpfr_ptr)0);
		mpfr_set_zero(t, 1);
		while (td < 3 * d.T_b) {
			enum ema_event_kind kd;
			int km;
			double te = ema_event_next(&d, p.fault, td, &kd), tm;
			double tol = 8 * DBL_EPSILON * (te + (d.s_f + d.loaded_arc) / d.omega_bs);

			ck_assert_int_eq(ema_mp_model_next_event(m, t, tn, &km), 0);
			tm = mpfr_get_d(tn, MPFR_RNDN);
			if (te - tm > tol) {	/* the MPFR model's extra sliver */
				ck_assert_msg(tm - td <= tol && km == (end ? EMA_EV_SPALL_OUT :
									   EMA_EV_SPALL_IN),
					      "end %d: MPFR event %d at %.17g s, double %d at %.17g s",
					      end, km, tm, (int)kd, te);
				mpfr_set(t, tn, MPFR_RNDN);
				slivers++;
				continue;
			}
			ck_assert_msg(fabs(tm - te) <= tol, "end %d: MPFR %.17g s, double %.17g s",
				      end, tm, te);
			check_segment(m, &p, &d, t, tn, td, te);
			mpfr_set(t, tn, MPFR_RNDN);
			td = te;
			n++;
		}
		ck_assert_int_ge(n, 15);
		/* at these two points the rounding does give the MPFR model its
		 * sliver, once a period (measured: 3 in 3 periods at each end) */
		ck_assert_int_ge(slivers, 2);
		mpfr_clears(t, tn, (mpfr_ptr)0);
		ema_mp_model_free(m);
	}
}
END_TEST

/* The MPFR model and driver across the coincident events of an arc end
 * (end 0: the entry at T_b, where the double driver's step-size underflow
 * was; end 1: the leave after it), from the MPFR equilibrium, over
 * [t_e - 0.01 T_b, t_e + 0.03 T_b]: GBS at 96 bits (rtol 1e-14) and the
 * double model's dop853 (rtol 1e-12, merged events) from the same state
 * agree to 1e-8 of the scales (measured below 1e-10). */
START_TEST(test_arc_end_run)
{
	for (int end = 0; end < 2; end++) {
		const mpfr_prec_t prec = 96;
		ema_params p;
		ema_derived d;
		ema_mp_model *m;
		ema_mp_gbs *w;
		ema_model *dm = NULL;
		mpfr_ptr y = ema_mp_vec_new(16, prec);
		double scale[16], atol[16], yd[16], te, worst = 0;
		ema_stats st;
		mpfr_t t0, t1;

		arc_end_params(&p, &d, end);
		te = d.T_b + (end ? d.ph_leave / d.omega_bs : 0);
		ck_assert_int_eq(ema_mp_model_create(&m, &p, &d, prec, EMA_MP_PARAMS_BINARY64), 0);
		ck_assert_int_eq(ema_mp_model_initial(m, y), 0);
		ema_mp_model_scales(m, scale);
		for (int i = 0; i < 16; i++) {
			yd[i] = mpfr_get_d(y + i, MPFR_RNDN);
			mpfr_set_d(y + i, yd[i], MPFR_RNDN);
			atol[i] = 1e-14 * scale[i];
		}
		mpfr_inits2(prec, t0, t1, (mpfr_ptr)0);
		mpfr_set_d(t0, te - 0.01 * d.T_b, MPFR_RNDN);
		mpfr_set_d(t1, te + 0.03 * d.T_b, MPFR_RNDN);
		{
			ema_tol tol = { 1e-14, atol };
			ema_mp_drive_opts o = { .t0 = t0, .t1 = t1, .h0 = 1e-6 };
			ck_assert_int_eq(ema_mp_gbs_create(&w, 16, prec, NULL), 0);
			ck_assert_msg(ema_mp_drive(&ema_mp_gbs_type, ema_mp_model_system(m), &tol, &o,
						   y, &st) == 0, "end %d: %s", end, ema_error_message());
		}
		ck_assert_msg(ema_model_create(&dm, &p) == 0, "%s", ema_error_message());
		{
			ema_tol tol = { 1e-12, atol };
			ema_drive_opts o = { .t0 = mpfr_get_d(t0, MPFR_RNDN),
					     .t1 = mpfr_get_d(t1, MPFR_RNDN) };
			for (int i = 0; i < 16; i++)
				atol[i] = 1e-12 * scale[i];
			ck_assert_msg(ema_drive(&ema_dop853_type, ema_model_system(dm), &tol, &o, yd,
						&st) == 0, "end %d: %s", end, ema_error_message());
		}
		for (int i = 0; i < 16; i++)
			worst = fmax(worst, fabs(yd[i] - mpfr_get_d(y + i, MPFR_RNDN)) / scale[i]);
		fprintf(stderr, "arc end %d: MPFR against double %.3g of the scales\n", end, worst);
		ck_assert_msg(worst <= 1e-8, "end %d: %.17g of the scales", end, worst);
		mpfr_clears(t0, t1, (mpfr_ptr)0);
		ema_mp_vec_free(y, 16);
		ema_mp_gbs_free(w);
		ema_mp_model_free(m);
		ema_model_free(dm);
	}
}
END_TEST

/* the memcheck case: create, equilibrium at low precision, a short run */
START_TEST(test_tiny)
{
	double y[16];
	ema_stats st;

	run_window(96, 1e-15, 1e-4, 1, y, &st);
	ck_assert(st.steps > 0);
	{
		ema_params p;
		ema_derived d;
		ema_mp_model *m = NULL;
		mpfr_ptr y0 = ema_mp_vec_new(16, 96);
		make_params(&p, &d, "paper", 1);
		ck_assert_msg(ema_mp_model_create(&m, &p, &d, 96, EMA_MP_PARAMS_DECIMAL) == 0,
			      "%s", ema_error_message());
		ck_assert_int_eq(ema_mp_model_paramset(m), EMA_MP_PARAMS_DECIMAL);
		ck_assert_int_eq(ema_mp_model_initial(m, y0), 0);
		ck_assert_int_eq(ema_mp_model_value(m, "no_such_key", y0), EMA_ECONFIG);
		ema_mp_vec_free(y0, 16);
		ema_mp_model_free(m);
		ck_assert_int_eq(ema_mp_model_create(&m, &p, &d, 96, (enum ema_mp_paramset)7),
				 EMA_ECONFIG);
		ck_assert_ptr_null(m);
	}
}
END_TEST

/* Contact crossings (MODEL_SPEC §7) in the MPFR model: over the window
 * [t_in - 10 us, t_in + 0.02 T_b] of the faulty case (t_in: a ball
 * reaches the spall), from the equilibrium state, the spall ball unloads
 * axially and radially (g[0], g[1] cross zero, located by the driver);
 * the crossing times of two runs (precision and tolerance both
 * tightened) agree and the states agree at the tolerance level.  (What
 * locating them is worth shows over longer runs: the faulty reference of
 * two periods certified 8-12 digits without, 28 with; README.) */
typedef struct cross_log { int n; double t[8]; int which[8], dir[8]; } cross_log;

static int log_crossing(void *ctx, mpfr_srcptr t, int i, int dir)
{
	cross_log *c = ctx;

	if (c->n < 8) {
		c->t[c->n] = mpfr_get_d(t, MPFR_RNDN);
		c->which[c->n] = i;
		c->dir[c->n] = dir;
	}
	c->n++;
	return 0;
}

static void run_spall(mpfr_prec_t prec, double rtol, double span, int no_sw,
		      mpfr_ptr yk, ema_stats *st, cross_log *cl)
{
	ema_params p;
	ema_derived d;
	ema_mp_model *m;
	ema_mp_gbs *w;
	mpfr_ptr y = ema_mp_vec_new(16, prec);
	double scale[16], atol[16], ts;
	mpfr_t t0, t1;

	make_params(&p, &d, "paper", 1);
	ck_assert_int_eq(ema_mp_model_create(&m, &p, &d, prec, EMA_MP_PARAMS_BINARY64), 0);
	ck_assert_int_eq(ema_mp_model_initial(m, y), 0);
	ema_mp_model_scales(m, scale);
	for (int i = 0; i < 16; i++)
		atol[i] = rtol * scale[i];
	/* a ball reaches the spall at ph_spall_in / omega_bs */
	ts = d.ph_spall_in / d.omega_bs;
	mpfr_inits2(prec, t0, t1, (mpfr_ptr)0);
	mpfr_set_d(t0, ts - 1e-5, MPFR_RNDN);
	mpfr_set_d(t1, ts + span * d.T_b, MPFR_RNDN);
	{
		ema_tol tol = { rtol, atol };
		ema_mp_drive_opts o = { .t0 = t0, .t1 = t1, .h0 = 1e-6, .no_switches = no_sw,
					.on_crossing = log_crossing, .ctx = cl };
		cl->n = 0;
		ck_assert_int_eq(ema_mp_gbs_create(&w, 16, prec, NULL), 0);
		ck_assert_msg(ema_mp_drive(&ema_mp_gbs_type, ema_mp_model_system(m), &tol, &o, y, st) == 0,
			      "%s", ema_error_message());
	}
	for (int i = 0; i < 16; i++) {
		mpfr_set(yk + i, y + i, MPFR_RNDN);
		mpfr_div_d(yk + i, yk + i, scale[i], MPFR_RNDN);
	}
	mpfr_clears(t0, t1, (mpfr_ptr)0);
	ema_mp_vec_free(y, 16);
	ema_mp_gbs_free(w);
	ema_mp_model_free(m);
}

static double mp_maxdiff(mpfr_srcptr a, mpfr_srcptr b)
{
	mpfr_t d;
	double m = 0;

	mpfr_init2(d, 256);
	for (int i = 0; i < 16; i++) {
		mpfr_sub(d, a + i, b + i, MPFR_RNDN);
		m = fmax(m, fabs(mpfr_get_d(d, MPFR_RNDN)));
	}
	mpfr_clear(d);
	return m;
}

START_TEST(test_contact_crossings)
{
	const int quick = ema_test_valgrind();
	const mpfr_prec_t p1 = quick ? 96 : 128, p2 = quick ? 128 : 192;
	const double r1 = quick ? 1e-12 : 1e-20, r2 = quick ? 1e-16 : 1e-26;
	const double span = 0.02;
	mpfr_ptr ya = ema_mp_vec_new(16, 256), yb = ema_mp_vec_new(16, 256);
	ema_stats sa, sb;
	cross_log la, lb;
	double e_on;

	run_spall(p1, r1, span, 0, ya, &sa, &la);
	run_spall(p2, r2, span, 0, yb, &sb, &lb);
	e_on = mp_maxdiff(ya, yb);
	fprintf(stderr, "mpfr spall window: %d crossings (", la.n);
	for (int i = 0; i < la.n && i < 8; i++)
		fprintf(stderr, "%s g%d %s at %.9g s", i ? ", " : "", la.which[i],
			la.dir[i] > 0 ? "up" : "down", la.t[i]);
	fprintf(stderr, "); %d bits rtol %.0e vs %d bits rtol %.0e: %.3e of the scales, "
		"%lu re-steps\n", (int)p1, r1, (int)p2, r2, e_on, sa.root_steps);
	ck_assert_int_ge(la.n, 2);
	ck_assert_int_eq(la.n, lb.n);
	ck_assert_int_eq((int)sa.crossings, la.n);
	for (int i = 0; i < la.n && i < 8; i++) {
		ck_assert_int_eq(la.dir[i], -1);	/* the ball unloads */
		ck_assert_int_le(la.which[i], 1);	/* the spall ball */
		ck_assert_abs(la.t[i], lb.t[i], 1e-12);
	}
	ck_assert_msg(e_on <= 1e3 * r1, "state difference %.17g", e_on);
	ema_mp_vec_free(ya, 16);
	ema_mp_vec_free(yb, 16);
}
END_TEST

/* Contact losses of the other balls (MODEL_SPEC §7: one switching pair
 * per loaded ball, ema_mp_model_nswitch): at 5 N preload, normal, two or
 * more balls are out of radial contact at once in the equilibrium, so the
 * smallest deformation over the balls is negative at both ends of the
 * window and never changes sign; one pair per ball locates crossings of
 * at least two different balls over [0, 0.4 T_b], none of them the
 * spall pair's (g[0], g[1]), and two runs (precision and tolerance
 * tightened) locate the same ones within 1e-12 s.  The double model
 * (ema_model_switches: every ball once the bound on the projections
 * cannot exclude a loss) locates as many, and its dop853 end state is
 * closer to MPFR's than without locating them. */
static void run_low_preload(mpfr_prec_t prec, double rtol, cross_log *cl,
			    int *out0, int *out1, double *min0, double *min1, double *yend)
{
	ema_params p;
	ema_derived d;
	ema_mp_model *m;
	ema_mp_gbs *w;
	ema_stats st;
	mpfr_ptr y = ema_mp_vec_new(16, prec), g;
	double scale[16], atol[16];
	size_t ns;
	mpfr_t t0, t1;

	ema_params_default(&p);
	ck_assert_int_eq(ema_params_set(&p, "operation.preload=5", "test"), 0);
	ck_assert_msg(ema_params_derive(&p, &d) == 0, "derive: %s", ema_error_message());
	ck_assert_int_eq(ema_mp_model_create(&m, &p, &d, prec, EMA_MP_PARAMS_BINARY64), 0);
	ns = ema_mp_model_nswitch(m);
	ck_assert_uint_eq(ns, 2 + 2 * ((size_t)ceil(d.n_loaded) + 1));
	ck_assert_uint_eq(ema_mp_model_system(m)->nswitch, ns);
	g = ema_mp_vec_new(ns, prec);
	ck_assert_int_eq(ema_mp_model_initial(m, y), 0);
	ema_mp_model_scales(m, scale);
	for (int i = 0; i < 16; i++)
		atol[i] = rtol * scale[i];
	mpfr_inits2(prec, t0, t1, (mpfr_ptr)0);
	mpfr_set_zero(t0, 1);
	mpfr_set_d(t1, 0.4 * d.T_b, MPFR_RNDN);
	for (int end = 0; end < 2; end++) {
		/* out-of-contact balls and the smallest deformation of all
		 * balls at t0 (before the run) and t1 (after it) */
		int *out = end ? out1 : out0;
		double *mn = end ? min1 : min0;

		if (end) {
			ema_tol tol = { rtol, atol };
			ema_mp_drive_opts o = { .t0 = t0, .t1 = t1, .h0 = 1e-6,
						.on_crossing = log_crossing, .ctx = cl };
			cl->n = 0;
			ck_assert_int_eq(ema_mp_gbs_create(&w, 16, prec, NULL), 0);
			ck_assert_msg(ema_mp_drive(&ema_mp_gbs_type, ema_mp_model_system(m), &tol,
						   &o, y, &st) == 0, "%s", ema_error_message());
			ck_assert_int_eq((int)st.crossings, cl->n);
			ema_mp_gbs_free(w);
		}
		/* the segment that ends (starts) at t1 (t0) */
		ck_assert_int_eq(ema_mp_model_segment(m, t0, t1), 0);
		ck_assert_int_eq(ema_mp_model_switches(m, end ? t1 : t0, y, g), 0);
		*out = 0;
		*mn = INFINITY;
		for (size_t k = 2; k < ns; k++) {
			double v = mpfr_get_d(g + k, MPFR_RNDN);
			*out += v < 0;
			*mn = fmin(*mn, v);
		}
	}
	for (int i = 0; i < 16; i++)
		yend[i] = mpfr_get_d(y + i, MPFR_RNDN) / scale[i];
	mpfr_clears(t0, t1, (mpfr_ptr)0);
	ema_mp_vec_free(g, ns);
	ema_mp_vec_free(y, 16);
	ema_mp_model_free(m);
}

/* The same window in the double model (dop853, rtol 1e-12), the other
 * balls' crossings located (off: not): crossings into *ncross, the end
 * state in the model's scales into yend. */
static void run_low_preload_double(int off, unsigned long *ncross, double *yend)
{
	ema_params p;
	ema_model *m;
	double y[16], scale[16], atol[16];
	ema_stats st;

	ema_params_default(&p);
	ck_assert_int_eq(ema_params_set(&p, "operation.preload=5", "test"), 0);
	ck_assert_msg(ema_model_create(&m, &p) == 0, "%s", ema_error_message());
	ck_assert_uint_eq(ema_model_nswitch(m), 2 + 2 * ((size_t)ceil(ema_model_derived(m)->n_loaded) + 2));
	ck_assert_int_eq(ema_model_initial(m, y), 0);
	ema_model_scales(m, scale);
	for (int i = 0; i < 16; i++)
		atol[i] = 1e-12 * scale[i];
	{
		ema_tol tol = { 1e-12, atol };
		ema_drive_opts o = { .t0 = 0, .t1 = 0.4 * ema_model_derived(m)->T_b,
				     .no_switches = off };
		ck_assert_msg(ema_drive(&ema_dop853_type, ema_model_system(m), &tol, &o, y, &st) == 0,
			      "%s", ema_error_message());
	}
	*ncross = st.crossings;
	for (int i = 0; i < 16; i++)
		yend[i] = y[i] / scale[i];
	ema_model_free(m);
}

START_TEST(test_ball_contact_losses)
{
	cross_log la, lb;
	int oa0, oa1, ob0, ob1, balls = 0;
	double ma0, ma1, mb0, mb1, ya[16], yb[16], yon[16], yoff[16], eon = 0, eoff = 0;
	unsigned long con, coff;

	run_low_preload(96, 1e-14, &la, &oa0, &oa1, &ma0, &ma1, ya);
	run_low_preload(128, 1e-18, &lb, &ob0, &ob1, &mb0, &mb1, yb);
	run_low_preload_double(0, &con, yon);
	run_low_preload_double(1, &coff, yoff);
	for (int i = 0; i < 16; i++) {
		eon = fmax(eon, fabs(yon[i] - yb[i]));
		eoff = fmax(eoff, fabs(yoff[i] - yb[i]));
	}
	fprintf(stderr, "double dop853 rtol 1e-12 against MPFR: %lu crossings located, %.3g of "
		"the scales (%.3g without locating them)\n", con, eon, eoff);
	ck_assert_int_eq((int)con, lb.n);
	ck_assert_uint_eq(coff, 0);
	ck_assert_msg(eon <= 1e-11 && eon <= 0.5 * eoff, "double %.3g, without crossings %.3g",
		      eon, eoff);
	fprintf(stderr, "mpfr 5 N preload over 0.4 T_b: %d crossings, balls out of contact "
		"%d at the start and %d at the end (smallest deformation %.3g, %.3g m)\n",
		la.n, oa0, oa1, ma0, ma1);
	ck_assert_int_ge(oa0, 2);
	ck_assert_msg(ma0 < 0 && ma1 < 0, "the smallest deformation changes sign: %g %g",
		      ma0, ma1);
	ck_assert_int_eq(la.n, lb.n);
	ck_assert_int_eq(oa0, ob0);
	ck_assert_int_eq(oa1, ob1);
	for (int i = 0; i < la.n && i < 8; i++) {
		int seen = 0;

		ck_assert_int_ge(la.which[i], 2);	/* not the spall pair */
		ck_assert_int_eq(la.which[i], lb.which[i]);
		ck_assert_int_eq(la.dir[i], lb.dir[i]);
		ck_assert_abs(la.t[i], lb.t[i], 1e-12);
		for (int j = 0; j < i; j++)
			seen |= (la.which[j] - 2) / 2 == (la.which[i] - 2) / 2;
		balls += !seen;
	}
	ck_assert_int_ge(balls, 2);
}
END_TEST

/* The decimal parameter set (issue 5): every derived quantity at 256 bits
 * against the double ema_params_derive() values (1e-14 relative, k_n
 * 1e-12; the phases, which carry the absolute rounding of s_f + Phi in
 * double, 1e-14 of s_f + Phi) and against MODEL_SPEC §3's printed
 * reference values to their printed digits (half a unit of the last one);
 * the symbolic default alpha = pi/4 exactly at working precision. */
static const struct { const char *key, *text; } spec3[] = {
	{ "omega_s", "18.84955592154" }, { "lead", "0.004999985673191" },
	{ "eta", "7.957724352770e-4" }, { "theta", "0.254" },
	{ "loaded_arc", "30.15928947446" }, { "n_loaded", "118.7373601357" },
	{ "k_n", "4.368503680e9" }, { "delta_p", "1.670867949051e-7" },
	{ "l_p", "3.176670867949e-4" }, { "omega_bs", "10.25039663642" },
	{ "omega_bn", "8.561078031126" }, { "T_b", "0.02477952893037" },
	{ "f_b", "40.35589226938" }, { "m_b", "1.315526097100e-4" },
	{ "J_s", "2.678515625000e-4" }, { "k_lin", "3.180404931552e8" },
	{ "c_n", "1449.364501183" }, { "c_b", "1851.620911526" },
	{ "c_c", "0.08199412940941" }, { "delta_fmax", "8.079623017661e-5" },
	{ "F_f", "0.03746522867340" }, { "s_f", "15.07964473723" },
};

/* half a unit in the last printed digit of a decimal text */
static double half_ulp_text(const char *t)
{
	const char *dot = strchr(t, '.'), *e = strpbrk(t, "eE");
	int frac = 0, ex = e ? atoi(e + 1) : 0;

	if (dot)
		frac = (int)((e ? e : t + strlen(t)) - dot - 1);
	return 0.5 * pow(10, ex - frac);
}

START_TEST(test_decimal_derived)
{
	ema_params p;
	ema_derived d;
	ema_mp_model *m;
	mpfr_t v, pi4;
	double worst = 0, worst_ph = 0, worst_spec = 0;

	make_params(&p, &d, "paper", 1);
	ck_assert_msg(ema_mp_model_create(&m, &p, &d, 256, EMA_MP_PARAMS_DECIMAL) == 0,
		      "%s", ema_error_message());
	mpfr_inits2(256, v, pi4, (mpfr_ptr)0);
	for (size_t i = 0; i < ema_derived_count(); i++) {
		const char *k = ema_derived_key(i);
		double want = ema_derived_value(&d, i), got, e;
		ck_assert_int_eq(ema_mp_model_value(m, k, v), 0);
		got = mpfr_get_d(v, MPFR_RNDN);
		if (!strncmp(k, "ph_", 3)) {
			e = fabs(got - want) / (d.s_f + d.loaded_arc);
			worst_ph = fmax(worst_ph, e);
			ck_assert_msg(e <= 1e-14, "%s: %.17g vs double %.17g", k, got, want);
			continue;
		}
		if (want == 0) {
			ck_assert_msg(mpfr_zero_p(v), "%s: %.17g, double 0", k, got);
			continue;
		}
		e = fabs(got - want) / fabs(want);
		if (strcmp(k, "k_n"))
			worst = fmax(worst, e);
		ck_assert_msg(e <= (strcmp(k, "k_n") ? 1e-14 : 1e-12),
			      "%s: decimal %.17g vs double %.17g (%.3g)", k, got, want, e);
		if (!strcmp(k, "k_n"))
			mpfr_fprintf(stderr, "decimal k_n %.25Rg vs double %.17g: %.3g relative\n",
				     v, want, e);
	}
	for (size_t j = 0; j < sizeof spec3 / sizeof spec3[0]; j++) {
		mpfr_t r;
		double e, tol = half_ulp_text(spec3[j].text);
		mpfr_init2(r, 256);
		mpfr_set_str(r, spec3[j].text, 10, MPFR_RNDN);
		ck_assert_int_eq(ema_mp_model_value(m, spec3[j].key, v), 0);
		mpfr_sub(r, r, v, MPFR_RNDN);
		e = fabs(mpfr_get_d(r, MPFR_RNDN));
		worst_spec = fmax(worst_spec, e / tol);
		ck_assert_msg(e <= tol * (1 + 1e-9), "%s: %.17g vs spec %s", spec3[j].key,
			      mpfr_get_d(v, MPFR_RNDN), spec3[j].text);
		mpfr_clear(r);
	}
	/* alpha = pi/4 and s_f = 4.8 pi at working precision */
	mpfr_const_pi(pi4, MPFR_RNDN);
	mpfr_div_2ui(pi4, pi4, 2, MPFR_RNDN);
	ema_mp_model_value(m, "geometry.contact_angle", v);
	ck_assert(mpfr_equal_p(v, pi4));
	ema_mp_model_value(m, "s_f", v);
	mpfr_mul_ui(pi4, pi4, 96, MPFR_RNDN);	/* pi/4 x 96/5 = 4.8 pi */
	mpfr_div_ui(pi4, pi4, 5, MPFR_RNDN);
	mpfr_sub(v, v, pi4, MPFR_RNDN);
	ck_assert(mpfr_zero_p(v) || mpfr_get_exp(v) < -240);
	fprintf(stderr, "decimal set vs double derive: worst %.3g relative (phases %.3g of "
		"s_f + Phi); vs MODEL_SPEC §3 at most %.3g of half a printed unit\n",
		worst, worst_ph, worst_spec);
	ema_mp_model_free(m);
	/* overrides ("user") come from their decimal text; a user contact
	 * angle is no multiple of pi */
	ck_assert_int_eq(ema_params_set(&p, "geometry.ball_spacing_angle=0.26", "test"), 0);
	ck_assert_int_eq(ema_params_set(&p, "stiffness.hertz=4.4e9", "test"), 0);
	ck_assert_int_eq(ema_params_set(&p, "geometry.contact_angle=0.7", "test"), 0);
	ck_assert_int_eq(ema_params_derive(&p, &d), 0);
	ck_assert_int_eq(ema_mp_model_create(&m, &p, &d, 256, EMA_MP_PARAMS_DECIMAL), 0);
	{
		const char *ov[][2] = { { "theta", "0.26" }, { "k_n", "4.4e9" },
					{ "geometry.contact_angle", "0.7" } };
		for (int j = 0; j < 3; j++) {
			mpfr_set_str(pi4, ov[j][1], 10, MPFR_RNDN);
			ck_assert_int_eq(ema_mp_model_value(m, ov[j][0], v), 0);
			ck_assert_msg(mpfr_equal_p(v, pi4), "%s", ov[j][0]);
		}
		ema_mp_model_value(m, "T_b", v);
		ck_assert_rel(mpfr_get_d(v, MPFR_RNDN), d.T_b, 1e-14);
	}
	mpfr_clears(v, pi4, (mpfr_ptr)0);
	ema_mp_model_free(m);
}
END_TEST

/* The binary64 set's period: every derived quantity is the double's value
 * exactly but T_b and f_b, which are theta/omega_bs and its inverse in
 * MPFR (the double T_b, that quotient rounded to 53 bits, is off the
 * problem's period by 6.6e-17 of it in the paper case: a harmonics window
 * of that length left the reference harmonics 2e-11 off and the state
 * change per period at 1e-15 of the scales).  Checked where it matters:
 * the event sequence (faulty case: all six kinds) shifted by one T_b
 * repeats to working precision. */
START_TEST(test_binary64_period)
{
	const mpfr_prec_t prec = 192;
	ema_params p;
	ema_derived d;
	ema_mp_model *m;
	mpfr_t v, w, t, e1, e2;
	double rel;

	make_params(&p, &d, "paper", 1);
	ck_assert_int_eq(ema_mp_model_create(&m, &p, &d, prec, EMA_MP_PARAMS_BINARY64), 0);
	mpfr_inits2(prec, v, w, t, e1, e2, (mpfr_ptr)0);
	for (size_t i = 0; i < ema_derived_count(); i++) {
		const char *k = ema_derived_key(i);
		if (!strcmp(k, "T_b") || !strcmp(k, "f_b"))
			continue;
		ck_assert_int_eq(ema_mp_model_value(m, k, v), 0);
		ck_assert_msg(mpfr_cmp_d(v, ema_derived_value(&d, i)) == 0, "%s", k);
	}
	mpfr_set_d(w, d.theta, MPFR_RNDN);
	mpfr_div_d(w, w, d.omega_bs, MPFR_RNDN);
	ema_mp_model_value(m, "T_b", v);
	ck_assert(mpfr_equal_p(v, w));
	mpfr_sub_d(w, v, d.T_b, MPFR_RNDN);
	rel = fabs(mpfr_get_d(w, MPFR_RNDN)) / d.T_b;
	fprintf(stderr, "binary64 T_b = theta/omega_bs in MPFR; the double T_b is %.3g "
		"of it off\n", rel);
	ck_assert(rel > 0 && rel <= DBL_EPSILON / 2);
	ema_mp_model_value(m, "f_b", w);
	mpfr_mul(w, w, v, MPFR_RNDN);
	mpfr_sub_ui(w, w, 1, MPFR_RNDN);
	ck_assert(mpfr_zero_p(w) || mpfr_get_exp(w) < -(mpfr_exp_t)prec + 2);
	/* 24 events (four periods) from 0.3 T_b, and the same one T_b later */
	mpfr_mul_d(t, v, 0.3, MPFR_RNDN);
	for (int n = 0; n < 24; n++) {
		int k1, k2;
		ck_assert_int_eq(ema_mp_model_next_event(m, t, e1, &k1), 0);
		mpfr_add(w, t, v, MPFR_RNDN);
		ck_assert_int_eq(ema_mp_model_next_event(m, w, e2, &k2), 0);
		ck_assert_int_eq(k1, k2);
		mpfr_sub(w, e2, e1, MPFR_RNDN);
		mpfr_sub(w, w, v, MPFR_RNDN);
		mpfr_div(w, w, e2, MPFR_RNDN);
		ck_assert_msg(mpfr_zero_p(w) || mpfr_get_exp(w) < -(mpfr_exp_t)prec + 8,
			      "event %d: %.3g of t off the period", n, mpfr_get_d(w, MPFR_RNDN));
		/* on 0.1 us past it: no event time is a query point (the
		 * events lie >= 30 us apart) */
		mpfr_add_d(t, e1, 1e-7, MPFR_RNDN);
	}
	mpfr_clears(v, w, t, e1, e2, (mpfr_ptr)0);
	ema_mp_model_free(m);
}
END_TEST

/* K(m), E(m) by the AGM against GSL (modulus k exact in double, m = k^2
 * exact in MPFR), relative 1e-15. */
START_TEST(test_ellint_agm)
{
	const double ks[] = { 0.0, 0.125, 0.5, 0.75, 0.9, 0.99 };
	mpfr_t mm, K, E;

	mpfr_inits2(256, mm, K, E, (mpfr_ptr)0);
	for (size_t i = 0; i < sizeof ks / sizeof ks[0]; i++) {
		double kg = gsl_sf_ellint_Kcomp(ks[i], GSL_PREC_DOUBLE);
		double eg = gsl_sf_ellint_Ecomp(ks[i], GSL_PREC_DOUBLE);
		mpfr_set_d(mm, ks[i], MPFR_RNDN);
		mpfr_sqr(mm, mm, MPFR_RNDN);
		ck_assert_int_eq(ema_mp_ellint_KE(K, E, mm), 0);
		ck_assert_rel(mpfr_get_d(K, MPFR_RNDN), kg, 1e-15);
		ck_assert_rel(mpfr_get_d(E, MPFR_RNDN), eg, 1e-15);
	}
	/* K(0) = E(0) = pi/2 at working precision */
	mpfr_set_zero(mm, 1);
	ema_mp_ellint_KE(K, E, mm);
	mpfr_const_pi(mm, MPFR_RNDN);
	mpfr_div_2ui(mm, mm, 1, MPFR_RNDN);
	ck_assert(mpfr_equal_p(K, mm));
	mpfr_set_d(mm, 1.0, MPFR_RNDN);
	ck_assert_int_eq(ema_mp_ellint_KE(K, E, mm), EMA_ECONFIG);
	mpfr_clears(mm, K, E, (mpfr_ptr)0);
}
END_TEST

/* The decimal and binary64 problems over 2 ms at 128 bits: different
 * problems (the states differ) but only by what the double rounding of the
 * inputs explains (states and accelerations within 1e-14 of their
 * scales); and the decimal set's precision ladder, 128 vs 192 bits, agree
 * to >= 30 digits of the scales. */
START_TEST(test_decimal_vs_binary64)
{
	const double T = 2e-3;
	mpfr_ptr yb = ema_mp_vec_new(16, 256), yd = ema_mp_vec_new(16, 256);
	mpfr_ptr ab = ema_mp_vec_new(8, 256), ad = ema_mp_vec_new(8, 256);
	mpfr_ptr y2 = ema_mp_vec_new(16, 256);
	ema_stats s1, s2, s3;
	double dy, da, lad;
	mpfr_t x;

	mpfr_init2(x, 256);
	run_window_set(128, 1e-33, T, 1, EMA_MP_PARAMS_BINARY64, yb, ab, &s1);
	run_window_set(128, 1e-33, T, 1, EMA_MP_PARAMS_DECIMAL, yd, ad, &s2);
	run_window_set(192, 1e-33, T, 1, EMA_MP_PARAMS_DECIMAL, y2, NULL, &s3);
	dy = mp_maxdiff(yb, yd);
	lad = mp_maxdiff(yd, y2);
	da = 0;
	for (int i = 0; i < 8; i++) {
		mpfr_sub(x, ab + i, ad + i, MPFR_RNDN);
		da = fmax(da, fabs(mpfr_get_d(x, MPFR_RNDN)));
	}
	fprintf(stderr, "decimal vs binary64 over %.3g s (spall, 128 bits): states %.3g, "
		"accelerations %.3g of their scales; decimal 128 vs 192 bits: %.3g (%.1f digits)\n",
		T, dy, da, lad, -log10(lad));
	ck_assert_msg(dy > 1e-30, "the two problems coincide: %.17g", dy);
	ck_assert_msg(dy <= 1e-14, "states %.17g", dy);
	ck_assert_msg(da <= 1e-14, "accelerations %.17g", da);
	ck_assert_msg(lad <= 1e-30, "decimal 128 vs 192 bits: %.17g", lad);
	mpfr_clear(x);
	ema_mp_vec_free(yb, 16);
	ema_mp_vec_free(yd, 16);
	ema_mp_vec_free(y2, 16);
	ema_mp_vec_free(ab, 8);
	ema_mp_vec_free(ad, 8);
}
END_TEST

Suite *make_suite(void)
{
	Suite *s = suite_create("mp");
	TCase *tc;

	tc = ema_tcase(s, "events_ballsets", 0, 60);
	tcase_add_loop_test(tc, test_events_ballsets, 0, 2);
	tc = ema_tcase(s, "preload", 0, 60);
	tcase_add_test(tc, test_preload);
	tc = ema_tcase(s, "equilibrium", 0, 60);
	tcase_add_test(tc, test_equilibrium);
	tc = ema_tcase(s, "vs_double", 0, 120);
	tcase_add_test(tc, test_vs_double);
	tc = ema_tcase(s, "precision_ladder", 0, 300);
	tcase_add_test(tc, test_precision_ladder);
	tc = ema_tcase(s, "tolerance", 0, 300);
	tcase_add_test(tc, test_vs_double_trajectory);
	tc = ema_tcase(s, "contact_crossings", 1, 300);
	tcase_add_test(tc, test_contact_crossings);
	tc = ema_tcase(s, "ball_contact_losses", 0, 300);
	tcase_add_test(tc, test_ball_contact_losses);
	tc = ema_tcase(s, "decimal_derived", 0, 60);
	tcase_add_test(tc, test_decimal_derived);
	tc = ema_tcase(s, "binary64_period", 0, 60);
	tcase_add_test(tc, test_binary64_period);
	tc = ema_tcase(s, "ellint_agm", 0, 60);
	tcase_add_test(tc, test_ellint_agm);
	tc = ema_tcase(s, "decimal_vs_binary64", 0, 300);
	tcase_add_test(tc, test_decimal_vs_binary64);
	tc = ema_tcase(s, "tiny", 1, 120);
	tcase_add_test(tc, test_tiny);
	tc = ema_tcase(s, "arc_ends", 1, 120);
	tcase_add_test(tc, test_arc_end_events);
	tcase_add_test(tc, test_arc_end_run);
	return s;
}

EMA_TEST_MAIN()
