/* ema_ranges.c - the ranges file reader (ema_ranges.h). */
#include "ema_ranges.h"

#include "ema_error.h"
#include "ema_ini.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

const char *ema_dist_name(enum ema_dist d)
{
	switch (d) {
	case EMA_DIST_UNIFORM: return "uniform";
	case EMA_DIST_LOGUNIFORM: return "loguniform";
	case EMA_DIST_DISCRETE: return "discrete";
	}
	return "?";
}

typedef struct rctx {
	int line;		/* the line of the key being read */
	int failed;
	ema_ranges *R;
	const ema_params *base;
	char cur[128];		/* the current section */
	int has_lo, has_hi, has_dist;
	int sec_line;		/* line of the [section] header of the key */
	int cur_line;		/* header line of the section being read */
} rctx;

/* a value as the configuration reads numbers (ema_ini_number): decimal,
 * finite, nothing after it; the message names the key's line */
static int number(rctx *c, const char *name, const char *value, double *out)
{
	if (ema_ini_number(value, out)) {
		EMA_ERROR(EMA_ECONFIG, "%s:%d: [%s] %s = %s: not a finite decimal number",
			  c->R->path, c->line, c->cur, name, value);
		return -1;
	}
	return 0;
}

/* spall.position: every set can be formed at the base, and both ends of
 * the unit coordinate put a spall the base parameters derive with */
static int finish_position(rctx *c, ema_range *r)
{
	for (int set = 0; set < EMA_POS_NSET; set++)
		for (int i = 0; i < 2; i++) {
			ema_params q = *c->base;
			ema_derived d;
			if (ema_pos_set_unit(&q, (enum ema_pos_set)set, r->pos_window, i, r->where) ||
			    ema_params_derive(&q, &d)) {
				char msg[1024];
				snprintf(msg, sizeof msg, "%s", ema_error_message());
				return EMA_ERROR(EMA_ECONFIG, "%s: [%s] window = %.17g: the set %s at u = %d "
						 "is not usable: %s", r->where, r->key, r->pos_window,
						 ema_pos_set_name((enum ema_pos_set)set), i, msg);
			}
		}
	ema_range_position_select(r, r->pos_set, c->base);
	return 0;
}

/* the fields of spall.position (window, distribution = uniform, the
 * texts); 1 when name is none of them (the caller's message) */
static int position_field(rctx *c, ema_range *r, const char *name, const char *value, int *bad)
{
	const char *sec = r->key;
	if (!strcmp(name, "window")) {
		double w;
		if ((*bad = number(c, name, value, &w)))
			return 0;
		if (!(w > 0 && w <= M_PI / 2)) {
			EMA_ERROR(EMA_ECONFIG, "%s:%d: [%s] window = %s rad: allowed (0, pi/2] (the "
				  "half-width of the windows about +y and -y)", c->R->path, c->line, sec,
				  value);
			*bad = 1;
			return 0;
		}
		r->pos_window = w;
		return 0;
	}
	if (!strcmp(name, "distribution") && strcmp(value, "uniform")) {
		EMA_ERROR(EMA_ECONFIG, "%s:%d: [%s] distribution = %s: allowed uniform (by arc length "
			  "over the hypothesis's set)", c->R->path, c->line, sec, value);
		*bad = 1;
		return 0;
	}
	if (!strcmp(name, "low") || !strcmp(name, "high") || !strcmp(name, "values") ||
	    (!strcmp(name, "scope") && strcmp(value, "paper"))) {
		EMA_ERROR(EMA_ECONFIG, "%s:%d: [%s] %s = %s: spall.position is the unit coordinate "
			  "[0, 1] over the location hypothesis's set of s_f; its fields are window, "
			  "distribution = uniform, source, quote, reason", c->R->path, c->line, sec,
			  name, value);
		*bad = 1;
		return 0;
	}
	return 1;
}

/* close the section being read: every field present and consistent */
static int finish(rctx *c)
{
	if (!c->cur[0] || c->failed)
		return 0;
	ema_range *r = &c->R->r[c->R->n - 1];
	if (r->param < 0)
		return finish_position(c, r);
	if (r->dist == EMA_DIST_DISCRETE) {
		if (!r->nvalues)
			return EMA_ERROR(EMA_ECONFIG, "%s: [%s] distribution = discrete needs values = a, b, ...",
					 r->where, r->key);
	} else {
		if (!c->has_lo || !c->has_hi)
			return EMA_ERROR(EMA_ECONFIG, "%s: [%s] needs low and high (distribution %s)",
					 r->where, r->key, ema_dist_name(r->dist));
		if (!(r->lo < r->hi))
			return EMA_ERROR(EMA_ECONFIG, "%s: [%s] low = %.15g must be smaller than high = %.15g",
					 r->where, r->key, r->lo, r->hi);
		if (r->dist == EMA_DIST_LOGUNIFORM && !(r->lo > 0))
			return EMA_ERROR(EMA_ECONFIG, "%s: [%s] distribution = loguniform needs low > 0 (low = %.15g)",
					 r->where, r->key, r->lo);
	}
	/* each end (each value) is a valid parameter value, and the base
	 * parameters still derive with it */
	size_t nv = r->dist == EMA_DIST_DISCRETE ? r->nvalues : 2;
	for (size_t i = 0; i < nv; i++) {
		double v = r->dist == EMA_DIST_DISCRETE ? r->values[i] : i ? r->hi : r->lo;
		ema_params q = *c->base;
		ema_derived d;
		if (ema_range_set(r, &q, v, r->where) || ema_params_derive(&q, &d)) {
			char msg[1024];
			snprintf(msg, sizeof msg, "%s", ema_error_message());
			return EMA_ERROR(EMA_ECONFIG, "%s: [%s] %s %.15g is not a usable value: %s",
					 r->where, r->key,
					 r->dist == EMA_DIST_DISCRETE ? "value" : i ? "high" : "low", v, msg);
		}
	}
	return 0;
}

static int handler(void *user, const char *section, const char *name,
		   const char *value, int line, int section_line)
{
	rctx *c = user;
	ema_ranges *R = c->R;
	c->line = line;
	c->sec_line = section_line;
	if (!*section)		/* found by fuzz_ranges: R->n - 1 underflowed */
		return EMA_ERROR(EMA_ECONFIG, "%s:%d: %s = %s: a field before any [key] "
				 "section", R->path, line, name, value);
	if (strcmp(section, c->cur) != 0 || c->sec_line != c->cur_line) {	/* a new section */
		if (finish(c))
			return EMA_ECONFIG;
		for (size_t i = 0; i < R->n; i++)
			if (!strcmp(R->r[i].key, section)) {
				EMA_ERROR(EMA_ECONFIG, "%s:%d: [%s] given twice (first at %s)",
					  R->path, c->sec_line, section, R->r[i].where);
				return EMA_ECONFIG;
			}
		int pos = !strcmp(section, EMA_POS_KEY);
		int idx = pos ? -1 : ema_param_index(section);
		if ((idx < 0 && !pos) || strlen(section) >= sizeof R->r[0].key) {
			EMA_ERROR(EMA_ECONFIG, "%s:%d: [%s]: not a parameter key (see `emaref params`)",
				  R->path, c->sec_line, section);
			return EMA_ECONFIG;
		}
		if (!pos && ema_param_kind((size_t)idx) == EMA_KIND_TEXT) {
			EMA_ERROR(EMA_ECONFIG, "%s:%d: [%s]: not a numeric parameter; a range needs numbers",
				  R->path, c->sec_line, section);
			return EMA_ECONFIG;
		}
		if (R->n == EMA_RANGES_MAX) {
			EMA_ERROR(EMA_ECONFIG, "%s:%d: more than %d ranges", R->path, c->line, EMA_RANGES_MAX);
			return EMA_ECONFIG;
		}
		ema_range *r = &R->r[R->n++];
		memset(r, 0, sizeof *r);
		snprintf(r->key, sizeof r->key, "%s", section);
		snprintf(r->where, sizeof r->where, "%s:%d", R->path, c->sec_line);
		r->param = idx;
		if (pos) {	/* the unit coordinate; the primary reading's set */
			r->dist = EMA_DIST_UNIFORM;
			r->lo = 0;
			r->hi = 1;
			r->pos_set = EMA_POS_PLUS_Y;
			r->pos_window = 15 * M_PI / 180;
			r->nominal = NAN;
		} else {
			r->nominal = ema_param_value(c->base, (size_t)idx);
		}
		snprintf(c->cur, sizeof c->cur, "%s", section);
		c->cur_line = c->sec_line;
		c->has_lo = c->has_hi = c->has_dist = 0;
	}
	ema_range *r = &R->r[R->n - 1];
	int bad = 0;
	if (r->param < 0 && !position_field(c, r, name, value, &bad))
		return bad ? EMA_ECONFIG : 0;
	if (!strcmp(name, "distribution")) {
		if (!strcmp(value, "uniform"))
			r->dist = EMA_DIST_UNIFORM;
		else if (!strcmp(value, "loguniform"))
			r->dist = EMA_DIST_LOGUNIFORM;
		else if (!strcmp(value, "discrete"))
			r->dist = EMA_DIST_DISCRETE;
		else {
			EMA_ERROR(EMA_ECONFIG, "%s:%d: [%s] distribution = %s: allowed uniform, loguniform, discrete",
				  R->path, c->line, section, value);
			bad = 1;
		}
		c->has_dist = 1;
	} else if (!strcmp(name, "low")) {
		bad = number(c, name, value, &r->lo);
		c->has_lo = 1;
	} else if (!strcmp(name, "high")) {
		bad = number(c, name, value, &r->hi);
		c->has_hi = 1;
	} else if (!strcmp(name, "values")) {
		char buf[1024], *tok = buf;
		snprintf(buf, sizeof buf, "%s", value);
		r->nvalues = 0;
		for (int item = 1; tok && !bad; item++) {
			char *next = strchr(tok, ',');
			if (next)
				*next++ = '\0';
			while (*tok == ' ' || *tok == '\t')
				tok++;
			for (char *e = tok + strlen(tok); e > tok && (e[-1] == ' ' || e[-1] == '\t');)
				*--e = '\0';
			if (!*tok) {
				EMA_ERROR(EMA_ECONFIG, "%s:%d: [%s] values = %s: item %d is empty",
					  R->path, c->line, section, value, item);
				bad = 1;
				break;
			}
			if (r->nvalues == EMA_RANGE_VALUES_MAX) {
				EMA_ERROR(EMA_ECONFIG, "%s:%d: [%s] values: more than %d",
					  R->path, c->line, section, EMA_RANGE_VALUES_MAX);
				bad = 1;
				break;
			}
			bad = number(c, name, tok, &r->values[r->nvalues++]);
			tok = next;
		}
		if (!bad && !r->nvalues) {
			EMA_ERROR(EMA_ECONFIG, "%s:%d: [%s] values is empty", R->path, c->line, section);
			bad = 1;
		}
	} else if (!strcmp(name, "scope")) {
		if (!strcmp(value, "rig"))
			r->rig_only = 1;
		else if (!strcmp(value, "paper"))
			r->rig_only = 0;
		else {
			EMA_ERROR(EMA_ECONFIG, "%s:%d: [%s] scope = %s: allowed paper, rig",
				  R->path, c->line, section, value);
			bad = 1;
		}
	} else if (!strcmp(name, "source")) {
		snprintf(r->source, sizeof r->source, "%s", value);
	} else if (!strcmp(name, "quote")) {
		snprintf(r->quote, sizeof r->quote, "%s", value);
	} else if (!strcmp(name, "reason")) {
		snprintf(r->reason, sizeof r->reason, "%s", value);
	} else {
		EMA_ERROR(EMA_ECONFIG, "%s:%d: [%s] %s = %s: unknown field (known: distribution, "
			  "low, high, values, scope, source, quote, reason%s)", R->path, c->line, section,
			  name, value, r->param < 0 ? ", window" : "");
		bad = 1;
	}
	return bad ? EMA_ECONFIG : 0;
}

int ema_ranges_load(ema_ranges *R, const char *path, const ema_params *base)
{
	memset(R, 0, sizeof *R);
	if (strlen(path) >= sizeof R->path)
		return EMA_ERROR(EMA_ECONFIG, "ranges file path too long (%zu characters)", strlen(path));
	snprintf(R->path, sizeof R->path, "%s", path);
	rctx c = { .R = R, .base = base };
	/* the configuration's reader and rules (ema_ini.h) */
	int rc = ema_ini_read(path, handler, &c);
	if (rc == EMA_EIO)
		return EMA_ERROR(EMA_ECONFIG, "cannot read the ranges file: %s",
				 ema_error_message());
	if (rc)
		return rc;
	if (finish(&c))
		return EMA_ECONFIG;
	if (!R->n)
		return EMA_ERROR(EMA_ECONFIG, "%s: no ranges (one [key] section per parameter)", path);
	int pos = ema_ranges_position(R);
	for (size_t i = 0; pos >= 0 && i < R->n; i++)
		if (!strcmp(R->r[i].key, "spall.angle") || !strcmp(R->r[i].key, "spall.crossing"))
			return EMA_ERROR(EMA_ECONFIG, "%s: [%s] with [%s] (%s): the position replaces "
					 "spall.angle and spall.crossing; give one or the other",
					 R->r[i].where, R->r[i].key, EMA_POS_KEY, R->r[pos].where);
	return 0;
}

int ema_ranges_position(const ema_ranges *R)
{
	for (size_t i = 0; i < R->n; i++)
		if (R->r[i].param < 0)
			return (int)i;
	return -1;
}

void ema_range_position_select(ema_range *r, enum ema_pos_set set, const ema_params *base)
{
	ema_params q = *base;
	ema_derived d;
	r->pos_set = set;
	r->nominal = ema_params_derive(&q, &d) ? NAN
						: ema_pos_unit(base, set, r->pos_window, d.s_f);
	ema_error_clear();
}

double ema_range_value(const ema_range *r, double u)
{
	if (u < 0)
		u = 0;
	if (u > 1)
		u = 1;
	switch (r->dist) {
	case EMA_DIST_LOGUNIFORM:
		return r->lo * pow(r->hi / r->lo, u);
	case EMA_DIST_DISCRETE: {
		size_t i = (size_t)(u * (double)r->nvalues);
		return r->values[i < r->nvalues ? i : r->nvalues - 1];
	}
	case EMA_DIST_UNIFORM:
	default:
		return r->lo + u * (r->hi - r->lo);
	}
}

double ema_range_unit(const ema_range *r, double v)
{
	switch (r->dist) {
	case EMA_DIST_LOGUNIFORM:
		return v >= r->lo && v <= r->hi ? log(v / r->lo) / log(r->hi / r->lo) : NAN;
	case EMA_DIST_DISCRETE:
		for (size_t i = 0; i < r->nvalues; i++)
			if (r->values[i] == v)
				return (i + 0.5) / (double)r->nvalues;
		return NAN;
	case EMA_DIST_UNIFORM:
	default:
		return v >= r->lo && v <= r->hi ? (v - r->lo) / (r->hi - r->lo) : NAN;
	}
}

int ema_range_set(const ema_range *r, ema_params *p, double value,
		  const char *origin)
{
	char a[160];
	if (r->param < 0)
		return ema_pos_set_unit(p, r->pos_set, r->pos_window, value, origin);
	if (r->dist == EMA_DIST_DISCRETE && value == floor(value) && fabs(value) < 1e15)
		snprintf(a, sizeof a, "%s=%.0f", r->key, value);
	else
		snprintf(a, sizeof a, "%s=%.17g", r->key, value);
	return ema_params_set(p, a, origin);
}

double ema_range_position_room(const ema_range *r, const ema_params *base)
{
	double a[EMA_POS_MAXINT], b[EMA_POS_MAXINT], L = 0, c = 0, room = 0;
	size_t n;
	if (r->param >= 0 || !isfinite(r->nominal) ||
	    ema_pos_intervals(base, r->pos_set, r->pos_window, a, b, &n)) {
		ema_error_clear();
		return 0;
	}
	for (size_t i = 0; i < n; i++)
		L += b[i] - a[i];
	for (size_t i = 0; i < n; i++) {
		double u0 = c / L, u1 = (c + b[i] - a[i]) / L;
		if (r->nominal >= u0 && r->nominal <= u1)
			room = fmin(r->nominal - u0, u1 - r->nominal);
		c += b[i] - a[i];
	}
	/* short of the joint: a joint maps to the end of the interval before */
	return room * (1 - 1e-6);
}
