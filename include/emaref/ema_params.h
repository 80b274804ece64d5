/* ema_params.h - the parameters of MODEL_SPEC.md §2, the derived
 * quantities of §3, the event phases of §7 and the errata switches of §12.
 *
 * A parameter set is read from an INI file (inih) and `section.key=value`
 * overrides, checked value by value (finite, in range, geometry consistent)
 * and completed by ema_params_derive().  Every error names the file, line,
 * key, value and allowed range (EMA_ECONFIG).
 *
 * Ownership: ema_params is a plain value; nothing in it is heap-allocated.
 * ema_params_json() returns a new jansson reference owned by the caller.
 *
 * Provenance: a key keeps its default provenance (paper/assumed/derived)
 * while its value equals the default (so loading reference/paper.ini gives
 * exactly ema_params_default()); a different value makes it "user".  An
 * auto-capable key set to a number is always "user", set to `auto` it is
 * "derived".  [errata] E2/E3/E4 accept fixed|printed ("user", overriding
 * the profile) or auto (from the profile, the default).
 */
#ifndef EMA_PARAMS_H
#define EMA_PARAMS_H

#include "ema_export.h"
#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Capacity of the per-entry arrays of ema_params (the table has fewer). */
#define EMA_PARAM_MAX 64
/* Distinct origins (files, "--set") remembered for messages. */
#define EMA_ORIGIN_MAX 8
#define EMA_ORIGIN_LEN 1024
/* Longest line of a configuration file (characters before the '\n'): the
 * Debian build of inih reads lines into a buffer of INI_MAX_LINE = 200
 * bytes, line end and NUL included.  A longer line is an error. */
#define EMA_INI_MAX_LINE 198
/* Largest configuration file read, bytes. */
#define EMA_CONFIG_MAX_BYTES (4 << 20)

enum ema_provenance {
	EMA_PROV_PAPER,		/* the paper (Table 1 or text) */
	EMA_PROV_ASSUMED,	/* assumed in MODEL_SPEC §2, with a reason */
	EMA_PROV_DERIVED,	/* computed by a formula of §3 */
	EMA_PROV_USER		/* set by the user (file or --set) */
};
EMAREF_API const char *ema_provenance_name(enum ema_provenance p);	/* "paper", ... */

enum ema_profile { EMA_PROFILE_LITERAL, EMA_PROFILE_PAPER, EMA_PROFILE_CONSISTENT };
enum ema_fault { EMA_FAULT_NONE, EMA_FAULT_SPALL };
enum ema_initial { EMA_INITIAL_EQUILIBRIUM, EMA_INITIAL_REST };

/* Errata switches with a switch (§12): 1 = fixed, 0 = as printed. */
typedef struct ema_errata {
	int E2, E3, E4;
} ema_errata;

typedef struct ema_params {
	/* [model] */
	enum ema_profile profile;
	enum ema_fault fault;
	/* [geometry] */
	double d_b;		/* ball_diameter, m */
	double d_s;		/* pitch_diameter, m */
	double beta;		/* lead_angle, rad */
	double alpha;		/* contact_angle, rad */
	double N_s;		/* loaded_turns */
	double f_s, f_n;	/* conformity_screw, conformity_nut */
	double theta;		/* ball_spacing_angle, rad (auto: 2 d_b/d_s) */
	double theta_pr;	/* return_tube_angle, rad */
	/* [inertia] */
	double m_n, m_s;	/* nut_mass, screw_mass, kg */
	double J_s;		/* screw_inertia, kg m^2 (auto: m_s d_s^2/8) */
	double J_m;		/* motor_inertia, kg m^2 */
	/* [stiffness] */
	double k_b;		/* bearing, N/m */
	double k_c;		/* coupling, N m/rad */
	double k_n;		/* hertz, N/m^1.5 (auto: §3.1) */
	double zeta;		/* damping_ratio */
	/* [material] */
	double E, nu, rho;	/* youngs_modulus, poisson_ratio, ball_density */
	/* [operation] */
	double n_s;		/* speed_rpm */
	double F_p;		/* preload, N */
	double g;		/* gravity, m/s^2 */
	double T_s0;		/* screw_torque, N m */
	double T_m0;		/* motor_torque, N m (auto: eta F_p - T_s0) */
	/* [spall] */
	double l_f;		/* width, m */
	double phi_f;		/* angle, rad */
	int k_f;		/* crossing (0-based) */
	double h_f;		/* depth cap, m (inf = none) */
	double t_f;		/* impact_time, s */
	/* [errata] resolved from the profile and explicit switches */
	ema_errata errata;
	/* [simulation] */
	double t_end;		/* s */
	double sample_rate;	/* Hz */
	double t_settle;	/* s */
	enum ema_initial initial;
	/* [solver] */
	char method[32];	/* rk45, rk45-fixed, radau5, dop853, mpfr */
	double rtol;
	double atol_scale;
	double fixed_step;	/* s (auto: 1/sample_rate) */

	/* provenance of every entry of the descriptor table, by index */
	unsigned char prov[EMA_PARAM_MAX];
	/* 1 where an auto-capable key was left auto (errata: follows the
	 * profile) */
	unsigned char is_auto[EMA_PARAM_MAX];

	/* Where entry i was last set, for messages of ema_params_derive():
	 * origin_of[i] indexes origins[] (-1: the default), origin_line[i] is
	 * the INI line (0 for --set). */
	signed char origin_of[EMA_PARAM_MAX];
	int origin_line[EMA_PARAM_MAX];
	char origins[EMA_ORIGIN_MAX][EMA_ORIGIN_LEN];
	int norigins;
} ema_params;

/* Derived quantities (§3), preloads (§8), event phases (§7). */
typedef struct ema_derived {
	double omega_s, lead, eta, theta, loaded_arc, n_loaded, k_n, delta_p,
	       l_p, omega_bs, omega_bn, T_b, f_b, m_b, J_s, k_lin, c_n, c_b,
	       c_c, delta_fmax, F_f, s_f;
	double phi_en;		/* -theta_pr */
	double span_f;		/* Delta_f = 2 l_f / d_s, rad of arc */
	double clearance;	/* (f_s + f_n - 1) d_b, the physical range */
	double T_s0, T_m0;
	double F_sx0, F_nx0, F_sy0, F_ny0, F_sz0, F_nz0;	/* §8 preloads */
	/* §7 phases in [0, theta), rad of arc (t = (phase + k theta)/omega_bs) */
	double ph_enter, ph_leave, ph_spall_in, ph_impact, ph_impact_end,
	       ph_spall_out;
	/* where the spall ball's release reaches and leaves the depth cap
	 * h_f (§6, §7: a kink of delta_f in t), NaN when the cap never acts
	 * (h_f >= delta_fmax); not in the derived table (ema_derived_key):
	 * they follow from spall.depth, and run.json lists them */
	double ph_cap_in, ph_cap_out;
} ema_derived;

/* One row of the parameter table. */
typedef struct ema_param_desc {
	const char *section, *key;
	const char *unit;
	const char *symbol;		/* as in MODEL_SPEC §2 */
	enum ema_provenance prov;	/* default provenance */
	int can_auto;			/* derived by default, may be set */
	/* ... private layout fields follow in the implementation */
} ema_param_desc;

/* Kind of an entry's value. */
enum ema_param_kind {
	EMA_KIND_NUMBER,	/* a finite real (depth: inf allowed) */
	EMA_KIND_INTEGER,	/* a non-negative integer */
	EMA_KIND_TEXT,		/* one of a list of names (enum or text) */
	EMA_KIND_AUTO		/* a real, `auto` (derived) by default */
};

/* Number of entries and entry i of the parameter table (INI order);
 * NULL when i is out of range. */
EMAREF_API size_t ema_param_count(void);
EMAREF_API const ema_param_desc *ema_param_get(size_t i);
/* Index of "section.key", or -1. */
EMAREF_API int ema_param_index(const char *name);
/* Kind, and the allowed range as text ("(0, inf) m", "one of none, spall")
 * of entry i. */
EMAREF_API enum ema_param_kind ema_param_kind(size_t i);
EMAREF_API int ema_param_range(size_t i, char *buf, size_t n);
/* "file:line: " (or "--set: ") where entry i was last set, "" for a
 * default; returns the length as snprintf. */
EMAREF_API int ema_param_where(const ema_params *p, size_t i, char *buf, size_t n);
/* Provenance of entry i in p. */
EMAREF_API enum ema_provenance ema_param_provenance(const ema_params *p, size_t i);
/* Value of entry i of p as text ("paper", "0.003175", "auto", ...; numbers
 * in the shortest form that reads back exactly).  0, or EMA_ECONFIG if i is
 * out of range or buf too small. */
EMAREF_API int ema_param_format(const ema_params *p, size_t i, char *buf, size_t n);
/* v in the shortest form that reads back exactly, without an exponent
 * for up to 6 integer digits ("180", "0.003175", "1e+08", "inf"). */
EMAREF_API void ema_fmt_number(char *buf, size_t n, double v);
/* Numeric value of entry i (NAN for text values; for an auto entry the
 * value resolved by the last ema_params_derive(), NAN before). */
EMAREF_API double ema_param_value(const ema_params *p, size_t i);

/* The defaults of MODEL_SPEC §2: profile paper, fault none. */
EMAREF_API void ema_params_default(ema_params *p);
/* The same on the heap, for callers that cannot hold the struct (language
 * bindings such as Python's ctypes): NULL when out of memory (EMA_ENOMEM
 * recorded).  ema_params_free() releases it; NULL is a no-op. */
EMAREF_API ema_params *ema_params_new(void);
EMAREF_API void ema_params_free(ema_params *p);

/* Read an INI file over p.  Unknown sections/keys and bad values are
 * errors naming file, line, key, value and range (EMA_ECONFIG); EMA_EIO if
 * the file cannot be read. */
EMAREF_API int ema_params_load(ema_params *p, const char *path);
/* Apply one "section.key=value" override (origin names it in messages,
 * e.g. "--set"). */
EMAREF_API int ema_params_set(ema_params *p, const char *assignment, const char *origin);

/* Set the entry named "section.key" (e.g. "solver.rtol") from its value
 * text, as a --set or INI line would; origin (e.g. "--rtol") names it in
 * messages and in ema_param_where().  p is unchanged on error. */
EMAREF_API int ema_params_set_key(ema_params *p, const char *name, const char *value,
				  const char *origin);
/* Set the numeric entry named "section.key" to v directly, with the range
 * check of the INI path (the message names origin, key, value and range);
 * provenance user (default provenance when v is the default).  p is
 * unchanged on error. */
EMAREF_API int ema_params_set_number(ema_params *p, const char *name, double v,
				     const char *origin);

/* Cross-checks (geometry consistency, spall inside the loaded arc,
 * t_f < T_b, ...) and the derived quantities.  Returns EMA_ECONFIG with a
 * message naming the keys involved. */
EMAREF_API int ema_params_derive(ema_params *p, ema_derived *d);

/* Hertz constant of §3.1 (both contacts in series), N/m^1.5, from the
 * geometry and material of p (ignores p->k_n).  0, or EMA_ECONFIG /
 * EMA_ENOCONV if the contact is degenerate or the root finder fails. */
EMAREF_API int ema_hertz_constant(const ema_params *p, double *k_n);

/* Errata switches of a profile (§12 table, E2..E4). */
EMAREF_API ema_errata ema_profile_errata(enum ema_profile prof);

/* Name tables */
EMAREF_API const char *ema_profile_name(enum ema_profile p);
EMAREF_API const char *ema_fault_name(enum ema_fault f);
EMAREF_API const char *ema_initial_name(enum ema_initial i);
EMAREF_API const char *ema_erratum_name(int fixed);		/* "fixed", "printed" */

/* Keys of ema_derived as in MODEL_SPEC §3 ("omega_s", ...), with units;
 * value of entry i of d. */
EMAREF_API size_t ema_derived_count(void);
EMAREF_API const char *ema_derived_key(size_t i);
EMAREF_API const char *ema_derived_unit(size_t i);
EMAREF_API double ema_derived_value(const ema_derived *d, size_t i);
/* Number of entries that are rows of the §3 table (the first ones); the
 * others are the extra fields (phi_en ... ph_spall_out). */
EMAREF_API size_t ema_derived_spec_count(void);
/* "derived", or "user" for theta, k_n, J_s, T_m0 when overridden. */
EMAREF_API enum ema_provenance ema_derived_provenance(const ema_params *p, size_t i);

/* The whole parameter set as JSON (jansson):
 * {"parameters": {"section.key": {"value", "unit", "provenance",
 * "symbol"}}, "derived": {"<key>": {"value", "unit", "provenance"}},
 * "profile": "...", "errata": {"E2": "fixed"|"printed", ...}}.
 * d must come from ema_params_derive(p, d).  Auto entries carry their
 * resolved number; an infinite depth is the string "inf".  Returns a new
 * reference (json_decref it) or NULL when out of memory. */
struct json_t;
EMAREF_API struct json_t *ema_params_json(const ema_params *p, const ema_derived *d);

#ifdef __cplusplus
}
#endif

#endif
