/* ema_params_derive.c - the cross-checks between keys and the derived
 * quantities of MODEL_SPEC.md §3, the preloads of §8 and the event
 * phases of §7 (ema_params.h, ema_params_derive()).
 */
#include "ema_params_table.h"
#include "ema_error.h"

#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

/* Numbers in messages, shortest form; a ring of buffers so that several
 * can appear in one message. */
#define NUM_RING 8
static const char *num(double v)
{
	static _Thread_local char ring[NUM_RING][40];
	static _Thread_local int next;
	char *b = ring[next];

	next = (next + 1) % NUM_RING;
	ema_fmt_number(b, sizeof ring[0], v);
	return b;
}

/* ---- cross-checks and ema_params_derive ----------------------------- */

/* Torque balance of §9: T_m0 + T_s0 = eta F_p within the equilibrium
 * residual that §9 asks of the torque row, 1e-12 eta F_p. */
#define TORQUE_BALANCE_RTOL 1e-12

/* "file:line: " of the first of the keys (section.key, NULL-terminated)
 * that the user set, or "" when all are defaults. */
static const char *where_any(const ema_params *p, char *buf, size_t n, ...)
{
	va_list ap;
	const char *name;

	buf[0] = '\0';
	va_start(ap, n);
	while ((name = va_arg(ap, const char *)) != NULL) {
		int i = ema_param_index(name);
		if (i >= 0 && p->origin_of[i] >= 0) {
			ema_param_where(p, (size_t)i, buf, n);
			break;
		}
	}
	va_end(ap);
	return buf;
}

/* x mod y in [0, y) for y > 0. */
static double fmod_pos(double x, double y)
{
	double r = fmod(x, y);

	if (r < 0)
		r += y;
	if (r >= y)		/* -tiny + y rounded up to y */
		r = 0;
	return r;
}

/* The rounding resolution of an arc coordinate, relative to the largest
 * one, max(Phi, 2 pi).  s_f and the event phases are sums of terms up to
 * Phi (the inputs' own decimal rounding, phi_f - phi_en, 2 pi k_f, the
 * mod theta), each rounded, so they carry a few ulp(Phi); 64 DBL_EPSILON
 * Phi (4e-13 rad, 4e-14 s at the paper's speed) bounds that with a
 * margin and has no physical meaning: the spall's release is C^1 at its
 * edges, and an impact moved by 4e-14 s changes the state by F_f 4e-14 s
 * of momentum, far below any tolerance. */
#define ARC_ROUND (64.0 * DBL_EPSILON)

/* §7 events that the configuration makes coincide are one event.  At the
 * ends of §6's range the spall's edge lies on the arc's entry (s_f =
 * Delta_f/2: a ball enters the arc and the spall at once, ph_spall_in =
 * ph_enter = 0) or exit (s_f = Phi - Delta_f/2: ph_spall_out =
 * ph_leave); elsewhere two phases can coincide too (s_f - Delta_f/2 a
 * multiple of theta, ...).  Computed, such phases differ by rounding
 * (3.5e-17 rad for s_f = Delta_f/2 + 3.6e-17 at theta_pr = 0.7 pi) or lie
 * on the two sides of 0 (theta - tiny): two event times ~1e-18 s apart,
 * a segment below the driver's step floor 16 eps t from t ~ 1 ms on, and
 * a step-size underflow (issue 22's spall scan).  A phase within eps of
 * an earlier kind's (cyclically, mod theta) takes that phase, so that
 * ema_event_next() gives one time for both and the ball set of the
 * segment after it (decided at its mid point) has the ball in the arc
 * and over the spall together.  The impact's own end is not merged into
 * its start: t_f > 0 is one impact of its own length, however short. */
static void merge_phases(ema_derived *x, double eps)
{
	enum { IMPACT = 3, IMPACT_END = 4, NPH = 8 };	/* §7's rows */
	double *ph[NPH] = { &x->ph_enter, &x->ph_leave, &x->ph_spall_in,
			    &x->ph_impact, &x->ph_impact_end, &x->ph_spall_out,
			    &x->ph_cap_in, &x->ph_cap_out };

	for (int k = 1; k < NPH; k++)
		for (int j = 0; j < k; j++) {
			double dist = fabs(*ph[k] - *ph[j]);

			if ((j == IMPACT && k == IMPACT_END) || isnan(dist))
				continue;	/* NaN: the cap does not act */
			if (fmin(dist, x->theta - dist) <= eps) {
				*ph[k] = *ph[j];
				break;
			}
		}
}

static int idx(const char *name)
{
	return ema_param_index(name);
}

int ema_params_derive(ema_params *p, ema_derived *d)
{
	ema_derived x;
	char at[EMA_ORIGIN_LEN + 32];
	double sa = sin(p->alpha), ca = cos(p->alpha), cb = cos(p->beta);
	double twopi = 2 * PI, J_eq, theta, k_n, J_s, T_m0, arc_eps;
	int rc;

	ema_params_resolve_errata(p);
	memset(&x, 0, sizeof x);

	if (!(p->d_b < p->d_s))
		return EMA_ERROR(EMA_ECONFIG,
				 "%s[geometry] ball_diameter = %s m: must be in "
				 "(0, geometry.pitch_diameter = %s m)",
				 where_any(p, at, sizeof at, "geometry.ball_diameter",
					   "geometry.pitch_diameter", NULL),
				 num(p->d_b), num(p->d_s));
	if (!(p->l_f < p->d_b))
		return EMA_ERROR(EMA_ECONFIG,
				 "%s[spall] width = %s m: must be in "
				 "(0, geometry.ball_diameter = %s m)",
				 where_any(p, at, sizeof at, "spall.width",
					   "geometry.ball_diameter", NULL),
				 num(p->l_f), num(p->d_b));

	x.omega_s = twopi * p->n_s / 60;
	x.lead = PI * p->d_s * tan(p->beta);
	x.eta = x.lead / twopi;
	theta = p->is_auto[idx("geometry.ball_spacing_angle")] ?
		2 * p->d_b / p->d_s : p->theta;
	x.theta = theta;
	x.loaded_arc = twopi * p->N_s;
	if (!(theta < x.loaded_arc))
		return EMA_ERROR(EMA_ECONFIG,
				 "%s[geometry] ball_spacing_angle = %s rad: must be "
				 "smaller than the loaded arc 2 pi geometry.loaded_turns "
				 "= %s rad (no ball would be loaded)",
				 where_any(p, at, sizeof at, "geometry.ball_spacing_angle",
					   "geometry.loaded_turns", "geometry.ball_diameter",
					   "geometry.pitch_diameter", NULL),
				 num(theta), num(x.loaded_arc));
	x.n_loaded = x.loaded_arc / theta;
	if (p->is_auto[idx("stiffness.hertz")]) {
		rc = ema_hertz_constant(p, &k_n);
		if (rc != EMA_OK)
			return rc;
	} else
		k_n = p->k_n;
	x.k_n = k_n;
	{	/* Eq. (19), (.)^(2/3) as the square of a cube root */
		double c = cbrt(p->F_p / (x.n_loaded * k_n * sa * cb));
		x.delta_p = c * c;
	}
	x.clearance = (p->f_s + p->f_n - 1) * p->d_b;
	x.l_p = x.clearance + x.delta_p;			/* Eq. (18), E1 */
	x.omega_bs = 0.5 * x.omega_s * (1 + p->d_b / p->d_s * ca) * cb;	/* Eq. (22) */
	x.omega_bn = x.omega_bs * (p->d_s - p->d_b * ca) /
		     (p->d_s + p->d_b * ca);			/* Eq. (29) */
	x.T_b = theta / x.omega_bs;
	x.f_b = 1 / x.T_b;
	x.m_b = p->rho * PI * p->d_b * p->d_b * p->d_b / 6;
	J_s = p->is_auto[idx("inertia.screw_inertia")] ?
	      p->m_s * p->d_s * p->d_s / 8 : p->J_s;
	x.J_s = J_s;
	x.k_lin = x.n_loaded * 1.5 * k_n * sqrt(x.delta_p);
	x.c_n = 2 * p->zeta * sqrt(x.k_lin * p->m_n);		/* Eq. (33), E6 */
	x.c_b = 2 * p->zeta * sqrt(p->k_b * p->m_s);
	J_eq = J_s * p->J_m / (J_s + p->J_m);
	x.c_c = 2 * p->zeta * sqrt(p->k_c * J_eq);
	/* Eq. (30) as l_f^2 / (2 (d_b + sqrt(d_b^2 - l_f^2))): no cancellation */
	x.delta_fmax = p->l_f * p->l_f /
		       (2 * (p->d_b + sqrt(p->d_b * p->d_b - p->l_f * p->l_f)));
	x.F_f = x.m_b * x.omega_bn * p->l_f * cb / p->t_f;	/* Eqs. (28)-(29) */
	x.phi_en = -p->theta_pr;
	x.s_f = fmod_pos(p->phi_f - x.phi_en, twopi) + twopi * p->k_f;	/* §6 */
	x.span_f = 2 * p->l_f / p->d_s;
	arc_eps = ARC_ROUND * fmax(x.loaded_arc, twopi);

	/* §6: the spall lies inside the loaded arc, the closed range
	 * [Delta_f/2, Phi - Delta_f/2].  Read at the ends: a centre that the
	 * inputs put on an end is on it, although s_f, computed from them,
	 * may round to an arc_eps outside (spall.angle = Delta_f/2 - theta_pr
	 * gives s_f = Delta_f/2 -+ ulp(theta_pr)); such a centre is taken
	 * onto the end, so that the events and ball sets below see the spall
	 * exactly at the arc's entry or exit. */
	if (x.s_f < x.span_f / 2 && x.s_f >= x.span_f / 2 - arc_eps)
		x.s_f = x.span_f / 2;
	if (x.s_f > x.loaded_arc - x.span_f / 2 &&
	    x.s_f <= x.loaded_arc - x.span_f / 2 + arc_eps)
		x.s_f = x.loaded_arc - x.span_f / 2;
	if (!(x.s_f >= x.span_f / 2 && x.s_f <= x.loaded_arc - x.span_f / 2))
		return EMA_ERROR(EMA_ECONFIG,
				 "%s[spall] crossing = %d, angle = %s rad: the spall "
				 "centre s_f = ((spall.angle + geometry.return_tube_angle) "
				 "mod 2 pi) + 2 pi spall.crossing = %s rad must lie in "
				 "[Delta_f/2, Phi - Delta_f/2] = [%s, %s] rad, inside "
				 "the loaded arc (geometry.loaded_turns = %s, "
				 "spall.width = %s m)",
				 where_any(p, at, sizeof at, "spall.crossing", "spall.angle",
					   "geometry.return_tube_angle",
					   "geometry.loaded_turns", "spall.width", NULL),
				 p->k_f, num(p->phi_f), num(x.s_f), num(x.span_f / 2),
				 num(x.loaded_arc - x.span_f / 2), num(p->N_s), num(p->l_f));
	/* §7: one impact at a time */
	if (!(p->t_f < x.T_b))
		return EMA_ERROR(EMA_ECONFIG,
				 "%s[spall] impact_time = %s s: must be in (0, T_b = "
				 "theta/omega_bs = %s s), the ball passage period "
				 "(geometry.ball_spacing_angle, operation.speed_rpm)",
				 where_any(p, at, sizeof at, "spall.impact_time",
					   "operation.speed_rpm",
					   "geometry.ball_spacing_angle", NULL),
				 num(p->t_f), num(x.T_b));
	/* t_settle may exceed t_end: such a run simply has no steady-state
	 * window (no harmonics); the report checks the window itself. */

	/* §2, §9: T_m0 balances the mean preload torque */
	x.T_s0 = p->T_s0;
	if (p->is_auto[idx("operation.motor_torque")])
		T_m0 = x.eta * p->F_p - p->T_s0;
	else {
		double ref = x.eta * p->F_p;
		T_m0 = p->T_m0;
		if (p->initial != EMA_INITIAL_REST &&
		    fabs(T_m0 + p->T_s0 - ref) > TORQUE_BALANCE_RTOL * ref)
			return EMA_ERROR(EMA_ECONFIG,
					 "%s[operation] motor_torque = %s N m: with "
					 "operation.screw_torque = %s N m there is no "
					 "static equilibrium (spec §9): motor_torque + "
					 "screw_torque must equal eta * operation.preload = "
					 "%s N m (or set motor_torque = auto, or "
					 "simulation.initial = rest)",
					 where_any(p, at, sizeof at, "operation.motor_torque",
						   "operation.screw_torque", NULL),
					 num(T_m0), num(p->T_s0), num(ref));
	}
	x.T_m0 = T_m0;

	/* §8 preloads as printed, then errata E3 (no eta F_p in force rows)
	 * and E4 (gravity once in the y rows) */
	x.F_sx0 = 0;
	x.F_nx0 = p->errata.E3 ? 0 : x.eta * p->F_p;
	x.F_sy0 = p->errata.E4 ? 0 : (p->m_s + p->m_n) * p->g;
	x.F_ny0 = (p->errata.E3 ? 0 : x.eta * p->F_p) +
		  (p->errata.E4 ? 0 : p->m_n * p->g);
	x.F_sz0 = 0;
	x.F_nz0 = p->F_p;

	/* §7 event phases in [0, theta) */
	x.ph_enter = 0;
	x.ph_leave = fmod_pos(x.loaded_arc, theta);
	x.ph_spall_in = fmod_pos(x.s_f - x.span_f / 2, theta);
	x.ph_impact = fmod_pos(x.s_f, theta);
	x.ph_impact_end = fmod_pos(x.ph_impact + x.omega_bs * p->t_f, theta);
	x.ph_spall_out = fmod_pos(x.s_f + x.span_f / 2, theta);
	x.ph_cap_in = x.ph_cap_out = NAN;
	if (p->h_f < x.delta_fmax) {
		/* delta_f(a) = h_f at a_c^2 = h_f (d_b - h_f) (§6's sphere over
		 * the gap): capped while |s - s_f| < Delta_f/2 - 2 a_c/d_s */
		double half = x.span_f / 2 - 2 * sqrt(p->h_f * (p->d_b - p->h_f)) / p->d_s;

		x.ph_cap_in = fmod_pos(x.s_f - half, theta);
		x.ph_cap_out = fmod_pos(x.s_f + half, theta);
	}
	merge_phases(&x, arc_eps);

	/* every derived quantity finite, magnitudes physical, a run within
	 * the allocation bounds (ema_params_bounds.c) */
	if ((rc = ema_params_check_derived(p, &x)) != EMA_OK)
		return rc;

	/* success: resolve the auto entries in p */
	if (p->is_auto[idx("geometry.ball_spacing_angle")])
		p->theta = theta;
	if (p->is_auto[idx("stiffness.hertz")])
		p->k_n = k_n;
	if (p->is_auto[idx("inertia.screw_inertia")])
		p->J_s = J_s;
	if (p->is_auto[idx("operation.motor_torque")])
		p->T_m0 = T_m0;
	if (p->is_auto[idx("solver.fixed_step")])
		p->fixed_step = 1 / p->sample_rate;
	*d = x;
	return EMA_OK;
}
