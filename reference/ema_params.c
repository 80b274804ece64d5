/* ema_params.c - the parameter table of MODEL_SPEC.md §2: defaults,
 * names, ranges and formatting (ema_params.h).
 *
 * One table describes every key: section, key, unit, symbol,
 * default, default provenance, kind, allowed range and where the value
 * lives in ema_params (offsetof).  Defaults, parsing, range checks,
 * formatting and the JSON export are all loops over that table, so a key
 * cannot be documented in one place and forgotten in another.
 *
 * The other jobs on the table live beside it: reading INI files and
 * --set (ema_params_ini.c), JSON and the derived-quantity table
 * (ema_params_json.c), the Hertz constant (ema_hertz.c) and the
 * cross-checks with the derivation (ema_params_derive.c).
 */
#include "ema_params_table.h"
#include "ema_error.h"

#include <float.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const profile_names[] = { "literal", "paper", "consistent", NULL };
static const char *const fault_names[] = { "none", "spall", NULL };
static const char *const initial_names[] = { "equilibrium", "rest", NULL };
static const char *const method_names[] = { "rk45", "rk45-fixed", "radau5", "dop853", "mpfr", NULL };
static const char *const erratum_names[] = { "printed", "fixed", NULL };

/* integer parts up to this many digits are printed without an exponent */
#define SHORT_INT_DIGITS 6
#define INF INFINITY

/* Row constructors: number with range (lo, hi) and openness flags. */
#define NUM(sec, key, unit, sym, prov, field, def, lo, lo_open, hi, hi_open) \
	{ { sec, key, unit, sym, prov, 0 }, EMA_KIND_NUMBER, OFF(field), def, \
	  lo, hi, lo_open, hi_open, NULL, TEXT_NONE }
#define AUTO(sec, key, unit, sym, field, lo, lo_open, hi, hi_open) \
	{ { sec, key, unit, sym, EMA_PROV_DERIVED, 1 }, EMA_KIND_AUTO, OFF(field), \
	  NAN, lo, hi, lo_open, hi_open, NULL, TEXT_NONE }
#define INT(sec, key, unit, sym, prov, field, def, lo, hi) \
	{ { sec, key, unit, sym, prov, 0 }, EMA_KIND_INTEGER, OFF(field), def, \
	  lo, hi, 0, 0, NULL, TEXT_NONE }
#define ENUM(sec, key, sym, prov, field, def, names) \
	{ { sec, key, "", sym, prov, 0 }, EMA_KIND_TEXT, OFF(field), def, \
	  0, 0, 0, 0, names, TEXT_ENUM }
#define STR(sec, key, sym, prov, field, def, names) \
	{ { sec, key, "", sym, prov, 0 }, EMA_KIND_TEXT, OFF(field), def, \
	  0, 0, 0, 0, names, TEXT_STRING }
#define ERRATUM(key, field) \
	{ { "errata", key, "", key, EMA_PROV_DERIVED, 0 }, EMA_KIND_TEXT, \
	  OFF(field), NAN, 0, 0, 0, 0, erratum_names, TEXT_ERRATUM }

/* The table, in INI order.  Defaults and provenance: MODEL_SPEC §2 (and
 * §10 for [simulation], issue 2 for [solver]).  Ranges are the physical
 * ones; relations between keys are checked by ema_params_derive(). */
const param_row ema_param_rows[] = {
	ENUM("model", "profile", "profile", EMA_PROV_ASSUMED, profile, EMA_PROFILE_PAPER, profile_names),
	ENUM("model", "fault", "fault", EMA_PROV_ASSUMED, fault, EMA_FAULT_NONE, fault_names),

	NUM("geometry", "ball_diameter", "m", "d_b", EMA_PROV_PAPER, d_b, 0.003175, 0, 1, INF, 1),
	NUM("geometry", "pitch_diameter", "m", "d_s", EMA_PROV_PAPER, d_s, 0.025, 0, 1, INF, 1),
	NUM("geometry", "lead_angle", "rad", "β", EMA_PROV_PAPER, beta, 0.063576, 0, 1, PI / 2, 1),
	NUM("geometry", "contact_angle", "rad", "α", EMA_PROV_PAPER, alpha, 0.25 * PI, 0, 1, PI / 2, 1),
	NUM("geometry", "loaded_turns", "", "N_s", EMA_PROV_PAPER, N_s, 4.8, 0, 1, INF, 1),
	NUM("geometry", "conformity_screw", "", "f_s", EMA_PROV_ASSUMED, f_s, 0.55, 0.5, 1, INF, 1),
	NUM("geometry", "conformity_nut", "", "f_n", EMA_PROV_ASSUMED, f_n, 0.55, 0.5, 1, INF, 1),
	AUTO("geometry", "ball_spacing_angle", "rad", "θ", theta, 0, 1, 2 * PI, 1),
	NUM("geometry", "return_tube_angle", "rad", "θ_pr", EMA_PROV_ASSUMED, theta_pr, 0.8 * PI, 0, 0, 2 * PI, 1),

	NUM("inertia", "nut_mass", "kg", "m_n", EMA_PROV_PAPER, m_n, 0.6605, 0, 1, INF, 1),
	NUM("inertia", "screw_mass", "kg", "m_s", EMA_PROV_PAPER, m_s, 3.4285, 0, 1, INF, 1),
	AUTO("inertia", "screw_inertia", "kg m^2", "J_s", J_s, 0, 1, INF, 1),
	NUM("inertia", "motor_inertia", "kg m^2", "J_m", EMA_PROV_ASSUMED, J_m, 2.7e-4, 0, 1, INF, 1),

	NUM("stiffness", "bearing", "N/m", "k_b", EMA_PROV_ASSUMED, k_b, 1.0e8, 0, 1, INF, 1),
	NUM("stiffness", "coupling", "N m/rad", "k_c", EMA_PROV_ASSUMED, k_c, 5.0e3, 0, 1, INF, 1),
	AUTO("stiffness", "hertz", "N/m^1.5", "k_n", k_n, 0, 1, INF, 1),
	NUM("stiffness", "damping_ratio", "", "ζ", EMA_PROV_PAPER, zeta, 0.05, 0, 0, INF, 1),

	NUM("material", "youngs_modulus", "Pa", "E", EMA_PROV_ASSUMED, E, 2.08e11, 0, 1, INF, 1),
	NUM("material", "poisson_ratio", "", "ν", EMA_PROV_ASSUMED, nu, 0.3, -1, 1, 0.5, 1),
	NUM("material", "ball_density", "kg/m^3", "ρ", EMA_PROV_ASSUMED, rho, 7850, 0, 1, INF, 1),

	NUM("operation", "speed_rpm", "rpm", "n_s", EMA_PROV_PAPER, n_s, 180, 0, 1, INF, 1),
	NUM("operation", "preload", "N", "F_p", EMA_PROV_PAPER, F_p, 25, 0, 1, INF, 1),
	NUM("operation", "gravity", "m/s^2", "g", EMA_PROV_ASSUMED, g, 9.80665, -INF, 1, INF, 1),
	NUM("operation", "screw_torque", "N m", "T_s0", EMA_PROV_ASSUMED, T_s0, 0, -INF, 1, INF, 1),
	AUTO("operation", "motor_torque", "N m", "T_m0", T_m0, -INF, 1, INF, 1),

	NUM("spall", "width", "m", "l_f", EMA_PROV_PAPER, l_f, 0.001, 0, 1, INF, 1),
	NUM("spall", "angle", "rad", "φ_f", EMA_PROV_ASSUMED, phi_f, 0, -2 * PI, 1, 2 * PI, 1),
	INT("spall", "crossing", "", "k_f", EMA_PROV_ASSUMED, k_f, 2, 0, INT_MAX),
	NUM("spall", "depth", "m", "h_f", EMA_PROV_ASSUMED, h_f, INF, 0, 1, INF, 0),
	NUM("spall", "impact_time", "s", "t_f", EMA_PROV_ASSUMED, t_f, 3.0e-5, 0, 1, INF, 1),

	ERRATUM("E2", errata.E2),
	ERRATUM("E3", errata.E3),
	ERRATUM("E4", errata.E4),

	NUM("simulation", "t_end", "s", "t_end", EMA_PROV_PAPER, t_end, 10, 0, 1, INF, 1),
	NUM("simulation", "sample_rate", "Hz", "f_sample", EMA_PROV_PAPER, sample_rate, 25600, 0, 1, INF, 1),
	NUM("simulation", "t_settle", "s", "t_settle", EMA_PROV_ASSUMED, t_settle, 0.5, 0, 0, INF, 1),
	ENUM("simulation", "initial", "initial", EMA_PROV_ASSUMED, initial, EMA_INITIAL_EQUILIBRIUM, initial_names),

	STR("solver", "method", "method", EMA_PROV_ASSUMED, method, 0, method_names),
	NUM("solver", "rtol", "", "rtol", EMA_PROV_ASSUMED, rtol, 1e-8, 0, 1, 1, 1),
	NUM("solver", "atol_scale", "", "atol_scale", EMA_PROV_ASSUMED, atol_scale, 1, 0, 1, INF, 1),
	AUTO("solver", "fixed_step", "s", "h", fixed_step, 0, 1, INF, 1),
};

#define NROWS_TABLE (sizeof ema_param_rows / sizeof ema_param_rows[0])
const size_t ema_param_nrows = NROWS_TABLE;
_Static_assert(NROWS_TABLE <= EMA_PARAM_MAX, "EMA_PARAM_MAX too small");
_Static_assert(sizeof(enum ema_profile) == sizeof(int) &&
	       sizeof(enum ema_fault) == sizeof(int) &&
	       sizeof(enum ema_initial) == sizeof(int), "enum storage");

static const param_row *ema_param_row(size_t i)
{
	return i < NROWS ? &ema_param_rows[i] : NULL;
}

size_t ema_param_count(void) { return NROWS; }

const ema_param_desc *ema_param_get(size_t i)
{
	return i < NROWS ? &ema_param_rows[i].pub : NULL;
}

int ema_param_index(const char *name)
{
	size_t i;

	for (i = 0; i < NROWS; i++) {
		size_t ls = strlen(ema_param_rows[i].pub.section);
		if (strncmp(name, ema_param_rows[i].pub.section, ls) == 0 &&
		    name[ls] == '.' && strcmp(name + ls + 1, ema_param_rows[i].pub.key) == 0)
			return (int)i;
	}
	return -1;
}

enum ema_param_kind ema_param_kind(size_t i)
{
	return i < NROWS ? ema_param_rows[i].kind : EMA_KIND_NUMBER;
}

/* ---- names ---------------------------------------------------------- */

const char *ema_provenance_name(enum ema_provenance p)
{
	switch (p) {
	case EMA_PROV_PAPER: return "paper";
	case EMA_PROV_ASSUMED: return "assumed";
	case EMA_PROV_DERIVED: return "derived";
	case EMA_PROV_USER: return "user";
	}
	return "unknown";
}

static const char *name_of(const char *const *names, int v, int n)
{
	return v >= 0 && v < n ? names[v] : "unknown";
}

const char *ema_profile_name(enum ema_profile p) { return name_of(profile_names, (int)p, 3); }
const char *ema_fault_name(enum ema_fault f) { return name_of(fault_names, (int)f, 2); }
const char *ema_initial_name(enum ema_initial i) { return name_of(initial_names, (int)i, 2); }
const char *ema_erratum_name(int fixed) { return fixed ? "fixed" : "printed"; }

/* §12 table: 1 = fixed, 0 = as printed. */
ema_errata ema_profile_errata(enum ema_profile prof)
{
	ema_errata e = { 1, 0, 0 };		/* paper */

	if (prof == EMA_PROFILE_LITERAL)
		e.E2 = 0;
	else if (prof == EMA_PROFILE_CONSISTENT)
		e.E3 = e.E4 = 1;
	return e;
}

/* Errata follow the profile where the user did not set them. */
void ema_params_resolve_errata(ema_params *p)
{
	ema_errata e = ema_profile_errata(p->profile);
	size_t i;

	for (i = 0; i < NROWS; i++) {
		const param_row *r = &ema_param_rows[i];
		if (r->text != TEXT_ERRATUM || !p->is_auto[i])
			continue;
		if (r->offset == OFF(errata.E2))
			int_put(p, r, e.E2);
		else if (r->offset == OFF(errata.E3))
			int_put(p, r, e.E3);
		else
			int_put(p, r, e.E4);
	}
}

void ema_params_default(ema_params *p)
{
	size_t i;

	memset(p, 0, sizeof *p);
	for (i = 0; i < NROWS; i++) {
		const param_row *r = &ema_param_rows[i];
		p->prov[i] = (unsigned char)r->pub.prov;
		p->origin_of[i] = -1;
		p->is_auto[i] = r->kind == EMA_KIND_AUTO || r->text == TEXT_ERRATUM;
		if (r->kind == EMA_KIND_NUMBER || r->kind == EMA_KIND_AUTO)
			*dbl_at(p, r) = r->def;
		else if (r->kind == EMA_KIND_INTEGER || r->text == TEXT_ENUM)
			int_put(p, r, (int)r->def);
		else if (r->text == TEXT_STRING)
			snprintf((char *)p + r->offset, sizeof p->method, "%s",
				 r->names[(int)r->def]);
	}
	ema_params_resolve_errata(p);
}

ema_params *ema_params_new(void)
{
	ema_params *p = malloc(sizeof *p);

	if (!p) {
		EMA_ERROR(EMA_ENOMEM, "a parameter set of %zu bytes", sizeof *p);
		return NULL;
	}
	ema_params_default(p);
	return p;
}

void ema_params_free(ema_params *p)
{
	free(p);
}

/* ---- formatting ----------------------------------------------------- */

void ema_fmt_number(char *buf, size_t n, double v)
{
	int prec, digits;

	if (isnan(v)) {
		snprintf(buf, n, "nan");
		return;
	}
	if (isinf(v)) {
		snprintf(buf, n, v > 0 ? "inf" : "-inf");
		return;
	}
	/* The shortest %g that reads back to the same double ... */
	for (prec = 1; prec < DBL_DECIMAL_DIG; prec++) {
		snprintf(buf, n, "%.*g", prec, v);
		if (strtod(buf, NULL) == v)
			break;
	}
	/* ... written without an exponent when it has at most
	 * SHORT_INT_DIGITS digits before the point (180, not 1.8e+02) */
	digits = v != 0 ? (int)floor(log10(fabs(v))) + 1 : 1;
	if (digits > prec && digits <= SHORT_INT_DIGITS)
		snprintf(buf, n, "%.*g", digits, v);
	else if (prec == DBL_DECIMAL_DIG)
		snprintf(buf, n, "%.*g", prec, v);
}

/* Append printf output to buf of size n at *len (truncation detected by
 * the caller through *len >= n). */
static void append(char *buf, size_t n, size_t *len, const char *fmt, ...)
	__attribute__((format(printf, 4, 5)));
static void append(char *buf, size_t n, size_t *len, const char *fmt, ...)
{
	va_list ap;
	int k;

	if (*len >= n)
		return;
	va_start(ap, fmt);
	k = vsnprintf(buf + *len, n - *len, fmt, ap);
	va_end(ap);
	*len += k > 0 ? (size_t)k : 0;
}

/* A bound as text: pi/2, 2 pi and -2 pi by name. */
static void bound_text(char *buf, size_t n, double v)
{
	if (v == PI / 2)
		snprintf(buf, n, "pi/2");
	else if (v == 2 * PI)
		snprintf(buf, n, "2 pi");
	else if (v == -2 * PI)
		snprintf(buf, n, "-2 pi");
	else
		ema_fmt_number(buf, n, v);
}

int ema_param_range(size_t i, char *buf, size_t n)
{
	const param_row *r = ema_param_row(i);
	char lo[32], hi[32];
	size_t k, len = 0;

	if (!r || n == 0)
		return EMA_ECONFIG;
	buf[0] = '\0';
	if (r->kind == EMA_KIND_TEXT) {
		append(buf, n, &len, "one of ");
		for (k = 0; r->names[k]; k++)
			append(buf, n, &len, "%s%s", k ? ", " : "", r->names[k]);
		if (r->text == TEXT_ERRATUM)
			append(buf, n, &len, ", auto (from model.profile)");
		return len < n ? 0 : EMA_ECONFIG;
	}
	bound_text(lo, sizeof lo, r->lo);
	bound_text(hi, sizeof hi, r->hi);
	if (r->kind == EMA_KIND_INTEGER)
		append(buf, n, &len, "an integer >= %s", lo);
	else
		append(buf, n, &len, "%s%s, %s%s%s%s%s", r->lo_open ? "(" : "[",
		       lo, hi, r->hi_open ? ")" : "]",
		       *r->pub.unit ? " " : "", r->pub.unit,
		       r->kind == EMA_KIND_AUTO ? " or auto" : "");
	return len < n ? 0 : EMA_ECONFIG;
}

int ema_param_format(const ema_params *p, size_t i, char *buf, size_t n)
{
	const param_row *r = ema_param_row(i);
	int len;

	if (!r || n == 0)
		return EMA_ECONFIG;
	if (r->kind == EMA_KIND_AUTO && p->is_auto[i])
		len = snprintf(buf, n, "auto");
	else if (r->kind == EMA_KIND_NUMBER || r->kind == EMA_KIND_AUTO) {
		char tmp[40];
		ema_fmt_number(tmp, sizeof tmp, *cdbl_at(p, r));
		len = snprintf(buf, n, "%s", tmp);
	} else if (r->kind == EMA_KIND_INTEGER)
		len = snprintf(buf, n, "%d", int_get(p, r));
	else if (r->text == TEXT_STRING)
		len = snprintf(buf, n, "%s", (const char *)p + r->offset);
	else if (r->text == TEXT_ERRATUM)
		len = snprintf(buf, n, "%s", ema_erratum_name(int_get(p, r)));
	else {
		int v = int_get(p, r), k;
		for (k = 0; r->names[k] && k < v; k++)
			;
		len = snprintf(buf, n, "%s", r->names[k] ? r->names[k] : "unknown");
	}
	return len >= 0 && (size_t)len < n ? 0 : EMA_ECONFIG;
}

double ema_param_value(const ema_params *p, size_t i)
{
	const param_row *r = ema_param_row(i);

	if (!r)
		return NAN;
	if (r->kind == EMA_KIND_NUMBER || r->kind == EMA_KIND_AUTO)
		return *cdbl_at(p, r);
	if (r->kind == EMA_KIND_INTEGER)
		return int_get(p, r);
	return NAN;
}

enum ema_provenance ema_param_provenance(const ema_params *p, size_t i)
{
	return i < NROWS ? (enum ema_provenance)p->prov[i] : EMA_PROV_USER;
}

/* ---- origins -------------------------------------------------------- */

int ema_param_where(const ema_params *p, size_t i, char *buf, size_t n)
{
	if (i >= NROWS || p->origin_of[i] < 0 || p->origin_of[i] >= p->norigins) {
		if (n)
			buf[0] = '\0';
		return 0;
	}
	if (p->origin_line[i] > 0)
		return snprintf(buf, n, "%s:%d: ", p->origins[(int)p->origin_of[i]],
				p->origin_line[i]);
	return snprintf(buf, n, "%s: ", p->origins[(int)p->origin_of[i]]);
}

