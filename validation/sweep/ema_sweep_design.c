/* ema_sweep_design.c - the design of a sweep (ema_sweep.h): the varied
 * keys checked against the parameter table, --grid specifications (a list
 * KEY=V1,V2,... or a range KEY=LO:HI:N[:log]) and the rows of a design CSV
 * read into the points, the full factorial of the grids built, every point
 * applied to the base parameter set with the configuration loader
 * (ema_sweep_point_params) and derived before anything runs, and the design
 * freed.  Running a point, the signature and the journal are in
 * ema_sweep.c.
 */
#include "ema_sweep.h"
#include "ema_error.h"
#include "ema_file.h"
#include "ema_number.h"
#include "ema_io.h"

#include <ctype.h>
#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* at most this many points (the design and results are held in memory) */
#define EMA_SWEEP_MAXPOINTS 10000000UL

static char *trim(char *s)
{
	char *e;

	while (isspace((unsigned char)*s))
		s++;
	e = s + strlen(s);
	while (e > s && isspace((unsigned char)e[-1]))
		*--e = '\0';
	return s;
}

/* a whole finite decimal number text (ema_number_parse), or 0 */
static int parse_number(const char *s, double *v)
{
	return ema_number_parse(s, v) == EMA_NUMBER_OK;
}

/* v, or its 15-digit rounding when that is within 4 ulp (0.00225 rather
 * than 0.0022500000000000003 for a grid point) */
static double tidy(double v)
{
	char buf[64];
	double r;

	snprintf(buf, sizeof buf, "%.15g", v);
	r = strtod(buf, NULL);
	return fabs(r - v) <= 4 * DBL_EPSILON * fabs(v) ? r : v;
}

/* The loader's message for key = text (from origin), which is known to be
 * bad; if the loader accepts it, say why the sweep does not. */
static int loader_error(const char *key, const char *text, const char *origin)
{
	ema_params tmp;
	char buf[1024];
	int rc;

	ema_params_default(&tmp);
	snprintf(buf, sizeof buf, "%s=%s", key, text);
	ema_error_clear();
	rc = ema_params_set(&tmp, buf, origin);
	if (rc != EMA_OK)
		return rc;
	return EMA_ERROR(EMA_ECONFIG, "%s: %s = %s: a sweep value must be a finite "
			 "number", origin, key, text);
}

/* Check key (not yet in d) and register it; returns its slot. */
static int add_key(ema_sweep_design *d, const char *key, const char *origin,
		   const char *sample)
{
	int idx, k;

	for (k = 0; k < d->nkeys; k++)
		if (strcmp(d->keys[k], key) == 0)
			return EMA_ERROR(EMA_ECONFIG, "%s: key %s is given twice "
					 "(each varied key once)", origin, key);
	if (d->nkeys >= EMA_SWEEP_MAXKEYS)
		return EMA_ERROR(EMA_ECONFIG, "%s: more than %d varied keys", origin,
				 EMA_SWEEP_MAXKEYS);
	if (strlen(key) >= sizeof d->keys[0])
		return EMA_ERROR(EMA_ECONFIG, "%s: key '%.64s...' is too long", origin, key);
	idx = ema_param_index(key);
	if (idx < 0) {
		/* the loader's message (unknown section or key, known keys) */
		int rc = loader_error(key, *sample ? sample : "0", origin);
		char msg[2048], *z;
		if (rc == EMA_OK)
			return EMA_ERROR(EMA_ECONFIG, "%s: unknown key %s", origin, key);
		snprintf(msg, sizeof msg, "%s", ema_error_message());
		/* no value yet: drop the placeholder from the loader's message */
		if (!*sample && (z = strstr(msg, " = 0: ")))
			memmove(z, z + 4, strlen(z + 4) + 1);
		return EMA_ERROR(rc, "%s", msg);
	}
	k = d->nkeys++;
	snprintf(d->keys[k], sizeof d->keys[k], "%s", key);
	d->index[k] = idx;
	d->numeric[k] = ema_param_kind((size_t)idx) != EMA_KIND_TEXT;
	return k;
}

/* One value of key slot k from origin, normalised (numbers in the shortest
 * exact form); a new string or NULL with the error recorded. */
static char *norm_value(const ema_sweep_design *d, int k, const char *text,
			const char *origin)
{
	char buf[64];
	double v;

	if (!d->numeric[k]) {
		ema_params tmp;
		char a[1024];
		ema_params_default(&tmp);
		snprintf(a, sizeof a, "%s=%s", d->keys[k], text);
		if (ema_params_set(&tmp, a, origin) != EMA_OK)
			return NULL;
		return strdup(text);
	}
	if (!parse_number(text, &v)) {
		loader_error(d->keys[k], text, origin);
		return NULL;
	}
	ema_fmt_number(buf, sizeof buf, v);
	return strdup(buf);
}

static int push_value(ema_sweep_design *d, int k, char *v)
{
	char **nv;

	if (!v)
		return ema_error_status() ? ema_error_status() :
		       EMA_ERROR(EMA_ENOMEM, "sweep: out of memory");
	nv = realloc(d->val[k], (d->nval[k] + 1) * sizeof *nv);
	if (!nv) {
		free(v);
		return EMA_ERROR(EMA_ENOMEM, "sweep: out of memory");
	}
	d->val[k] = nv;
	nv[d->nval[k]++] = v;
	return EMA_OK;
}

int ema_sweep_design_add_grid(ema_sweep_design *d, const char *spec)
{
	char buf[1024], *eq, *key, *rhs, *f[5], *s;
	const char *o = "--grid";
	int k, nf = 0, rc;

	if (d->file[0])
		return EMA_ERROR(EMA_ECONFIG, "--grid and --design exclude each other");
	if (strlen(spec) >= sizeof buf)
		return EMA_ERROR(EMA_ECONFIG, "--grid '%.64s...': too long", spec);
	strcpy(buf, spec);
	eq = strchr(buf, '=');
	if (!eq)
		return EMA_ERROR(EMA_ECONFIG, "--grid '%s': expected KEY=V1,V2,... or "
				 "KEY=LO:HI:N[:log]", spec);
	*eq = '\0';
	key = trim(buf);
	rhs = trim(eq + 1);
	{
		char sample[128];
		size_t n = strcspn(rhs, ",:");
		snprintf(sample, sizeof sample, "%.*s", (int)(n < 100 ? n : 100), rhs);
		if ((k = add_key(d, key, o, trim(sample))) < 0)
			return k;
	}
	snprintf(d->spec[k], sizeof d->spec[k], "%s", spec);
	if (!*rhs)
		return EMA_ERROR(EMA_ECONFIG, "--grid %s: empty value list (expected "
				 "%s=V1,V2,... or %s=LO:HI:N[:log])", spec, key, key);
	if (!strchr(rhs, ':')) {
		/* a list */
		char *save = NULL, *tok;
		size_t n = 0;
		for (s = rhs; *s; s++)
			if (*s == ',' && (s == rhs || s[-1] == ',' || !s[1]))
				return EMA_ERROR(EMA_ECONFIG, "--grid %s: an empty value "
						 "in the list", spec);
		for (tok = strtok_r(rhs, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
			char *t = trim(tok);
			if (!*t)
				return EMA_ERROR(EMA_ECONFIG, "--grid %s: an empty value "
						 "in the list", spec);
			if ((rc = push_value(d, k, norm_value(d, k, t, o))))
				return rc;
			n++;
		}
		return n ? EMA_OK : EMA_ERROR(EMA_ECONFIG, "--grid %s: empty value list", spec);
	}
	/* a range LO:HI:N[:log] */
	if (!d->numeric[k])
		return EMA_ERROR(EMA_ECONFIG, "--grid %s: %s takes names (%s); a range "
				 "LO:HI:N needs a numeric key: list the values",
				 spec, key, "see emaref params");
	for (s = rhs; nf < 5; ) {
		f[nf++] = s;
		s = strchr(s, ':');
		if (!s)
			break;
		*s++ = '\0';
	}
	if (nf < 3 || nf > 4 || s)
		return EMA_ERROR(EMA_ECONFIG, "--grid %s: a range is LO:HI:N or "
				 "LO:HI:N:log", spec);
	{
		double lo, hi;
		char *end, buf2[64];
		long n;
		int lg = 0;
		for (int i = 0; i < 2; i++)
			if (!parse_number(trim(f[i]), i ? &hi : &lo))
				return loader_error(key, trim(f[i]), o);
		errno = 0;
		n = strtol(trim(f[2]), &end, 10);
		if (!*trim(f[2]) || *end || errno || n < 0 ||
		    (unsigned long)n > EMA_SWEEP_MAXPOINTS)
			return EMA_ERROR(EMA_ECONFIG, "--grid %s: the point count N = '%s' "
					 "must be an integer in [1, %lu]", spec, trim(f[2]),
					 EMA_SWEEP_MAXPOINTS);
		if (nf == 4) {
			if (strcmp(trim(f[3]), "log") != 0)
				return EMA_ERROR(EMA_ECONFIG, "--grid %s: '%s' after N: "
						 "only 'log' is allowed", spec, trim(f[3]));
			lg = 1;
		}
		if (lo > hi)
			return EMA_ERROR(EMA_ECONFIG, "--grid %s: reversed range: LO = %s "
					 "is above HI = %s (give LO <= HI)", spec,
					 trim(f[0]), trim(f[1]));
		if (n == 0 || (lo == hi && n > 1) || (lo < hi && n == 1))
			return EMA_ERROR(EMA_ECONFIG, "--grid %s: empty range: %ld points "
					 "between %s and %s (N >= 2 points for LO < HI, "
					 "N = 1 for LO = HI)", spec, n, trim(f[0]), trim(f[1]));
		if (lg && !(lo > 0))
			return EMA_ERROR(EMA_ECONFIG, "--grid %s: a log range needs LO > 0 "
					 "(LO = %s)", spec, trim(f[0]));
		d->logscale[k] = lg;
		for (long i = 0; i < n; i++) {
			double u = n > 1 ? (double)i / (double)(n - 1) : 0.0, v;
			if (i == 0)
				v = lo;
			else if (i == n - 1)
				v = hi;
			else if (lg)
				v = exp(log(lo) + (log(hi) - log(lo)) * u);
			else
				v = lo + (hi - lo) * u;
			v = tidy(v);
			ema_fmt_number(buf2, sizeof buf2, v);
			if ((rc = push_value(d, k, norm_value(d, k, buf2, o))))
				return rc;
		}
	}
	return EMA_OK;
}

/* split a CSV line at commas into at most max trimmed fields */
static int split_csv(char *line, char **f, int max)
{
	int n = 0;
	char *s = line;

	for (;;) {
		char *c = strchr(s, ',');
		if (n < max)
			f[n] = s;
		n++;
		if (!c)
			break;
		*c = '\0';
		s = c + 1;
	}
	for (int i = 0; i < n && i < max; i++)
		f[i] = trim(f[i]);
	return n;
}

static int add_point_row(ema_sweep_design *d, char **vals, int line)
{
	size_t n = d->npoints, nk = (size_t)d->nkeys;
	char **t = realloc(d->text, (n + 1) * nk * sizeof *t);
	int *l;

	if (!t)
		return EMA_ERROR(EMA_ENOMEM, "sweep: out of memory");
	d->text = t;
	l = realloc(d->line, (n + 1) * sizeof *l);
	if (!l)
		return EMA_ERROR(EMA_ENOMEM, "sweep: out of memory");
	d->line = l;
	memcpy(t + n * nk, vals, nk * sizeof *t);
	l[n] = line;
	d->npoints = n + 1;
	return EMA_OK;
}

int ema_sweep_design_load(ema_sweep_design *d, const char *path)
{
	char line[8192], origin[4200], *f[EMA_SWEEP_MAXKEYS + 1], *text;
	const char *at, *end;
	size_t len;
	int lineno = 0, header = 0, rc = EMA_OK;

	if (d->nkeys)
		return EMA_ERROR(EMA_ECONFIG, "--grid and --design exclude each other");
	if (strlen(path) >= sizeof d->file)
		return EMA_ERROR(EMA_ECONFIG, "--design: path too long");
	snprintf(d->file, sizeof d->file, "%s", path);
	/* bounded, a NUL byte named with its line (ema_file.h) */
	if ((rc = ema_file_read(path, EMA_FILE_MAX_BYTES, "CSV", NULL, &text, &len)))
		return rc;
	for (at = text, end = text + len; at < end; ) {
		const char *nl = memchr(at, '\n', (size_t)(end - at));
		size_t ll = nl ? (size_t)(nl - at) : (size_t)(end - at);
		char *s;
		int n;
		lineno++;
		snprintf(origin, sizeof origin, "%s:%d", path, lineno);
		if (ll > sizeof line - 2) {
			rc = EMA_ERROR(EMA_ECONFIG, "%s: line longer than %zu characters",
				       origin, sizeof line - 2);
			break;
		}
		memcpy(line, at, ll);
		line[ll] = '\0';
		at += ll + (nl != NULL);
		s = trim(line);
		if (!*s || *s == '#')
			continue;
		n = split_csv(s, f, EMA_SWEEP_MAXKEYS + 1);
		if (!header) {
			if (n > EMA_SWEEP_MAXKEYS) {
				rc = EMA_ERROR(EMA_ECONFIG, "%s: more than %d varied keys",
					       origin, EMA_SWEEP_MAXKEYS);
				break;
			}
			for (int i = 0; i < n && rc == EMA_OK; i++) {
				if (!*f[i])
					rc = EMA_ERROR(EMA_ECONFIG, "%s: column %d of the "
						       "header has no key", origin, i + 1);
				else if ((rc = add_key(d, f[i], origin, "")) > 0)
					rc = EMA_OK;
			}
			if (rc < 0)
				break;
			rc = EMA_OK;
			header = 1;
			continue;
		}
		if (n != d->nkeys) {
			rc = EMA_ERROR(EMA_ECONFIG, "%s: %d value%s for %d key%s (%s%s): "
				       "%s", origin, n, n == 1 ? "" : "s", d->nkeys,
				       d->nkeys == 1 ? "" : "s", d->keys[0],
				       d->nkeys > 1 ? ", ..." : "",
				       n < d->nkeys ? "a value is missing" : "too many values");
			break;
		}
		{
			char *vals[EMA_SWEEP_MAXKEYS] = { 0 };
			for (int i = 0; i < n && rc == EMA_OK; i++) {
				if (!*f[i])
					rc = EMA_ERROR(EMA_ECONFIG, "%s: column %s has no value",
						       origin, d->keys[i]);
				else if (!(vals[i] = norm_value(d, i, f[i], origin)))
					rc = ema_error_status() ? ema_error_status() :
					     EMA_ERROR(EMA_ENOMEM, "sweep: out of memory");
			}
			if (rc == EMA_OK)
				rc = add_point_row(d, vals, lineno);
			if (rc) {
				for (int i = 0; i < n; i++)
					free(vals[i]);
				break;
			}
		}
	}
	free(text);
	if (rc == EMA_OK && !header)
		rc = EMA_ERROR(EMA_ECONFIG, "%s: no header line (the varied keys)", path);
	if (rc == EMA_OK && d->npoints == 0)
		rc = EMA_ERROR(EMA_ECONFIG, "%s: no design points after the header", path);
	return rc;
}

int ema_sweep_point_params(const ema_sweep_design *d, const ema_params *base,
			   size_t i, ema_params *p)
{
	char a[1024], origin[4200];
	int rc;

	*p = *base;
	if (d->file[0])
		snprintf(origin, sizeof origin, "%s:%d", d->file, d->line[i]);
	else
		snprintf(origin, sizeof origin, "--grid");
	for (int k = 0; k < d->nkeys; k++) {
		snprintf(a, sizeof a, "%s=%s", d->keys[k], d->text[i * (size_t)d->nkeys + (size_t)k]);
		if ((rc = ema_params_set(p, a, origin)))
			return rc;
	}
	return EMA_OK;
}

int ema_sweep_design_check_keys(const ema_sweep_design *d, int cases)
{
	static const struct { const char *key, *why; } fixed[] = {
		{ "simulation.t_end", "each case runs to its periodic steady state, "
		  "not to t_end" },
		{ "simulation.t_settle", "the steady-state window is found, not set" },
		{ "model.fault", "every point runs the cases of --cases (normal: "
		  "fault none, faulty: fault spall)" },
	};
	const char *what = d->file[0] ? d->file : "--grid";

	for (int k = 0; k < d->nkeys; k++) {
		for (size_t i = 0; i < sizeof fixed / sizeof fixed[0]; i++)
			if (!strcmp(d->keys[k], fixed[i].key))
				return EMA_ERROR(EMA_ECONFIG, "%s: %s does not change a sweep "
						 "point (%s); its rows would be identical under "
						 "different labels", what, d->keys[k], fixed[i].why);
		if (!strncmp(d->keys[k], "spall.", 6) && (cases & 3) == 1)
			return EMA_ERROR(EMA_ECONFIG, "%s: %s does not change a sweep point "
					 "when only the normal case runs (--cases normal: no "
					 "spall); add the faulty case or drop the key", what,
					 d->keys[k]);
	}
	return EMA_OK;
}

int ema_sweep_design_finish(ema_sweep_design *d, const ema_params *base)
{
	size_t nk = (size_t)d->nkeys;
	int rc;

	if (d->nkeys == 0)
		return EMA_ERROR(EMA_ECONFIG, "no design: give --grid KEY=... (repeatable) "
				 "or --design FILE.csv");
	if (!d->file[0]) {
		size_t n = 1;
		for (size_t k = 0; k < nk; k++) {
			if (d->nval[k] == 0 || n > EMA_SWEEP_MAXPOINTS / d->nval[k])
				return EMA_ERROR(EMA_ECONFIG, "--grid: more than %lu points",
						 EMA_SWEEP_MAXPOINTS);
			n *= d->nval[k];
		}
		d->text = calloc(n * nk, sizeof *d->text);
		d->line = calloc(n, sizeof *d->line);
		if (!d->text || !d->line)
			return EMA_ERROR(EMA_ENOMEM, "sweep: out of memory for %zu points", n);
		d->npoints = n;
		for (size_t i = 0; i < n; i++) {
			size_t r = i;
			for (size_t k = nk; k-- > 0; ) {
				char *v = strdup(d->val[k][r % d->nval[k]]);
				if (!v)
					return EMA_ERROR(EMA_ENOMEM, "sweep: out of memory");
				d->text[i * nk + k] = v;
				r /= d->nval[k];
			}
		}
	}
	d->num = malloc(d->npoints * nk * sizeof *d->num);
	if (!d->num)
		return EMA_ERROR(EMA_ENOMEM, "sweep: out of memory");
	for (size_t i = 0; i < d->npoints; i++) {
		ema_params p;
		ema_derived dd;
		for (size_t k = 0; k < nk; k++) {
			double v;
			d->num[i * nk + k] = d->numeric[k] &&
				parse_number(d->text[i * nk + k], &v) ? v : NAN;
		}
		if ((rc = ema_sweep_point_params(d, base, i, &p)))
			return rc;
		if ((rc = ema_params_derive(&p, &dd))) {
			char msg[2048], where[1024];
			int w = 0;
			snprintf(msg, sizeof msg, "%s", ema_error_message());
			if (d->file[0])
				w = snprintf(where, sizeof where, "%s:%d", d->file, d->line[i]);
			else
				w = snprintf(where, sizeof where, "--grid point %zu", i);
			for (size_t k = 0; k < nk && w > 0 && (size_t)w < sizeof where; k++)
				w += snprintf(where + w, sizeof where - (size_t)w, "%s%s=%s",
					      k ? ", " : " (", d->keys[k], d->text[i * nk + k]);
			if (w > 0 && (size_t)w < sizeof where - 1)
				strcat(where, ")");
			return EMA_ERROR(rc, "%s: %s", where, msg);
		}
	}
	return EMA_OK;
}

void ema_sweep_design_free(ema_sweep_design *d)
{
	if (!d)
		return;
	for (int k = 0; k < EMA_SWEEP_MAXKEYS; k++) {
		for (size_t i = 0; i < d->nval[k]; i++)
			free(d->val[k][i]);
		free(d->val[k]);
	}
	if (d->text)
		for (size_t i = 0; i < d->npoints * (size_t)d->nkeys; i++)
			free(d->text[i]);
	free(d->text);
	free(d->num);
	free(d->line);
	memset(d, 0, sizeof *d);
}
