/* ema_sweep.c - the design of a sweep, one point, the signature and the
 * journal (ema_sweep.h). */
#include "ema_sweep.h"
#include "ema_error.h"
#include "ema_io.h"
#include "ema_spec.h"

#include <ctype.h>
#include <errno.h>
#include <float.h>
#include <jansson.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

const char *const ema_sweep_case_names[EMA_SWEEP_NCASE] = { "normal", "faulty" };

/* at most this many points (the design and results are held in memory) */
#define EMA_SWEEP_MAXPOINTS 10000000UL

static double now_s(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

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

/* a whole number text, or 0 */
static int parse_number(const char *s, double *v)
{
	char *end;

	if (!*s)
		return 0;
	errno = 0;
	*v = strtod(s, &end);
	return *end == '\0' && errno == 0 && isfinite(*v);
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
	FILE *fp;
	char line[8192], origin[4200], *f[EMA_SWEEP_MAXKEYS + 1];
	int lineno = 0, header = 0, rc = EMA_OK;

	if (d->nkeys)
		return EMA_ERROR(EMA_ECONFIG, "--grid and --design exclude each other");
	if (strlen(path) >= sizeof d->file)
		return EMA_ERROR(EMA_ECONFIG, "--design: path too long");
	snprintf(d->file, sizeof d->file, "%s", path);
	fp = fopen(path, "r");
	if (!fp)
		return EMA_ERROR(EMA_EIO, "%s: cannot open the design: %s", path,
				 strerror(errno));
	while (fgets(line, sizeof line, fp)) {
		char *s;
		int n;
		lineno++;
		snprintf(origin, sizeof origin, "%s:%d", path, lineno);
		if (!strchr(line, '\n') && !feof(fp)) {
			rc = EMA_ERROR(EMA_ECONFIG, "%s: line longer than %zu characters",
				       origin, sizeof line - 2);
			break;
		}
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
	if (rc == EMA_OK && ferror(fp))
		rc = EMA_ERROR(EMA_EIO, "%s: read error", path);
	fclose(fp);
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

/* ---- one point ------------------------------------------------------ */

/* a point's fields before anything is known */
static void result_init(ema_sweep_result *r, long point)
{
	memset(r, 0, sizeof *r);
	r->point = point;
	r->f_b = NAN;
	for (int ch = 0; ch < EMA_NDOF; ch++)
		r->fc[ch] = NAN;
	for (int c = 0; c < EMA_SWEEP_NCASE; c++) {
		r->cs[c].t_settle = r->cs[c].change = NAN;
		for (int ch = 0; ch < EMA_NDOF; ch++)
			for (int h = 0; h < EMA_NHARM; h++)
				r->cs[c].P[ch][h] = NAN;
	}
}

void ema_sweep_run_point(const ema_sweep_design *d, const ema_params *base,
			 const ema_sweep_settings *s, size_t i,
			 ema_sweep_result *r)
{
	const double t0 = now_s();
	ema_params p;

	ema_error_clear();
	if (ema_sweep_point_params(d, base, i, &p) == EMA_OK) {
		ema_sweep_run_params(&p, s, (long)i, r);
		return;
	}
	result_init(r, (long)i);
	r->status = ema_error_status() ? ema_error_status() : EMA_ECONFIG;
	snprintf(r->message, sizeof r->message, "%s", ema_error_message());
	r->wall_s = now_s() - t0;
}

void ema_sweep_run_params(const ema_params *p0, const ema_sweep_settings *s,
			  long point, ema_sweep_result *r)
{
	const double t0 = now_s();
	ema_params p = *p0, pd = *p0;
	ema_derived dd;
	int rc;

	result_init(r, point);
	ema_error_clear();
	if ((rc = ema_params_derive(&pd, &dd)) == EMA_OK)
		r->f_b = dd.f_b;
	if (rc) {
		r->status = rc;
		snprintf(r->message, sizeof r->message, "%s", ema_error_message());
		r->wall_s = now_s() - t0;
		return;
	}
	for (int c = 0; c < EMA_SWEEP_NCASE; c++) {
		ema_sweep_case_result *cr = &r->cs[c];
		ema_params q = p;
		ema_steady st;

		if (!(s->cases & (1 << c)))
			continue;
		q.fault = c ? EMA_FAULT_SPALL : EMA_FAULT_NONE;
		cr->status = ema_steady_run(&q, &s->steady, &st);
		cr->periods = st.periods;
		cr->steps = st.st.steps;
		cr->rejected = st.st.rejected;
		cr->rhs_evals = st.st.rhs_evals;
		cr->wall_s = st.wall_s;
		if (cr->status == EMA_OK) {
			cr->t_settle = st.t_settle;
			cr->change = st.change;
			memcpy(cr->P, st.c.P, sizeof cr->P);
		} else if (!r->status) {
			r->status = cr->status;
			snprintf(r->message, sizeof r->message, "%s: %.1000s",
				 ema_sweep_case_names[c], st.message);
		}
		ema_case_free(&st.c);
	}
	if (!r->status && (s->cases & 3) == 3) {
		int w = 0;
		for (int ch = 0; ch < EMA_NDOF; ch++) {
			double fc;
			ema_error_clear();
			if (ema_spec_fc(r->cs[0].P[ch], r->cs[1].P[ch], &fc) == EMA_OK)
				r->fc[ch] = fc;
			else if (w >= 0 && (size_t)w < sizeof r->message)
				w += snprintf(r->message + w, sizeof r->message - (size_t)w,
					      "%sfc_%s: %s", w ? "; " : "",
					      ema_channel_names[ch], ema_error_message());
		}
	}
	r->wall_s = now_s() - t0;
}

/* ---- signature ------------------------------------------------------ */

static void fnv(uint64_t *h, const char *s)
{
	for (; *s; s++) {
		*h ^= (unsigned char)*s;
		*h *= 1099511628211ULL;
	}
	*h ^= 0xff;
	*h *= 1099511628211ULL;
}

void ema_sweep_signature(const ema_sweep_design *d, const ema_params *base,
			 const ema_sweep_settings *s, char out[17])
{
	uint64_t h = 14695981039346656037ULL;
	char buf[256];
	ema_params p = *base;
	ema_derived dd;
	json_t *j;

	fnv(&h, "emaref-sweep/1");
	for (int k = 0; k < d->nkeys; k++)
		fnv(&h, d->keys[k]);
	for (size_t i = 0; i < d->npoints * (size_t)d->nkeys; i++)
		fnv(&h, d->text[i]);
	/* the base parameters: every entry's value */
	for (size_t i = 0; i < ema_param_count(); i++) {
		if (ema_param_format(&p, i, buf, sizeof buf) == EMA_OK)
			fnv(&h, buf);
	}
	(void)dd;
	(void)j;
	snprintf(buf, sizeof buf, "cases %d tol %.17g max %d min %d", s->cases,
		 s->steady.tol, s->steady.max_periods, s->steady.min_periods);
	fnv(&h, buf);
	snprintf(out, 17, "%016llx", (unsigned long long)h);
}

/* ---- journal -------------------------------------------------------- */

static json_t *num(double v)
{
	return isfinite(v) ? json_real(v) : json_null();
}

static double unnum(json_t *v)
{
	return json_is_number(v) ? json_number_value(v) : NAN;
}

static json_t *result_json(const ema_sweep_result *r)
{
	json_t *o = json_object(), *cs = json_object(), *fc = json_array();

	json_object_set_new(o, "point", json_integer(r->point));
	json_object_set_new(o, "status", json_integer(r->status));
	json_object_set_new(o, "message", json_string(r->message));
	json_object_set_new(o, "rank", json_integer(r->rank));
	json_object_set_new(o, "f_b", num(r->f_b));
	json_object_set_new(o, "wall_s", num(r->wall_s));
	for (int c = 0; c < EMA_SWEEP_NCASE; c++) {
		const ema_sweep_case_result *cr = &r->cs[c];
		json_t *x = json_object(), *P = json_array();
		for (int ch = 0; ch < EMA_NDOF; ch++)
			for (int h = 0; h < EMA_NHARM; h++)
				json_array_append_new(P, num(cr->P[ch][h]));
		json_object_set_new(x, "status", json_integer(cr->status));
		json_object_set_new(x, "P", P);
		json_object_set_new(x, "t_settle", num(cr->t_settle));
		json_object_set_new(x, "change", num(cr->change));
		json_object_set_new(x, "periods", json_integer(cr->periods));
		json_object_set_new(x, "steps", json_integer((json_int_t)cr->steps));
		json_object_set_new(x, "rejected", json_integer((json_int_t)cr->rejected));
		json_object_set_new(x, "rhs_evals", json_integer((json_int_t)cr->rhs_evals));
		json_object_set_new(x, "wall_s", num(cr->wall_s));
		json_object_set_new(cs, ema_sweep_case_names[c], x);
	}
	json_object_set_new(o, "cases", cs);
	for (int ch = 0; ch < EMA_NDOF; ch++)
		json_array_append_new(fc, num(r->fc[ch]));
	json_object_set_new(o, "fc", fc);
	return o;
}

static int result_from_json(json_t *o, ema_sweep_result *r)
{
	json_t *cs = json_object_get(o, "cases"), *fc = json_object_get(o, "fc");
	const char *msg = json_string_value(json_object_get(o, "message"));

	memset(r, 0, sizeof *r);
	if (!json_is_integer(json_object_get(o, "point")) || !json_is_object(cs) ||
	    !json_is_array(fc) || json_array_size(fc) != EMA_NDOF || !msg)
		return -1;
	r->point = (long)json_integer_value(json_object_get(o, "point"));
	r->status = (int)json_integer_value(json_object_get(o, "status"));
	r->rank = (int)json_integer_value(json_object_get(o, "rank"));
	snprintf(r->message, sizeof r->message, "%s", msg);
	r->f_b = unnum(json_object_get(o, "f_b"));
	r->wall_s = unnum(json_object_get(o, "wall_s"));
	for (int ch = 0; ch < EMA_NDOF; ch++)
		r->fc[ch] = unnum(json_array_get(fc, (size_t)ch));
	for (int c = 0; c < EMA_SWEEP_NCASE; c++) {
		ema_sweep_case_result *cr = &r->cs[c];
		json_t *x = json_object_get(cs, ema_sweep_case_names[c]);
		json_t *P = json_object_get(x, "P");
		if (!json_is_object(x) || !json_is_array(P) ||
		    json_array_size(P) != EMA_NDOF * EMA_NHARM)
			return -1;
		for (int ch = 0; ch < EMA_NDOF; ch++)
			for (int h = 0; h < EMA_NHARM; h++)
				cr->P[ch][h] = unnum(json_array_get(P, (size_t)(ch * EMA_NHARM + h)));
		cr->status = (int)json_integer_value(json_object_get(x, "status"));
		cr->t_settle = unnum(json_object_get(x, "t_settle"));
		cr->change = unnum(json_object_get(x, "change"));
		cr->periods = (int)json_integer_value(json_object_get(x, "periods"));
		cr->steps = (unsigned long)json_integer_value(json_object_get(x, "steps"));
		cr->rejected = (unsigned long)json_integer_value(json_object_get(x, "rejected"));
		cr->rhs_evals = (unsigned long)json_integer_value(json_object_get(x, "rhs_evals"));
		cr->wall_s = unnum(json_object_get(x, "wall_s"));
	}
	return 0;
}

static int journal_new(ema_sweep_journal *j, const char *signature)
{
	char head[256];
	int rc;

	snprintf(head, sizeof head, "{\"emaref_sweep_journal\": 1, \"signature\": \"%s\"}\n",
		 signature);
	if ((rc = ema_out_write_string(j->path, head)))
		return rc;
	j->f = fopen(j->path, "a");
	if (!j->f)
		return EMA_ERROR(EMA_EIO, "%s: cannot append: %s", j->path, strerror(errno));
	return EMA_OK;
}

int ema_sweep_journal_open(ema_sweep_journal *j, const char *dir,
			   const char *signature, int resume, size_t npoints,
			   unsigned char *done, ema_sweep_result *res,
			   size_t *ndone)
{
	FILE *f;
	char *buf = NULL, *line, *nl;
	long size;
	size_t complete;
	int rc = EMA_OK, lineno = 0;

	memset(j, 0, sizeof *j);
	*ndone = 0;
	if ((rc = ema_mkdir_p(dir)) ||
	    (rc = ema_path_join(j->path, sizeof j->path, dir, "sweep.journal")))
		return rc;
	if (!resume || !(f = fopen(j->path, "r")))
		return journal_new(j, signature);
	if (fseek(f, 0, SEEK_END) || (size = ftell(f)) < 0 || fseek(f, 0, SEEK_SET) ||
	    !(buf = malloc((size_t)size + 1)) ||
	    fread(buf, 1, (size_t)size, f) != (size_t)size) {
		fclose(f);
		free(buf);
		return EMA_ERROR(EMA_EIO, "%s: cannot read the journal", j->path);
	}
	fclose(f);
	buf[size] = '\0';
	/* only whole lines count: a torn last line is cut off */
	nl = strrchr(buf, '\n');
	complete = nl ? (size_t)(nl - buf) + 1 : 0;
	buf[complete] = '\0';
	line = buf;
	while (*line && rc == EMA_OK) {
		json_error_t je;
		json_t *o;
		char *end = strchr(line, '\n');
		*end = '\0';
		lineno++;
		o = json_loads(line, 0, &je);
		if (!o) {
			rc = EMA_ERROR(EMA_EINPUT, "%s:%d: not a journal line (%s)", j->path,
				       lineno, je.text);
		} else if (lineno == 1) {
			const char *sig = json_string_value(json_object_get(o, "signature"));
			if (!json_is_integer(json_object_get(o, "emaref_sweep_journal")) || !sig)
				rc = EMA_ERROR(EMA_EINPUT, "%s:1: not an emaref sweep journal",
					       j->path);
			else if (strcmp(sig, signature) != 0)
				rc = EMA_ERROR(EMA_ECONFIG, "%s was written by another sweep "
					       "(signature %s; this one is %s: a different "
					       "design, parameter set or setting): remove it or "
					       "run without --resume", j->path, sig, signature);
		} else {
			ema_sweep_result r;
			if (result_from_json(o, &r) || r.point < 0 || (size_t)r.point >= npoints)
				rc = EMA_ERROR(EMA_EINPUT, "%s:%d: not a point of this sweep",
					       j->path, lineno);
			else if (!done[r.point]) {
				done[r.point] = 1;
				res[r.point] = r;
				++*ndone;
			}
		}
		json_decref(o);
		line = end + 1;
	}
	free(buf);
	if (rc)
		return rc;
	if (lineno == 0)	/* not even the header: start again */
		return journal_new(j, signature);
	if (truncate(j->path, (off_t)complete) != 0)
		return EMA_ERROR(EMA_EIO, "%s: cannot cut the torn last line: %s",
				 j->path, strerror(errno));
	j->f = fopen(j->path, "a");
	if (!j->f)
		return EMA_ERROR(EMA_EIO, "%s: cannot append: %s", j->path, strerror(errno));
	return EMA_OK;
}

int ema_sweep_journal_append(ema_sweep_journal *j, const ema_sweep_result *r)
{
	json_t *o = result_json(r);
	char *s = o ? json_dumps(o, JSON_COMPACT | JSON_REAL_PRECISION(17)) : NULL;
	int bad;

	json_decref(o);
	if (!s)
		return EMA_ERROR(EMA_ENOMEM, "sweep journal: out of memory");
	bad = fputs(s, j->f) == EOF || fputc('\n', j->f) == EOF || fflush(j->f) ||
	      fsync(fileno(j->f));
	free(s);
	if (bad)
		return EMA_ERROR(EMA_EIO, "%s: cannot append point %ld: %s", j->path,
				 r->point, strerror(errno));
	return EMA_OK;
}

void ema_sweep_journal_close(ema_sweep_journal *j)
{
	if (j->f)
		fclose(j->f);
	j->f = NULL;
}

json_t *ema_sweep_result_json(const ema_sweep_result *r);
json_t *ema_sweep_result_json(const ema_sweep_result *r)
{
	return result_json(r);
}
