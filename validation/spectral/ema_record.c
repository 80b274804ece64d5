/* ema_record.c - CSV records (time records and amplitude spectra): reading
 * a file or a buffer (input limit, NUL bytes), lines, comments and
 * metadata, BOM, header or none, the abscissa column (time or frequency),
 * and the assembly of the record from its rows; the public functions of
 * ema_record.h.  The header row, the channel selection and the data rows
 * are parsed in ema_record_rows.c, the abscissa checked (the uniform time
 * grid, the frequency spacing) in ema_record_grid.c; what they share is in
 * ema_record_priv.h.  Format and error contract: ema_record.h.
 *
 * The input is held as one NUL-terminated buffer and parsed in place: each
 * field is scanned with strtod after skipping blanks by hand (strtod itself
 * would skip a newline and read the next row's number for an empty last
 * field).
 */
#include "ema_record_priv.h"
#include "ema_error.h"
#include "ema_file.h"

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

char *ema_rec_dupn(const char *s, size_t n)
{
	char *d = malloc(n + 1);

	if (d) {
		memcpy(d, s, n);
		d[n] = '\0';
	}
	return d;
}

int ema_rec_is_blank(char c) { return c == ' ' || c == '\t'; }

/* End of the line starting at p (at '\n' or the NUL), and the content end
 * without a trailing '\r'. */
const char *ema_rec_line_end(const char *p, const char **content_end)
{
	const char *e = strchr(p, '\n');

	if (!e)
		e = p + strlen(p);
	*content_end = (e > p && e[-1] == '\r') ? e - 1 : e;
	return e;
}

/* 1 for a line to skip: blank, or a '#' comment. */
int ema_rec_line_is_skipped(const char *p, const char *e)
{
	for (; p < e; p++)
		if (!ema_rec_is_blank(*p))
			return *p == '#';
	return 1;
}

/* A "# key: value" comment into the record's metadata (other comments are
 * ignored). */
static int add_meta(ema_record *r, const char *p, const char *e)
{
	const char *k, *ke, *v, *ve, *colon;
	char **nk, **nv;

	while (p < e && (ema_rec_is_blank(*p) || *p == '#'))
		p++;
	colon = memchr(p, ':', (size_t)(e - p));
	if (!colon)
		return EMA_OK;
	k = p;
	ke = colon;
	while (ke > k && ema_rec_is_blank(ke[-1]))
		ke--;
	v = colon + 1;
	ve = e;
	while (v < ve && ema_rec_is_blank(*v))
		v++;
	while (ve > v && ema_rec_is_blank(ve[-1]))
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
	r->meta_key[r->nmeta] = ema_rec_dupn(k, (size_t)(ke - k));
	r->meta_val[r->nmeta] = ema_rec_dupn(v, (size_t)(ve - v));
	if (!r->meta_key[r->nmeta] || !r->meta_val[r->nmeta]) {
		free(r->meta_key[r->nmeta]);
		free(r->meta_val[r->nmeta]);
		return EMA_ERROR(EMA_ENOMEM, "no memory");
	}
	r->nmeta++;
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
	r->path = ema_rec_dupn(path, strlen(path));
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
		e = ema_rec_line_end(p, &ce);
		lineno++;
		if (!ema_rec_line_is_skipped(p, ce))
			break;
		rc = add_meta(r, p, ce);
		if (rc)
			goto fail;
		p = *e ? e + 1 : e;
	}
	hline = lineno;
	hdrless = ema_rec_row_is_numeric(p, ce);
	r->headerless = hdrless;
	rc = ema_rec_parse_header(path, hline, p, ce, hdrless, &h);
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
				       ema_rec_column_list(&h, cols,
							   sizeof cols));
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
	rc = ema_rec_select_columns(path, &h, o->channels, tcol, map, r);
	if (rc)
		goto fail;
	if (!spec && tcol < 0 && !(o->rate > 0)) {
		char cols[512];
		rc = EMA_ERROR(EMA_EINPUT,
			       "%s has no time column ('t' or 'time'; columns "
			       "found: %s); state the sample rate", path,
			       ema_rec_column_list(&h, cols, sizeof cols));
		goto fail;
	}
	if (tcol >= 0) {
		r->xname = ema_rec_dupn(h.name[tcol], strlen(h.name[tcol]));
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
	rc = ema_rec_parse_rows(path, p, &h, map, cap, max_abs, r, tv, lines,
				lineno, &xi,
				hdrless && !spec && map[0] == 0 ? &q0 : NULL);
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
		rc = ema_rec_check_freq(path, tv, r->n, &xi, r);
		if (rc)
			goto fail;
		r->x = tv;
		tv = NULL;
	} else if (tcol >= 0) {
		double allow;
		rc = ema_rec_check_time(path, tv, lines, r->n, tol, r->xname,
					&xi, r);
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
	ema_rec_header_free(&h);
	free(map);
	free(tv);
	free(lines);
	*out = r;
	return EMA_OK;
fail:
	ema_rec_header_free(&h);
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
	rc = ema_file_read(path, o->max_bytes ? o->max_bytes : EMA_RECORD_MAX_BYTES,
			   "CSV", "raise it with --max-input-mb", &buf, &len);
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
		return ema_file_nul_error(name, buf, (size_t)(z - buf), "CSV");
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
