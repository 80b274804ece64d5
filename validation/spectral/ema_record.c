/* ema_record.c - CSV acceleration records: header row, optional time
 * column, uniform-rate check, channel selection.  Format and error
 * contract: ema_record.h.
 *
 * The file is slurped and parsed in place: each field is scanned with
 * strtod after skipping blanks by hand (strtod itself would skip a newline
 * and read the next row's number for an empty last field).
 */
#include "ema_record.h"
#include "ema_error.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#define DEFAULT_SPACING_TOL 1e-6

void ema_record_free(ema_record *r)
{
	size_t c;

	if (!r)
		return;
	if (r->names)
		for (c = 0; c < r->nchan; c++)
			free(r->names[c]);
	free(r->names);
	free(r->data);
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

static char *dupn(const char *s, size_t n)
{
	char *d = malloc(n + 1);

	if (d) {
		memcpy(d, s, n);
		d[n] = '\0';
	}
	return d;
}

/* Whole file, NUL-terminated; *len its size. */
static int slurp(const char *path, char **buf, size_t *len)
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
		n += got;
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

static int line_is_empty(const char *p, const char *e)
{
	for (; p < e; p++)
		if (!is_blank(*p))
			return 0;
	return 1;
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

static int parse_header(const char *path, const char *p, const char *e,
			header *h)
{
	size_t cap = 8;

	h->ncol = 0;
	h->name = malloc(cap * sizeof *h->name);
	if (!h->name)
		return EMA_ERROR(EMA_ENOMEM, "no memory for %s's header", path);
	for (;;) {
		const char *q = p, *a, *b;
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
		if (a == b)
			return EMA_ERROR(EMA_EINPUT,
					 "%s:1: column %zu of the header has no "
					 "name", path, h->ncol + 1);
		if (h->ncol == cap) {
			char **nn = realloc(h->name, 2 * cap * sizeof *nn);
			if (!nn)
				return EMA_ERROR(EMA_ENOMEM, "no memory");
			h->name = nn;
			cap *= 2;
		}
		h->name[h->ncol] = dupn(a, (size_t)(b - a));
		if (!h->name[h->ncol])
			return EMA_ERROR(EMA_ENOMEM, "no memory");
		h->ncol++;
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

/* map[col] = channel index, -1 skipped, -2 time.  Fills r->names. */
static int select_columns(const char *path, const header *h,
			  const char *list, int tcol, int *map,
			  ema_record *r)
{
	char cols[1024];
	size_t i, cnt = 0;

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
					 "%s:1: no channel columns (only a time "
					 "column)", path);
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
					 "%s: '%.*s' is the time column, not a "
					 "channel", path, (int)(b - a), a);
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

static int parse_rows(const char *path, const char *p, const header *h,
		      const int *map, size_t cap, ema_record *r,
		      double *tcolv, size_t *lines, size_t lineno)
{
	size_t n = 0, ncol = h->ncol;

	while (*p) {
		const char *ce, *e = line_end(p, &ce), *q = p;
		size_t col;

		lineno++;
		if (line_is_empty(p, ce)) {
			p = *e ? e + 1 : e;
			continue;
		}
		if (n == cap)	/* cannot happen: cap counts the lines */
			return EMA_ERROR(EMA_EINPUT, "%s: too many rows", path);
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
			if (map[col] >= 0)
				r->data[(size_t)map[col] * cap + n] = v;
			else if (map[col] == -2) {
				if (n > 0 && !(v > tcolv[n - 1]))
					return EMA_ERROR(EMA_EINPUT,
							 "%s:%zu: column %zu ('%s'): "
							 "time %.17g s does not "
							 "increase (previous %.17g s)",
							 path, lineno, col + 1,
							 h->name[col], v,
							 tcolv[n - 1]);
				tcolv[n] = v;
			}
		}
		lines[n++] = lineno;
		p = *e ? e + 1 : e;
	}
	r->n = n;
	return EMA_OK;
}

/* Rate from the time column and the uniform-spacing check. */
static int check_time(const char *path, const double *t, const size_t *lines,
		      size_t n, double tol, const char *tname, double *rate)
{
	double dt, span;
	size_t i;

	if (n < 2)
		return EMA_ERROR(EMA_EINPUT,
				 "%s: one sample is not enough to infer a rate "
				 "from '%s'", path, tname);
	span = t[n - 1] - t[0];
	dt = span / (double)(n - 1);
	for (i = 1; i < n; i++) {
		double want = t[0] + (double)i * dt;
		if (fabs(t[i] - want) > tol * dt)
			return EMA_ERROR(EMA_EINPUT,
					 "%s:%zu: time %.17g s is off the uniform "
					 "grid t0 + i/rate (%.17g s, rate %.10g Hz) "
					 "by %.3g sample intervals (tolerance %g)",
					 path, lines[i], t[i], want, 1 / dt,
					 fabs(t[i] - want) / dt, tol);
	}
	*rate = (double)(n - 1) / span;
	return EMA_OK;
}

int ema_record_read(const char *path, const ema_record_opts *o,
		    ema_record **out)
{
	ema_record_opts def = { 0, NULL, 0 };
	char *buf = NULL;
	const char *p, *ce, *e;
	size_t len, cap = 1, c, lineno = 0, *lines = NULL;
	header h = { 0, NULL };
	ema_record *r;
	int *map = NULL, tcol = -1, rc;
	double *tv = NULL, tol;

	*out = NULL;
	if (!o)
		o = &def;
	tol = o->spacing_tol > 0 ? o->spacing_tol : DEFAULT_SPACING_TOL;
	if (o->rate < 0 || !isfinite(o->rate))
		return EMA_ERROR(EMA_ECONFIG, "sample rate %g Hz must be positive",
				 o->rate);
	r = calloc(1, sizeof *r);
	if (!r)
		return EMA_ERROR(EMA_ENOMEM, "no memory");
	r->path = dupn(path, strlen(path));
	if (!r->path) {
		rc = EMA_ERROR(EMA_ENOMEM, "no memory");
		goto fail;
	}
	rc = slurp(path, &buf, &len);
	if (rc)
		goto fail;
	/* the header: first non-empty line */
	p = buf;
	for (;;) {
		if (!*p) {
			rc = EMA_ERROR(EMA_EINPUT,
				       "%s: empty file (no header row)", path);
			goto fail;
		}
		e = line_end(p, &ce);
		lineno++;
		if (!line_is_empty(p, ce))
			break;
		p = *e ? e + 1 : e;
	}
	rc = parse_header(path, p, ce, &h);
	if (rc)
		goto fail;
	p = *e ? e + 1 : e;
	for (c = 0; c < h.ncol; c++)
		if (!strcasecmp(h.name[c], "t") || !strcasecmp(h.name[c], "time")) {
			if (tcol >= 0) {
				rc = EMA_ERROR(EMA_EINPUT,
					       "%s:1: two time columns ('%s' and "
					       "'%s')", path, h.name[tcol],
					       h.name[c]);
				goto fail;
			}
			tcol = (int)c;
		}
	map = malloc(h.ncol * sizeof *map);
	if (!map) {
		rc = EMA_ERROR(EMA_ENOMEM, "no memory");
		goto fail;
	}
	rc = select_columns(path, &h, o->channels, tcol, map, r);
	if (rc)
		goto fail;
	if (tcol < 0 && !(o->rate > 0)) {
		rc = EMA_ERROR(EMA_EINPUT,
			       "%s has no time column ('t' or 'time'); state "
			       "the sample rate", path);
		goto fail;
	}
	for (e = p; *e; e++)	/* rows <= newlines + 1 */
		cap += *e == '\n';
	r->data = malloc(r->nchan * cap * sizeof *r->data);
	lines = malloc(cap * sizeof *lines);
	tv = tcol >= 0 ? malloc(cap * sizeof *tv) : NULL;
	if (!r->data || !lines || (tcol >= 0 && !tv)) {
		rc = EMA_ERROR(EMA_ENOMEM, "no memory for %zu rows of %s", cap,
			       path);
		goto fail;
	}
	rc = parse_rows(path, p, &h, map, cap, r, tv, lines, lineno);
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
	if (tcol >= 0) {
		double rt = 0;
		rc = check_time(path, tv, lines, r->n, tol, h.name[tcol], &rt);
		if (rc)
			goto fail;
		if (o->rate > 0 && fabs(o->rate - rt) > tol * rt) {
			rc = EMA_ERROR(EMA_EINPUT,
				       "%s: stated rate %.10g Hz disagrees with "
				       "the time column '%s' (%.10g Hz)", path,
				       o->rate, h.name[tcol], rt);
			goto fail;
		}
		r->rate = rt;
		r->t0 = tv[0];
		r->has_time = 1;
	} else {
		r->rate = o->rate;
		r->t0 = 0;
	}
	header_free(&h);
	free(map);
	free(tv);
	free(lines);
	free(buf);
	*out = r;
	return EMA_OK;
fail:
	header_free(&h);
	free(map);
	free(tv);
	free(lines);
	free(buf);
	ema_record_free(r);
	return rc;
}
