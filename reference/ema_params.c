/* ema_params.c - the parameter table of MODEL_SPEC.md §2 and its INI and
 * "section.key=value" front ends (ema_params.h).
 *
 * One static table describes every key: section, key, unit, symbol,
 * default, default provenance, kind, allowed range and where the value
 * lives in ema_params (offsetof).  Defaults, parsing, range checks,
 * formatting and the JSON export are all loops over that table, so a key
 * cannot be documented in one place and forgotten in another.
 *
 * The INI file is read with inih's ini_parse_stream() through a reader
 * that counts lines, because the Debian build of inih passes no line
 * number to the handler; inih counts one line per reader call, so the
 * count is the line inih itself reports.  Cross-checks between keys live
 * in ema_params_derive.c.
 */
#include "ema_params.h"
#include "ema_error.h"

#include <errno.h>
#include <stdarg.h>
#include <float.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_math.h>		/* M_PI, M_SQRT2 */
#include <gsl/gsl_roots.h>
#include <gsl/gsl_sf_ellint.h>
#include <ini.h>
#include <jansson.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* A row of the table: the public descriptor, then the private layout. */
enum text_kind { TEXT_NONE, TEXT_ENUM, TEXT_STRING, TEXT_ERRATUM };
typedef struct param_row {
	ema_param_desc pub;
	enum ema_param_kind kind;
	size_t offset;			/* of the value in ema_params */
	double def;			/* default (enum: index into names) */
	double lo, hi;			/* allowed range */
	int lo_open, hi_open;		/* 1: the bound itself is excluded */
	const char *const *names;	/* TEXT values, NULL-terminated */
	enum text_kind text;
} param_row;

#define OFF(field) offsetof(ema_params, field)

static const char *const profile_names[] = { "literal", "paper", "consistent", NULL };
static const char *const fault_names[] = { "none", "spall", NULL };
static const char *const initial_names[] = { "equilibrium", "rest", NULL };
static const char *const method_names[] = { "rk45", "rk45-fixed", "radau5", "dop853", "mpfr", NULL };
static const char *const erratum_names[] = { "printed", "fixed", NULL };

#define PI M_PI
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
static const param_row rows[] = {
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

#define NROWS (sizeof rows / sizeof rows[0])
_Static_assert(NROWS <= EMA_PARAM_MAX, "EMA_PARAM_MAX too small");
_Static_assert(sizeof(enum ema_profile) == sizeof(int) &&
	       sizeof(enum ema_fault) == sizeof(int) &&
	       sizeof(enum ema_initial) == sizeof(int), "enum storage");

static const param_row *ema_param_row(size_t i)
{
	return i < NROWS ? &rows[i] : NULL;
}

size_t ema_param_count(void) { return NROWS; }

const ema_param_desc *ema_param_get(size_t i)
{
	return i < NROWS ? &rows[i].pub : NULL;
}

int ema_param_index(const char *name)
{
	size_t i;

	for (i = 0; i < NROWS; i++) {
		size_t ls = strlen(rows[i].pub.section);
		if (strncmp(name, rows[i].pub.section, ls) == 0 &&
		    name[ls] == '.' && strcmp(name + ls + 1, rows[i].pub.key) == 0)
			return (int)i;
	}
	return -1;
}

enum ema_param_kind ema_param_kind(size_t i)
{
	return i < NROWS ? rows[i].kind : EMA_KIND_NUMBER;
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

/* ---- raw access ----------------------------------------------------- */

static double *dbl_at(ema_params *p, const param_row *r)
{
	return (double *)(void *)((char *)p + r->offset);
}

static const double *cdbl_at(const ema_params *p, const param_row *r)
{
	return (const double *)(const void *)((const char *)p + r->offset);
}

static int int_get(const ema_params *p, const param_row *r)
{
	int v;
	memcpy(&v, (const char *)p + r->offset, sizeof v);
	return v;
}

static void int_put(ema_params *p, const param_row *r, int v)
{
	memcpy((char *)p + r->offset, &v, sizeof v);
}

/* Errata follow the profile where the user did not set them. */
static void resolve_errata(ema_params *p)
{
	ema_errata e = ema_profile_errata(p->profile);
	size_t i;

	for (i = 0; i < NROWS; i++) {
		const param_row *r = &rows[i];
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
		const param_row *r = &rows[i];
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
	resolve_errata(p);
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

static int origin_slot(ema_params *p, const char *origin)
{
	int k;

	for (k = 0; k < p->norigins; k++)
		if (strncmp(p->origins[k], origin, EMA_ORIGIN_LEN - 1) == 0)
			return k;
	if (p->norigins < EMA_ORIGIN_MAX)
		k = p->norigins++;
	else
		k = EMA_ORIGIN_MAX - 1;		/* full: reuse the last slot */
	snprintf(p->origins[k], EMA_ORIGIN_LEN, "%s", origin);
	return k;
}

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

/* ---- parsing one value ---------------------------------------------- */

/* "origin:line: [section] key = value unit: " into buf. */
static void lead_in(char *buf, size_t n, const char *origin, int line,
		    const char *section, const char *key, const char *value,
		    const char *unit)
{
	if (line > 0)
		snprintf(buf, n, "%s:%d: [%s] %s = %s%s%s: ", origin, line, section,
			 key, value, *unit ? " " : "", unit);
	else
		snprintf(buf, n, "%s: [%s] %s = %s%s%s: ", origin, section, key,
			 value, *unit ? " " : "", unit);
}

static int in_range(const param_row *r, double v)
{
	if (r->lo_open ? !(v > r->lo) : !(v >= r->lo))
		return 0;
	if (r->hi_open ? !(v < r->hi) : !(v <= r->hi))
		return 0;
	return 1;
}

/* Set entry i of p from text.  Errors name origin:line, key, value, range
 * and unit. */
static int set_value(ema_params *p, size_t i, const char *value,
		     const char *origin, int line)
{
	const param_row *r = &rows[i];
	char lead[EMA_ORIGIN_LEN + 512], range[256];
	enum ema_provenance prov = EMA_PROV_USER;
	int is_auto = 0;

	lead_in(lead, sizeof lead, origin, line, r->pub.section, r->pub.key,
		value, r->pub.unit);
	ema_param_range(i, range, sizeof range);

	if (r->kind == EMA_KIND_TEXT) {
		int k;
		if (r->text == TEXT_ERRATUM && strcmp(value, "auto") == 0) {
			p->is_auto[i] = 1;
			p->prov[i] = EMA_PROV_DERIVED;
			resolve_errata(p);
			goto record;
		}
		for (k = 0; r->names[k]; k++)
			if (strcmp(value, r->names[k]) == 0)
				break;
		if (!r->names[k])
			return EMA_ERROR(EMA_ECONFIG, "%smust be %s", lead, range);
		if (r->text == TEXT_STRING) {
			snprintf((char *)p + r->offset, sizeof p->method, "%s", value);
			if (k == (int)r->def)
				prov = r->pub.prov;
		} else if (r->text == TEXT_ERRATUM) {
			int_put(p, r, k);		/* printed = 0, fixed = 1 */
		} else {
			int_put(p, r, k);
			if (k == (int)r->def)
				prov = r->pub.prov;
		}
		if (r->offset == OFF(profile))
			resolve_errata(p);
	} else if (r->kind == EMA_KIND_INTEGER) {
		char *end;
		long v;
		errno = 0;
		v = strtol(value, &end, 10);
		if (end == value || *end != '\0')
			return EMA_ERROR(EMA_ECONFIG, "%snot an integer; must be %s",
					 lead, range);
		if (errno == ERANGE || v < (long)r->lo || v > (long)r->hi)
			return EMA_ERROR(EMA_ECONFIG, "%smust be %s", lead, range);
		int_put(p, r, (int)v);
		if (v == (long)r->def)
			prov = r->pub.prov;
	} else {
		char *end;
		double v;
		if (r->kind == EMA_KIND_AUTO && strcmp(value, "auto") == 0) {
			*dbl_at(p, r) = NAN;
			is_auto = 1;
			prov = EMA_PROV_DERIVED;
		} else {
			v = strtod(value, &end);
			if (end == value || *end != '\0')
				return EMA_ERROR(EMA_ECONFIG,
						 "%snot a number; must be in %s",
						 lead, range);
			if (isnan(v))
				return EMA_ERROR(EMA_ECONFIG,
						 "%sNaN is not allowed; must be in %s",
						 lead, range);
			if (isinf(v) && !(r->offset == OFF(h_f) && v > 0))
				return EMA_ERROR(EMA_ECONFIG,
						 "%smust be finite and in %s",
						 lead, range);
			if (!in_range(r, v))
				return EMA_ERROR(EMA_ECONFIG, "%smust be in %s",
						 lead, range);
			*dbl_at(p, r) = v;
			/* equal to the default: keep the default provenance */
			if (r->kind == EMA_KIND_NUMBER && v == r->def)
				prov = r->pub.prov;
		}
	}
	p->is_auto[i] = (unsigned char)is_auto;
	p->prov[i] = (unsigned char)prov;
record:
	p->origin_of[i] = (signed char)origin_slot(p, origin);
	p->origin_line[i] = line;
	return EMA_OK;
}

/* Find "section"/"key"; errors name the unknown part. */
static int lookup(const char *section, const char *key, const char *value,
		  const char *origin, int line, size_t *out)
{
	char at[EMA_ORIGIN_LEN + 32];
	size_t i;
	int section_known = 0;

	if (line > 0)
		snprintf(at, sizeof at, "%s:%d", origin, line);
	else
		snprintf(at, sizeof at, "%s", origin);
	for (i = 0; i < NROWS; i++) {
		if (strcmp(rows[i].pub.section, section) != 0)
			continue;
		section_known = 1;
		if (strcmp(rows[i].pub.key, key) == 0) {
			*out = i;
			return EMA_OK;
		}
	}
	if (!*section)
		return EMA_ERROR(EMA_ECONFIG,
				 "%s: %s = %s: key outside any [section]",
				 at, key, value);
	if (!section_known)
		return EMA_ERROR(EMA_ECONFIG,
				 "%s: [%s] %s = %s: unknown section [%s] (known: "
				 "model, geometry, inertia, stiffness, material, "
				 "operation, spall, errata, simulation, solver)",
				 at, section, key, value, section);
	{
		char known[512];
		size_t len = 0;
		known[0] = '\0';
		for (i = 0; i < NROWS && len < sizeof known; i++)
			if (strcmp(rows[i].pub.section, section) == 0)
				len += (size_t)snprintf(known + len, sizeof known - len,
							"%s%s", len ? ", " : "",
							rows[i].pub.key);
		return EMA_ERROR(EMA_ECONFIG,
				 "%s: [%s] %s = %s: unknown key %s in [%s] (known: %s)",
				 at, section, key, value, key, section, known);
	}
}

/* ---- INI loading ---------------------------------------------------- */

typedef struct load_ctx {
	FILE *f;
	int line;		/* lines read so far = inih's line number */
	const char *path;
	ema_params *p;
	int failed;		/* an error is recorded; ignore the rest */
	int seen[EMA_PARAM_MAX];	/* line where entry i was set, 0 = not */
} load_ctx;

static char *counting_reader(char *str, int num, void *stream)
{
	load_ctx *c = stream;
	char *s = fgets(str, num, c->f);

	if (s)
		c->line++;
	return s;
}

static int ini_handler_fn(void *user, const char *section, const char *name,
			  const char *value)
{
	load_ctx *c = user;
	size_t i;

	if (c->failed)
		return 1;
	if (lookup(section, name, value, c->path, c->line, &i) != EMA_OK) {
		c->failed = 1;
		return 0;
	}
	if (c->seen[i]) {
		EMA_ERROR(EMA_ECONFIG,
			  "%s:%d: [%s] %s = %s: duplicate key (already set on line %d)",
			  c->path, c->line, section, name, value, c->seen[i]);
		c->failed = 1;
		return 0;
	}
	c->seen[i] = c->line;
	if (set_value(c->p, i, value, c->path, c->line) != EMA_OK) {
		c->failed = 1;
		return 0;
	}
	return 1;
}

int ema_params_load(ema_params *p, const char *path)
{
	load_ctx c;
	ema_params tmp = *p;
	int rc;

	memset(&c, 0, sizeof c);
	c.path = path;
	c.p = &tmp;
	c.f = fopen(path, "r");
	if (!c.f)
		return EMA_ERROR(EMA_EIO, "cannot read configuration file %s: %s",
				 path, strerror(errno));
	rc = ini_parse_stream(counting_reader, &c, ini_handler_fn, &c);
	fclose(c.f);
	if (c.failed)
		return EMA_ECONFIG;
	if (rc > 0)
		return EMA_ERROR(EMA_ECONFIG,
				 "%s:%d: syntax error: expected [section] or key = value",
				 path, rc);
	if (rc != 0)
		return EMA_ERROR(rc == -2 ? EMA_ENOMEM : EMA_EIO,
				 "%s: inih could not parse the file (%d)", path, rc);
	*p = tmp;
	return EMA_OK;
}

/* Strip leading and trailing blanks of s in place. */
static char *strip(char *s)
{
	char *e;

	while (*s == ' ' || *s == '\t')
		s++;
	e = s + strlen(s);
	while (e > s && (e[-1] == ' ' || e[-1] == '\t' || e[-1] == '\n' ||
			 e[-1] == '\r'))
		*--e = '\0';
	return s;
}

int ema_params_set(ema_params *p, const char *assignment, const char *origin)
{
	char buf[1024];
	char *eq, *dot, *name, *value;
	size_t i;
	int rc;

	if (!origin)
		origin = "--set";
	if (strlen(assignment) >= sizeof buf)
		return EMA_ERROR(EMA_ECONFIG, "%s: '%.64s...': assignment too long",
				 origin, assignment);
	strcpy(buf, assignment);
	eq = strchr(buf, '=');
	if (!eq)
		return EMA_ERROR(EMA_ECONFIG,
				 "%s: '%s': expected section.key=value (no '=')",
				 origin, assignment);
	*eq = '\0';
	name = strip(buf);
	value = strip(eq + 1);
	dot = strchr(name, '.');
	if (!dot || dot == name || !dot[1])
		return EMA_ERROR(EMA_ECONFIG,
				 "%s: '%s': expected section.key=value (key '%s' has no "
				 "section)", origin, assignment, name);
	*dot = '\0';
	rc = lookup(strip(name), strip(dot + 1), value, origin, 0, &i);
	if (rc != EMA_OK)
		return rc;
	{
		ema_params tmp = *p;
		rc = set_value(&tmp, i, value, origin, 0);
		if (rc == EMA_OK)
			*p = tmp;
	}
	return rc;
}

/* The entry named "section.key", or an error naming origin and name. */
static int named_entry(const char *name, const char *origin, size_t *i)
{
	int k = ema_param_index(name);

	if (k < 0)
		return EMA_ERROR(EMA_ECONFIG, "%s: '%s': unknown parameter "
				 "(expected section.key)", origin, name);
	*i = (size_t)k;
	return EMA_OK;
}

int ema_params_set_key(ema_params *p, const char *name, const char *value,
		       const char *origin)
{
	ema_params tmp;
	size_t i = 0;
	int rc;

	if (!origin)
		origin = "--set";
	if ((rc = named_entry(name, origin, &i)))
		return rc;
	tmp = *p;
	rc = set_value(&tmp, i, value, origin, 0);
	if (rc == EMA_OK)
		*p = tmp;
	return rc;
}

int ema_params_set_number(ema_params *p, const char *name, double v,
			  const char *origin)
{
	char lead[EMA_ORIGIN_LEN + 512], range[256];
	const param_row *r;
	size_t i = 0;
	int rc;

	if (!origin)
		origin = "--set";
	if ((rc = named_entry(name, origin, &i)))
		return rc;
	r = &rows[i];
	lead_in(lead, sizeof lead, origin, 0, r->pub.section, r->pub.key, num(v),
		r->pub.unit);
	if (r->kind != EMA_KIND_NUMBER && r->kind != EMA_KIND_AUTO)
		return EMA_ERROR(EMA_ECONFIG, "%snot a numeric parameter", lead);
	ema_param_range(i, range, sizeof range);
	/* the checks of set_value() for a number, in the same order */
	if (isnan(v))
		return EMA_ERROR(EMA_ECONFIG, "%sNaN is not allowed; must be in %s",
				 lead, range);
	if (isinf(v) && !(r->offset == OFF(h_f) && v > 0))
		return EMA_ERROR(EMA_ECONFIG, "%smust be finite and in %s", lead, range);
	if (!in_range(r, v))
		return EMA_ERROR(EMA_ECONFIG, "%smust be in %s", lead, range);
	*dbl_at(p, r) = v;
	p->is_auto[i] = 0;
	p->prov[i] = (unsigned char)(r->kind == EMA_KIND_NUMBER && v == r->def ?
				     r->pub.prov : EMA_PROV_USER);
	p->origin_of[i] = (signed char)origin_slot(p, origin);
	p->origin_line[i] = 0;
	return EMA_OK;
}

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
		const param_row *r = &rows[i];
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

/* ---- §3.1 Hertz constant -------------------------------------------- */

/* Search interval of the elliptic parameter m.  Below M_LO the residual
 * ((2-m)E - 2(1-m)K)/(mE) ~ 3m/8 is computed as a difference of O(1)
 * numbers with relative error ~ DBL_EPSILON/m^2, so the series is used
 * instead; M_HI keeps k = sqrt(m) below 1 for GSL. */
#define M_LO cbrt(DBL_EPSILON)
#define M_HI (1.0 - DBL_EPSILON)
#define HERTZ_MAX_ITER 200
#define HERTZ_RTOL (4 * DBL_EPSILON)

static double ellipticity_residual(double m, void *params)
{
	double F = *(const double *)params;
	double k = sqrt(m);
	double K = gsl_sf_ellint_Kcomp(k, GSL_PREC_DOUBLE);
	double E = gsl_sf_ellint_Ecomp(k, GSL_PREC_DOUBLE);

	return ((2 - m) * E - 2 * (1 - m) * K) / (m * E) - F;
}

/* One point contact: Q = K delta^(3/2); curvatures as in §3.1. */
static int contact_constant(double kx, double ky, double Eprime,
			    gsl_root_fsolver *s, double *Kc)
{
	double sum = kx + ky, F = fabs(kx - ky) / sum, m, K, E;
	int iter, st = GSL_CONTINUE;

	if (F <= 0)
		m = 0;
	else if (ellipticity_residual(M_LO, &F) >= 0)
		m = 8 * F / 3;			/* series: F = 3m/8 + O(m^2) */
	else if (ellipticity_residual(M_HI, &F) <= 0)
		return EMA_ERROR(EMA_ECONFIG,
				 "Hertz contact of §3.1 degenerate (curvature difference "
				 "F(rho) = %.17g): geometry.conformity_screw and "
				 "geometry.conformity_nut are too close to 0.5", F);
	else {
		gsl_function fn;
		fn.function = ellipticity_residual;
		fn.params = &F;
		gsl_root_fsolver_set(s, &fn, M_LO, M_HI);
		for (iter = 0; iter < HERTZ_MAX_ITER && st == GSL_CONTINUE; iter++) {
			gsl_root_fsolver_iterate(s);
			st = gsl_root_test_interval(gsl_root_fsolver_x_lower(s),
						    gsl_root_fsolver_x_upper(s),
						    0, HERTZ_RTOL);
		}
		if (st != GSL_SUCCESS)
			return EMA_ERROR(EMA_ENOCONV,
					 "Hertz constant: Brent's method found no "
					 "elliptic parameter for F(rho) = %.17g in %d "
					 "iterations", F, HERTZ_MAX_ITER);
		m = gsl_root_fsolver_root(s);
	}
	K = gsl_sf_ellint_Kcomp(sqrt(m), GSL_PREC_DOUBLE);
	E = gsl_sf_ellint_Ecomp(sqrt(m), GSL_PREC_DOUBLE);
	*Kc = (PI * M_SQRT2 / 3) * Eprime / sqrt(1 - m) * sqrt(E / sum) /
	      (K * sqrt(K));
	return EMA_OK;
}

int ema_hertz_constant(const ema_params *p, double *k_n)
{
	double R_b = p->d_b / 2, ca = cos(p->alpha);
	double rc_s = p->d_s / 2 - R_b * ca, rc_n = p->d_s / 2 + R_b * ca;
	double Eprime = p->E / (1 - p->nu * p->nu);
	double K_s = 0, K_n = 0;
	gsl_root_fsolver *s;
	gsl_error_handler_t *old;
	int rc;

	if (!(rc_s > 0))
		return EMA_ERROR(EMA_ECONFIG,
				 "[geometry] ball_diameter = %.17g m: the screw contact "
				 "lies on or beyond the axis (pitch_diameter = %.17g m)",
				 p->d_b, p->d_s);
	s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
	if (!s)
		return EMA_ERROR(EMA_ENOMEM, "Hertz constant: out of memory");
	/* library code must not abort: report GSL failures as statuses */
	old = gsl_set_error_handler_off();
	rc = contact_constant(1 / R_b + ca / rc_s,
			      1 / R_b - 1 / (p->f_s * p->d_b), Eprime, s, &K_s);
	if (rc == EMA_OK)
		rc = contact_constant(1 / R_b - ca / rc_n,
				      1 / R_b - 1 / (p->f_n * p->d_b), Eprime, s, &K_n);
	gsl_set_error_handler(old);
	gsl_root_fsolver_free(s);
	if (rc != EMA_OK)
		return rc;
	/* series combination: delta = delta_s + delta_n at the same Q */
	{
		double a = cbrt(K_s), b = cbrt(K_n);
		double u = 1 / (a * a) + 1 / (b * b);
		*k_n = 1 / (u * sqrt(u));
	}
	if (!isfinite(*k_n) || !(*k_n > 0))
		return EMA_ERROR(EMA_ECONFIG,
				 "Hertz constant of §3.1 is not finite and positive "
				 "(%.17g N/m^1.5): check [geometry] and [material]", *k_n);
	return EMA_OK;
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

static int idx(const char *name)
{
	return ema_param_index(name);
}

int ema_params_derive(ema_params *p, ema_derived *d)
{
	ema_derived x;
	char at[EMA_ORIGIN_LEN + 32];
	double sa = sin(p->alpha), ca = cos(p->alpha), cb = cos(p->beta);
	double twopi = 2 * PI, J_eq, theta, k_n, J_s, T_m0;
	int rc;

	resolve_errata(p);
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

	/* §6: the spall lies inside the loaded arc */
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
