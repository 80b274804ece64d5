/* ema_params_bounds.c - the checks ema_params_derive() makes on its result
 * (ema_params_table.h, ema_params_check_derived()).
 *
 * Each key passes its own range check (ema_params_ini.c), but values in
 * range can still combine into nonsense: operation.gravity = 1e308 makes
 * the preload F_sy0 = (m_s + m_n) g infinite, stiffness.hertz = 1e-300 a
 * preload deflection of 1e200 m, simulation.sample_rate = 2^61 a sample
 * count no memory holds.  So, after the derivation:
 *  - every derived quantity of ema_derived must be finite; the message
 *    names it and the keys it is computed from (the dependency table
 *    below, from the formulas of ema_params_derive.c);
 *  - the preload deflection delta_p (Eq. 19) must be smaller than the
 *    ball diameter: a contact that compresses a ball by more than its
 *    size is outside Hertz theory (and the equilibrium of §9 would be a
 *    singular Newton system);
 *  - the balls in the loaded arc, n_loaded, within EMA_MAX_BALLS (the
 *    model allocates and loops over each; a cast of 1e181 to int is
 *    undefined behaviour - found by tests/fuzz/fuzz_simulate.c);
 *  - the samples a run stores, t_end * sample_rate, and for rk45-fixed the
 *    steps t_end / fixed_step, must be within the bounds of ema_limits.h.
 * All are EMA_ECONFIG (exit 2).
 */
#include "ema_params_table.h"
#include "ema_error.h"
#include "ema_limits.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* The keys each derived quantity is computed from (ema_params_derive.c). */
#define GEO_SPEED "operation.speed_rpm", "geometry.ball_diameter", \
	"geometry.pitch_diameter", "geometry.contact_angle", "geometry.lead_angle"
#define THETA "geometry.ball_spacing_angle", "geometry.ball_diameter", \
	"geometry.pitch_diameter"
#define HERTZ "stiffness.hertz", "geometry.contact_angle", \
	"geometry.conformity_screw", "geometry.conformity_nut", \
	"material.youngs_modulus", "material.poisson_ratio"
#define PRELOAD "operation.preload", "geometry.loaded_turns", "geometry.lead_angle"
#define SPALL "spall.angle", "geometry.return_tube_angle", "spall.crossing", \
	"spall.width", "spall.impact_time"
#define DEPS_MAX 20

static const struct {
	const char *key;
	const char *deps[DEPS_MAX];
} deps[] = {
	{ "omega_s", { "operation.speed_rpm" } },
	{ "lead", { "geometry.pitch_diameter", "geometry.lead_angle" } },
	{ "eta", { "geometry.pitch_diameter", "geometry.lead_angle" } },
	{ "theta", { THETA } },
	{ "loaded_arc", { "geometry.loaded_turns" } },
	{ "n_loaded", { "geometry.loaded_turns", THETA } },
	{ "k_n", { HERTZ, "geometry.ball_diameter", "geometry.pitch_diameter" } },
	{ "delta_p", { PRELOAD, HERTZ, THETA } },
	{ "l_p", { "geometry.conformity_screw", "geometry.conformity_nut", PRELOAD,
		   HERTZ, THETA } },
	{ "omega_bs", { GEO_SPEED } },
	{ "omega_bn", { GEO_SPEED } },
	{ "T_b", { GEO_SPEED, "geometry.ball_spacing_angle" } },
	{ "f_b", { GEO_SPEED, "geometry.ball_spacing_angle" } },
	{ "m_b", { "material.ball_density", "geometry.ball_diameter" } },
	{ "J_s", { "inertia.screw_inertia", "inertia.screw_mass",
		   "geometry.pitch_diameter" } },
	{ "k_lin", { PRELOAD, HERTZ, THETA } },
	{ "c_n", { "stiffness.damping_ratio", "inertia.nut_mass", PRELOAD, HERTZ,
		   THETA } },
	{ "c_b", { "stiffness.damping_ratio", "stiffness.bearing",
		   "inertia.screw_mass" } },
	{ "c_c", { "stiffness.damping_ratio", "stiffness.coupling",
		   "inertia.screw_inertia", "inertia.screw_mass",
		   "inertia.motor_inertia" } },
	{ "delta_fmax", { "spall.width", "geometry.ball_diameter" } },
	{ "F_f", { "material.ball_density", "spall.width", "spall.impact_time",
		   GEO_SPEED } },
	{ "s_f", { "spall.angle", "geometry.return_tube_angle", "spall.crossing" } },
	{ "phi_en", { "geometry.return_tube_angle" } },
	{ "span_f", { "spall.width", "geometry.pitch_diameter" } },
	{ "clearance", { "geometry.conformity_screw", "geometry.conformity_nut",
			 "geometry.ball_diameter" } },
	{ "T_s0", { "operation.screw_torque" } },
	{ "T_m0", { "operation.motor_torque", "operation.screw_torque",
		    "operation.preload", "geometry.pitch_diameter",
		    "geometry.lead_angle" } },
	{ "F_nx0", { "operation.preload", "geometry.pitch_diameter",
		     "geometry.lead_angle" } },
	{ "F_sy0", { "inertia.screw_mass", "inertia.nut_mass", "operation.gravity" } },
	{ "F_ny0", { "inertia.nut_mass", "operation.gravity", "operation.preload",
		     "geometry.pitch_diameter", "geometry.lead_angle" } },
	{ "F_nz0", { "operation.preload" } },
};
#define NDEPS (sizeof deps / sizeof deps[0])

/* "key = value (file:line)" for every key of list that is not at its
 * default, else the whole list; into buf. */
static void name_keys(const ema_params *p, const char *const *list,
		      char *buf, size_t n)
{
	size_t len = 0, k;
	int any_set = 0;

	buf[0] = '\0';
	for (k = 0; k < DEPS_MAX && list[k]; k++) {
		int i = ema_param_index(list[k]);
		if (i >= 0 && p->origin_of[i] >= 0)
			any_set = 1;
	}
	for (k = 0; k < DEPS_MAX && list[k] && len < n; k++) {
		int i = ema_param_index(list[k]);
		char val[64], at[EMA_ORIGIN_LEN + 32];
		int w;

		if (i < 0 || (any_set && p->origin_of[i] < 0))
			continue;
		if (strstr(buf, list[k]))	/* listed twice through the macros */
			continue;
		ema_param_format(p, (size_t)i, val, sizeof val);
		ema_param_where(p, (size_t)i, at, sizeof at);
		if (*at) {	/* "file:line: " -> "file:line" */
			size_t al = strlen(at);
			if (al >= 2)
				at[al - 2] = '\0';
		}
		w = snprintf(buf + len, n - len, "%s%s = %s%s%s%s", len ? ", " : "",
			     list[k], val, *at ? " (" : "", at, *at ? ")" : "");
		len += w > 0 ? (size_t)w : 0;
	}
}

/* The first key of list the user set, as "file:line: ", or "". */
static void where_first(const ema_params *p, const char *const *list,
			char *buf, size_t n)
{
	buf[0] = '\0';
	for (size_t k = 0; k < DEPS_MAX && list[k]; k++) {
		int i = ema_param_index(list[k]);
		if (i >= 0 && p->origin_of[i] >= 0) {
			ema_param_where(p, (size_t)i, buf, n);
			return;
		}
	}
}

int ema_params_check_derived(const ema_params *p, const ema_derived *d)
{
	char keys[1536], at[EMA_ORIGIN_LEN + 32];
	size_t i, k;

	for (i = 0; i < ema_derived_count(); i++) {
		double v = ema_derived_value(d, i);
		const char *key = ema_derived_key(i);
		const char *const *list = NULL;

		if (isfinite(v))
			continue;
		for (k = 0; k < NDEPS; k++)
			if (strcmp(deps[k].key, key) == 0)
				list = deps[k].deps;
		if (!list) {	/* the event phases: from the spall and speed */
			static const char *const phase[DEPS_MAX] = { SPALL, GEO_SPEED,
				"geometry.ball_spacing_angle", "geometry.loaded_turns" };
			list = phase;
		}
		where_first(p, list, at, sizeof at);
		name_keys(p, list, keys, sizeof keys);
		return EMA_ERROR(EMA_ECONFIG,
				 "%sthe derived quantity %s = %g %s is not finite "
				 "(overflow in MODEL_SPEC §3/§8); it is computed from %s",
				 at, key, v, ema_derived_unit(i), keys);
	}
	if (!(d->n_loaded <= EMA_MAX_BALLS)) {
		static const char *const list[DEPS_MAX] = { "geometry.loaded_turns",
			THETA };
		where_first(p, list, at, sizeof at);
		name_keys(p, list, keys, sizeof keys);
		return EMA_ERROR(EMA_ECONFIG,
				 "%sn_loaded = 2 pi geometry.loaded_turns / theta = %g "
				 "balls in the loaded arc, over the limit of %g balls the "
				 "model holds; check %s", at, d->n_loaded, EMA_MAX_BALLS,
				 keys);
	}
	if (!(d->delta_p < p->d_b)) {
		static const char *const list[DEPS_MAX] = { "stiffness.hertz",
			"operation.preload", "geometry.ball_diameter", HERTZ, PRELOAD };
		where_first(p, list, at, sizeof at);
		name_keys(p, list, keys, sizeof keys);
		return EMA_ERROR(EMA_ECONFIG,
				 "%sthe preload deflection delta_p = (F_p / (n_loaded "
				 "k_n sin(alpha) cos(beta)))^(2/3) = %g m (Eq. 19) is not "
				 "smaller than the ball diameter %g m: no Hertz contact "
				 "deforms a ball by its size (k_n = %g N/m^1.5); check %s",
				 at, d->delta_p, p->d_b, d->k_n, keys);
	}
	{
		static const char *const list[DEPS_MAX] = { "simulation.t_end",
			"simulation.sample_rate" };
		size_t n;
		where_first(p, list, at, sizeof at);
		if (ema_sample_count(p->t_end, p->sample_rate, NULL, &n) != EMA_OK) {
			char msg[2048];
			snprintf(msg, sizeof msg, "%s%s", at, ema_error_message());
			return EMA_ERROR(EMA_ECONFIG, "%s", msg);
		}
	}
	if (strcmp(p->method, "rk45-fixed") == 0) {
		static const char *const list[DEPS_MAX] = { "solver.fixed_step",
			"simulation.t_end", "simulation.sample_rate" };
		double h = p->is_auto[ema_param_index("solver.fixed_step")] ?
			   1 / p->sample_rate : p->fixed_step;
		double steps = p->t_end / h;
		if (!(steps <= EMA_MAX_FIXED_STEPS)) {
			where_first(p, list, at, sizeof at);
			return EMA_ERROR(EMA_ECONFIG,
					 "%s[solver] fixed_step = %g s: simulation.t_end "
					 "/ fixed_step = %g s / %g s = %.3g steps, over the "
					 "limit of %.3g steps of a fixed-step run (choose a "
					 "larger fixed_step or solver.method = rk45)",
					 at, h, p->t_end, h, steps, EMA_MAX_FIXED_STEPS);
		}
	}
	return EMA_OK;
}
