/* ema_record.c - CSV records (time records and amplitude spectra): comments
 * and metadata, BOM, header or none, abscissa column (time or frequency),
 * channel selection, value range, the uniform-grid check of the time stamps
 * with their printed precision (least-squares fit for rounded stamps).
 * Format and error contract: ema_record.h.
 *
 * The input is held as one NUL-terminated buffer and parsed in place: each
 * field is scanned with strtod after skipping blanks by hand (strtod itself
 * would skip a newline and read the next row's number for an empty last
 * field).
 */
#include "ema_record.h"
#include "ema_error.h"

#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#define DEFAULT_SPACING_TOL 1e-6
/* Stamps must resolve the interval: |t| DBL_EPSILON below dt / 100. */
#define TIME_RESOLVE 100.0
/* Rounding larger than this fraction of dt (2 Q) cannot be told from
 * jitter. */
#define MAX_ROUNDING 0.25
/* Spacings within this fraction of the mean count as uniform. */
#define UNIFORM_TOL 1e-6

void ema_record_free(ema_record *r)
{
	size_t c;

	if (!r)
		return;
	if (r->names)
		for (c = 0; c < r->nchan; c++)
			free(r->names[c]);
	for (c = 0; c < r->nmeta; c++) {
		free(r->meta_key[c]);
		free(r->meta_val[c]);
	}
	free(r->meta_key);
	free(r->meta_val);
	free(r->names);
	free(r->data);
	free(r->x);
	free(r->xname);
	free(r->path);
	free(r);
}

const double *ema_record_channel(const ema_record *r, size_t c)
{
	return r->data + c * r->n;
}

int ema_record_find(const ema_record *r, const char *name)
{
	size_t c;

	for (c = 0; c < r->nchan; c++)
		if (!strcmp(r->names[c], name))
			return (int)c;
	return -1;
}

const char *ema_record_meta(const ema_record *r, const char *key)
{
	size_t i;

	for (i = 0; i < r->nmeta; i++)
		if (!strcasecmp(r->meta_key[i], key))
			return r->meta_val[i];
	return NULL;
}

static char *dupn(const char *s, size_t n)
{
	char *d = malloc(n + 1);

	if (d) {
		memcpy(d, s, n);
		d[n] = '\0';
	}
	return d;
}

/* Line number (1-based) of byte offset off in b. */
static size_t line_of(const char *b, size_t off)
{
	size_t i, l = 1;

	for (i = 0; i < off; i++)
		l += b[i] == '\n';
	return l;
}

static int nul_error(const char *name, const char *b, size_t off)
{
	return EMA_ERROR(EMA_EINPUT, "%s:%zu: a NUL byte (byte %zu of the "
			 "file): not a text CSV file", name, line_of(b, off),
			 off);
}

/* Whole file, NUL-terminated, at most max bytes; *len its size.  A NUL
 * byte stops the read at once (so /dev/zero fails on the first block). */
static int slurp(const char *path, size_t max, char **buf, size_t *len)
{
	FILE *f = fopen(path, "rb");
	size_t cap = 1 << 16, n = 0, got;
	char *b;

	*buf = NULL;
	if (!f)
		return EMA_ERROR(EMA_EIO, "cannot open %s: %s", path,
				 strerror(errno));
	b = malloc(cap);
	if (!b) {
		fclose(f);
		return EMA_ERROR(EMA_ENOMEM, "no memory to read %s", path);
	}
	while ((got = fread(b + n, 1, cap - 1 - n, f)) > 0) {
		const char *z = memchr(b + n, '\0', got);
		if (z) {
			int rc = nul_error(path, b, (size_t)(z - b));
			free(b);
			fclose(f);
			return rc;
		}
		n += got;
		if (n > max) {
			free(b);
			fclose(f);
			return EMA_ERROR(EMA_EINPUT,
					 "%s is larger than the input limit of "
					 "%zu bytes (raise it with --max-input-mb)",
					 path, max);
		}
		if (cap - 1 - n == 0) {
			char *nb = realloc(b, 2 * cap);
			if (!nb) {
				free(b);
				fclose(f);
				return EMA_ERROR(EMA_ENOMEM,
						 "no memory to read %s", path);
			}
			b = nb;
			cap *= 2;
		}
	}
	if (ferror(f)) {
		int e = errno;
		free(b);
		fclose(f);
		return EMA_ERROR(EMA_EIO, "cannot read %s: %s", path,
				 strerror(e));
	}
	fclose(f);
	b[n] = '\0';
	*buf = b;
	*len = n;
	return EMA_OK;
}

static int is_blank(char c) { return c == ' ' || c == '\t'; }

/* End of the line starting at p (at '\n' or the NUL), and the content end
 * without a trailing '\r'. */
static const char *line_end(const char *p, const char **content_end)
{
	const char *e = strchr(p, '\n');

	if (!e)
		e = p + strlen(p);
	*content_end = (e > p && e[-1] == '\r') ? e - 1 : e;
	return e;
}

/* 1 for a line to skip: blank, or a '#' comment. */
static int line_is_skipped(const char *p, const char *e)
{
	for (; p < e; p++)
		if (!is_blank(*p))
			return *p == '#';
	return 1;
}

/* A "# key: value" comment into the record's metadata (other comments are
 * ignored). */
static int add_meta(ema_record *r, const char *p, const char *e)
{
	const char *k, *ke, *v, *ve, *colon;
	char **nk, **nv;

	while (p < e && (is_blank(*p) || *p == '#'))
		p++;
	colon = memchr(p, ':', (size_t)(e - p));
	if (!colon)
		return EMA_OK;
	k = p;
	ke = colon;
	while (ke > k && is_blank(ke[-1]))
		ke--;
	v = colon + 1;
	ve = e;
	while (v < ve && is_blank(*v))
		v++;
	while (ve > v && is_blank(ve[-1]))
		ve--;
	if (ke == k)
		return EMA_OK;
	nk = realloc(r->meta_key, (r->nmeta + 1) * sizeof *nk);
	if (!nk)
		return EMA_ERROR(EMA_ENOMEM, "no memory");
	r->meta_key = nk;
	nv = realloc(r->meta_val, (r->nmeta + 1) * sizeof *nv);
	if (!nv)
		return EMA_ERROR(EMA_ENOMEM, "no memory");
	r->meta_val = nv;
	r->meta_key[r->nmeta] = dupn(k, (size_t)(ke - k));
	r->meta_val[r->nmeta] = dupn(v, (size_t)(ve - v));
	if (!r->meta_key[r->nmeta] || !r->meta_val[r->nmeta]) {
		free(r->meta_key[r->nmeta]);
		free(r->meta_val[r->nmeta]);
		return EMA_ERROR(EMA_ENOMEM, "no memory");
	}
	r->nmeta++;
	return EMA_OK;
}

typedef struct header {
	size_t ncol;
	char **name;
} header;

static void header_free(header *h)
{
	size_t i;

	for (i = 0; i < h->ncol; i++)
		free(h->name[i]);
	free(h->name);
}

static int header_add(header *h, size_t *cap, char *name)
{
	if (!name)
		return EMA_ERROR(EMA_ENOMEM, "no memory");
	if (h->ncol == *cap) {
		char **nn = realloc(h->name, 2 * *cap * sizeof *nn);
		if (!nn) {
			free(name);
			return EMA_ERROR(EMA_ENOMEM, "no memory");
		}
		h->name = nn;
		*cap *= 2;
	}
	h->name[h->ncol++] = name;
	return EMA_OK;
}

/* 1 when every comma-separated field of [p, e) is a number. */
static int row_is_numeric(const char *p, const char *e)
{
	for (;;) {
		const char *q = p;
		char *end;
		while (q < e && *q != ',')
			q++;
		while (p < q && is_blank(*p))
			p++;
		if (p == q)
			return 0;
		strtod(p, &end);
		if (end == p || end > q)
			return 0;
		while (end < q && is_blank(*end))
			end++;
		if (end != q)
			return 0;
		if (q >= e)
			return 1;
		p = q + 1;
	}
}

static int parse_header(const char *path, size_t lineno, const char *p,
			const char *e, int headerless, header *h)
{
	size_t cap = 8;

	h->ncol = 0;
	h->name = malloc(cap * sizeof *h->name);
	if (!h->name)
		return EMA_ERROR(EMA_ENOMEM, "no memory for %s's header", path);
	for (;;) {
		const char *q = p, *a, *b;
		int rc;
		while (q < e && *q != ',')
			q++;
		a = p;
		b = q;
		while (a < b && is_blank(*a))
			a++;
		while (b > a && is_blank(b[-1]))
			b--;
		if (b - a >= 2 && *a == '"' && b[-1] == '"') {
			a++;
			b--;
		}
		if (headerless) {
			char nm[32];
			snprintf(nm, sizeof nm, "col%zu", h->ncol + 1);
			rc = header_add(h, &cap, dupn(nm, strlen(nm)));
		} else if (a == b) {
			return EMA_ERROR(EMA_EINPUT,
					 "%s:%zu: column %zu of the header has no "
					 "name", path, lineno, h->ncol + 1);
		} else {
			rc = header_add(h, &cap, dupn(a, (size_t)(b - a)));
		}
		if (rc)
			return rc;
		if (q >= e)
			break;
		p = q + 1;
	}
	return EMA_OK;
}

/* Column list of h for messages, into buf. */
static const char *column_list(const header *h, char *buf, size_t n)
{
	size_t i, len = 0;

	buf[0] = '\0';
	for (i = 0; i < h->ncol && len + 1 < n; i++) {
		int w = snprintf(buf + len, n - len, "%s%s", i ? ", " : "",
				 h->name[i]);
		if (w < 0)
			break;
		len += (size_t)w;
	}
	return buf;
}

/* map[col] = channel index, -1 skipped, -2 abscissa.  Fills r->names. */
static int select_columns(const char *path, const header *h,
			  const char *list, int tcol, int *map,
			  ema_record *r)
{
	char cols[1024];
	size_t i, cnt = 0;
	const char *what = r->kind == EMA_RECORD_SPECTRUM ? "frequency" : "time";

	for (i = 0; i < h->ncol; i++)
		map[i] = (int)i == tcol ? -2 : -1;
	r->names = calloc(h->ncol, sizeof *r->names);
	if (!r->names)
		return EMA_ERROR(EMA_ENOMEM, "no memory");
	if (!list || !*list) {
		for (i = 0; i < h->ncol; i++) {
			if ((int)i == tcol)
				continue;
			r->names[cnt] = dupn(h->name[i], strlen(h->name[i]));
			if (!r->names[cnt])
				return EMA_ERROR(EMA_ENOMEM, "no memory");
			map[i] = (int)cnt++;
			r->nchan = cnt;
		}
		if (cnt == 0)
			return EMA_ERROR(EMA_EINPUT,
					 "%s: no channel columns (only a %s "
					 "column)", path, what);
		return EMA_OK;
	}
	while (*list) {
		const char *q = strchr(list, ','), *a = list, *b;
		size_t k;
		int found = -1;
		if (!q)
			q = list + strlen(list);
		b = q;
		while (a < b && is_blank(*a))
			a++;
		while (b > a && is_blank(b[-1]))
			b--;
		for (k = 0; k < h->ncol; k++)
			if (strlen(h->name[k]) == (size_t)(b - a) &&
			    !strncmp(h->name[k], a, (size_t)(b - a))) {
				found = (int)k;
				break;
			}
		if (a == b)
			return EMA_ERROR(EMA_ECONFIG,
					 "empty channel name in the list '%s'",
					 list);
		if (found < 0)
			return EMA_ERROR(EMA_EINPUT,
					 "%s: no column '%.*s' (columns: %s)", path,
					 (int)(b - a), a,
					 column_list(h, cols, sizeof cols));
		if (found == tcol)
			return EMA_ERROR(EMA_EINPUT,
					 "%s: '%.*s' is the %s column, not a "
					 "channel", path, (int)(b - a), a, what);
		if (map[found] >= 0)
			return EMA_ERROR(EMA_ECONFIG,
					 "channel '%.*s' is listed twice",
					 (int)(b - a), a);
		r->names[cnt] = dupn(a, (size_t)(b - a));
		if (!r->names[cnt])
			return EMA_ERROR(EMA_ENOMEM, "no memory");
		map[found] = (int)cnt++;
		r->nchan = cnt;
		list = *q ? q + 1 : q;
	}
	return EMA_OK;
}

/* A field's text for messages (up to the comma or line end). */
static int field_len(const char *p, const char *e)
{
	const char *q = p;

	while (q < e && *q != ',')
		q++;
	return (int)(q - p > 40 ? 40 : q - p);
}

/* Unit of the last printed digit of the decimal number [p, e) (strtod
 * syntax already checked): "0.000083" -> 1e-6, "8.3e-05" -> 1e-6,
 * "12" -> 1.  0 for hexadecimal and other forms without digits to count. */
static double decimal_quantum(const char *p, const char *e)
{
	long frac = 0, ex = 0;
	int seen = 0;

	if (p < e && (*p == '+' || *p == '-'))
		p++;
	if (e - p >= 2 && p[0] == '0' && (p[1] == 'x' || p[1] == 'X'))
		return 0;
	while (p < e && *p >= '0' && *p <= '9') {
		p++;
		seen = 1;
	}
	if (p < e && *p == '.')
		for (p++; p < e && *p >= '0' && *p <= '9'; p++) {
			frac++;
			seen = 1;
		}
	if (!seen)
		return 0;
	if (p < e && (*p == 'e' || *p == 'E')) {
		char *end;
		ex = strtol(p + 1, &end, 10);
		if (ex > 400 || ex < -400)
			return 0;
	}
	return pow(10.0, (double)(ex - frac));
}

/* Printed units are powers of ten 10^e, e in -QEXP..QEXP; the column's
 * unit is the median over its values: a value printed shorter than the
 * rest ("0.0", "0.25" in a shortest-round-trip column, "0.00025" among
 * 6-decimal values with the trailing zero dropped) is an exact or rounded
 * value whose short form says nothing about the others. */
#define QEXP 400

typedef struct xinfo {		/* the abscissa column while parsing */
	double qmax;		/* the column's printed unit (median) */
	int f32;		/* every value a float32 printed to its digits */
	size_t count[2 * QEXP + 1];	/* values per printed unit 10^(i-QEXP) */
} xinfo;

static double median_unit(const xinfo *xi)
{
	size_t i, tot = 0, acc = 0;

	for (i = 0; i <= 2 * QEXP; i++)
		tot += xi->count[i];
	for (i = 0; i <= 2 * QEXP; i++) {
		acc += xi->count[i];
		if (tot && 2 * acc >= tot)
			return i == 0 ? 0 : pow(10.0, (double)i - QEXP);
	}
	return 0;
}

static void count_unit(xinfo *xi, double q)
{
	int e = q > 0 ? (int)lround(log10(q)) : -QEXP;

	if (e < -QEXP)
		e = -QEXP;
	if (e > QEXP)
		e = QEXP;
	xi->count[e + QEXP]++;
}

static int parse_rows(const char *path, const char *p, const header *h,
		      const int *map, size_t cap, double max_abs,
		      ema_record *r, double *tcolv, size_t *lines,
		      size_t lineno, xinfo *xi, xinfo *q0)
{
	size_t n = 0, ncol = h->ncol;
	int spec = r->kind == EMA_RECORD_SPECTRUM;

	memset(xi, 0, sizeof *xi);
	xi->f32 = 1;
	while (*p) {
		const char *ce, *e = line_end(p, &ce), *q = p;
		size_t col;

		lineno++;
		if (line_is_skipped(p, ce)) {
			p = *e ? e + 1 : e;
			continue;
		}
		if (n == cap)	/* only when a row is shorter than ncol fields */
			return EMA_ERROR(EMA_EINPUT, "%s:%zu: more rows than %zu "
					 "fields each fit in the file (a short "
					 "row)", path, lineno, ncol);
		for (col = 0; col < ncol; col++) {
			char *end;
			const char *fs;
			double v;
			while (q < ce && is_blank(*q))
				q++;
			fs = q;
			if (q >= ce || *q == ',')
				return EMA_ERROR(EMA_EINPUT,
						 "%s:%zu: column %zu ('%s') is "
						 "empty", path, lineno, col + 1,
						 h->name[col]);
			v = strtod(q, &end);
			q = end;
			while (q < ce && is_blank(*q))
				q++;
			if (end == fs || end > ce || (q < ce && *q != ','))
				return EMA_ERROR(EMA_EINPUT,
						 "%s:%zu: column %zu ('%s'): '%.*s' "
						 "is not a number", path, lineno,
						 col + 1, h->name[col],
						 field_len(fs, ce), fs);
			if (!isfinite(v))
				return EMA_ERROR(EMA_EINPUT,
						 "%s:%zu: column %zu ('%s'): '%.*s' "
						 "is not a finite number", path,
						 lineno, col + 1, h->name[col],
						 field_len(fs, ce), fs);
			if (col + 1 < ncol) {
				if (q >= ce)
					return EMA_ERROR(EMA_EINPUT,
							 "%s:%zu: %zu fields, the "
							 "header has %zu (ragged row)",
							 path, lineno, col + 1, ncol);
				q++;	/* the comma */
			} else if (q < ce) {
				size_t extra = 1;
				for (; q < ce; q++)
					extra += *q == ',';
				return EMA_ERROR(EMA_EINPUT,
						 "%s:%zu: %zu fields, the header "
						 "has %zu (ragged row)", path,
						 lineno, ncol + extra - 1, ncol);
			}
			if (map[col] >= 0) {
				if (fabs(v) > max_abs)
					return EMA_ERROR(EMA_EINPUT,
							 "%s:%zu: column %zu ('%s'): "
							 "%.17g is beyond the plausible "
							 "range |value| <= %g (a logging "
							 "fault? the limit is set by "
							 "--max-abs)", path, lineno,
							 col + 1, h->name[col], v,
							 max_abs);
				if (spec && v < 0)
					return EMA_ERROR(EMA_EINPUT,
							 "%s:%zu: column %zu ('%s'): "
							 "amplitude %.17g is negative",
							 path, lineno, col + 1,
							 h->name[col], v);
				r->data[(size_t)map[col] * cap + n] = v;
				if (col == 0 && q0)	/* headerless col1 */
					count_unit(q0, decimal_quantum(fs, end));
			} else if (map[col] == -2) {
				double qq = decimal_quantum(fs, end);
				const char *what = spec ? "frequency" : "time";
				if (spec && v < 0)
					return EMA_ERROR(EMA_EINPUT,
							 "%s:%zu: column %zu ('%s'): "
							 "frequency %.17g Hz is "
							 "negative", path, lineno,
							 col + 1, h->name[col], v);
				if (n > 0 && !(v > tcolv[n - 1]))
					return EMA_ERROR(EMA_EINPUT,
							 "%s:%zu: column %zu ('%s'): "
							 "%s %.17g %s does not "
							 "increase (previous %.17g)",
							 path, lineno, col + 1,
							 h->name[col], what, v,
							 spec ? "Hz" : "s",
							 tcolv[n - 1]);
				count_unit(xi, qq);
				if (!(fabs(v) <= FLT_MAX) ||
				    fabs((double)(float)v - v) >
				    0.5 * qq * (1 + 1e-6) + 4 * DBL_EPSILON * fabs(v))
					xi->f32 = 0;
				tcolv[n] = v;
			}
		}
		lines[n++] = lineno;
		p = *e ? e + 1 : e;
	}
	r->n = n;
	xi->qmax = median_unit(xi);
	if (q0)
		q0->qmax = median_unit(q0);
	return EMA_OK;
}

/* The rounding Q a stamp of the column may carry: half its printed unit,
 * plus a float32 ulp (half for the conversion to float32, half for a value
 * rounded before it) when the digits are finer than float32 and every value
 * is a float32 value. */
static double rounding_of(const xinfo *xi, double tmax)
{
	double Q = 0.5 * xi->qmax;

	if (xi->f32 && tmax <= FLT_MAX) {
		float f = (float)tmax;
		double ulp = (double)nextafterf(f, INFINITY) - (double)f;
		if (xi->qmax < ulp)
			Q += ulp;
	}
	return Q;
}

static int cmp_double(const void *pa, const void *pb)
{
	double a = *(const double *)pa, b = *(const double *)pb;
	return (a > b) - (a < b);
}

/* Median of t[i] - t[i-1] (n >= 2). */
static int median_increment(const double *t, size_t n, double *med)
{
	double *d = malloc((n - 1) * sizeof *d);
	size_t i, m = n - 1;

	if (!d)
		return EMA_ERROR(EMA_ENOMEM, "no memory for %zu time steps", m);
	for (i = 0; i < m; i++)
		d[i] = t[i + 1] - t[i];
	qsort(d, m, sizeof *d, cmp_double);
	*med = m % 2 ? d[m / 2] : 0.5 * (d[m / 2 - 1] + d[m / 2]);
	free(d);
	return EMA_OK;
}

/* Rate from the time column and the uniform-grid check (ema_record.h). */
static int check_time(const char *path, const double *t, const size_t *lines,
		      size_t n, double tol, const char *tname,
		      const xinfo *xi, ema_record *r)
{
	double dt, span, rate, tmax, Q, slack, lim, worst = 0, dmed = 0;
	size_t i, bad = 0;
	int rc;

	if (n < 2)
		return EMA_ERROR(EMA_EINPUT,
				 "%s: one sample is not enough to infer a rate "
				 "from '%s'", path, tname);
	span = t[n - 1] - t[0];
	if (!isfinite(span))
		return EMA_ERROR(EMA_EINPUT,
				 "%s:%zu: the time column '%s' spans %.17g .. "
				 "%.17g s, a span that overflows", path,
				 lines[n - 1], tname, t[0], t[n - 1]);
	dt = span / (double)(n - 1);
	rate = (double)(n - 1) / span;
	if (!isfinite(rate) || rate > EMA_RECORD_MAX_RATE)
		return EMA_ERROR(EMA_EINPUT,
				 "%s: the time column '%s' gives a sample "
				 "interval of %.17g s (rate %g Hz): beyond the "
				 "plausible %g Hz", path, tname, dt, rate,
				 EMA_RECORD_MAX_RATE);
	tmax = fmax(fabs(t[0]), fabs(t[n - 1]));
	if (tmax * DBL_EPSILON * TIME_RESOLVE >= dt)
		return EMA_ERROR(EMA_EINPUT,
				 "%s: time stamps of magnitude %.17g s cannot "
				 "resolve the sample interval %.17g s in double "
				 "precision", path, tmax, dt);
	Q = rounding_of(xi, tmax);
	slack = 8 * DBL_EPSILON * tmax;
	/* increments first, against their median (which one gap does not
	 * move): a gap or a repeated stamp is named where it is */
	rc = median_increment(t, n, &dmed);
	if (rc)
		return rc;
	lim = fmin(2 * Q, MAX_ROUNDING * dmed) + tol * dmed + slack;
	for (i = 1; i < n; i++) {
		double d = t[i] - t[i - 1];
		if (fabs(d - dmed) > lim)
			return EMA_ERROR(EMA_EINPUT,
					 "%s:%zu: time %.17g s follows %.17g s "
					 "(line %zu) after %.6g sample intervals "
					 "instead of 1 (interval %.10g s, "
					 "tolerance %.3g): dropped samples or a "
					 "jump in the time stamps", path,
					 lines[i], t[i], t[i - 1], lines[i - 1],
					 d / dmed, dmed, lim / dmed);
	}
	/* exact stamps: the endpoint grid */
	for (i = 1; i < n; i++) {
		double dev = fabs(t[i] - (t[0] + (double)i * dt));
		if (dev > tol * dt && !bad)
			bad = i;
		worst = fmax(worst, dev / dt);
	}
	if (!bad || Q <= tol * dt || 2 * Q >= MAX_ROUNDING * dt) {
		if (bad) {
			double want = t[0] + (double)bad * dt;
			return EMA_ERROR(EMA_EINPUT,
					 "%s:%zu: time %.17g s is off the "
					 "uniform grid t0 + i/rate (%.17g s, "
					 "rate %.10g Hz) by %.3g sample "
					 "intervals (tolerance %g%s)", path,
					 lines[bad], t[bad], want, 1 / dt,
					 fabs(t[bad] - want) / dt, tol,
					 Q > tol * dt ? "; the column's printed "
					 "digits are too coarse to tell rounding "
					 "from jitter" : "");
		}
		r->rate = rate;
		r->t0 = t[0];
		r->time_quantum = 0;
	} else {
		/* rounded stamps: least-squares line t0 + i dt through
		 * t_i - t_0 (centred in i, so the normal equations are
		 * diagonal) */
		double ibar = 0.5 * (double)(n - 1), sxx, sxy = 0, sy = 0;
		double a, b;
		for (i = 0; i < n; i++)
			sy += t[i] - t[0];
		sy /= (double)n;
		for (i = 0; i < n; i++)
			sxy += ((double)i - ibar) * (t[i] - t[0] - sy);
		sxx = (double)n * ((double)n * (double)n - 1) / 12.0;
		b = sxy / sxx;
		a = t[0] + sy - b * ibar;
		if (!(b > 0) || !isfinite(1 / b))
			return EMA_ERROR(EMA_EINPUT,
					 "%s: no positive sample interval fits "
					 "the time column '%s'", path, tname);
		lim = Q + tol * b + slack;
		worst = 0;
		for (i = 0; i < n; i++) {
			double want = a + (double)i * b;
			double dev = fabs(t[i] - want);
			if (dev > lim)
				return EMA_ERROR(EMA_EINPUT,
						 "%s:%zu: time %.17g s is off the "
						 "least-squares grid (%.17g s, rate "
						 "%.10g Hz) by %.3g sample intervals, "
						 "more than its printed precision "
						 "allows (%.3g)", path, lines[i],
						 t[i], want, 1 / b, dev / b,
						 lim / b);
			worst = fmax(worst, dev / b);
		}
		r->rate = 1 / b;
		r->t0 = a;
		r->rate_fitted = 1;
		r->time_quantum = Q;
	}
	r->max_dev = worst;
	return EMA_OK;
}

/* Frequency column checks: spacing statistics (ema_record.h). */
static int check_freq(const char *path, const double *f, size_t n,
		      const xinfo *xi, ema_record *r)
{
	double span, df, dmax = 0, lim;
	size_t i;

	if (n < 2)
		return EMA_ERROR(EMA_EINPUT,
				 "%s: a spectrum needs at least 2 frequencies",
				 path);
	span = f[n - 1] - f[0];
	if (!isfinite(span) || !(span > 0))
		return EMA_ERROR(EMA_EINPUT, "%s: the frequencies span %.17g .. "
				 "%.17g Hz", path, f[0], f[n - 1]);
	df = span / (double)(n - 1);
	/* rounding of the printed values counts when it is fine against the
	 * spacing (short exact values such as "0.5" say nothing) */
	lim = UNIFORM_TOL * df + 8 * DBL_EPSILON * f[n - 1] +
	      (xi->qmax < 0.01 * df ? xi->qmax : 0);
	r->uniform = 1;
	for (i = 1; i < n; i++) {
		double d = f[i] - f[i - 1];
		dmax = fmax(dmax, d);
		if (fabs(d - df) > lim)
			r->uniform = 0;
	}
	r->df = df;
	r->df_max = dmax;
	return EMA_OK;
}

static int is_xname(int kind, const char *s)
{
	static const char *const tn[] = { "t", "time", NULL };
	static const char *const fn[] = { "f", "freq", "frequency", "f_hz",
					  "frequency_hz", "freq_hz", NULL };
	const char *const *l = kind == EMA_RECORD_SPECTRUM ? fn : tn;

	for (; *l; l++)
		if (!strcasecmp(s, *l))
			return 1;
	return 0;
}

/* A headerless time record whose first column increases on every row:
 * that column is the time.  Moves channel 0 into tv. */
static int take_time_column(ema_record *r, double *tv)
{
	size_t i, c;
	const double *c0 = r->data;

	if (r->nchan < 2 || r->n < 2)
		return 0;
	for (i = 1; i < r->n; i++)
		if (!(c0[i] > c0[i - 1]))
			return 0;
	memcpy(tv, c0, r->n * sizeof *tv);
	memmove(r->data, r->data + r->n, (r->nchan - 1) * r->n * sizeof *r->data);
	r->xname = r->names[0];
	for (c = 1; c < r->nchan; c++)
		r->names[c - 1] = r->names[c];
	r->nchan--;
	return 1;
}

/* Parse the NUL-terminated text buf of len bytes (owned by the caller). */
static int parse(const char *path, const char *buf, size_t len,
		 const ema_record_opts *o, ema_record **out)
{
	const char *p, *ce, *e;
	size_t cap = 1, c, lineno = 0, hline, *lines = NULL;
	header h = { 0, NULL };
	ema_record *r;
	int *map = NULL, tcol = -1, rc, spec, hdrless;
	double *tv = NULL, tol, max_abs;
	xinfo xi, q0;		/* 13 kB of counters */

	*out = NULL;
	memset(&xi, 0, sizeof xi);
	memset(&q0, 0, sizeof q0);
	spec = o->kind == EMA_RECORD_SPECTRUM;
	tol = o->spacing_tol > 0 ? o->spacing_tol : DEFAULT_SPACING_TOL;
	max_abs = o->max_abs > 0 ? o->max_abs : EMA_RECORD_MAX_ABS;
	if (o->rate < 0 || !isfinite(o->rate) || !(tol < 1) ||
	    !(max_abs <= EMA_RECORD_MAX_ABS_LIMIT) ||
	    (o->kind != EMA_RECORD_TIME && !spec))
		return EMA_ERROR(EMA_ECONFIG, "record options: rate %g Hz must "
				 "be >= 0, spacing tolerance %g below 1, value "
				 "limit %g at most %g, kind %d 0 or 1", o->rate,
				 tol, max_abs, EMA_RECORD_MAX_ABS_LIMIT, o->kind);
	r = calloc(1, sizeof *r);
	if (!r)
		return EMA_ERROR(EMA_ENOMEM, "no memory");
	r->kind = o->kind;
	r->path = dupn(path, strlen(path));
	if (!r->path) {
		rc = EMA_ERROR(EMA_ENOMEM, "no memory");
		goto fail;
	}
	p = buf;
	if (len >= 2 && ((unsigned char)p[0] == 0xFF && (unsigned char)p[1] == 0xFE)) {
		rc = EMA_ERROR(EMA_EINPUT, "%s:1: UTF-16 text (byte-order mark FF "
			       "FE); save the file as UTF-8 or ASCII", path);
		goto fail;
	}
	if (len >= 2 && ((unsigned char)p[0] == 0xFE && (unsigned char)p[1] == 0xFF)) {
		rc = EMA_ERROR(EMA_EINPUT, "%s:1: UTF-16 text (byte-order mark FE "
			       "FF); save the file as UTF-8 or ASCII", path);
		goto fail;
	}
	if (len >= 3 && !memcmp(p, "\xEF\xBB\xBF", 3)) {
		p += 3;
		r->bom = 1;
	}
	/* the header: first line that is neither blank nor a comment */
	for (;;) {
		if (!*p) {
			rc = EMA_ERROR(EMA_EINPUT,
				       "%s: empty file (no header row)", path);
			goto fail;
		}
		e = line_end(p, &ce);
		lineno++;
		if (!line_is_skipped(p, ce))
			break;
		rc = add_meta(r, p, ce);
		if (rc)
			goto fail;
		p = *e ? e + 1 : e;
	}
	hline = lineno;
	hdrless = row_is_numeric(p, ce);
	r->headerless = hdrless;
	rc = parse_header(path, hline, p, ce, hdrless, &h);
	if (rc)
		goto fail;
	if (!hdrless) {
		p = *e ? e + 1 : e;
	} else {
		lineno--;	/* the row is data */
		if (!spec && !(o->rate > 0)) {
			char cols[256];
			rc = EMA_ERROR(EMA_EINPUT,
				       "%s:%zu: the first row holds numbers, not "
				       "column names: the file has no header row "
				       "(columns would be %s); state the sample "
				       "rate (--rate)", path, hline,
				       column_list(&h, cols, sizeof cols));
			goto fail;
		}
	}
	if (spec && hdrless) {
		tcol = 0;
	} else if (!hdrless) {
		for (c = 0; c < h.ncol; c++)
			if (is_xname(o->kind, h.name[c])) {
				if (tcol >= 0) {
					rc = EMA_ERROR(EMA_EINPUT,
						       "%s:%zu: two %s columns ('%s' "
						       "and '%s')", path, hline,
						       spec ? "frequency" : "time",
						       h.name[tcol], h.name[c]);
					goto fail;
				}
				tcol = (int)c;
			}
		if (spec && tcol < 0)
			tcol = 0;	/* the first column is the frequency */
	}
	map = malloc(h.ncol * sizeof *map);
	if (!map) {
		rc = EMA_ERROR(EMA_ENOMEM, "no memory");
		goto fail;
	}
	rc = select_columns(path, &h, o->channels, tcol, map, r);
	if (rc)
		goto fail;
	if (!spec && tcol < 0 && !(o->rate > 0)) {
		char cols[512];
		rc = EMA_ERROR(EMA_EINPUT,
			       "%s has no time column ('t' or 'time'; columns "
			       "found: %s); state the sample rate", path,
			       column_list(&h, cols, sizeof cols));
		goto fail;
	}
	if (tcol >= 0) {
		r->xname = dupn(h.name[tcol], strlen(h.name[tcol]));
		if (!r->xname) {
			rc = EMA_ERROR(EMA_ENOMEM, "no memory");
			goto fail;
		}
	}
	for (e = p; *e; e++)	/* rows <= newlines + 1 */
		cap += *e == '\n';
	/* and a row of ncol fields takes at least 2 ncol bytes: storage is
	 * bounded by the input's size whatever its shape */
	if (cap > len / (2 * h.ncol) + 1)
		cap = len / (2 * h.ncol) + 1;
	r->data = malloc(r->nchan * cap * sizeof *r->data);
	lines = malloc(cap * sizeof *lines);
	tv = malloc(cap * sizeof *tv);
	if (!r->data || !lines || !tv) {
		rc = EMA_ERROR(EMA_ENOMEM, "no memory for %zu rows of %s", cap,
			       path);
		goto fail;
	}
	rc = parse_rows(path, p, &h, map, cap, max_abs, r, tv, lines, lineno,
			&xi, hdrless && !spec && map[0] == 0 ? &q0 : NULL);
	if (rc)
		goto fail;
	if (r->n == 0) {
		rc = EMA_ERROR(EMA_EINPUT, "%s: no data rows after the header",
			       path);
		goto fail;
	}
	if (cap != r->n)	/* compact channel-major storage */
		for (c = 1; c < r->nchan; c++)
			memmove(r->data + c * r->n, r->data + c * cap,
				r->n * sizeof *r->data);
	if (hdrless && !spec && map[0] == 0 && take_time_column(r, tv)) {
		tcol = 0;
		xi = q0;
		xi.f32 = 0;
	}
	if (spec) {
		rc = check_freq(path, tv, r->n, &xi, r);
		if (rc)
			goto fail;
		r->x = tv;
		tv = NULL;
	} else if (tcol >= 0) {
		double allow;
		rc = check_time(path, tv, lines, r->n, tol, r->xname, &xi, r);
		if (rc)
			goto fail;
		allow = (tol + 4 * r->time_quantum * r->rate /
			 (double)(r->n - 1)) * r->rate;
		if (o->rate > 0 && fabs(o->rate - r->rate) > allow) {
			rc = EMA_ERROR(EMA_EINPUT,
				       "%s: stated rate %.10g Hz disagrees with "
				       "the time column '%s' (%.10g Hz)", path,
				       o->rate, r->xname, r->rate);
			goto fail;
		}
		r->has_time = 1;
	} else {
		r->rate = o->rate;
		r->t0 = 0;
	}
	header_free(&h);
	free(map);
	free(tv);
	free(lines);
	*out = r;
	return EMA_OK;
fail:
	header_free(&h);
	free(map);
	free(tv);
	free(lines);
	ema_record_free(r);
	return rc;
}

static const ema_record_opts default_opts = { 0, NULL, 0, 0, 0, 0 };

int ema_record_read(const char *path, const ema_record_opts *o,
		    ema_record **out)
{
	char *buf;
	size_t len = 0;
	int rc;

	*out = NULL;
	if (!o)
		o = &default_opts;
	rc = slurp(path, o->max_bytes ? o->max_bytes : EMA_RECORD_MAX_BYTES,
		   &buf, &len);
	if (rc)
		return rc;
	rc = parse(path, buf, len, o, out);
	free(buf);
	return rc;
}

int ema_record_read_buffer(const char *buf, size_t len, const char *name,
			   const ema_record_opts *o, ema_record **out)
{
	size_t max;
	const char *z;
	char *copy;
	int rc;

	*out = NULL;
	if (!o)
		o = &default_opts;
	if (!name)
		name = "(buffer)";
	max = o->max_bytes ? o->max_bytes : EMA_RECORD_MAX_BYTES;
	if (len > max)
		return EMA_ERROR(EMA_EINPUT, "%s is larger than the input limit "
				 "of %zu bytes (raise it with --max-input-mb)",
				 name, max);
	z = len ? memchr(buf, '\0', len) : NULL;
	if (z)
		return nul_error(name, buf, (size_t)(z - buf));
	copy = malloc(len + 1);
	if (!copy)
		return EMA_ERROR(EMA_ENOMEM, "no memory for %s", name);
	if (len)
		memcpy(copy, buf, len);
	copy[len] = '\0';
	rc = parse(name, copy, len, o, out);
	free(copy);
	return rc;
}
