/* ema_params_ini.c - reading parameters: one value checked against its row
 * of the table (ema_params.c), the INI file (inih) and the
 * "section.key=value" overrides (ema_params.h).
 *
 * The INI file is read whole and checked line by line first
 * (ema_ini_text.c: line length within inih's buffer, no NUL, CR, BOM,
 * indented continuation or repeated section), then given to inih's
 * ini_parse_stream() one line per reader call, because the Debian build
 * of inih passes no line number to the handler; the reader counts the
 * lines, which is the line inih itself reports.
 */
#include "ema_params_table.h"
#include "ema_error.h"
#include "ema_number.h"
#include "ema_suggest.h"

#include <errno.h>
#include <float.h>
#include <ini.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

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

/* ---- parsing one value ---------------------------------------------- */

/* "origin:line: [section] key = value unit: " into buf. */
static void lead_in(char *buf, size_t n, const char *origin, int line,
		    const char *section, const char *key, const char *value,
		    const char *unit)
{
	char *end;

	/* the unit only after a number: "4mm", not "4mm m" */
	(void)strtod(value, &end);
	if (end == value || *end)
		unit = "";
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
	const param_row *r = &ema_param_rows[i];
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
			ema_params_resolve_errata(p);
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
			ema_params_resolve_errata(p);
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
		double v;
		if (r->kind == EMA_KIND_AUTO && strcmp(value, "auto") == 0) {
			*dbl_at(p, r) = NAN;
			is_auto = 1;
			prov = EMA_PROV_DERIVED;
		} else {
			enum ema_number_class nc = ema_number_parse(value, &v);
			if (nc == EMA_NUMBER_SYNTAX)
				return EMA_ERROR(EMA_ECONFIG,
						 "%snot a number (a decimal one); must be in %s",
						 lead, range);
			if (nc == EMA_NUMBER_UNDERFLOW)
				return EMA_ERROR(EMA_ECONFIG,
						 "%sbelow the smallest normal double "
						 "(%.3g); must be in %s", lead, DBL_MIN,
						 range);
			if (nc == EMA_NUMBER_OVERFLOW)
				return EMA_ERROR(EMA_ECONFIG,
						 "%soverflows a double (largest %.17g); "
						 "must be finite and in %s", lead,
						 DBL_MAX, range);
			if (nc == EMA_NUMBER_NAN)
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

/* "; did you mean 'PRE best POST'?" into buf when sg has a close
 * candidate, else "". */
static void suggestion(char *buf, size_t n, const ema_suggest *sg,
		       const char *pre, const char *post)
{
	const char *b = ema_suggest_best(sg);

	if (b)
		snprintf(buf, n, "; did you mean '%s%s%s'?", pre, b, post);
	else if (n)
		buf[0] = '\0';
}

/* Find "section"/"key"; errors name the unknown part and the nearest
 * known name. */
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
		if (strcmp(ema_param_rows[i].pub.section, section) != 0)
			continue;
		section_known = 1;
		if (strcmp(ema_param_rows[i].pub.key, key) == 0) {
			*out = i;
			return EMA_OK;
		}
	}
	if (!*section)
		return EMA_ERROR(EMA_ECONFIG,
				 "%s: %s = %s: key outside any [section]",
				 at, key, value);
	if (!section_known) {
		char hint[EMA_SUGGEST_LEN + 40];
		ema_suggest sg;
		ema_suggest_init(&sg, section);
		for (i = 0; i < NROWS; i++)
			ema_suggest_add(&sg, ema_param_rows[i].pub.section);
		suggestion(hint, sizeof hint, &sg, "[", "]");
		return EMA_ERROR(EMA_ECONFIG,
				 "%s: [%s] %s = %s: unknown section [%s] (known: "
				 "model, geometry, inertia, stiffness, material, "
				 "operation, spall, errata, simulation, solver)%s",
				 at, section, key, value, section, hint);
	}
	{
		char known[512], hint[EMA_SUGGEST_LEN + 40];
		size_t len = 0;
		ema_suggest sg;
		known[0] = '\0';
		ema_suggest_init(&sg, key);
		for (i = 0; i < NROWS && len < sizeof known; i++)
			if (strcmp(ema_param_rows[i].pub.section, section) == 0) {
				len += (size_t)snprintf(known + len, sizeof known - len,
							"%s%s", len ? ", " : "",
							ema_param_rows[i].pub.key);
				ema_suggest_add(&sg, ema_param_rows[i].pub.key);
			}
		suggestion(hint, sizeof hint, &sg, "", "");
		if (!*hint)	/* the key of another section, written in this one */
			for (i = 0; i < NROWS; i++)
				if (strcmp(ema_param_rows[i].pub.key, key) == 0) {
					snprintf(hint, sizeof hint, "; did you mean '[%s] %s'?",
						 ema_param_rows[i].pub.section, key);
					break;
				}
		return EMA_ERROR(EMA_ECONFIG,
				 "%s: [%s] %s = %s: unknown key %s in [%s] (known: %s)%s",
				 at, section, key, value, key, section, known, hint);
	}
}

/* ---- INI loading ---------------------------------------------------- */

typedef struct load_ctx {
	const char *text, *end;	/* the checked file (ema_ini_text_read) */
	int line;		/* lines read so far = inih's line number */
	const char *path;
	ema_params *p;
	int failed;		/* an error is recorded; ignore the rest */
	int seen[EMA_PARAM_MAX];	/* line where entry i was set, 0 = not */
} load_ctx;

/* One physical line per call: ema_ini_text_read() has made sure that
 * every line fits inih's buffer, so inih never splits one and its line
 * count is the file's. */
static char *counting_reader(char *str, int num, void *stream)
{
	load_ctx *c = stream;
	const char *nl;
	size_t n;

	if (c->text >= c->end || num < 2)
		return NULL;
	nl = memchr(c->text, '\n', (size_t)(c->end - c->text));
	n = nl ? (size_t)(nl - c->text) + 1 : (size_t)(c->end - c->text);
	if (n > (size_t)num - 1)
		n = (size_t)num - 1;	/* not reached: lines are checked */
	memcpy(str, c->text, n);
	str[n] = '\0';
	c->text += n;
	c->line++;
	return str;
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
	char *text;
	size_t len;
	int rc;

	memset(&c, 0, sizeof c);
	c.path = path;
	c.p = &tmp;
	if ((rc = ema_ini_text_read(path, &text, &len)) != EMA_OK)
		return rc;
	c.text = text;
	c.end = text + len;
	rc = ini_parse_stream(counting_reader, &c, ini_handler_fn, &c);
	free(text);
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
	if (!dot || dot == name)
		return EMA_ERROR(EMA_ECONFIG,
				 "%s: '%s': expected section.key=value (key '%s' has no "
				 "section)", origin, assignment, name);
	if (!dot[1])
		return EMA_ERROR(EMA_ECONFIG,
				 "%s: '%s': expected section.key=value (no key after "
				 "'%s')", origin, assignment, name);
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

	if (k < 0) {
		char full[EMA_SUGGEST_LEN], hint[EMA_SUGGEST_LEN + 40];
		ema_suggest sg;
		ema_suggest_init(&sg, name);
		for (size_t j = 0; j < NROWS; j++) {
			snprintf(full, sizeof full, "%s.%s", ema_param_rows[j].pub.section,
				 ema_param_rows[j].pub.key);
			ema_suggest_add(&sg, full);
		}
		suggestion(hint, sizeof hint, &sg, "", "");
		return EMA_ERROR(EMA_ECONFIG, "%s: '%s': unknown parameter "
				 "(expected section.key)%s", origin, name, hint);
	}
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
	char lead[EMA_ORIGIN_LEN + 512], range[256], vtext[40];
	const param_row *r;
	size_t i = 0;
	int rc;

	if (!origin)
		origin = "--set";
	if ((rc = named_entry(name, origin, &i)))
		return rc;
	r = &ema_param_rows[i];
	ema_fmt_number(vtext, sizeof vtext, v);
	lead_in(lead, sizeof lead, origin, 0, r->pub.section, r->pub.key, vtext,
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
