/* test_params.c - the parameter module (reference/ema_params.h).
 *
 * Layer 1 (unit values): every derived quantity of MODEL_SPEC §3 against
 * the spec's table at 1e-11 relative (k_n at 1e-8), the §7 event phases as
 * fractions of T_b at 1e-9 absolute (and merged where they coincide: the
 * spall at an end of the loaded arc), the §8 preloads per profile at 1e-15
 * relative, the §12 errata resolution exactly, reference/paper.ini against
 * ema_params_default() exactly (bit for bit).
 * Layer 6 (error paths): each class of bad configuration gives EMA_ECONFIG
 * and a message naming file:line (or --set), key and value.
 * The command-line cases run the built emaref program (EMAREF_BIN) and are
 * skipped when it is not there.
 */
#include "ema_test.h"

#include "ema_error.h"
#include "ema_model.h"
#include "ema_params.h"

#include <float.h>
#include <jansson.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define REL_SPEC 1e-11		/* §3: 13-digit reference values */
#define REL_KN 1e-8		/* §3: k_n depends on the root finder */
#define ABS_PHASE 1e-9		/* §7: phases given to 10 digits */
#define REL_EXACT (4 * DBL_EPSILON)

/* The §3 table (key, value) for the defaults. */
static const struct {
	const char *key;
	double value;
} spec3[] = {
	{ "omega_s", 18.84955592154 },
	{ "lead", 0.004999985673191 },
	{ "eta", 7.957724352770e-4 },
	{ "theta", 0.254 },
	{ "loaded_arc", 30.15928947446 },
	{ "n_loaded", 118.7373601357 },
	{ "k_n", 4.368503680e9 },
	{ "delta_p", 1.670867949051e-7 },
	{ "l_p", 3.176670867949e-4 },
	{ "omega_bs", 10.25039663642 },
	{ "omega_bn", 8.561078031126 },
	{ "T_b", 0.02477952893037 },
	{ "f_b", 40.35589226938 },
	{ "m_b", 1.315526097100e-4 },
	{ "J_s", 2.678515625000e-4 },
	{ "k_lin", 3.180404931552e8 },
	{ "c_n", 1449.364501183 },
	{ "c_b", 1851.620911526 },
	{ "c_c", 0.08199412940941 },
	{ "delta_fmax", 8.079623017661e-5 },
	{ "F_f", 0.03746522867340 },
	{ "s_f", 15.07964473723 },
};
#define NSPEC3 (sizeof spec3 / sizeof spec3[0])

static double spec_tol(const char *key)
{
	return strcmp(key, "k_n") == 0 ? REL_KN : REL_SPEC;
}

static void defaults(ema_params *p, ema_derived *d)
{
	ema_params_default(p);
	ck_assert_msg(ema_params_derive(p, d) == EMA_OK, "%s", ema_error_message());
}

static size_t derived_index(const char *key)
{
	size_t i;

	for (i = 0; i < ema_derived_count(); i++)
		if (strcmp(ema_derived_key(i), key) == 0)
			return i;
	ck_abort_msg("no derived key %s", key);
	return 0;
}

static char *data_path(const char *name)
{
	static char buf[4096];

	snprintf(buf, sizeof buf, "%s/tests/data/config/%s", ema_test_src(), name);
	return buf;
}

/* Load a test file over the defaults and derive; return the status. */
static int load_derive(const char *name, ema_params *p, ema_derived *d)
{
	int rc;

	ema_params_default(p);
	ema_error_clear();
	rc = ema_params_load(p, data_path(name));
	if (rc == EMA_OK)
		rc = ema_params_derive(p, d);
	return rc;
}

#define ck_assert_has(msg, sub) \
	ck_assert_msg(strstr((msg), (sub)) != NULL, \
		      "message \"%s\" lacks \"%s\"", (msg), (sub))

/* ---- layer 1 -------------------------------------------------------- */

START_TEST(test_spec3_values)
{
	ema_params p;
	ema_derived d;
	size_t i;

	defaults(&p, &d);
	ck_assert_uint_ge(ema_derived_spec_count(), NSPEC3);
	for (i = 0; i < NSPEC3; i++) {
		double got = ema_derived_value(&d, derived_index(spec3[i].key));
		ck_assert_msg(strcmp(ema_derived_key(i), spec3[i].key) == 0,
			      "§3 row %zu is %s, want %s", i, ema_derived_key(i),
			      spec3[i].key);
		ck_assert_msg(fabs(got - spec3[i].value) <=
			      spec_tol(spec3[i].key) * fabs(spec3[i].value),
			      "%s = %.17g, want %.17g (rel. err %.3g)", spec3[i].key,
			      got, spec3[i].value,
			      fabs(got - spec3[i].value) / fabs(spec3[i].value));
	}
	/* the auto entries are resolved into p */
	ck_assert_rel(p.theta, d.theta, REL_EXACT);
	ck_assert_rel(p.k_n, d.k_n, REL_EXACT);
	ck_assert_rel(p.J_s, d.J_s, REL_EXACT);
	ck_assert_rel(p.T_m0, d.T_m0, REL_EXACT);
	ck_assert_rel(p.fixed_step, 1.0 / 25600, REL_EXACT);
	ck_assert_rel(ema_param_value(&p, (size_t)ema_param_index("stiffness.hertz")),
		      d.k_n, REL_EXACT);
}
END_TEST

START_TEST(test_extra_derived)
{
	ema_params p;
	ema_derived d;

	defaults(&p, &d);
	ck_assert_rel(d.phi_en, -0.8 * 3.14159265358979323846, REL_EXACT);
	ck_assert_rel(d.span_f, 2 * 0.001 / 0.025, REL_EXACT);
	ck_assert_rel(d.clearance, 0.3175e-3, 1e-13);
	ck_assert_rel(d.T_s0, 0, REL_EXACT);
	ck_assert_rel(d.T_m0, d.eta * 25, REL_EXACT);
	ck_assert_msg(isinf(p.h_f) && p.h_f > 0, "depth default inf");
	ck_assert_int_eq(ema_derived_provenance(&p, derived_index("k_n")), EMA_PROV_DERIVED);
}
END_TEST

START_TEST(test_event_phases)
{
	/* §7 table, fractions of T_b = phase / theta */
	ema_params p;
	ema_derived d;
	double th;

	defaults(&p, &d);
	th = d.theta;
	ck_assert_abs(d.ph_enter / th, 0, ABS_PHASE);
	ck_assert_abs(d.ph_leave / th, 0.7373601357, ABS_PHASE);
	ck_assert_abs(d.ph_spall_in / th, 0.2111997529, ABS_PHASE);
	ck_assert_abs(d.ph_impact / th, 0.3686800678, ABS_PHASE);
	ck_assert_abs(d.ph_impact_end / th, 0.3698907446, ABS_PHASE);
	ck_assert_abs(d.ph_spall_out / th, 0.5261603828, ABS_PHASE);
	/* all in [0, theta) */
	ck_assert(d.ph_leave >= 0 && d.ph_leave < th);
	ck_assert(d.ph_spall_out >= 0 && d.ph_spall_out < th);
}
END_TEST

/* §7's depth-cap events: none where the cap never acts (h_f = inf, or
 * h_f >= delta_fmax); with h_f = 0.1 um (below delta_p) the release of
 * §6 computed at the cap's phases is h_f, they lie inside the spall's
 * (spall_in < cap_in < impact < cap_out < spall_out), symmetric about the
 * centre, and the event sequence of a period has them in that order. */
START_TEST(test_cap_phases)
{
	ema_params p;
	ema_derived d;
	const char *none[] = { "spall.depth=inf", "spall.depth=8.1e-5", "spall.depth=1e-3" };
	static const enum ema_event_kind order[] = { EMA_EV_SPALL_IN, EMA_EV_CAP_IN,
		EMA_EV_IMPACT, EMA_EV_IMPACT_END, EMA_EV_CAP_OUT, EMA_EV_SPALL_OUT,
		EMA_EV_LEAVE, EMA_EV_ENTER };
	double off_in, off_out, t;

	for (size_t i = 0; i < sizeof none / sizeof none[0]; i++) {
		defaults(&p, &d);
		ck_assert_int_eq(ema_params_set(&p, "model.fault=spall", "test"), 0);
		ck_assert_int_eq(ema_params_set(&p, none[i], "test"), 0);
		ck_assert_int_eq(ema_params_derive(&p, &d), 0);
		ck_assert_msg(isnan(d.ph_cap_in) && isnan(d.ph_cap_out), "%s: cap phases %g %g",
			      none[i], d.ph_cap_in, d.ph_cap_out);
	}
	defaults(&p, &d);
	ck_assert_int_eq(ema_params_set(&p, "model.fault=spall", "test"), 0);
	ck_assert_int_eq(ema_params_set(&p, "spall.depth=1e-7", "test"), 0);
	ck_assert_int_eq(ema_params_derive(&p, &d), 0);
	ck_assert(d.ph_spall_in < d.ph_cap_in && d.ph_cap_in < d.ph_impact);
	ck_assert(d.ph_impact_end < d.ph_cap_out && d.ph_cap_out < d.ph_spall_out);
	off_in = d.ph_impact - d.ph_cap_in;
	off_out = d.ph_cap_out - d.ph_impact;
	ck_assert_abs(off_in, off_out, 16 * DBL_EPSILON * d.s_f);
	for (int side = 0; side < 2; side++) {
		double a = p.l_f / 2 - p.d_s / 2 * (side ? off_out : off_in);
		double R = p.d_b / 2, rel = a * a / (R + sqrt(R * R - a * a));

		ck_assert_rel(rel, p.h_f, 1e-9);
	}
	t = 0;
	for (size_t k = 0; k < sizeof order / sizeof order[0]; k++) {
		enum ema_event_kind kind;

		t = ema_event_next(&d, EMA_FAULT_SPALL, t, &kind);
		ck_assert_msg(kind == order[k], "event %zu: %s, expected %s", k,
			      ema_event_name(kind), ema_event_name(order[k]));
	}
	ck_assert_str_eq(ema_event_name(EMA_EV_CAP_IN), "the release reaches the depth cap");
}
END_TEST

/* Regression (issue 22's spall scan): the spall centre at either end of
 * the closed range [Delta_f/2, Phi - Delta_f/2] of §6, at theta_pr = 0.7 pi
 * and 0.9 pi, with spall.angle the end's value and up to 8 ulps either
 * side of it (the rounding of an angle given in decimal).  Each is
 * accepted and lies on the end, and its edge event is the arc's: at
 * Delta_f/2 "reaches the spall" has the "enters" phase 0 exactly (it was
 * 3.5e-17 rad at the point, an event 3.4e-18 s after each entry
 * and a step-size underflow at t = T_b; a nudged angle was refused), at
 * Phi - Delta_f/2 "leaves the spall" has the "leaves" phase.  An angle
 * 1e-9 rad beyond an end is refused. */
START_TEST(test_spall_at_arc_ends)
{
	const double pi = 3.14159265358979323846, th[2] = { 0.7 * pi, 0.9 * pi };
	ema_params p0;
	ema_derived d0;
	double lo, hi;

	defaults(&p0, &d0);
	lo = d0.span_f / 2;
	hi = d0.loaded_arc - d0.span_f / 2;
	for (int i = 0; i < 2; i++)
		for (int end = 0; end < 2; end++)
			for (int nudge = -8; nudge <= 9; nudge++) {
				double s = end ? hi : lo, k = floor(s / (2 * pi));
				double phi = (s - 2 * pi * k) - th[i];
				char set[48];
				ema_params p = p0;
				ema_derived d;
				int rc;

				if (phi > pi)
					phi -= 2 * pi;
				for (int n = 0; n < abs(nudge) && nudge < 9; n++)
					phi = nextafter(phi, nudge > 0 ? INFINITY : -INFINITY);
				if (nudge == 9)	/* beyond the end, not rounding */
					phi += end ? 1e-9 : -1e-9;
				snprintf(set, sizeof set, "spall.crossing=%d", (int)k);
				ck_assert_int_eq(ema_params_set(&p, "model.fault=spall", "test"), 0);
				ck_assert_int_eq(ema_params_set(&p, set, "test"), 0);
				ck_assert_int_eq(ema_params_set_number(&p, "geometry.return_tube_angle",
								       th[i], "test"), 0);
				ck_assert_int_eq(ema_params_set_number(&p, "spall.angle", phi, "test"),
						 0);
				rc = ema_params_derive(&p, &d);
				if (nudge == 9) {
					ck_assert_int_eq(rc, EMA_ECONFIG);
					ck_assert_ptr_nonnull(strstr(ema_error_message(),
								     "[Delta_f/2, Phi - Delta_f/2]"));
					continue;
				}
				ck_assert_msg(rc == EMA_OK, "theta_pr %.17g angle %.17g: %s", th[i],
					      phi, ema_error_message());
				ck_assert_msg(d.s_f >= lo && d.s_f <= hi && fabs(d.s_f - s) < 1e-13,
					      "s_f %.17g, range [%.17g, %.17g]", d.s_f, lo, hi);
				if (end == 0)
					ck_assert_msg(d.ph_spall_in == 0 && d.ph_enter == 0,
						      "angle %.17g: spall_in %.17g", phi, d.ph_spall_in);
				else
					ck_assert_msg(d.ph_spall_out == d.ph_leave,
						      "angle %.17g: spall_out %.17g leave %.17g", phi,
						      d.ph_spall_out, d.ph_leave);
			}
}
END_TEST

START_TEST(test_hertz_scaling)
{
	/* Q = K delta^(3/2): K is linear in E' and scales as sqrt(length) */
	ema_params p;
	double k0, k1, k2;

	ema_params_default(&p);
	ck_assert_int_eq(ema_hertz_constant(&p, &k0), EMA_OK);
	p.E *= 2;
	ck_assert_int_eq(ema_hertz_constant(&p, &k1), EMA_OK);
	ck_assert_rel(k1, 2 * k0, 1e-13);
	ema_params_default(&p);
	p.d_b *= 4;
	p.d_s *= 4;
	ck_assert_int_eq(ema_hertz_constant(&p, &k2), EMA_OK);
	ck_assert_rel(k2, 2 * k0, 1e-12);
	/* a nearly flat groove still converges, a stiffer one is larger */
	ema_params_default(&p);
	p.f_s = p.f_n = 0.5 + 1e-6;
	ck_assert_int_eq(ema_hertz_constant(&p, &k1), EMA_OK);
	ck_assert(isfinite(k1) && k1 > k0);
}
END_TEST

START_TEST(test_profiles)
{
	ema_params p;
	ema_derived d;
	ema_errata e;

	e = ema_profile_errata(EMA_PROFILE_LITERAL);
	ck_assert(e.E2 == 0 && e.E3 == 0 && e.E4 == 0);
	e = ema_profile_errata(EMA_PROFILE_PAPER);
	ck_assert(e.E2 == 1 && e.E3 == 0 && e.E4 == 0);
	e = ema_profile_errata(EMA_PROFILE_CONSISTENT);
	ck_assert(e.E2 == 1 && e.E3 == 1 && e.E4 == 1);

	defaults(&p, &d);
	ck_assert(p.profile == EMA_PROFILE_PAPER && p.errata.E2 == 1 &&
		  p.errata.E3 == 0 && p.errata.E4 == 0);

	ck_assert_int_eq(ema_params_set(&p, "model.profile=literal", "--set"), EMA_OK);
	ck_assert(p.errata.E2 == 0 && p.errata.E3 == 0 && p.errata.E4 == 0);
	ck_assert_int_eq(ema_params_set(&p, "errata.E3=fixed", "--set"), EMA_OK);
	ck_assert_int_eq(ema_params_set(&p, "model.profile=consistent", "--set"), EMA_OK);
	ck_assert(p.errata.E2 == 1 && p.errata.E3 == 1 && p.errata.E4 == 1);
	ck_assert_int_eq(ema_params_set(&p, "model.profile=literal", "--set"), EMA_OK);
	ck_assert(p.errata.E2 == 0 && p.errata.E3 == 1 && p.errata.E4 == 0);
	ck_assert_int_eq(ema_param_provenance(&p, (size_t)ema_param_index("errata.E3")),
			 EMA_PROV_USER);
	ck_assert_int_eq(ema_params_set(&p, "errata.E3=auto", "--set"), EMA_OK);
	ck_assert(p.errata.E3 == 0);

	/* explicit switches in a file, before and after the profile */
	ck_assert_msg(load_derive("consistent_E3_printed.ini", &p, &d) == EMA_OK,
		      "%s", ema_error_message());
	ck_assert(p.errata.E2 == 1 && p.errata.E3 == 0 && p.errata.E4 == 1);
	ck_assert_msg(load_derive("errata_first.ini", &p, &d) == EMA_OK,
		      "%s", ema_error_message());
	ck_assert(p.profile == EMA_PROFILE_CONSISTENT && p.errata.E2 == 0 &&
		  p.errata.E3 == 1 && p.errata.E4 == 1);
}
END_TEST

START_TEST(test_preloads)
{
	ema_params p;
	ema_derived d;
	const double g = 9.80665, m_n = 0.6605, m_s = 3.4285, F_p = 25;
	double eF;
	int prof;

	for (prof = EMA_PROFILE_LITERAL; prof <= EMA_PROFILE_PAPER; prof++) {
		ema_params_default(&p);
		p.profile = (enum ema_profile)prof;
		ck_assert_int_eq(ema_params_derive(&p, &d), EMA_OK);
		eF = d.eta * F_p;
		ck_assert_rel(d.F_sx0, 0, REL_EXACT);
		ck_assert_rel(d.F_nx0, eF, REL_EXACT);
		ck_assert_rel(d.F_sy0, (m_s + m_n) * g, REL_EXACT);
		ck_assert_rel(d.F_ny0, eF + m_n * g, REL_EXACT);
		ck_assert_rel(d.F_sz0, 0, REL_EXACT);
		ck_assert_rel(d.F_nz0, F_p, REL_EXACT);
	}
	ema_params_default(&p);
	ck_assert_int_eq(ema_params_set(&p, "model.profile=consistent", NULL), EMA_OK);
	ck_assert_int_eq(ema_params_derive(&p, &d), EMA_OK);
	ck_assert(d.F_sx0 == 0 && d.F_nx0 == 0 && d.F_sy0 == 0 && d.F_ny0 == 0 &&
		  d.F_sz0 == 0);
	ck_assert_rel(d.F_nz0, F_p, REL_EXACT);

	/* E3 alone drops eta F_p, E4 alone the second gravity */
	ema_params_default(&p);
	ck_assert_int_eq(ema_params_set(&p, "errata.E3=fixed", NULL), EMA_OK);
	ck_assert_int_eq(ema_params_derive(&p, &d), EMA_OK);
	ck_assert(d.F_nx0 == 0);
	ck_assert_rel(d.F_ny0, m_n * g, REL_EXACT);
	ck_assert_rel(d.F_sy0, (m_s + m_n) * g, REL_EXACT);
	ema_params_default(&p);
	ck_assert_int_eq(ema_params_set(&p, "errata.E4=fixed", NULL), EMA_OK);
	ck_assert_int_eq(ema_params_derive(&p, &d), EMA_OK);
	ck_assert_rel(d.F_nx0, d.eta * F_p, REL_EXACT);
	ck_assert_rel(d.F_ny0, d.eta * F_p, REL_EXACT);
	ck_assert(d.F_sy0 == 0);
}
END_TEST

/* Same values bit for bit (NaN equals NaN) and the same provenance. */
static void assert_same_params(const ema_params *a, const ema_params *b)
{
	size_t i;

	for (i = 0; i < ema_param_count(); i++) {
		const ema_param_desc *e = ema_param_get(i);
		char ta[64], tb[64];
		double va = ema_param_value(a, i), vb = ema_param_value(b, i);

		ck_assert_int_eq(ema_param_format(a, i, ta, sizeof ta), 0);
		ck_assert_int_eq(ema_param_format(b, i, tb, sizeof tb), 0);
		ck_assert_msg(strcmp(ta, tb) == 0, "%s.%s: %s vs %s", e->section,
			      e->key, ta, tb);
		ck_assert_msg((isnan(va) && isnan(vb)) || memcmp(&va, &vb, sizeof va) == 0,
			      "%s.%s: %.17g vs %.17g", e->section, e->key, va, vb);
		ck_assert_msg(a->prov[i] == b->prov[i], "%s.%s: provenance %s vs %s",
			      e->section, e->key,
			      ema_provenance_name(ema_param_provenance(a, i)),
			      ema_provenance_name(ema_param_provenance(b, i)));
		ck_assert_msg(a->is_auto[i] == b->is_auto[i], "%s.%s: auto", e->section,
			      e->key);
	}
	ck_assert(a->errata.E2 == b->errata.E2 && a->errata.E3 == b->errata.E3 &&
		  a->errata.E4 == b->errata.E4);
	ck_assert_str_eq(a->method, b->method);
}

START_TEST(test_paper_ini_is_default)
{
	ema_params a, b;
	ema_derived da, db;
	char path[4096], *text;
	size_t i;

	snprintf(path, sizeof path, "%s/reference/paper.ini", ema_test_src());
	ema_params_default(&a);
	ema_params_default(&b);
	ck_assert_msg(ema_params_load(&b, path) == EMA_OK, "%s", ema_error_message());
	assert_same_params(&a, &b);
	ck_assert_int_eq(ema_params_derive(&a, &da), EMA_OK);
	ck_assert_int_eq(ema_params_derive(&b, &db), EMA_OK);
	ck_assert(memcmp(&da, &db, sizeof da) == 0);
	assert_same_params(&a, &b);
	/* the file names every key */
	text = ema_test_slurp(path);
	ck_assert_ptr_nonnull(text);
	for (i = 0; i < ema_param_count(); i++) {
		char line[128];
		snprintf(line, sizeof line, "\n%s = ", ema_param_get(i)->key);
		ck_assert_msg(strstr(text, line) != NULL, "paper.ini lacks %s",
			      ema_param_get(i)->key);
	}
	free(text);
}
END_TEST

START_TEST(test_table)
{
	size_t i, n = ema_param_count();
	ema_params p;
	char buf[256];

	ck_assert_uint_eq(n, 43);
	ck_assert_uint_le(n, EMA_PARAM_MAX);
	ck_assert_ptr_null(ema_param_get(n));
	ema_params_default(&p);
	for (i = 0; i < n; i++) {
		const ema_param_desc *e = ema_param_get(i);
		char name[96];
		snprintf(name, sizeof name, "%s.%s", e->section, e->key);
		ck_assert_int_eq(ema_param_index(name), (int)i);
		ck_assert_int_eq(ema_param_range(i, buf, sizeof buf), 0);
		ck_assert(e->unit && e->symbol);
		ck_assert_int_eq(e->can_auto, ema_param_kind(i) == EMA_KIND_AUTO);
	}
	ck_assert_int_eq(ema_param_index("geometry.nothing"), -1);
	ck_assert_int_eq(ema_param_index("geometry"), -1);
	/* exactly the four derived quantities of §2 and fixed_step are auto */
	ck_assert(ema_param_get((size_t)ema_param_index("geometry.ball_spacing_angle"))->can_auto);
	ck_assert(ema_param_get((size_t)ema_param_index("stiffness.hertz"))->can_auto);
	ck_assert(ema_param_get((size_t)ema_param_index("inertia.screw_inertia"))->can_auto);
	ck_assert(ema_param_get((size_t)ema_param_index("operation.motor_torque"))->can_auto);
	ck_assert(ema_param_get((size_t)ema_param_index("solver.fixed_step"))->can_auto);
	ck_assert(!ema_param_get((size_t)ema_param_index("geometry.ball_diameter"))->can_auto);
	ck_assert_int_eq(ema_param_provenance(&p, (size_t)ema_param_index("geometry.ball_diameter")),
			 EMA_PROV_PAPER);
	ck_assert_int_eq(ema_param_provenance(&p, (size_t)ema_param_index("stiffness.bearing")),
			 EMA_PROV_ASSUMED);
	ck_assert_int_eq(ema_param_provenance(&p, (size_t)ema_param_index("stiffness.hertz")),
			 EMA_PROV_DERIVED);
	ck_assert_int_eq(ema_param_format(&p, (size_t)ema_param_index("stiffness.hertz"),
					  buf, sizeof buf), 0);
	ck_assert_str_eq(buf, "auto");
	ck_assert_int_eq(ema_param_format(&p, (size_t)ema_param_index("spall.depth"),
					  buf, sizeof buf), 0);
	ck_assert_str_eq(buf, "inf");
	ck_assert_int_eq(ema_param_format(&p, (size_t)ema_param_index("operation.speed_rpm"),
					  buf, sizeof buf), 0);
	ck_assert_str_eq(buf, "180");
	ck_assert_int_eq(ema_param_format(&p, 0, buf, 3), EMA_ECONFIG);	/* "paper" */
}
END_TEST

START_TEST(test_overrides_and_provenance)
{
	ema_params p;
	ema_derived d;
	int ih = ema_param_index("stiffness.hertz");
	int idb = ema_param_index("geometry.ball_diameter");

	ck_assert_msg(load_derive("overrides.ini", &p, &d) == EMA_OK, "%s",
		      ema_error_message());
	ck_assert_rel(d.theta, 0.3, REL_EXACT);
	ck_assert_rel(d.k_n, 5e9, REL_EXACT);
	ck_assert_rel(d.J_s, 3e-4, REL_EXACT);
	ck_assert_rel(p.h_f, 1e-6, REL_EXACT);
	ck_assert_rel(p.fixed_step, 1e-5, REL_EXACT);
	ck_assert_str_eq(p.method, "radau5");
	ck_assert_rel(d.T_b, 0.3 / d.omega_bs, REL_EXACT);
	ck_assert_int_eq(ema_param_provenance(&p, (size_t)ih), EMA_PROV_USER);
	ck_assert_int_eq(ema_derived_provenance(&p, derived_index("k_n")), EMA_PROV_USER);
	ck_assert_int_eq(ema_derived_provenance(&p, derived_index("theta")), EMA_PROV_USER);
	ck_assert_int_eq(ema_derived_provenance(&p, derived_index("J_s")), EMA_PROV_USER);
	ck_assert_int_eq(ema_derived_provenance(&p, derived_index("T_m0")), EMA_PROV_DERIVED);
	ck_assert_int_eq(ema_derived_provenance(&p, derived_index("eta")), EMA_PROV_DERIVED);

	/* back to auto */
	ck_assert_int_eq(ema_params_set(&p, "stiffness.hertz = auto", "--set"), EMA_OK);
	ck_assert_int_eq(ema_params_derive(&p, &d), EMA_OK);
	ck_assert_rel(d.k_n, 4.368503680e9, REL_KN);
	ck_assert_int_eq(ema_param_provenance(&p, (size_t)ih), EMA_PROV_DERIVED);

	/* a changed value is "user", the default value keeps its provenance */
	ck_assert_int_eq(ema_params_set(&p, "geometry.ball_diameter=0.003", "--set"), EMA_OK);
	ck_assert_int_eq(ema_param_provenance(&p, (size_t)idb), EMA_PROV_USER);
	ck_assert_int_eq(ema_params_set(&p, "geometry.ball_diameter=3.175e-3", "--set"), EMA_OK);
	ck_assert_int_eq(ema_param_provenance(&p, (size_t)idb), EMA_PROV_PAPER);

	/* the auto theta follows a new ball diameter */
	ck_assert_int_eq(ema_params_set(&p, "geometry.ball_spacing_angle=auto", NULL), EMA_OK);
	ck_assert_int_eq(ema_params_set(&p, "geometry.ball_diameter=0.0035", NULL), EMA_OK);
	ck_assert_int_eq(ema_params_derive(&p, &d), EMA_OK);
	ck_assert_rel(d.theta, 2 * 0.0035 / 0.025, REL_EXACT);

	/* a torque override is accepted when starting from rest */
	ck_assert_msg(load_derive("torque_rest.ini", &p, &d) == EMA_OK, "%s",
		      ema_error_message());
	ck_assert_rel(d.T_m0, 0.03, REL_EXACT);
	ck_assert_int_eq(ema_derived_provenance(&p, derived_index("T_m0")), EMA_PROV_USER);
	/* ... and when it balances the preload torque */
	ema_params_default(&p);
	{
		char set[128];
		snprintf(set, sizeof set, "operation.motor_torque=%.17g",
			 7.957724352770347e-4 * 25);
		ck_assert_int_eq(ema_params_set(&p, set, NULL), EMA_OK);
	}
	ck_assert_msg(ema_params_derive(&p, &d) == EMA_OK, "%s", ema_error_message());
}
END_TEST

START_TEST(test_json)
{
	ema_params p;
	ema_derived d;
	json_t *j, *par, *der, *e;
	size_t i;
	char *text;

	defaults(&p, &d);
	j = ema_params_json(&p, &d);
	ck_assert_ptr_nonnull(j);
	par = json_object_get(j, "parameters");
	der = json_object_get(j, "derived");
	ck_assert_uint_eq(json_object_size(par), ema_param_count());
	ck_assert_uint_eq(json_object_size(der), ema_derived_count());
	for (i = 0; i < NSPEC3; i++) {
		e = json_object_get(der, spec3[i].key);
		ck_assert_ptr_nonnull(e);
		ck_assert_rel(json_real_value(json_object_get(e, "value")), spec3[i].value,
			      spec_tol(spec3[i].key));
		ck_assert_ptr_nonnull(json_object_get(e, "unit"));
		ck_assert_str_eq(json_string_value(json_object_get(e, "provenance")), "derived");
	}
	e = json_object_get(par, "geometry.ball_diameter");
	ck_assert_rel(json_real_value(json_object_get(e, "value")), 0.003175, 0);
	ck_assert_str_eq(json_string_value(json_object_get(e, "unit")), "m");
	ck_assert_str_eq(json_string_value(json_object_get(e, "provenance")), "paper");
	ck_assert_str_eq(json_string_value(json_object_get(e, "symbol")), "d_b");
	e = json_object_get(par, "stiffness.hertz");
	ck_assert_rel(json_real_value(json_object_get(e, "value")), d.k_n, 0);
	ck_assert_str_eq(json_string_value(json_object_get(e, "provenance")), "derived");
	e = json_object_get(par, "spall.crossing");
	ck_assert_int_eq(json_integer_value(json_object_get(e, "value")), 2);
	e = json_object_get(par, "spall.depth");
	ck_assert_str_eq(json_string_value(json_object_get(e, "value")), "inf");
	ck_assert_str_eq(json_string_value(json_object_get(j, "profile")), "paper");
	e = json_object_get(j, "errata");
	ck_assert_str_eq(json_string_value(json_object_get(e, "E2")), "fixed");
	ck_assert_str_eq(json_string_value(json_object_get(e, "E3")), "printed");
	ck_assert_str_eq(json_string_value(json_object_get(e, "E4")), "printed");
	/* 17 significant digits read back exactly */
	text = json_dumps(j, JSON_REAL_PRECISION(17));
	json_decref(j);
	j = json_loads(text, 0, NULL);
	free(text);
	ck_assert_ptr_nonnull(j);
	e = json_object_get(json_object_get(j, "derived"), "k_n");
	ck_assert(json_real_value(json_object_get(e, "value")) == d.k_n);
	json_decref(j);
}
END_TEST

/* ---- layer 6: bad configurations ------------------------------------ */

/* Each bad file: expected status and message fragments. */
static const struct {
	const char *file;
	const char *sub[4];
} bad_files[] = {
	{ "unknown_key.ini", { "unknown_key.ini:4:", "ball_diamter", "0.003", "unknown key" } },
	{ "unknown_section.ini", { "unknown_section.ini:6:", "[geometri]", "ball_diameter", "unknown section" } },
	{ "not_a_number.ini", { "not_a_number.ini:3:", "[spall] width = abc: not", "not a number", "(0, inf) m" } },
	{ "out_of_range.ini", { "out_of_range.ini:2:", "conformity_screw = 0.4", "(0.5, inf)", "must be in" } },
	{ "nan.ini", { "nan.ini:2:", "preload = nan N", "NaN", "(0, inf) N" } },
	{ "inf.ini", { "inf.ini:2:", "t_end = inf s", "finite", "(0, inf) s" } },
	{ "duplicate.ini", { "duplicate.ini:4:", "ball_diameter = 0.004", "duplicate", "line 2" } },
	{ "bad_enum.ini", { "bad_enum.ini:2:", "profile = papr", "literal, paper, consistent", NULL } },
	{ "not_an_integer.ini", { "not_an_integer.ini:2:", "crossing = 1.5", "integer", NULL } },
	{ "syntax.ini", { "syntax.ini:2:", "syntax error", NULL, NULL } },
	{ "no_section.ini", { "no_section.ini:1:", "ball_diameter = 0.003", "outside any [section]", NULL } },
	/* cross-checks of ema_params_derive(), with the line of the key */
	{ "spall_too_wide.ini", { "spall_too_wide.ini:7: [spall] width = 0.004 m: must be in (0, geometry.ball_diameter = 0.003175 m)", NULL, NULL, NULL } },
	{ "ball_too_big.ini", { "ball_too_big.ini:2:", "ball_diameter = 0.003175 m", "geometry.pitch_diameter = 0.003 m", NULL } },
	{ "spall_outside_arc.ini", { "spall_outside_arc.ini:2:", "crossing = 5", "loaded arc", "geometry.loaded_turns" } },
	{ "impact_too_long.ini", { "impact_too_long.ini:2:", "impact_time = 0.03 s", "T_b", "0.0247795" } },
	{ "torque_imbalance.ini", { "torque_imbalance.ini:2:", "motor_torque = 0.03 N m", "screw_torque", "rest" } },
};
#define NBAD (sizeof bad_files / sizeof bad_files[0])

START_TEST(test_bad_file)
{
	ema_params p, before;
	ema_derived d;
	int rc, k;
	const char *msg;

	ema_params_default(&p);
	before = p;
	ema_error_clear();
	rc = ema_params_load(&p, data_path(bad_files[_i].file));
	if (rc != EMA_OK)	/* a rejected file leaves p as it was */
		ck_assert(memcmp(&p, &before, sizeof p) == 0);
	if (rc == EMA_OK)
		rc = ema_params_derive(&p, &d);
	msg = ema_error_message();
	ck_assert_msg(rc == EMA_ECONFIG, "%s: status %d (%s), message \"%s\"",
		      bad_files[_i].file, rc, ema_strerror(rc), msg);
	for (k = 0; k < 4 && bad_files[_i].sub[k]; k++)
		ck_assert_has(msg, bad_files[_i].sub[k]);
}
END_TEST

START_TEST(test_missing_file)
{
	ema_params p;

	ema_params_default(&p);
	ck_assert_int_eq(ema_params_load(&p, data_path("does_not_exist.ini")), EMA_EIO);
	ck_assert_has(ema_error_message(), "does_not_exist.ini");
}
END_TEST

static const struct {
	const char *set;
	const char *sub[3];
} bad_sets[] = {
	{ "spall.width", { "--set", "'spall.width'", "section.key=value" } },
	{ "width=0.002", { "--set", "'width=0.002'", "section.key=value" } },
	{ ".width=0.002", { "--set", "section.key=value", NULL } },
	{ "spall.=0.002", { "--set", "section.key=value", NULL } },
	{ "=", { "--set", "section.key=value", NULL } },
	{ "spall.widht=0.002", { "--set", "widht", "unknown key" } },
	{ "spal.width=0.002", { "--set", "[spal]", "unknown section" } },
	{ "spall.width=", { "--set: [spall] width = : not", "not a number", NULL } },
	{ "spall.width=1e-3x", { "--set: [spall] width = 1e-3x: not", "not a number", NULL } },
	{ "spall.width=-0.001", { "--set: [spall] width = -0.001 m", "(0, inf) m", NULL } },
	{ "geometry.contact_angle=1.6", { "contact_angle = 1.6 rad", "(0, pi/2) rad", NULL } },
	{ "geometry.lead_angle=0", { "lead_angle = 0 rad", "(0, pi/2) rad", NULL } },
	{ "inertia.nut_mass=0", { "nut_mass = 0 kg", "(0, inf) kg", NULL } },
	{ "stiffness.bearing=-1", { "bearing = -1 N/m", "(0, inf) N/m", NULL } },
	{ "stiffness.hertz=nan", { "hertz = nan N/m^1.5", "or auto", NULL } },
	{ "geometry.ball_diameter=auto", { "ball_diameter = auto: not", "not a number", NULL } },
	{ "simulation.sample_rate=0", { "sample_rate = 0 Hz", "(0, inf) Hz", NULL } },
	{ "simulation.initial=still", { "initial = still", "equilibrium, rest", NULL } },
	{ "solver.method=euler", { "method = euler", "rk45, rk45-fixed, radau5, dop853, mpfr", NULL } },
	{ "errata.E2=maybe", { "E2 = maybe", "printed, fixed", NULL } },
	{ "spall.depth=-inf", { "depth = -inf m", "(0, inf] m", NULL } },
	{ "spall.crossing=-1", { "crossing = -1", "integer >= 0", NULL } },
	{ "material.poisson_ratio=0.5", { "poisson_ratio = 0.5", "(-1, 0.5)", NULL } },
};
#define NBADSET (sizeof bad_sets / sizeof bad_sets[0])

START_TEST(test_bad_set)
{
	ema_params p, before;
	int rc, k;

	ema_params_default(&p);
	before = p;
	ema_error_clear();
	rc = ema_params_set(&p, bad_sets[_i].set, "--set");
	ck_assert_msg(rc == EMA_ECONFIG, "%s: status %d", bad_sets[_i].set, rc);
	ck_assert(memcmp(&p, &before, sizeof p) == 0);
	for (k = 0; k < 3 && bad_sets[_i].sub[k]; k++)
		ck_assert_has(ema_error_message(), bad_sets[_i].sub[k]);
}
END_TEST

START_TEST(test_set_cross_checks)
{
	/* cross-checks name the origin of a --set */
	ema_params p;
	ema_derived d;

	ema_params_default(&p);
	ck_assert_int_eq(ema_params_set(&p, "spall.width=0.004", "--set"), EMA_OK);
	ck_assert_int_eq(ema_params_derive(&p, &d), EMA_ECONFIG);
	ck_assert_has(ema_error_message(),
		      "--set: [spall] width = 0.004 m: must be in (0, geometry.ball_diameter = 0.003175 m)");
	ema_params_default(&p);
	ck_assert_int_eq(ema_params_set(&p, "geometry.ball_spacing_angle=6", "cfg"), EMA_OK);
	ck_assert_int_eq(ema_params_set(&p, "geometry.loaded_turns=0.9", "cfg"), EMA_OK);
	ck_assert_int_eq(ema_params_derive(&p, &d), EMA_ECONFIG);
	ck_assert_has(ema_error_message(), "ball_spacing_angle = 6 rad");
	ck_assert_has(ema_error_message(), "loaded_turns");
	ema_params_default(&p);
	ck_assert_int_eq(ema_params_set(&p, "spall.angle=-2.5", "--set"), EMA_OK);
	ck_assert_int_eq(ema_params_set(&p, "spall.crossing=0", "--set"), EMA_OK);
	ck_assert_int_eq(ema_params_derive(&p, &d), EMA_ECONFIG);	/* s_f < span/2 */
	ck_assert_has(ema_error_message(), "--set: [spall] crossing = 0");
	ema_params_default(&p);
	ck_assert_int_eq(ema_params_set(&p, "operation.speed_rpm=3000", "--set"), EMA_OK);
	ck_assert_int_eq(ema_params_set(&p, "spall.impact_time=0.002", "--set"), EMA_OK);
	ck_assert_int_eq(ema_params_derive(&p, &d), EMA_ECONFIG);
	ck_assert_has(ema_error_message(), "impact_time = 0.002 s");
}
END_TEST

/* ---- the command line ------------------------------------------------ */

static int have_bin(void)
{
	return access(ema_test_bin(), X_OK) == 0;
}

START_TEST(test_cli_params)
{
	char cmd[8192], out[1 << 17];
	json_t *j;
	size_t i;
	int st;

	if (!have_bin())
		return;		/* the program is not built: nothing to run */
	snprintf(cmd, sizeof cmd, "%s params --json --config %s/reference/paper.ini",
		 ema_test_bin(), ema_test_src());
	st = ema_test_run(cmd, out, sizeof out);
	ck_assert_int_eq(st, 0);
	j = json_loads(out, 0, NULL);
	ck_assert_ptr_nonnull(j);
	for (i = 0; i < NSPEC3; i++) {
		json_t *e = json_object_get(json_object_get(j, "derived"), spec3[i].key);
		ck_assert_rel(json_real_value(json_object_get(e, "value")),
			      spec3[i].value, spec_tol(spec3[i].key));
	}
	json_decref(j);

	snprintf(cmd, sizeof cmd, "%s params", ema_test_bin());
	ck_assert_int_eq(ema_test_run(cmd, out, sizeof out), 0);
	ck_assert_has(out, "geometry.ball_diameter");
	ck_assert_has(out, "omega_bs");

	snprintf(cmd, sizeof cmd, "%s params --help", ema_test_bin());
	ck_assert_int_eq(ema_test_run(cmd, out, sizeof out), 0);
	ck_assert_has(out, "--set");

	snprintf(cmd, sizeof cmd, "%s params --set spall.width=0.004 2>&1", ema_test_bin());
	ck_assert_int_eq(ema_test_run(cmd, out, sizeof out), 2);
	ck_assert_has(out, "[spall] width = 0.004 m: must be in (0, geometry.ball_diameter");

	snprintf(cmd, sizeof cmd, "%s params --config %s 2>&1", ema_test_bin(),
		 data_path("torque_imbalance.ini"));
	ck_assert_int_eq(ema_test_run(cmd, out, sizeof out), 2);
	ck_assert_has(out, "torque_imbalance.ini:2:");

	snprintf(cmd, sizeof cmd, "%s params --set 2>&1", ema_test_bin());
	ck_assert_int_eq(ema_test_run(cmd, out, sizeof out), 2);
	snprintf(cmd, sizeof cmd, "%s params --bogus 2>&1", ema_test_bin());
	ck_assert_int_eq(ema_test_run(cmd, out, sizeof out), 2);
	ck_assert_has(out, "--bogus");
}
END_TEST

Suite *make_suite(void)
{
	Suite *s = suite_create("params");
	TCase *tc;

	tc = ema_tcase(s, "spec3", 1, 0);
	tcase_add_test(tc, test_spec3_values);
	tcase_add_test(tc, test_extra_derived);
	tcase_add_test(tc, test_event_phases);
	tcase_add_test(tc, test_cap_phases);
	tcase_add_test(tc, test_spall_at_arc_ends);
	tcase_add_test(tc, test_json);
	tc = ema_tcase(s, "hertz", 0, 0);
	tcase_add_test(tc, test_hertz_scaling);
	tc = ema_tcase(s, "profiles", 1, 0);
	tcase_add_test(tc, test_profiles);
	tcase_add_test(tc, test_preloads);
	tcase_add_test(tc, test_paper_ini_is_default);
	tc = ema_tcase(s, "table", 0, 0);
	tcase_add_test(tc, test_table);
	tcase_add_test(tc, test_overrides_and_provenance);
	tc = ema_tcase(s, "errors", 1, 0);
	tcase_add_loop_test(tc, test_bad_file, 0, NBAD);
	tcase_add_test(tc, test_missing_file);
	tcase_add_loop_test(tc, test_bad_set, 0, NBADSET);
	tcase_add_test(tc, test_set_cross_checks);
	tc = ema_tcase(s, "cli", 0, 0);
	tcase_add_test(tc, test_cli_params);
	return s;
}

EMA_TEST_MAIN()
