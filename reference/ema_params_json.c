/* ema_params_json.c - the parameter set as JSON and the table of derived
 * quantities (MODEL_SPEC.md §3) with their units and provenance
 * (ema_params.h).
 */
#include "ema_params_table.h"
#include "ema_error.h"

#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

/* ---- JSON ----------------------------------------------------------- */

static json_t *num_json(double v)
{
	if (isinf(v))
		return json_string(v > 0 ? "inf" : "-inf");
	if (isnan(v))
		return json_null();
	return json_real(v);
}

json_t *ema_params_json(const ema_params *p, const ema_derived *d)
{
	json_t *root = json_object(), *par = json_object(), *der = json_object(),
	       *err = json_object();
	size_t i;
	int bad;

	/* attach the containers first, so that one decref frees everything */
	bad = !root || json_object_set_new(root, "parameters", par) ||
	      json_object_set_new(root, "derived", der) ||
	      json_object_set_new(root, "profile",
				  json_string(ema_profile_name(p->profile))) ||
	      json_object_set_new(root, "errata", err);
	for (i = 0; !bad && i < NROWS; i++) {
		const param_row *r = &ema_param_rows[i];
		char name[96], text[64];
		json_t *e = json_object(), *v;

		snprintf(name, sizeof name, "%s.%s", r->pub.section, r->pub.key);
		if (json_object_set_new(par, name, e)) {
			bad = 1;
			break;
		}
		if (r->kind == EMA_KIND_NUMBER || r->kind == EMA_KIND_AUTO)
			v = num_json(*cdbl_at(p, r));
		else if (r->kind == EMA_KIND_INTEGER)
			v = json_integer(int_get(p, r));
		else {
			ema_param_format(p, i, text, sizeof text);
			v = json_string(text);
		}
		bad |= json_object_set_new(e, "value", v) ||
		       json_object_set_new(e, "unit", json_string(r->pub.unit)) ||
		       json_object_set_new(e, "provenance",
			       json_string(ema_provenance_name(ema_param_provenance(p, i)))) ||
		       json_object_set_new(e, "symbol", json_string(r->pub.symbol));
	}
	for (i = 0; !bad && i < ema_derived_count(); i++) {
		json_t *e = json_object();
		if (json_object_set_new(der, ema_derived_key(i), e)) {
			bad = 1;
			break;
		}
		bad |= json_object_set_new(e, "value", num_json(ema_derived_value(d, i))) ||
		       json_object_set_new(e, "unit", json_string(ema_derived_unit(i))) ||
		       json_object_set_new(e, "provenance",
			       json_string(ema_provenance_name(ema_derived_provenance(p, i))));
	}
	if (!bad)
		bad |= json_object_set_new(err, "E2", json_string(ema_erratum_name(p->errata.E2))) ||
		       json_object_set_new(err, "E3", json_string(ema_erratum_name(p->errata.E3))) ||
		       json_object_set_new(err, "E4", json_string(ema_erratum_name(p->errata.E4)));
	if (bad) {
		json_decref(root);
		EMA_ERROR(EMA_ENOMEM, "out of memory building the parameter JSON");
		return NULL;
	}
	return root;
}

/* ---- derived quantities (§3) ---------------------------------------- */

#define DOFF(field) offsetof(ema_derived, field)

typedef struct derived_row {
	const char *key, *unit;
	size_t offset;
} derived_row;

/* The §3 table first (its key column), then the extra fields. */
static const derived_row drows[] = {
	{ "omega_s", "rad/s", DOFF(omega_s) },
	{ "lead", "m", DOFF(lead) },
	{ "eta", "m/rad", DOFF(eta) },
	{ "theta", "rad", DOFF(theta) },
	{ "loaded_arc", "rad", DOFF(loaded_arc) },
	{ "n_loaded", "", DOFF(n_loaded) },
	{ "k_n", "N/m^1.5", DOFF(k_n) },
	{ "delta_p", "m", DOFF(delta_p) },
	{ "l_p", "m", DOFF(l_p) },
	{ "omega_bs", "rad/s", DOFF(omega_bs) },
	{ "omega_bn", "rad/s", DOFF(omega_bn) },
	{ "T_b", "s", DOFF(T_b) },
	{ "f_b", "Hz", DOFF(f_b) },
	{ "m_b", "kg", DOFF(m_b) },
	{ "J_s", "kg m^2", DOFF(J_s) },
	{ "k_lin", "N/m", DOFF(k_lin) },
	{ "c_n", "N s/m", DOFF(c_n) },
	{ "c_b", "N s/m", DOFF(c_b) },
	{ "c_c", "N m s/rad", DOFF(c_c) },
	{ "delta_fmax", "m", DOFF(delta_fmax) },
	{ "F_f", "N", DOFF(F_f) },
	{ "s_f", "rad", DOFF(s_f) },
	/* extra fields */
	{ "phi_en", "rad", DOFF(phi_en) },
	{ "span_f", "rad", DOFF(span_f) },
	{ "clearance", "m", DOFF(clearance) },
	{ "T_s0", "N m", DOFF(T_s0) },
	{ "T_m0", "N m", DOFF(T_m0) },
	{ "F_sx0", "N", DOFF(F_sx0) },
	{ "F_nx0", "N", DOFF(F_nx0) },
	{ "F_sy0", "N", DOFF(F_sy0) },
	{ "F_ny0", "N", DOFF(F_ny0) },
	{ "F_sz0", "N", DOFF(F_sz0) },
	{ "F_nz0", "N", DOFF(F_nz0) },
	{ "ph_enter", "rad", DOFF(ph_enter) },
	{ "ph_leave", "rad", DOFF(ph_leave) },
	{ "ph_spall_in", "rad", DOFF(ph_spall_in) },
	{ "ph_impact", "rad", DOFF(ph_impact) },
	{ "ph_impact_end", "rad", DOFF(ph_impact_end) },
	{ "ph_spall_out", "rad", DOFF(ph_spall_out) },
};
#define NDROWS (sizeof drows / sizeof drows[0])
#define NDSPEC 22

size_t ema_derived_count(void) { return NDROWS; }
size_t ema_derived_spec_count(void) { return NDSPEC; }
const char *ema_derived_key(size_t i) { return i < NDROWS ? drows[i].key : NULL; }
const char *ema_derived_unit(size_t i) { return i < NDROWS ? drows[i].unit : NULL; }

double ema_derived_value(const ema_derived *d, size_t i)
{
	double v;

	if (i >= NDROWS)
		return NAN;
	memcpy(&v, (const char *)d + drows[i].offset, sizeof v);
	return v;
}

/* The four overridable derived quantities and their keys (§2). */
static const struct {
	size_t doff;
	const char *param;
} overridable[] = {
	{ DOFF(theta), "geometry.ball_spacing_angle" },
	{ DOFF(k_n), "stiffness.hertz" },
	{ DOFF(J_s), "inertia.screw_inertia" },
	{ DOFF(T_m0), "operation.motor_torque" },
};

enum ema_provenance ema_derived_provenance(const ema_params *p, size_t i)
{
	size_t k;

	if (i >= NDROWS)
		return EMA_PROV_DERIVED;
	for (k = 0; k < sizeof overridable / sizeof overridable[0]; k++)
		if (drows[i].offset == overridable[k].doff) {
			int j = ema_param_index(overridable[k].param);
			return j >= 0 && !p->is_auto[j] ? EMA_PROV_USER
							: EMA_PROV_DERIVED;
		}
	return EMA_PROV_DERIVED;
}
