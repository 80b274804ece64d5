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
 */
#ifndef EMA_RANGES_H
#define EMA_RANGES_H

#include "ema_params.h"

#include <stddef.h>

#define EMA_RANGES_MAX 32
#define EMA_RANGE_VALUES_MAX 16

enum ema_dist { EMA_DIST_UNIFORM = 0, EMA_DIST_LOGUNIFORM, EMA_DIST_DISCRETE };

typedef struct ema_range {
	char key[64];		/* "spall.angle" */
	int param;		/* ema_param_index(key) */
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

/* Set r's parameter in p to value (checked like --set; origin for
 * messages). */
int ema_range_set(const ema_range *r, ema_params *p, double value,
		  const char *origin);

#endif
