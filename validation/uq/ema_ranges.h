/* ema_ranges.h - the ranges file of the uncertainty study: every assumed
 * parameter with a range or a discrete set, a distribution and a source
 * (experimental_data/assumed-ranges.ini states the format).
 *
 * Checks, each an EMA_ECONFIG naming file:line, section, key and value: an
 * unknown parameter key (one of `emaref params`) or field; a non-number; a
 * missing low/high or values; low >= high; log-uniform with low <= 0; a
 * value the parameter itself rejects (its allowed range and unit, as the
 * configuration loader says it); a value that breaks a derived constraint
 * (e.g. t_f >= T_b), found by deriving the base parameters with each end
 * of the range; a section given twice; a line longer than the reader's
 * limit; fewer than one range.
 * Mapping: u in [0, 1] onto the range: uniform lo + u (hi - lo);
 * log-uniform lo (hi/lo)^u; discrete values[min(floor(u n), n - 1)].
 *
 * The pseudo-range `spall.position` (not an `emaref params` key: param
 * -1) is the spall's position as one unit coordinate u in [0, 1], mapped
 * by arc length onto the set of s_f a location hypothesis allows
 * (ema_pos.h), at the point's own θ_pr and spall width: its value is u
 * itself, and setting it puts spall.angle and spall.crossing.  Fields:
 * `window` (the half-width of the ±y windows, rad, in (0, π/2]; default
 * 15°), `distribution` (uniform only), source, quote, reason; low, high,
 * values and scope = rig are refused, and so is spall.angle or
 * spall.crossing in the same file (the position replaces both).  Its
 * nominal value is the base's s_f mapped back (NaN outside the set).
 */
#ifndef EMA_RANGES_H
#define EMA_RANGES_H

#include "ema_params.h"
#include "ema_pos.h"

#include <stddef.h>

#define EMA_RANGES_MAX 32
#define EMA_RANGE_VALUES_MAX 16

enum ema_dist { EMA_DIST_UNIFORM = 0, EMA_DIST_LOGUNIFORM, EMA_DIST_DISCRETE };

typedef struct ema_range {
	char key[64];		/* "spall.angle" */
	int param;		/* ema_param_index(key); -1: spall.position */
	enum ema_dist dist;
	double lo, hi;		/* continuous */
	double values[EMA_RANGE_VALUES_MAX];
	size_t nvalues;		/* discrete */
	int rig_only;		/* scope = rig */
	double nominal;		/* the base parameters' value */
	char source[400];
	char quote[400];	/* what the paper says (or that it says nothing) */
	char reason[400];	/* why this range */
	char where[4160];	/* "file:line" of the section */
	enum ema_pos_set pos_set;	/* spall.position: the hypothesis's set */
	double pos_window;		/* its ±y half-width, rad */
} ema_range;

typedef struct ema_ranges {
	ema_range r[EMA_RANGES_MAX];
	size_t n;
	char path[4096];
} ema_ranges;

const char *ema_dist_name(enum ema_dist d);

/* Read path; base: the parameters the study varies around (their values
 * become the nominal ones, and derived constraints are checked on them). */
int ema_ranges_load(ema_ranges *R, const char *path, const ema_params *base);

/* The parameter value at unit coordinate u. */
double ema_range_value(const ema_range *r, double u);
/* Where the nominal value sits in [0, 1] (NaN when outside the range,
 * e.g. h_f = inf). */
double ema_range_unit(const ema_range *r, double value);

/* The spall.position range of R (its index), or -1. */
int ema_ranges_position(const ema_ranges *R);
/* Select the position set of the spall.position range r (a location
 * hypothesis) and recompute its nominal unit value at base. */
void ema_range_position_select(ema_range *r, enum ema_pos_set set, const ema_params *base);

/* spall.position: the distance in u from its nominal to the nearer end of
 * the nominal's interval of the set (a step that stays on one crossing),
 * just short of it; 0 when the nominal is outside the set or r is not the
 * position. */
double ema_range_position_room(const ema_range *r, const ema_params *base);

/* Set r's parameter in p to value (checked like --set; origin for
 * messages).  spall.position: value is the unit coordinate, mapped at p's
 * θ_pr and spall width, so those are set first. */
int ema_range_set(const ema_range *r, ema_params *p, double value,
		  const char *origin);

#endif
