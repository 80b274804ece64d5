/* ema_mp_model.c - the ball-screw model of MODEL_SPEC.md §4-§9 in MPFR
 * (ema_mp_model.h).
 *
 * An independent second implementation: nothing here calls the double
 * model's arithmetic; the only inputs shared with it are the parameter set
 * (ema_params, ema_derived: binary64, converted exactly by mpfr_set_d; or
 * decimal, the primaries from their decimal texts and every derived
 * quantity recomputed here in MPFR, k_n of §3.1 by AGM elliptic integrals
 * and bisection; ema_mp_model.h) and the event kinds' names.  Event times and ball sets are recomputed in MPFR from
 * their definitions (§4, §7), so that the reference problem's switching
 * times are exact at working precision; the tests check them against
 * ema_event_next() and ema_ballset_at().
 *
 * Method, per right-hand side:
 *  - ball angles phi_j = phi_en + omega_bs t + j theta (§4) for the
 *    segment's fixed set j = j_lo .. j_lo + M - 1: one mpfr_sin_cos for the
 *    first ball, then the rotation recurrence (c, s) <- (c cos theta -
 *    s sin theta, s cos theta + c sin theta) at working precision, each
 *    product rounded (mp_dot2: the rounding error grows by about three
 *    units per ball, 360 units at most, 2^-87 at 96 bits);
 *  - deformations Eqs. (20), (21), (25), the spall release of §6 in its
 *    cancellation-free form, the contact law Eqs. (18), (24) with
 *    delta(d) = delta_p + d cos b (2 l_p sin a + d cos b)/(D + l_p) (D - l_p
 *    computed directly would lose the digits of delta_p);
 *  - totals Eqs. (23), (26), (27), the impact force of Eq. (28);
 *  - M qdd = F - C qd - K q (§8) with M factored once by Cholesky in MPFR.
 * Contact crossings (§7): the system's switching functions are the signed
 * deformations delta(d) of §5 (before the clip at 0) of the ball over the
 * spall (axial, radial) and the smallest of all other balls' (axial,
 * radial); the integrator steps onto their zeros.
 * The equilibrium of §9 is found by Newton's method with a forward
 * difference Jacobian (step 2^(-prec/2) of the component's scale, so the
 * iteration contracts by about 2^(-prec/2) per step) and Gaussian
 * elimination with partial pivoting, iterated to working precision.
 */
#include "ema_mp_model.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ema_error.h"
#include "ema_model.h"	/* enum ema_event_kind only */
#include "ema_scales.h"

#define N8 EMA_MP_NDOF
#define NEQ 7			/* equilibrium unknowns q0..q6 (theta~_m = 0) */
#define NEWTON_MAX 100		/* Newton iterations before EMA_ENOCONV */
#define NEWTON_GUARD_BITS 12	/* stop when |dq| < 2^-(prec - guard) scale */

struct ema_mp_model {
	ema_params p;
	ema_derived d;
	mpfr_prec_t prec;
	enum ema_mp_paramset set;
	ema_mp_system sys;
	ema_mp_ballset bs;
	size_t nswitch;		/* 2 + 2 (the most balls a segment loads) */
	int abs_dx;		/* profile literal: |x_n - x_s|, |y_n - y_s| (E2) */
	/* the parameter set in MPFR: primaries by ema_param index, derived
	 * quantities by ema_derived index (ema_derived_key) */
	mpfr_ptr pv, dv;

	/* constants */
	mpfr_t sa, ca, sb, cb, lp, dp, ksa, kca, lpsa, lpca2, two_lpsa;
	mpfr_t eta, wbs, theta, Phi, cth, sth, phi_en, s_f, half_span, tf;
	mpfr_t half_lf, half_db, qdb2, h_f, half_ds, imp_z, imp_x, imp_y;
	mpfr_t clearance;
	mpfr_t cap_half;	/* half the capped arc, rad (§7), where cap */
	int cap;		/* the depth cap acts: h_f < delta_fmax */
	mpfr_ptr F0;		/* constant part of F (8) */
	mpfr_ptr L;		/* Cholesky factor of M, 8 x 8 row-major */
	mpfr_ptr C, K;		/* 8 x 8 row-major */
	/* temporaries */
	mpfr_t dx, dy, dz, s0, cs, sn, u, da, dr, e, w, D, del, t1, t2, xi;
	mpfr_t Fx, Fy, Fz, tm, x;
	mpfr_t p1, p2;		/* the two products of mp_dot2() */
	mpfr_t ev_c, ev_off, ev_r, nw_save, nw_step, nw_t0, nw_t1;
	mpfr_ptr r8, F3, q8;
	/* equilibrium */
	mpfr_ptr J, res, res2, dq;
	double res_force, res_torque;
	int newton_iters;
	double scale[EMA_MP_NSTATE];	/* tolerance scales, ema_tol_scales() */
};

const char *ema_mp_paramset_name(enum ema_mp_paramset s)
{
	return s == EMA_MP_PARAMS_DECIMAL ? "decimal" : "binary64";
}

int ema_mp_paramset_parse(const char *name, enum ema_mp_paramset *s)
{
	if (name && !strcmp(name, "binary64"))
		*s = EMA_MP_PARAMS_BINARY64;
	else if (name && !strcmp(name, "decimal"))
		*s = EMA_MP_PARAMS_DECIMAL;
	else
		return EMA_ERROR(EMA_ECONFIG, "parameter set '%s': must be binary64 or decimal",
				 name ? name : "");
	return 0;
}

static int sys_rhs(void *p, mpfr_srcptr t, mpfr_srcptr y, mpfr_ptr f)
{
	return ema_mp_model_rhs(p, t, y, f);
}

static int sys_segment(void *p, mpfr_srcptr t0, mpfr_srcptr t1)
{
	return ema_mp_model_segment(p, t0, t1);
}

static int sys_next(void *p, mpfr_srcptr t, mpfr_ptr tn)
{
	return ema_mp_model_next_event(p, t, tn, NULL);
}

static int sys_switches(void *p, mpfr_srcptr t, mpfr_srcptr y, mpfr_ptr g)
{
	return ema_mp_model_switches(p, t, y, g);
}


/* r -= a b with one rounding (r = -(a b - r); the negation is exact). */
static void mp_submul(mpfr_ptr r, mpfr_srcptr a, mpfr_srcptr b, mpfr_rnd_t rnd)
{
	mpfr_fms(r, a, b, r, rnd);
	mpfr_neg(r, r, MPFR_RNDN);
}

/* r = a b + s c d (s = +1 or -1) with three roundings: mpfr_fmma and
 * mpfr_fmms round once but form the products exactly (mpfr_ubf_mul_exact):
 * 7.4 % of a reference run at 128 bits (perf; solvers/README.md).  The
 * products go to m->p1, m->p2 first, so r may be any of a, b, c, d. */
static void mp_dot2(ema_mp_model *m, mpfr_ptr r, mpfr_srcptr a, mpfr_srcptr b,
		    int s, mpfr_srcptr c, mpfr_srcptr d)
{
	mpfr_mul(m->p1, a, b, MPFR_RNDN);
	mpfr_mul(m->p2, c, d, MPFR_RNDN);
	if (s > 0)
		mpfr_add(r, m->p1, m->p2, MPFR_RNDN);
	else
		mpfr_sub(r, m->p1, m->p2, MPFR_RNDN);
}

/* ---- parameter sets ------------------------------------------------- */

/* Index of derived key k in ema_derived (ema_derived_key), -1 if none. */
static int dkey(const char *k)
{
	for (size_t i = 0; i < ema_derived_count(); i++)
		if (!strcmp(ema_derived_key(i), k))
			return (int)i;
	return -1;
}

/* The model's MPFR value of a primary parameter ("section.key") or of a
 * derived quantity (key of ema_derived) (both indices are known-good at
 * every call site: a bad name is a programming error caught by the
 * tests). */
static mpfr_srcptr PV(const ema_mp_model *m, const char *name)
{
	return m->pv + ema_param_index(name);
}

static mpfr_ptr DV(const ema_mp_model *m, const char *key)
{
	return m->dv + dkey(key);
}

/* Symbolic defaults of the decimal set: entries whose MODEL_SPEC §2
 * default is a rational multiple num/den of pi.  While such an entry keeps
 * its default provenance (its double equals the table's default, see
 * ema_params.h), the decimal set takes num pi / den at working precision
 * (mpfr_const_pi), not the decimal text of the rounded double. */
static const struct { const char *name; long num, den; } pi_defaults[] = {
	{ "geometry.contact_angle", 1, 4 },	/* 0.25 pi */
	{ "geometry.return_tube_angle", 4, 5 },	/* 0.8 pi */
};

/* x mod y in [0, y) for y > 0, in MPFR (r may not alias y). */
static void mp_fmod_pos(mpfr_ptr r, mpfr_srcptr x, mpfr_srcptr y)
{
	mpfr_fmod(r, x, y, MPFR_RNDN);
	if (mpfr_sgn(r) < 0)
		mpfr_add(r, r, y, MPFR_RNDN);
	if (mpfr_greaterequal_p(r, y))
		mpfr_set_zero(r, 1);
}

/* (2 - m) E - 2 (1 - m) K) / (m E) - F of §3.1 into r (t: 3 temps). */
static void ellipticity_residual_mp(mpfr_ptr r, mpfr_srcptr mm, mpfr_srcptr F,
				    mpfr_ptr K, mpfr_ptr E, mpfr_ptr a)
{
	ema_mp_ellint_KE(K, E, mm);
	mpfr_ui_sub(a, 2, mm, MPFR_RNDN);
	mpfr_mul(a, a, E, MPFR_RNDN);
	mpfr_ui_sub(r, 1, mm, MPFR_RNDN);
	mpfr_mul(r, r, K, MPFR_RNDN);
	mpfr_mul_2ui(r, r, 1, MPFR_RNDN);
	mpfr_sub(a, a, r, MPFR_RNDN);
	mpfr_mul(r, mm, E, MPFR_RNDN);
	mpfr_div(r, a, r, MPFR_RNDN);
	mpfr_sub(r, r, F, MPFR_RNDN);
}

int ema_mp_ellint_KE(mpfr_ptr K, mpfr_ptr E, mpfr_srcptr mm)
{
	mpfr_prec_t prec = mpfr_get_prec(K) + 16;
	mpfr_t a, b, c2, an, s, t;
	long n;

	if (!(mpfr_cmp_ui(mm, 0) >= 0 && mpfr_cmp_ui(mm, 1) < 0))
		return EMA_ERROR(EMA_ECONFIG, "elliptic parameter m = %.17g outside [0, 1)",
				 mpfr_get_d(mm, MPFR_RNDN));
	mpfr_inits2(prec, a, b, c2, an, s, t, (mpfr_ptr)0);
	/* a_0 = 1, b_0 = sqrt(1 - m), c_0^2 = m; sum_n 2^(n-1) c_n^2 */
	mpfr_set_ui(a, 1, MPFR_RNDN);
	mpfr_ui_sub(b, 1, mm, MPFR_RNDN);
	mpfr_sqrt(b, b, MPFR_RNDN);
	mpfr_set(c2, mm, MPFR_RNDN);
	mpfr_div_2ui(s, c2, 1, MPFR_RNDN);
	for (n = 1; n < 10000; n++) {
		/* a_n = (a + b)/2, b_n = sqrt(a b), c_n = c_(n-1)^2 / (4 a_n):
		 * the last form has no cancellation (c_n = (a - b)/2) */
		mpfr_add(an, a, b, MPFR_RNDN);
		mpfr_div_2ui(an, an, 1, MPFR_RNDN);
		mpfr_mul(b, a, b, MPFR_RNDN);
		mpfr_sqrt(b, b, MPFR_RNDN);
		mpfr_set(a, an, MPFR_RNDN);
		mpfr_sqr(c2, c2, MPFR_RNDN);
		mpfr_div(c2, c2, a, MPFR_RNDN);
		mpfr_div(c2, c2, a, MPFR_RNDN);
		mpfr_div_2ui(c2, c2, 4, MPFR_RNDN);		/* c_n^2 */
		mpfr_mul_2si(t, c2, n - 1, MPFR_RNDN);
		mpfr_add(s, s, t, MPFR_RNDN);
		if (mpfr_zero_p(t) ||
		    mpfr_get_exp(t) < mpfr_get_exp(s) - (mpfr_exp_t)prec - 2)
			break;
	}
	/* K = pi / (2 AGM(1, sqrt(1 - m))) */
	mpfr_ui_sub(t, 1, mm, MPFR_RNDN);
	mpfr_sqrt(t, t, MPFR_RNDN);
	mpfr_set_ui(b, 1, MPFR_RNDN);
	mpfr_agm(t, b, t, MPFR_RNDN);
	mpfr_const_pi(b, MPFR_RNDN);
	mpfr_div(t, b, t, MPFR_RNDN);
	mpfr_div_2ui(t, t, 1, MPFR_RNDN);
	mpfr_ui_sub(s, 1, s, MPFR_RNDN);
	mpfr_mul(s, s, t, MPFR_RNDN);
	mpfr_set(K, t, MPFR_RNDN);
	mpfr_set(E, s, MPFR_RNDN);
	mpfr_clears(a, b, c2, an, s, t, (mpfr_ptr)0);
	return 0;
}

/* One point contact of §3.1 in MPFR: kx, ky the curvatures, Ep = E', the
 * constant into Kc.  m by bisection on [2^-(prec/2), 1 - 2^-(prec/2)] to
 * adjacent numbers at prec + 32 bits (the residual increases from -F to
 * 1 - F). */
static int contact_constant_mp(mpfr_srcptr kx, mpfr_srcptr ky, mpfr_srcptr Ep,
			       mpfr_ptr Kc, mpfr_prec_t prec)
{
	mpfr_prec_t wp = prec + 32;
	mpfr_t sum, F, lo, hi, mid, r, K, E, a;
	int rc = 0, it;

	mpfr_inits2(wp, sum, F, lo, hi, mid, r, K, E, a, (mpfr_ptr)0);
	mpfr_add(sum, kx, ky, MPFR_RNDN);
	mpfr_sub(F, kx, ky, MPFR_RNDN);
	mpfr_abs(F, F, MPFR_RNDN);
	mpfr_div(F, F, sum, MPFR_RNDN);
	if (mpfr_zero_p(F)) {
		mpfr_set_zero(mid, 1);
	} else {
		mpfr_set_ui_2exp(lo, 1, -(long)prec / 2, MPFR_RNDN);
		mpfr_set_ui_2exp(hi, 1, -(long)prec / 2, MPFR_RNDN);
		mpfr_ui_sub(hi, 1, hi, MPFR_RNDN);
		ellipticity_residual_mp(r, lo, F, K, E, a);
		if (mpfr_sgn(r) >= 0) {
			/* series F = 3m/8 + O(m^2): m = 8F/3 to O(m^2) < 2^-prec */
			mpfr_mul_ui(mid, F, 8, MPFR_RNDN);
			mpfr_div_ui(mid, mid, 3, MPFR_RNDN);
		} else {
			ellipticity_residual_mp(r, hi, F, K, E, a);
			if (mpfr_sgn(r) <= 0) {
				rc = EMA_ERROR(EMA_ECONFIG,
					       "mpfr Hertz contact of §3.1 degenerate (F(rho) = "
					       "%.17g): geometry.conformity_screw and "
					       "geometry.conformity_nut are too close to 0.5",
					       mpfr_get_d(F, MPFR_RNDN));
				goto out;
			}
			/* bisection to the working precision: the bracket halves
			 * until its ends are adjacent numbers at wp bits */
			for (it = 0; it < 4 * (int)wp; it++) {
				mpfr_add(mid, lo, hi, MPFR_RNDN);
				mpfr_div_2ui(mid, mid, 1, MPFR_RNDN);
				if (mpfr_equal_p(mid, lo) || mpfr_equal_p(mid, hi))
					break;
				ellipticity_residual_mp(r, mid, F, K, E, a);
				if (mpfr_sgn(r) < 0)
					mpfr_set(lo, mid, MPFR_RNDN);
				else
					mpfr_set(hi, mid, MPFR_RNDN);
			}
		}
	}
	ema_mp_ellint_KE(K, E, mid);
	/* Kc = (pi sqrt2 / 3) E' kappa sqrt(E / sum) K^(-3/2), kappa = 1/sqrt(1-m) */
	mpfr_div(r, E, sum, MPFR_RNDN);
	mpfr_sqrt(r, r, MPFR_RNDN);
	mpfr_mul(r, r, Ep, MPFR_RNDN);
	mpfr_ui_sub(a, 1, mid, MPFR_RNDN);
	mpfr_sqrt(a, a, MPFR_RNDN);
	mpfr_div(r, r, a, MPFR_RNDN);
	mpfr_sqrt(a, K, MPFR_RNDN);
	mpfr_mul(a, a, K, MPFR_RNDN);
	mpfr_div(r, r, a, MPFR_RNDN);
	mpfr_const_pi(a, MPFR_RNDN);
	mpfr_mul(r, r, a, MPFR_RNDN);
	mpfr_sqrt_ui(a, 2, MPFR_RNDN);
	mpfr_mul(r, r, a, MPFR_RNDN);
	mpfr_div_ui(Kc, r, 3, MPFR_RNDN);
out:
	mpfr_clears(sum, F, lo, hi, mid, r, K, E, a, (mpfr_ptr)0);
	return rc;
}

int ema_mp_hertz_constant(mpfr_ptr k_n, mpfr_srcptr d_b, mpfr_srcptr d_s,
			  mpfr_srcptr alpha, mpfr_srcptr f_s, mpfr_srcptr f_n,
			  mpfr_srcptr E, mpfr_srcptr nu)
{
	mpfr_prec_t prec = mpfr_get_prec(k_n), wp = prec + 32;
	mpfr_t iRb, ca, rc, Ep, kx, ky, Ks, Kn, t;
	int rc_ = 0;

	mpfr_inits2(wp, iRb, ca, rc, Ep, kx, ky, Ks, Kn, t, (mpfr_ptr)0);
	mpfr_ui_div(iRb, 2, d_b, MPFR_RNDN);		/* 1/R_b */
	mpfr_cos(ca, alpha, MPFR_RNDN);
	mpfr_sqr(Ep, nu, MPFR_RNDN);
	mpfr_ui_sub(Ep, 1, Ep, MPFR_RNDN);
	mpfr_div(Ep, E, Ep, MPFR_RNDN);			/* E' = E/(1 - nu^2) */
	mpfr_mul(t, d_b, ca, MPFR_RNDN);
	mpfr_div_2ui(t, t, 1, MPFR_RNDN);		/* R_b cos a */
	/* screw: r_c = d_s/2 - R_b cos a, k_x = 1/R_b + cos a / r_c */
	mpfr_div_2ui(rc, d_s, 1, MPFR_RNDN);
	mpfr_sub(rc, rc, t, MPFR_RNDN);
	if (mpfr_sgn(rc) <= 0) {
		rc_ = EMA_ERROR(EMA_ECONFIG, "mpfr Hertz constant: the screw contact "
				"lies on or beyond the axis");
		goto out;
	}
	mpfr_div(kx, ca, rc, MPFR_RNDN);
	mpfr_add(kx, iRb, kx, MPFR_RNDN);
	mpfr_mul(ky, f_s, d_b, MPFR_RNDN);
	mpfr_ui_div(ky, 1, ky, MPFR_RNDN);
	mpfr_sub(ky, iRb, ky, MPFR_RNDN);
	rc_ = contact_constant_mp(kx, ky, Ep, Ks, prec);
	if (rc_)
		goto out;
	/* nut: r_c = d_s/2 + R_b cos a, k_x = 1/R_b - cos a / r_c */
	mpfr_div_2ui(rc, d_s, 1, MPFR_RNDN);
	mpfr_add(rc, rc, t, MPFR_RNDN);
	mpfr_div(kx, ca, rc, MPFR_RNDN);
	mpfr_sub(kx, iRb, kx, MPFR_RNDN);
	mpfr_mul(ky, f_n, d_b, MPFR_RNDN);
	mpfr_ui_div(ky, 1, ky, MPFR_RNDN);
	mpfr_sub(ky, iRb, ky, MPFR_RNDN);
	rc_ = contact_constant_mp(kx, ky, Ep, Kn, prec);
	if (rc_)
		goto out;
	/* series: k_n = (K_s^(-2/3) + K_n^(-2/3))^(-3/2) */
	mpfr_cbrt(Ks, Ks, MPFR_RNDN);
	mpfr_sqr(Ks, Ks, MPFR_RNDN);
	mpfr_ui_div(Ks, 1, Ks, MPFR_RNDN);
	mpfr_cbrt(Kn, Kn, MPFR_RNDN);
	mpfr_sqr(Kn, Kn, MPFR_RNDN);
	mpfr_ui_div(Kn, 1, Kn, MPFR_RNDN);
	mpfr_add(t, Ks, Kn, MPFR_RNDN);
	mpfr_sqrt(Ks, t, MPFR_RNDN);
	mpfr_mul(t, t, Ks, MPFR_RNDN);
	mpfr_ui_div(k_n, 1, t, MPFR_RNDN);
out:
	mpfr_clears(iRb, ca, rc, Ep, kx, ky, Ks, Kn, t, (mpfr_ptr)0);
	return rc_;
}

/* m->pv, m->dv of the binary64 set: every value as the double code holds
 * it, exactly (mpfr_set_d), but T_b and f_b: no equation uses them, they
 * are the period theta/omega_bs of this problem and its inverse, so they
 * are formed in MPFR from the set's theta and omega_bs (the double T_b is
 * that quotient rounded to 53 bits: a harmonics window or a period of that
 * length is off the problem's period by up to 1.1e-16 of it). */
static void load_binary64(ema_mp_model *m)
{
	for (size_t i = 0; i < ema_param_count(); i++)
		mpfr_set_d(m->pv + i, ema_param_value(&m->p, i), MPFR_RNDN);
	for (size_t i = 0; i < ema_derived_count(); i++)
		mpfr_set_d(m->dv + i, ema_derived_value(&m->d, i), MPFR_RNDN);
	mpfr_div(DV(m, "T_b"), DV(m, "theta"), DV(m, "omega_bs"), MPFR_RNDN);
	mpfr_div(DV(m, "f_b"), DV(m, "omega_bs"), DV(m, "theta"), MPFR_RNDN);
}

/* Primary entry i of the decimal set into v: num pi/den for a symbolic
 * default (pi_defaults), else mpfr_set_str of ema_param_format's text
 * (the shortest decimal that reads back to the double: the user's text
 * whenever it had at most 15 significant digits).  Text entries: NaN.
 * Returns 1 if the entry is auto (derived here, left NaN). */
static int decimal_entry(ema_mp_model *m, size_t i, mpfr_ptr v)
{
	const ema_param_desc *ds = ema_param_get(i);
	enum ema_param_kind k = ema_param_kind(i);
	char name[96], buf[64];

	mpfr_set_nan(v);
	if (k == EMA_KIND_TEXT)
		return 0;
	if (k == EMA_KIND_AUTO && m->p.is_auto[i])
		return 1;
	snprintf(name, sizeof name, "%s.%s", ds->section, ds->key);
	for (size_t j = 0; j < sizeof pi_defaults / sizeof pi_defaults[0]; j++)
		if (!strcmp(name, pi_defaults[j].name) &&
		    ema_param_provenance(&m->p, i) != EMA_PROV_USER) {
			mpfr_const_pi(v, MPFR_RNDN);
			mpfr_mul_si(v, v, pi_defaults[j].num, MPFR_RNDN);
			mpfr_div_si(v, v, pi_defaults[j].den, MPFR_RNDN);
			return 0;
		}
	if (ema_param_format(&m->p, i, buf, sizeof buf) ||
	    mpfr_set_str(v, buf, 10, MPFR_RNDN) != 0)
		return EMA_ERROR(EMA_ECONFIG, "mpfr model: %s = '%s' is not a decimal number",
				 name, buf);
	return 0;
}

/* m->pv, m->dv of the decimal set: primaries from their decimal text
 * (decimal_entry), every derived quantity of §3, the preloads of §8 and
 * the phases of §7 recomputed in MPFR by the formulas of
 * ema_params_derive(), k_n of §3.1 by ema_mp_hertz_constant(); an
 * overridden theta, k_n, J_s, T_m0 ("user") from its decimal text. */
static int load_decimal(ema_mp_model *m)
{
	const ema_params *p = &m->p;
	mpfr_t pi2, a, b, c;
	int rc = 0;

	for (size_t i = 0; i < ema_param_count(); i++) {
		rc = decimal_entry(m, i, m->pv + i);
		if (rc < 0)
			return rc;
	}
	rc = 0;
	mpfr_inits2(m->prec, pi2, a, b, c, (mpfr_ptr)0);
#define P_(k) PV(m, k)
#define D_(k) DV(m, k)
	mpfr_const_pi(pi2, MPFR_RNDN);
	mpfr_mul_2ui(pi2, pi2, 1, MPFR_RNDN);
	/* omega_s = 2 pi n_s / 60 */
	mpfr_mul(D_("omega_s"), pi2, P_("operation.speed_rpm"), MPFR_RNDN);
	mpfr_div_ui(D_("omega_s"), D_("omega_s"), 60, MPFR_RNDN);
	/* lead = pi d_s tan beta, eta = lead / (2 pi) */
	mpfr_tan(a, P_("geometry.lead_angle"), MPFR_RNDN);
	mpfr_mul(a, a, P_("geometry.pitch_diameter"), MPFR_RNDN);
	mpfr_const_pi(b, MPFR_RNDN);
	mpfr_mul(D_("lead"), a, b, MPFR_RNDN);
	mpfr_div_2ui(D_("eta"), a, 1, MPFR_RNDN);		/* d_s tan b / 2 */
	/* theta = 2 d_b / d_s unless overridden */
	if (p->is_auto[ema_param_index("geometry.ball_spacing_angle")]) {
		mpfr_div(D_("theta"), P_("geometry.ball_diameter"),
			 P_("geometry.pitch_diameter"), MPFR_RNDN);
		mpfr_mul_2ui(D_("theta"), D_("theta"), 1, MPFR_RNDN);
	} else
		mpfr_set(D_("theta"), P_("geometry.ball_spacing_angle"), MPFR_RNDN);
	mpfr_mul(D_("loaded_arc"), pi2, P_("geometry.loaded_turns"), MPFR_RNDN);
	mpfr_div(D_("n_loaded"), D_("loaded_arc"), D_("theta"), MPFR_RNDN);
	if (p->is_auto[ema_param_index("stiffness.hertz")]) {
		rc = ema_mp_hertz_constant(D_("k_n"), P_("geometry.ball_diameter"),
					   P_("geometry.pitch_diameter"),
					   P_("geometry.contact_angle"),
					   P_("geometry.conformity_screw"),
					   P_("geometry.conformity_nut"),
					   P_("material.youngs_modulus"),
					   P_("material.poisson_ratio"));
		if (rc)
			goto out;
	} else
		mpfr_set(D_("k_n"), P_("stiffness.hertz"), MPFR_RNDN);
	/* Eq. (19): delta_p = (F_p / (N k_n sin a cos b))^(2/3) */
	mpfr_sin(a, P_("geometry.contact_angle"), MPFR_RNDN);
	mpfr_cos(c, P_("geometry.lead_angle"), MPFR_RNDN);	/* cos b */
	mpfr_mul(a, a, c, MPFR_RNDN);
	mpfr_mul(a, a, D_("k_n"), MPFR_RNDN);
	mpfr_mul(a, a, D_("n_loaded"), MPFR_RNDN);
	mpfr_div(a, P_("operation.preload"), a, MPFR_RNDN);
	mpfr_cbrt(a, a, MPFR_RNDN);
	mpfr_sqr(D_("delta_p"), a, MPFR_RNDN);
	/* clearance (f_s + f_n - 1) d_b, l_p = clearance + delta_p (Eq. 18, E1) */
	mpfr_add(a, P_("geometry.conformity_screw"), P_("geometry.conformity_nut"), MPFR_RNDN);
	mpfr_sub_ui(a, a, 1, MPFR_RNDN);
	mpfr_mul(D_("clearance"), a, P_("geometry.ball_diameter"), MPFR_RNDN);
	mpfr_add(D_("l_p"), D_("clearance"), D_("delta_p"), MPFR_RNDN);
	/* Eq. (22): omega_bs = omega_s (1 + d_b/d_s cos a) cos b / 2 */
	mpfr_cos(b, P_("geometry.contact_angle"), MPFR_RNDN);
	mpfr_mul(b, b, P_("geometry.ball_diameter"), MPFR_RNDN);	/* d_b cos a */
	mpfr_div(a, b, P_("geometry.pitch_diameter"), MPFR_RNDN);
	mpfr_add_ui(a, a, 1, MPFR_RNDN);
	mpfr_mul(a, a, D_("omega_s"), MPFR_RNDN);
	mpfr_mul(a, a, c, MPFR_RNDN);
	mpfr_div_2ui(D_("omega_bs"), a, 1, MPFR_RNDN);
	/* Eq. (29): omega_bn = omega_bs (d_s - d_b cos a)/(d_s + d_b cos a) */
	mpfr_sub(a, P_("geometry.pitch_diameter"), b, MPFR_RNDN);
	mpfr_add(b, P_("geometry.pitch_diameter"), b, MPFR_RNDN);
	mpfr_div(a, a, b, MPFR_RNDN);
	mpfr_mul(D_("omega_bn"), a, D_("omega_bs"), MPFR_RNDN);
	mpfr_div(D_("T_b"), D_("theta"), D_("omega_bs"), MPFR_RNDN);
	mpfr_ui_div(D_("f_b"), 1, D_("T_b"), MPFR_RNDN);
	/* m_b = rho pi d_b^3 / 6 */
	mpfr_pow_ui(a, P_("geometry.ball_diameter"), 3, MPFR_RNDN);
	mpfr_mul(a, a, P_("material.ball_density"), MPFR_RNDN);
	mpfr_const_pi(b, MPFR_RNDN);
	mpfr_mul(a, a, b, MPFR_RNDN);
	mpfr_div_ui(D_("m_b"), a, 6, MPFR_RNDN);
	if (p->is_auto[ema_param_index("inertia.screw_inertia")]) {
		mpfr_sqr(a, P_("geometry.pitch_diameter"), MPFR_RNDN);
		mpfr_mul(a, a, P_("inertia.screw_mass"), MPFR_RNDN);
		mpfr_div_2ui(D_("J_s"), a, 3, MPFR_RNDN);
	} else
		mpfr_set(D_("J_s"), P_("inertia.screw_inertia"), MPFR_RNDN);
	/* k_lin = N (3/2) k_n sqrt(delta_p) */
	mpfr_sqrt(a, D_("delta_p"), MPFR_RNDN);
	mpfr_mul(a, a, D_("k_n"), MPFR_RNDN);
	mpfr_mul(a, a, D_("n_loaded"), MPFR_RNDN);
	mpfr_mul_ui(a, a, 3, MPFR_RNDN);
	mpfr_div_2ui(D_("k_lin"), a, 1, MPFR_RNDN);
	/* Eq. (33), E6: c = 2 zeta sqrt(k m) */
#define DAMP(out, k, mass) do { \
		mpfr_mul(a, (k), (mass), MPFR_RNDN); \
		mpfr_sqrt(a, a, MPFR_RNDN); \
		mpfr_mul(a, a, P_("stiffness.damping_ratio"), MPFR_RNDN); \
		mpfr_mul_2ui((out), a, 1, MPFR_RNDN); \
	} while (0)
	DAMP(D_("c_n"), D_("k_lin"), P_("inertia.nut_mass"));
	DAMP(D_("c_b"), P_("stiffness.bearing"), P_("inertia.screw_mass"));
	mpfr_mul(b, D_("J_s"), P_("inertia.motor_inertia"), MPFR_RNDN);
	mpfr_add(a, D_("J_s"), P_("inertia.motor_inertia"), MPFR_RNDN);
	mpfr_div(b, b, a, MPFR_RNDN);				/* J_eq */
	DAMP(D_("c_c"), P_("stiffness.coupling"), b);
#undef DAMP
	/* Eq. (30) as l_f^2 / (2 (d_b + sqrt(d_b^2 - l_f^2))): no cancellation */
	mpfr_sqr(a, P_("geometry.ball_diameter"), MPFR_RNDN);
	mpfr_sqr(b, P_("spall.width"), MPFR_RNDN);
	mpfr_sub(a, a, b, MPFR_RNDN);
	mpfr_sqrt(a, a, MPFR_RNDN);
	mpfr_add(a, a, P_("geometry.ball_diameter"), MPFR_RNDN);
	mpfr_mul_2ui(a, a, 1, MPFR_RNDN);
	mpfr_div(D_("delta_fmax"), b, a, MPFR_RNDN);
	/* Eqs. (28)-(29): F_f = m_b omega_bn l_f cos b / t_f */
	mpfr_mul(a, D_("m_b"), D_("omega_bn"), MPFR_RNDN);
	mpfr_mul(a, a, P_("spall.width"), MPFR_RNDN);
	mpfr_mul(a, a, c, MPFR_RNDN);
	mpfr_div(D_("F_f"), a, P_("spall.impact_time"), MPFR_RNDN);
	/* §6: phi_en = -theta_pr, s_f = ((phi_f - phi_en) mod 2 pi) + 2 pi k_f */
	mpfr_neg(D_("phi_en"), P_("geometry.return_tube_angle"), MPFR_RNDN);
	mpfr_sub(a, P_("spall.angle"), D_("phi_en"), MPFR_RNDN);
	mp_fmod_pos(b, a, pi2);
	mpfr_mul_si(a, pi2, p->k_f, MPFR_RNDN);
	mpfr_add(D_("s_f"), b, a, MPFR_RNDN);
	mpfr_div(a, P_("spall.width"), P_("geometry.pitch_diameter"), MPFR_RNDN);
	mpfr_mul_2ui(D_("span_f"), a, 1, MPFR_RNDN);
	/* §2, §9 torques; §8 preloads (errata E3, E4) */
	mpfr_set(D_("T_s0"), P_("operation.screw_torque"), MPFR_RNDN);
	mpfr_mul(c, D_("eta"), P_("operation.preload"), MPFR_RNDN);	/* eta F_p */
	if (p->is_auto[ema_param_index("operation.motor_torque")])
		mpfr_sub(D_("T_m0"), c, D_("T_s0"), MPFR_RNDN);
	else
		mpfr_set(D_("T_m0"), P_("operation.motor_torque"), MPFR_RNDN);
	mpfr_set_zero(D_("F_sx0"), 1);
	if (p->errata.E3)
		mpfr_set_zero(D_("F_nx0"), 1);
	else
		mpfr_set(D_("F_nx0"), c, MPFR_RNDN);
	mpfr_add(a, P_("inertia.screw_mass"), P_("inertia.nut_mass"), MPFR_RNDN);
	if (p->errata.E4)
		mpfr_set_zero(D_("F_sy0"), 1);
	else
		mpfr_mul(D_("F_sy0"), a, P_("operation.gravity"), MPFR_RNDN);
	mpfr_set(D_("F_ny0"), D_("F_nx0"), MPFR_RNDN);
	if (!p->errata.E4) {
		mpfr_mul(a, P_("inertia.nut_mass"), P_("operation.gravity"), MPFR_RNDN);
		mpfr_add(D_("F_ny0"), D_("F_ny0"), a, MPFR_RNDN);
	}
	mpfr_set_zero(D_("F_sz0"), 1);
	mpfr_set(D_("F_nz0"), P_("operation.preload"), MPFR_RNDN);
	/* §7 phases in [0, theta) */
	mpfr_set_zero(D_("ph_enter"), 1);
	mp_fmod_pos(D_("ph_leave"), D_("loaded_arc"), D_("theta"));
	mpfr_div_2ui(b, D_("span_f"), 1, MPFR_RNDN);
	mpfr_sub(a, D_("s_f"), b, MPFR_RNDN);
	mp_fmod_pos(D_("ph_spall_in"), a, D_("theta"));
	mp_fmod_pos(D_("ph_impact"), D_("s_f"), D_("theta"));
	mpfr_mul(a, D_("omega_bs"), P_("spall.impact_time"), MPFR_RNDN);
	mpfr_add(a, a, D_("ph_impact"), MPFR_RNDN);
	mp_fmod_pos(D_("ph_impact_end"), a, D_("theta"));
	mpfr_add(a, D_("s_f"), b, MPFR_RNDN);
	mp_fmod_pos(D_("ph_spall_out"), a, D_("theta"));
	/* the auto entries resolved, as ema_params_derive does */
	mpfr_set(m->pv + ema_param_index("geometry.ball_spacing_angle"), D_("theta"), MPFR_RNDN);
	mpfr_set(m->pv + ema_param_index("stiffness.hertz"), D_("k_n"), MPFR_RNDN);
	mpfr_set(m->pv + ema_param_index("inertia.screw_inertia"), D_("J_s"), MPFR_RNDN);
	mpfr_set(m->pv + ema_param_index("operation.motor_torque"), D_("T_m0"), MPFR_RNDN);
#undef P_
#undef D_
out:
	mpfr_clears(pi2, a, b, c, (mpfr_ptr)0);
	return rc;
}

int ema_mp_model_value(const ema_mp_model *m, const char *name, mpfr_ptr v)
{
	int i = dkey(name);

	if (i >= 0)
		return mpfr_set(v, m->dv + i, MPFR_RNDN), 0;
	i = ema_param_index(name);
	if (i >= 0)
		return mpfr_set(v, m->pv + i, MPFR_RNDN), 0;
	return EMA_ERROR(EMA_ECONFIG, "mpfr model: no parameter or derived quantity '%s'",
			 name);
}

/* The z/theta block that M and C of §8 share (indices 4 z_s, 5 z_n,
 * 6 theta_s): with n the nut coefficient (m_n or c_n), s the screw's
 * (m_s or c_b) and r the rotation's (J_s or c_c):
 *   [ n+s  -n   eta n ; -n  n  -eta n ; eta n  -eta n  eta^2 n + r ]. */
static void nut_block(ema_mp_model *m, mpfr_ptr A, mpfr_srcptr n, mpfr_srcptr sc,
		      mpfr_srcptr r)
{
#define AT8(i, j) (A + 8 * (i) + (j))
	mpfr_add(AT8(4, 4), n, sc, MPFR_RNDN);
	mpfr_neg(AT8(4, 5), n, MPFR_RNDN);
	mpfr_neg(AT8(5, 4), n, MPFR_RNDN);
	mpfr_set(AT8(5, 5), n, MPFR_RNDN);
	mpfr_mul(AT8(4, 6), m->eta, n, MPFR_RNDN);
	mpfr_set(AT8(6, 4), AT8(4, 6), MPFR_RNDN);
	mpfr_neg(AT8(5, 6), AT8(4, 6), MPFR_RNDN);
	mpfr_set(AT8(6, 5), AT8(5, 6), MPFR_RNDN);
	mpfr_mul(AT8(6, 6), AT8(4, 6), m->eta, MPFR_RNDN);
	mpfr_add(AT8(6, 6), AT8(6, 6), r, MPFR_RNDN);
#undef AT8
}

/* M, C, K of §8 into dense 8 x 8 matrices from the model's parameter set
 * (m->pv, m->dv), products formed in MPFR. */
static void build_matrices(ema_mp_model *m, mpfr_ptr M)
{
	mpfr_ptr C = m->C, K = m->K;
	mpfr_t a, b;

	mpfr_inits2(m->prec, a, b, (mpfr_ptr)0);
	for (int i = 0; i < 64; i++) {
		mpfr_set_zero(M + i, 1);
		mpfr_set_zero(C + i, 1);
		mpfr_set_zero(K + i, 1);
	}
#define AT(A, i, j) ((A) + 8 * (i) + (j))
	/* x and y blocks */
	for (int o = 0; o <= 2; o += 2) {
		mpfr_set(a, PV(m, "inertia.nut_mass"), MPFR_RNDN);
		mpfr_set(b, PV(m, "inertia.screw_mass"), MPFR_RNDN);
		mpfr_add(AT(M, o, o), a, b, MPFR_RNDN);
		mpfr_neg(AT(M, o, o + 1), a, MPFR_RNDN);
		mpfr_neg(AT(M, o + 1, o), a, MPFR_RNDN);
		mpfr_set(AT(M, o + 1, o + 1), a, MPFR_RNDN);
		mpfr_set(a, DV(m, "c_n"), MPFR_RNDN);
		mpfr_set(b, DV(m, "c_b"), MPFR_RNDN);
		mpfr_mul_2ui(b, b, 1, MPFR_RNDN);
		mpfr_add(AT(C, o, o), a, b, MPFR_RNDN);
		mpfr_neg(AT(C, o, o + 1), a, MPFR_RNDN);
		mpfr_neg(AT(C, o + 1, o), a, MPFR_RNDN);
		mpfr_set(AT(C, o + 1, o + 1), a, MPFR_RNDN);
		mpfr_set(a, PV(m, "stiffness.bearing"), MPFR_RNDN);
		mpfr_mul_2ui(AT(K, o, o), a, 1, MPFR_RNDN);
	}
	/* z/theta block: indices 4 (z_s), 5 (z_n), 6 (theta_s), 7 (theta_m) */
	mpfr_set(a, PV(m, "inertia.nut_mass"), MPFR_RNDN);
	mpfr_set(b, PV(m, "inertia.screw_mass"), MPFR_RNDN);
	nut_block(m, M, a, b, DV(m, "J_s"));
	mpfr_set(AT(M, 7, 7), PV(m, "inertia.motor_inertia"), MPFR_RNDN);

	mpfr_set(a, DV(m, "c_n"), MPFR_RNDN);
	mpfr_set(b, DV(m, "c_b"), MPFR_RNDN);
	nut_block(m, C, a, b, DV(m, "c_c"));
	mpfr_set(b, DV(m, "c_c"), MPFR_RNDN);
	mpfr_neg(AT(C, 6, 7), b, MPFR_RNDN);
	mpfr_neg(AT(C, 7, 6), b, MPFR_RNDN);
	mpfr_set(AT(C, 7, 7), b, MPFR_RNDN);

	mpfr_set(AT(K, 4, 4), PV(m, "stiffness.bearing"), MPFR_RNDN);
	mpfr_set(AT(K, 6, 6), PV(m, "stiffness.coupling"), MPFR_RNDN);
	mpfr_set(AT(K, 7, 7), PV(m, "stiffness.coupling"), MPFR_RNDN);
	mpfr_neg(AT(K, 6, 7), AT(K, 6, 6), MPFR_RNDN);
	mpfr_neg(AT(K, 7, 6), AT(K, 6, 6), MPFR_RNDN);
	mpfr_clears(a, b, (mpfr_ptr)0);
}

/* Cholesky M = L L^T in place into m->L (lower triangle); EMA_ECONFIG if
 * M is not positive definite (a non-positive mass or inertia). */
static int cholesky(ema_mp_model *m, mpfr_srcptr M)
{
	mpfr_ptr L = m->L;

	for (int i = 0; i < 64; i++)
		mpfr_set_zero(L + i, 1);
	for (int j = 0; j < N8; j++) {
		mpfr_set(m->t1, M + 8 * j + j, MPFR_RNDN);
		for (int k = 0; k < j; k++)
			mp_submul(m->t1, L + 8 * j + k, L + 8 * j + k, MPFR_RNDN);
		if (mpfr_sgn(m->t1) <= 0)
			return EMA_ERROR(EMA_ECONFIG,
					 "mpfr model: the mass matrix is not positive definite "
					 "(pivot %d); check inertia.* masses and inertias", j);
		mpfr_sqrt(L + 8 * j + j, m->t1, MPFR_RNDN);
		for (int i = j + 1; i < N8; i++) {
			mpfr_set(m->t1, M + 8 * i + j, MPFR_RNDN);
			for (int k = 0; k < j; k++)
				mp_submul(m->t1, L + 8 * i + k, L + 8 * j + k, MPFR_RNDN);
			mpfr_div(L + 8 * i + j, m->t1, L + 8 * j + j, MPFR_RNDN);
		}
	}
	return 0;
}

static void chol_solve(ema_mp_model *m, mpfr_ptr x)
{
	mpfr_srcptr L = m->L;

	for (int i = 0; i < N8; i++) {
		for (int k = 0; k < i; k++)
			mp_submul(x + i, L + 8 * i + k, x + k, MPFR_RNDN);
		mpfr_div(x + i, x + i, L + 8 * i + i, MPFR_RNDN);
	}
	for (int i = N8 - 1; i >= 0; i--) {
		for (int k = i + 1; k < N8; k++)
			mp_submul(x + i, L + 8 * k + i, x + k, MPFR_RNDN);
		mpfr_div(x + i, x + i, L + 8 * i + i, MPFR_RNDN);
	}
}

int ema_mp_model_create(ema_mp_model **out, const ema_params *p,
			const ema_derived *d, mpfr_prec_t prec,
			enum ema_mp_paramset set)
{
	ema_mp_model *m;
	mpfr_ptr M;
	int rc;

	*out = NULL;
	if (set != EMA_MP_PARAMS_BINARY64 && set != EMA_MP_PARAMS_DECIMAL)
		return EMA_ERROR(EMA_ECONFIG, "mpfr model: unknown parameter set %d",
				 (int)set);
	if (prec < 53 || prec > 65536)
		return EMA_ERROR(EMA_ECONFIG,
				 "mpfr model: precision %ld bits must be in [53, 65536]",
				 (long)prec);
	m = calloc(1, sizeof *m);
	if (!m)
		return EMA_ERROR(EMA_ENOMEM, "mpfr model: out of memory");
	m->p = *p;
	m->d = *d;
	ema_tol_scales(p, d, NULL, m->scale);
	m->prec = prec;
	m->set = set;
	m->abs_dx = p->errata.E2 == 0;
	mpfr_inits2(prec, m->sa, m->ca, m->sb, m->cb, m->lp, m->dp, m->ksa,
		    m->kca, m->lpsa, m->lpca2, m->two_lpsa, m->eta, m->wbs,
		    m->theta, m->Phi, m->cth, m->sth, m->phi_en, m->s_f,
		    m->half_span, m->tf, m->half_lf, m->half_db, m->qdb2, m->h_f,
		    m->half_ds, m->imp_z, m->imp_x, m->imp_y, m->clearance,
		    m->cap_half, (mpfr_ptr)0);
	mpfr_inits2(prec, m->dx, m->dy, m->dz, m->s0, m->cs, m->sn, m->u,
		    m->da, m->dr, m->e, m->w, m->D, m->del, m->t1, m->t2, m->xi,
		    m->Fx, m->Fy, m->Fz, m->tm, m->x, m->p1, m->p2, (mpfr_ptr)0);
	mpfr_inits2(prec, m->ev_c, m->ev_off, m->ev_r, m->nw_save, m->nw_step,
		    m->nw_t0, m->nw_t1, (mpfr_ptr)0);
	m->F0 = ema_mp_vec_new(N8, prec);
	m->L = ema_mp_vec_new(64, prec);
	m->C = ema_mp_vec_new(64, prec);
	m->K = ema_mp_vec_new(64, prec);
	m->r8 = ema_mp_vec_new(N8, prec);
	m->F3 = ema_mp_vec_new(3, prec);
	m->q8 = ema_mp_vec_new(EMA_MP_NSTATE, prec);
	m->J = ema_mp_vec_new(NEQ * NEQ, prec);
	m->res = ema_mp_vec_new(NEQ, prec);
	m->res2 = ema_mp_vec_new(NEQ, prec);
	m->dq = ema_mp_vec_new(NEQ, prec);
	m->pv = ema_mp_vec_new(ema_param_count(), prec);
	m->dv = ema_mp_vec_new(ema_derived_count(), prec);
	M = ema_mp_vec_new(64, prec);
	if (!m->F0 || !m->L || !m->C || !m->K || !m->r8 || !m->F3 || !m->q8 ||
	    !m->J || !m->res || !m->res2 || !m->dq || !m->pv || !m->dv || !M) {
		ema_mp_vec_free(M, 64);
		ema_mp_model_free(m);
		return EMA_ERROR(EMA_ENOMEM, "mpfr model: out of memory");
	}

	/* the parameter set: binary64 (mpfr_set_d of the double code's
	 * values) or decimal (recomputed in MPFR); everything below reads it */
	if (set == EMA_MP_PARAMS_DECIMAL)
		rc = load_decimal(m);
	else {
		load_binary64(m);
		rc = 0;
	}
	if (rc) {
		ema_mp_vec_free(M, 64);
		ema_mp_model_free(m);
		return rc;
	}
	mpfr_sin_cos(m->sa, m->ca, PV(m, "geometry.contact_angle"), MPFR_RNDN);
	mpfr_sin_cos(m->sb, m->cb, PV(m, "geometry.lead_angle"), MPFR_RNDN);
	mpfr_set(m->lp, DV(m, "l_p"), MPFR_RNDN);
	mpfr_set(m->dp, DV(m, "delta_p"), MPFR_RNDN);
	mpfr_mul(m->ksa, DV(m, "k_n"), m->sa, MPFR_RNDN);	/* Eq. (18) */
	mpfr_mul(m->ksa, m->ksa, m->cb, MPFR_RNDN);
	mpfr_mul(m->kca, DV(m, "k_n"), m->ca, MPFR_RNDN);	/* Eq. (24) */
	mpfr_mul(m->kca, m->kca, m->cb, MPFR_RNDN);
	mpfr_mul(m->lpsa, m->lp, m->sa, MPFR_RNDN);
	mpfr_mul_2ui(m->two_lpsa, m->lpsa, 1, MPFR_RNDN);
	mpfr_mul(m->lpca2, m->lp, m->ca, MPFR_RNDN);
	mpfr_sqr(m->lpca2, m->lpca2, MPFR_RNDN);
	mpfr_set(m->eta, DV(m, "eta"), MPFR_RNDN);
	mpfr_set(m->wbs, DV(m, "omega_bs"), MPFR_RNDN);
	mpfr_set(m->theta, DV(m, "theta"), MPFR_RNDN);
	mpfr_set(m->Phi, DV(m, "loaded_arc"), MPFR_RNDN);
	mpfr_sin_cos(m->sth, m->cth, m->theta, MPFR_RNDN);
	mpfr_set(m->phi_en, DV(m, "phi_en"), MPFR_RNDN);
	mpfr_set(m->s_f, DV(m, "s_f"), MPFR_RNDN);
	mpfr_div_2ui(m->half_span, DV(m, "span_f"), 1, MPFR_RNDN);
	mpfr_set(m->tf, PV(m, "spall.impact_time"), MPFR_RNDN);
	mpfr_div_2ui(m->half_lf, PV(m, "spall.width"), 1, MPFR_RNDN);
	mpfr_div_2ui(m->half_db, PV(m, "geometry.ball_diameter"), 1, MPFR_RNDN);
	mpfr_sqr(m->qdb2, m->half_db, MPFR_RNDN);
	mpfr_set(m->h_f, PV(m, "spall.depth"), MPFR_RNDN);	/* +Inf: no cap */
	mpfr_div_2ui(m->half_ds, PV(m, "geometry.pitch_diameter"), 1, MPFR_RNDN);
	/* the release reaches h_f at a_c^2 = h_f (d_b - h_f): capped while
	 * |s - s_f| < Delta_f/2 - a_c/(d_s/2) (§7, as ema_params_derive) */
	m->cap = mpfr_less_p(m->h_f, DV(m, "delta_fmax"));
	mpfr_set_nan(m->cap_half);
	if (m->cap) {
		mpfr_sub(m->t1, PV(m, "geometry.ball_diameter"), m->h_f, MPFR_RNDN);
		mpfr_mul(m->t1, m->t1, m->h_f, MPFR_RNDN);
		mpfr_sqrt(m->t1, m->t1, MPFR_RNDN);
		mpfr_div(m->t1, m->t1, m->half_ds, MPFR_RNDN);
		mpfr_sub(m->cap_half, m->half_span, m->t1, MPFR_RNDN);
	}
	/* Eq. (28): F_f along the contact normal at phi_f */
	mpfr_mul(m->imp_z, DV(m, "F_f"), m->sa, MPFR_RNDN);
	mpfr_mul(m->t1, DV(m, "F_f"), m->ca, MPFR_RNDN);
	mpfr_sin_cos(m->imp_x, m->imp_y, PV(m, "spall.angle"), MPFR_RNDN);
	mpfr_mul(m->imp_x, m->imp_x, m->t1, MPFR_RNDN);
	mpfr_mul(m->imp_y, m->imp_y, m->t1, MPFR_RNDN);
	mpfr_set(m->clearance, DV(m, "clearance"), MPFR_RNDN);

	/* constant part of F (§8) */
	mpfr_set(m->F0 + 0, DV(m, "F_sx0"), MPFR_RNDN);
	mpfr_set(m->F0 + 1, DV(m, "F_nx0"), MPFR_RNDN);
	mpfr_add(m->t2, PV(m, "inertia.nut_mass"), PV(m, "inertia.screw_mass"), MPFR_RNDN);
	mpfr_mul(m->F0 + 2, m->t2, PV(m, "operation.gravity"), MPFR_RNDN);
	mpfr_add(m->F0 + 2, m->F0 + 2, DV(m, "F_sy0"), MPFR_RNDN);
	mpfr_mul(m->F0 + 3, PV(m, "inertia.nut_mass"), PV(m, "operation.gravity"), MPFR_RNDN);
	mpfr_add(m->F0 + 3, m->F0 + 3, DV(m, "F_ny0"), MPFR_RNDN);
	mpfr_set(m->F0 + 4, DV(m, "F_sz0"), MPFR_RNDN);
	mpfr_set(m->F0 + 5, DV(m, "F_nz0"), MPFR_RNDN);
	mpfr_set(m->F0 + 6, DV(m, "T_s0"), MPFR_RNDN);
	mpfr_set(m->F0 + 7, DV(m, "T_m0"), MPFR_RNDN);	/* + T_m(t) = 0: constant-torque drive */

	build_matrices(m, M);
	rc = cholesky(m, M);
	ema_mp_vec_free(M, 64);
	if (rc) {
		ema_mp_model_free(m);
		return rc;
	}
	/* a segment loads M = ceil((Phi - psi)/theta) <= ceil(n_loaded) balls (§4) */
	m->nswitch = 2 + 2 * ((size_t)ceil(m->d.n_loaded) + 1);
	m->sys = (ema_mp_system){ EMA_MP_NSTATE, m, sys_rhs, sys_segment, sys_next,
				  m->nswitch, sys_switches };
	m->bs = (ema_mp_ballset){ 0, 0, -1, 0 };
	{	/* default segment: the one after t = 0 */
		mpfr_set_zero(m->tm, 1);
		rc = ema_mp_model_next_event(m, m->tm, m->x, NULL);
		if (!rc)
			rc = ema_mp_model_segment(m, m->tm, m->x);
		if (rc) {
			ema_mp_model_free(m);
			return rc;
		}
	}
	*out = m;
	return 0;
}

void ema_mp_model_free(ema_mp_model *m)
{
	if (!m)
		return;
	mpfr_clears(m->sa, m->ca, m->sb, m->cb, m->lp, m->dp, m->ksa, m->kca,
		    m->lpsa, m->lpca2, m->two_lpsa, m->eta, m->wbs, m->theta,
		    m->Phi, m->cth, m->sth, m->phi_en, m->s_f, m->half_span,
		    m->tf, m->half_lf, m->half_db, m->qdb2, m->h_f, m->half_ds,
		    m->imp_z, m->imp_x, m->imp_y, m->clearance, m->cap_half,
		    (mpfr_ptr)0);
	mpfr_clears(m->dx, m->dy, m->dz, m->s0, m->cs, m->sn, m->u, m->da,
		    m->dr, m->e, m->w, m->D, m->del, m->t1, m->t2, m->xi, m->Fx,
		    m->Fy, m->Fz, m->tm, m->x, m->p1, m->p2, (mpfr_ptr)0);
	mpfr_clears(m->ev_c, m->ev_off, m->ev_r, m->nw_save, m->nw_step,
		    m->nw_t0, m->nw_t1, (mpfr_ptr)0);
	ema_mp_vec_free(m->pv, ema_param_count());
	ema_mp_vec_free(m->dv, ema_derived_count());
	ema_mp_vec_free(m->F0, N8);
	ema_mp_vec_free(m->L, 64);
	ema_mp_vec_free(m->C, 64);
	ema_mp_vec_free(m->K, 64);
	ema_mp_vec_free(m->r8, N8);
	ema_mp_vec_free(m->F3, 3);
	ema_mp_vec_free(m->q8, EMA_MP_NSTATE);
	ema_mp_vec_free(m->J, NEQ * NEQ);
	ema_mp_vec_free(m->res, NEQ);
	ema_mp_vec_free(m->res2, NEQ);
	ema_mp_vec_free(m->dq, NEQ);
	free(m);
}

mpfr_prec_t ema_mp_model_prec(const ema_mp_model *m) { return m->prec; }
enum ema_mp_paramset ema_mp_model_paramset(const ema_mp_model *m) { return m->set; }
const ema_params *ema_mp_model_params(const ema_mp_model *m) { return &m->p; }
const ema_derived *ema_mp_model_derived(const ema_mp_model *m) { return &m->d; }
const ema_mp_system *ema_mp_model_system(ema_mp_model *m) { return &m->sys; }
void ema_mp_model_ballset(const ema_mp_model *m, ema_mp_ballset *bs) { *bs = m->bs; }

/* ceil / floor / round of an MPFR value to long (the ball indices stay far
 * below LONG_MAX for any run length). */
static long mp_to_long(mpfr_ptr x, mpfr_rnd_t r)
{
	return mpfr_get_si(x, r);
}

int ema_mp_model_segment(ema_mp_model *m, mpfr_srcptr t0, mpfr_srcptr t1)
{
	ema_mp_ballset bs = { 0, 0, -1, 0 };
	long j_hi;

	if (mpfr_inf_p(t1))
		mpfr_set(m->tm, t0, MPFR_RNDN);
	else {
		mpfr_add(m->tm, t0, t1, MPFR_RNDN);
		mpfr_div_2ui(m->tm, m->tm, 1, MPFR_RNDN);
	}
	/* u = omega_bs t_mid; loaded: 0 <= u + j theta < Phi (§4) */
	mpfr_mul(m->u, m->wbs, m->tm, MPFR_RNDN);
	mpfr_neg(m->x, m->u, MPFR_RNDN);
	mpfr_div(m->x, m->x, m->theta, MPFR_RNDN);
	bs.j_lo = mp_to_long(m->x, MPFR_RNDU);
	mpfr_sub(m->x, m->Phi, m->u, MPFR_RNDN);
	mpfr_div(m->x, m->x, m->theta, MPFR_RNDN);
	j_hi = mp_to_long(m->x, MPFR_RNDU) - 1;
	bs.M = (int)(j_hi - bs.j_lo + 1);
	if (m->p.fault == EMA_FAULT_SPALL) {
		long jc;
		/* the ball nearest the spall centre: over it if |s - s_f| < Delta_f/2 (§6) */
		mpfr_sub(m->x, m->s_f, m->u, MPFR_RNDN);
		mpfr_div(m->x, m->x, m->theta, MPFR_RNDN);
		jc = mp_to_long(m->x, MPFR_RNDN);
		mpfr_mul_si(m->t1, m->theta, jc, MPFR_RNDN);
		mpfr_add(m->t1, m->t1, m->u, MPFR_RNDN);
		mpfr_sub(m->t1, m->t1, m->s_f, MPFR_RNDN);
		mpfr_abs(m->t1, m->t1, MPFR_RNDN);
		if (mpfr_less_p(m->t1, m->half_span) && jc >= bs.j_lo && jc <= j_hi)
			bs.spall_i = (int)(jc - bs.j_lo);
		/* the last ball to cross s_f: smallest j with u + j theta >= s_f;
		 * impact while t_mid - t_cross < t_f (Eq. 28) */
		jc = mp_to_long(m->x, MPFR_RNDU);
		mpfr_mul_si(m->t1, m->theta, jc, MPFR_RNDN);
		mpfr_sub(m->t1, m->s_f, m->t1, MPFR_RNDN);
		mpfr_div(m->t1, m->t1, m->wbs, MPFR_RNDN);	/* t_cross */
		mpfr_sub(m->t1, m->tm, m->t1, MPFR_RNDN);
		bs.impact = mpfr_sgn(m->t1) >= 0 && mpfr_less_p(m->t1, m->tf);
	}
	m->bs = bs;
	return 0;
}

/* Next time > t with omega_bs (t' - off) + j theta = c for an integer j,
 * into r (uses m->x, m->t1, m->t2). */
static void next_crossing(ema_mp_model *m, mpfr_srcptr t, mpfr_srcptr c,
			  mpfr_srcptr off, mpfr_ptr r)
{
	long j;

	/* j < (c - omega_bs (t - off)) / theta */
	mpfr_sub(m->t2, t, off, MPFR_RNDN);
	mpfr_mul(m->t2, m->t2, m->wbs, MPFR_RNDN);
	mpfr_sub(m->x, c, m->t2, MPFR_RNDN);
	mpfr_div(m->x, m->x, m->theta, MPFR_RNDN);
	j = mp_to_long(m->x, MPFR_RNDU) - 1;
#define TIME_OF(jj) do { \
		mpfr_mul_si(m->t1, m->theta, (jj), MPFR_RNDN); \
		mpfr_sub(m->t1, c, m->t1, MPFR_RNDN); \
		mpfr_div(m->t1, m->t1, m->wbs, MPFR_RNDN); \
		mpfr_add(m->t1, m->t1, off, MPFR_RNDN); \
	} while (0)
	/* correct a rounding of the ceiling in either direction */
	for (;;) {
		TIME_OF(j + 1);
		if (!mpfr_greater_p(m->t1, t))
			break;
		j++;
	}
	for (;;) {
		TIME_OF(j);
		if (mpfr_greater_p(m->t1, t))
			break;
		j--;
	}
#undef TIME_OF
	mpfr_set(r, m->t1, MPFR_RNDN);
}

int ema_mp_model_next_event(ema_mp_model *m, mpfr_srcptr t, mpfr_ptr t_next,
			    int *kind)
{
	int nk = m->p.fault != EMA_FAULT_SPALL ? 2 : m->cap ? EMA_EV_NKIND : EMA_EV_CAP_IN;
	mpfr_ptr c = m->ev_c, off = m->ev_off, r = m->ev_r;

	mpfr_set_inf(t_next, 1);
	if (kind)
		*kind = -1;
	for (int k = 0; k < nk; k++) {
		mpfr_set_zero(off, 1);
		switch (k) {
		case EMA_EV_ENTER: mpfr_set_zero(c, 1); break;
		case EMA_EV_LEAVE: mpfr_set(c, m->Phi, MPFR_RNDN); break;
		case EMA_EV_SPALL_IN: mpfr_sub(c, m->s_f, m->half_span, MPFR_RNDN); break;
		case EMA_EV_IMPACT: mpfr_set(c, m->s_f, MPFR_RNDN); break;
		case EMA_EV_IMPACT_END:
			mpfr_set(c, m->s_f, MPFR_RNDN);
			mpfr_set(off, m->tf, MPFR_RNDN);
			break;
		case EMA_EV_SPALL_OUT: mpfr_add(c, m->s_f, m->half_span, MPFR_RNDN); break;
		case EMA_EV_CAP_IN: mpfr_sub(c, m->s_f, m->cap_half, MPFR_RNDN); break;
		default: mpfr_add(c, m->s_f, m->cap_half, MPFR_RNDN); break;
		}
		next_crossing(m, t, c, off, r);
		if (mpfr_less_p(r, t_next)) {
			mpfr_set(t_next, r, MPFR_RNDN);
			if (kind)
				*kind = k;
		}
	}
	return 0;
}

/* The signed contact deformation delta(d) of §5 into m->del and D(d) into
 * m->D (d in m->da or m->dr). */
static void deform(ema_mp_model *m, mpfr_srcptr d)
{
	mpfr_mul(m->e, d, m->cb, MPFR_RNDN);			/* d cos b */
	mpfr_add(m->w, m->lpsa, m->e, MPFR_RNDN);
	mpfr_sqr(m->D, m->w, MPFR_RNDN);
	mpfr_add(m->D, m->D, m->lpca2, MPFR_RNDN);
	mpfr_sqrt(m->D, m->D, MPFR_RNDN);			/* D(d) */
	/* delta = delta_p + e (2 l_p sin a + e) / (D + l_p): no cancellation */
	mpfr_add(m->w, m->two_lpsa, m->e, MPFR_RNDN);
	mpfr_mul(m->w, m->w, m->e, MPFR_RNDN);
	mpfr_add(m->t2, m->D, m->lp, MPFR_RNDN);
	mpfr_div(m->w, m->w, m->t2, MPFR_RNDN);
	mpfr_add(m->del, m->dp, m->w, MPFR_RNDN);
}

/* (l_p / D(d)) delta(d)^(3/2), Eqs. (18), (24), into m->del; 0 when the
 * ball does not touch (delta <= 0).  d is in m->da or m->dr. */
static void contact(ema_mp_model *m, mpfr_srcptr d)
{
	deform(m, d);
	if (mpfr_sgn(m->del) <= 0) {
		mpfr_set_zero(m->del, 1);
		return;
	}
	mpfr_sqrt(m->w, m->del, MPFR_RNDN);
	mpfr_mul(m->del, m->del, m->w, MPFR_RNDN);		/* delta^(3/2) */
	mpfr_mul(m->del, m->del, m->lp, MPFR_RNDN);
	mpfr_div(m->del, m->del, m->D, MPFR_RNDN);
}

/* delta_f(xi) of §6 into m->xi (xi given in m->xi):
 * a = max(0, l_f/2 - |xi|), a^2 / (d_b/2 + sqrt(d_b^2/4 - a^2)), capped. */
static void release(ema_mp_model *m)
{
	mpfr_abs(m->xi, m->xi, MPFR_RNDN);
	mpfr_sub(m->xi, m->half_lf, m->xi, MPFR_RNDN);
	if (mpfr_sgn(m->xi) <= 0) {
		mpfr_set_zero(m->xi, 1);
		return;
	}
	mpfr_sqr(m->xi, m->xi, MPFR_RNDN);			/* a^2 */
	mpfr_sub(m->w, m->qdb2, m->xi, MPFR_RNDN);
	mpfr_sqrt(m->w, m->w, MPFR_RNDN);
	mpfr_add(m->w, m->w, m->half_db, MPFR_RNDN);
	mpfr_div(m->xi, m->xi, m->w, MPFR_RNDN);
	if (mpfr_greater_p(m->xi, m->h_f))
		mpfr_set(m->xi, m->h_f, MPFR_RNDN);
}

/* The relative displacements of Eq. (21) (signed, or absolute values in
 * the literal profile, erratum E2), delta_z, the arc coordinate s_0 of
 * ball 0 and sin, cos of its angle phi_0 = phi_en + s_0 (§4), into m: what
 * ball_forces() and the switching functions both start from. */
static void ball_kinematics(ema_mp_model *m, mpfr_srcptr t, mpfr_srcptr q)
{
	mpfr_sub(m->dx, q + 1, q + 0, MPFR_RNDN);
	mpfr_sub(m->dy, q + 3, q + 2, MPFR_RNDN);
	if (m->abs_dx) {
		mpfr_abs(m->dx, m->dx, MPFR_RNDN);
		mpfr_abs(m->dy, m->dy, MPFR_RNDN);
	}
	mpfr_sub(m->dz, q + 5, q + 4, MPFR_RNDN);	/* z~_n - z_s - eta theta~_s */
	mpfr_mul(m->t1, m->eta, q + 6, MPFR_RNDN);
	mpfr_sub(m->dz, m->dz, m->t1, MPFR_RNDN);
	/* s_0 = omega_bs t + j_lo theta */
	mpfr_mul(m->s0, m->wbs, t, MPFR_RNDN);
	mpfr_mul_si(m->t1, m->theta, m->bs.j_lo, MPFR_RNDN);
	mpfr_add(m->s0, m->s0, m->t1, MPFR_RNDN);
	mpfr_add(m->t1, m->s0, m->phi_en, MPFR_RNDN);
	mpfr_sin_cos(m->sn, m->cs, m->t1, MPFR_RNDN);
}

/* The projections delta_a, delta_r (Eqs. 20, 21, 25) of ball i at the
 * current angle (m->sn, m->cs) into m->da, m->dr, less the spall release
 * delta_f (§6) for the ball over the spall. */
static void ball_projections(ema_mp_model *m, int i)
{
	/* Eq. (21): delta_x = dx sin phi, delta_y = dy cos phi */
	mp_dot2(m, m->u, m->dx, m->sn, 1, m->dy, m->cs);
	mp_dot2(m, m->da, m->u, m->sb, 1, m->dz, m->cb);	/* Eq. (20) */
	mp_dot2(m, m->dr, m->u, m->cb, 1, m->dz, m->sb);	/* Eq. (25) */
	if (i == m->bs.spall_i) {
		/* xi = (d_s/2)(s_j - s_f), §6 */
		mpfr_mul_si(m->xi, m->theta, i, MPFR_RNDN);
		mpfr_add(m->xi, m->xi, m->s0, MPFR_RNDN);
		mpfr_sub(m->xi, m->xi, m->s_f, MPFR_RNDN);
		mpfr_mul(m->xi, m->xi, m->half_ds, MPFR_RNDN);
		release(m);
		mpfr_sub(m->da, m->da, m->xi, MPFR_RNDN);
		mpfr_sub(m->dr, m->dr, m->xi, MPFR_RNDN);
	}
}

/* Ball totals into m->Fx, m->Fy, m->Fz (§5, §6, Eqs. 23, 26, 27, 28). */
static void ball_forces(ema_mp_model *m, mpfr_srcptr t, mpfr_srcptr q)
{
	const ema_mp_ballset *bs = &m->bs;

	ball_kinematics(m, t, q);
	mpfr_set_zero(m->Fx, 1);
	mpfr_set_zero(m->Fy, 1);
	mpfr_set_zero(m->Fz, 1);
	for (int i = 0; i < bs->M; i++) {
		ball_projections(m, i);
		contact(m, m->da);
		mpfr_add(m->Fz, m->Fz, m->del, MPFR_RNDN);	/* sum of F_a / ksa */
		contact(m, m->dr);
		mpfr_mul(m->del, m->del, m->kca, MPFR_RNDN);	/* F_r */
		mpfr_fma(m->Fx, m->del, m->sn, m->Fx, MPFR_RNDN);
		mpfr_fma(m->Fy, m->del, m->cs, m->Fy, MPFR_RNDN);
		/* rotate by theta */
		mp_dot2(m, m->t1, m->cs, m->cth, -1, m->sn, m->sth);
		mp_dot2(m, m->sn, m->sn, m->cth, 1, m->cs, m->sth);
		mpfr_set(m->cs, m->t1, MPFR_RNDN);
	}
	mpfr_mul(m->Fz, m->Fz, m->ksa, MPFR_RNDN);
	if (bs->impact) {			/* Eq. (28) */
		mpfr_add(m->Fz, m->Fz, m->imp_z, MPFR_RNDN);
		mpfr_add(m->Fx, m->Fx, m->imp_x, MPFR_RNDN);
		mpfr_add(m->Fy, m->Fy, m->imp_y, MPFR_RNDN);
	}
}

int ema_mp_model_forces(ema_mp_model *m, mpfr_srcptr t, mpfr_srcptr q,
			mpfr_ptr F3)
{
	ball_forces(m, t, q);
	mpfr_set(F3 + 0, m->Fx, MPFR_RNDN);
	mpfr_set(F3 + 1, m->Fy, MPFR_RNDN);
	mpfr_set(F3 + 2, m->Fz, MPFR_RNDN);
	return 0;
}

size_t ema_mp_model_nswitch(const ema_mp_model *m)
{
	return m->nswitch;
}

int ema_mp_model_switches(ema_mp_model *m, mpfr_srcptr t, mpfr_srcptr y,
			  mpfr_ptr g)
{
	const ema_mp_ballset *bs = &m->bs;

	for (size_t k = 0; k < m->nswitch; k++)
		mpfr_set(g + k, m->dp, MPFR_RNDN);
	/* the deformations exactly as ball_forces() forms them */
	ball_kinematics(m, t, y);
	for (int i = 0; i < bs->M; i++) {
		/* the spall ball in g[0], g[1]; ball i in g[2 + 2i], g[3 + 2i] */
		size_t k = i == bs->spall_i ? 0 : 2 + 2 * (size_t)i;

		ball_projections(m, i);
		deform(m, m->da);
		mpfr_set(g + k, m->del, MPFR_RNDN);
		deform(m, m->dr);
		mpfr_set(g + k + 1, m->del, MPFR_RNDN);
		mp_dot2(m, m->t1, m->cs, m->cth, -1, m->sn, m->sth);
		mp_dot2(m, m->sn, m->sn, m->cth, 1, m->cs, m->sth);
		mpfr_set(m->cs, m->t1, MPFR_RNDN);
	}
	return 0;
}

/* r8 = F(q) - C v - K q (§8); v may be NULL (zero velocities). */
static void load_minus(ema_mp_model *m, mpfr_srcptr t, mpfr_srcptr q,
		       mpfr_srcptr v)
{
	mpfr_ptr r = m->r8;

	ball_forces(m, t, q);
	mpfr_sub(r + 0, m->F0 + 0, m->Fx, MPFR_RNDN);
	mpfr_sub(r + 1, m->F0 + 1, m->Fx, MPFR_RNDN);
	mpfr_sub(r + 2, m->F0 + 2, m->Fy, MPFR_RNDN);
	mpfr_sub(r + 3, m->F0 + 3, m->Fy, MPFR_RNDN);
	mpfr_sub(r + 4, m->F0 + 4, m->Fz, MPFR_RNDN);
	mpfr_sub(r + 5, m->F0 + 5, m->Fz, MPFR_RNDN);
	mpfr_mul(m->t1, m->eta, m->Fz, MPFR_RNDN);		/* E5: faulty F_nz */
	mpfr_sub(r + 6, m->F0 + 6, m->t1, MPFR_RNDN);
	mpfr_set(r + 7, m->F0 + 7, MPFR_RNDN);
	for (int i = 0; i < N8; i++)
		for (int j = 0; j < N8; j++) {
			if (!mpfr_zero_p(m->K + 8 * i + j))
				mp_submul(r + i, m->K + 8 * i + j, q + j, MPFR_RNDN);
			if (v && !mpfr_zero_p(m->C + 8 * i + j))
				mp_submul(r + i, m->C + 8 * i + j, v + j, MPFR_RNDN);
		}
}

int ema_mp_model_rhs(ema_mp_model *m, mpfr_srcptr t, mpfr_srcptr y,
		     mpfr_ptr dydt)
{
	load_minus(m, t, y, y + N8);
	chol_solve(m, m->r8);
	for (int i = 0; i < N8; i++) {
		mpfr_set(dydt + i, y + N8 + i, MPFR_RNDN);
		mpfr_set(dydt + N8 + i, m->r8 + i, MPFR_RNDN);
	}
	return 0;
}

/* Residual rows 0..6 of K q - F(q) at q (theta~_m = q[7] = 0) into res. */
static void eq_residual(ema_mp_model *m, mpfr_srcptr t, mpfr_srcptr q,
			mpfr_ptr res)
{
	load_minus(m, t, q, NULL);
	for (int i = 0; i < NEQ; i++)
		mpfr_neg(res + i, m->r8 + i, MPFR_RNDN);
}

/* Solve J dq = res (NEQ x NEQ, destroyed) by partial pivoting. */
static int gauss_solve(ema_mp_model *m, mpfr_ptr J, mpfr_ptr b)
{
	for (int c = 0; c < NEQ; c++) {
		int piv = c;
		for (int r = c + 1; r < NEQ; r++)
			if (mpfr_cmpabs(J + NEQ * r + c, J + NEQ * piv + c) > 0)
				piv = r;
		if (mpfr_zero_p(J + NEQ * piv + c))
			return EMA_ERROR(EMA_ENOCONV,
					 "mpfr model: singular equilibrium Jacobian (column %d)", c);
		if (piv != c) {
			for (int k = 0; k < NEQ; k++)
				mpfr_swap(J + NEQ * c + k, J + NEQ * piv + k);
			mpfr_swap(b + c, b + piv);
		}
		for (int r = c + 1; r < NEQ; r++) {
			mpfr_div(m->t1, J + NEQ * r + c, J + NEQ * c + c, MPFR_RNDN);
			for (int k = c; k < NEQ; k++)
				mp_submul(J + NEQ * r + k, m->t1, J + NEQ * c + k, MPFR_RNDN);
			mp_submul(b + r, m->t1, b + c, MPFR_RNDN);
		}
	}
	for (int r = NEQ - 1; r >= 0; r--) {
		for (int k = r + 1; k < NEQ; k++)
			mp_submul(b + r, J + NEQ * r + k, b + k, MPFR_RNDN);
		mpfr_div(b + r, b + r, J + NEQ * r + r, MPFR_RNDN);
	}
	return 0;
}

int ema_mp_model_initial(ema_mp_model *m, mpfr_ptr y0)
{
	double scale[EMA_MP_NSTATE];
	mpfr_ptr q = m->q8, t0 = m->nw_t0, t1 = m->nw_t1;
	int rc = 0, it;

	for (int i = 0; i < EMA_MP_NSTATE; i++)
		mpfr_set_zero(y0 + i, 1);
	m->res_force = m->res_torque = 0;
	m->newton_iters = 0;
	ema_tol_scales(&m->p, &m->d, NULL, m->scale);
	mpfr_set_zero(t0, 1);
	ema_mp_model_next_event(m, t0, t1, NULL);
	ema_mp_model_segment(m, t0, t1);
	if (m->p.initial == EMA_INITIAL_REST)
		goto done;
	/* the Newton's own step and convergence scales: the uniform delta_p
	 * ones (the tolerance scales need the equilibrium being solved) */
	ema_tol_scales(&m->p, &m->d, NULL, scale);
	for (int i = 0; i < EMA_MP_NSTATE; i++)
		mpfr_set_zero(q + i, 1);
	for (it = 1; it <= NEWTON_MAX; it++) {
		int small = 1;
		eq_residual(m, t0, q, m->res);
		/* forward-difference Jacobian, step 2^(-prec/2) scale_k */
		for (int k = 0; k < NEQ; k++) {
			mpfr_set(m->nw_save, q + k, MPFR_RNDN);
			mpfr_set_d(m->nw_step, ldexp(scale[k], -(int)(m->prec / 2)), MPFR_RNDN);
			mpfr_add(q + k, q + k, m->nw_step, MPFR_RNDN);
			/* the step actually taken */
			mpfr_sub(m->nw_step, q + k, m->nw_save, MPFR_RNDN);
			eq_residual(m, t0, q, m->res2);
			mpfr_set(q + k, m->nw_save, MPFR_RNDN);
			for (int i = 0; i < NEQ; i++) {
				mpfr_sub(m->J + NEQ * i + k, m->res2 + i, m->res + i, MPFR_RNDN);
				mpfr_div(m->J + NEQ * i + k, m->J + NEQ * i + k, m->nw_step, MPFR_RNDN);
			}
		}
		for (int i = 0; i < NEQ; i++)
			mpfr_set(m->dq + i, m->res + i, MPFR_RNDN);
		rc = gauss_solve(m, m->J, m->dq);
		if (rc)
			goto out;
		for (int i = 0; i < NEQ; i++) {
			double rel;
			mpfr_sub(q + i, q + i, m->dq + i, MPFR_RNDN);
			rel = fabs(mpfr_get_d(m->dq + i, MPFR_RNDN)) / scale[i];
			if (!(rel <= ldexp(1.0, -(int)m->prec + NEWTON_GUARD_BITS)))
				small = 0;
		}
		m->newton_iters = it;
		if (small)
			break;
	}
	if (it > NEWTON_MAX) {
		rc = EMA_ERROR(EMA_ENOCONV,
			       "mpfr model: the equilibrium Newton iteration did not "
			       "converge in %d iterations", NEWTON_MAX);
		goto out;
	}
	eq_residual(m, t0, q, m->res);
	for (int i = 0; i < NEQ; i++) {
		double r = fabs(mpfr_get_d(m->res + i, MPFR_RNDN));
		if (i == 6)
			m->res_torque = r;
		else if (r > m->res_force)
			m->res_force = r;
	}
	for (int i = 0; i < NEQ; i++)
		mpfr_set(y0 + i, q + i, MPFR_RNDN);
	{
		/* the tolerance scales from this equilibrium (ema_scales.h) */
		double qd[EMA_MP_NDOF];
		for (int i = 0; i < EMA_MP_NDOF; i++)
			qd[i] = mpfr_get_d(y0 + i, MPFR_RNDN);
		ema_tol_scales(&m->p, &m->d, qd, m->scale);
	}
done:
	rc = 0;
out:
	return rc;
}

void ema_mp_model_residual(const ema_mp_model *m, double *force,
			   double *torque, int *iters)
{
	if (force)
		*force = m->res_force;
	if (torque)
		*torque = m->res_torque;
	if (iters)
		*iters = m->newton_iters;
}

int ema_mp_model_check(ema_mp_model *m, mpfr_srcptr t, mpfr_srcptr y)
{
	static const char *const what[3] = { "|x_n - x_s|", "|y_n - y_s|", "|delta_z|" };

	for (int i = 0; i < EMA_MP_NSTATE; i++)
		if (!mpfr_number_p(y + i))
			return EMA_ERROR(EMA_EDIVERGE,
					 "mpfr model: state %d not finite at t = %.17g s",
					 i, mpfr_get_d(t, MPFR_RNDN));
	mpfr_sub(m->dx, y + 1, y + 0, MPFR_RNDN);
	mpfr_sub(m->dy, y + 3, y + 2, MPFR_RNDN);
	mpfr_sub(m->dz, y + 5, y + 4, MPFR_RNDN);
	mpfr_mul(m->t1, m->eta, y + 6, MPFR_RNDN);
	mpfr_sub(m->dz, m->dz, m->t1, MPFR_RNDN);
	{
		mpfr_ptr v[3] = { m->dx, m->dy, m->dz };
		for (int k = 0; k < 3; k++)
			if (mpfr_cmpabs(v[k], m->clearance) > 0)
				return EMA_ERROR(EMA_EDIVERGE,
						 "mpfr model: %s = %.6g m exceeds the clearance "
						 "(f_s + f_n - 1) d_b = %.6g m at t = %.17g s: the "
						 "state has left the physical range", what[k],
						 fabs(mpfr_get_d(v[k], MPFR_RNDN)),
						 m->d.clearance, mpfr_get_d(t, MPFR_RNDN));
	}
	return 0;
}

void ema_mp_model_scales(const ema_mp_model *m, double *scale)
{
	memcpy(scale, m->scale, sizeof m->scale);
}
