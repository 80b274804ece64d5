/* ema_record_rows.c - the table of a CSV record (see ema_record.h): the
 * header row (or the col1 .. colN names of a headerless file), the
 * selection of channel columns, and the data rows, each field scanned with
 * strtod after skipping blanks by hand (strtod itself would skip a newline
 * and read the next row's number for an empty last field), checked
 * (empty, not a number, not finite, ragged row, beyond --max-abs, a
 * negative amplitude or frequency, an abscissa that does not increase) and
 * stored channel-major; the printed unit of the abscissa column is counted
 * on the way for the grid checks of ema_record_grid.c.  Called by parse()
 * in ema_record.c; shared declarations in ema_record_priv.h.
 */
#include "ema_record_priv.h"
#include "ema_error.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void ema_rec_header_free(header *h)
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
int ema_rec_row_is_numeric(const char *p, const char *e)
{
	for (;;) {
		const char *q = p;
		char *end;
		while (q < e && *q != ',')
			q++;
		while (p < q && ema_rec_is_blank(*p))
			p++;
		if (p == q)
			return 0;
		strtod(p, &end);
		if (end == p || end > q)
			return 0;
		while (end < q && ema_rec_is_blank(*end))
			end++;
		if (end != q)
			return 0;
		if (q >= e)
			return 1;
		p = q + 1;
	}
}

int ema_rec_parse_header(const char *path, size_t lineno, const char *p,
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
		while (a < b && ema_rec_is_blank(*a))
			a++;
		while (b > a && ema_rec_is_blank(b[-1]))
			b--;
		if (b - a >= 2 && *a == '"' && b[-1] == '"') {
			a++;
			b--;
		}
		if (headerless) {
			char nm[32];
			snprintf(nm, sizeof nm, "col%zu", h->ncol + 1);
			rc = header_add(h, &cap, ema_rec_dupn(nm, strlen(nm)));
		} else if (a == b) {
			return EMA_ERROR(EMA_EINPUT,
					 "%s:%zu: column %zu of the header has no "
					 "name", path, lineno, h->ncol + 1);
		} else {
			rc = header_add(h, &cap,
					ema_rec_dupn(a, (size_t)(b - a)));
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
const char *ema_rec_column_list(const header *h, char *buf, size_t n)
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
int ema_rec_select_columns(const char *path, const header *h,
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
			r->names[cnt] = ema_rec_dupn(h->name[i],
						     strlen(h->name[i]));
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
		while (a < b && ema_rec_is_blank(*a))
			a++;
		while (b > a && ema_rec_is_blank(b[-1]))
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
					 ema_rec_column_list(h, cols,
							     sizeof cols));
		if (found == tcol)
			return EMA_ERROR(EMA_EINPUT,
					 "%s: '%.*s' is the %s column, not a "
					 "channel", path, (int)(b - a), a, what);
		if (map[found] >= 0)
			return EMA_ERROR(EMA_ECONFIG,
					 "channel '%.*s' is listed twice",
					 (int)(b - a), a);
		r->names[cnt] = ema_rec_dupn(a, (size_t)(b - a));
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

int ema_rec_parse_rows(const char *path, const char *p, const header *h,
		       const int *map, size_t cap, double max_abs,
		       ema_record *r, double *tcolv, size_t *lines,
		       size_t lineno, xinfo *xi, xinfo *q0)
{
	size_t n = 0, ncol = h->ncol;
	int spec = r->kind == EMA_RECORD_SPECTRUM;

	memset(xi, 0, sizeof *xi);
	xi->f32 = 1;
	while (*p) {
		const char *ce, *e = ema_rec_line_end(p, &ce), *q = p;
		size_t col;

		lineno++;
		if (ema_rec_line_is_skipped(p, ce)) {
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
			while (q < ce && ema_rec_is_blank(*q))
				q++;
			fs = q;
			if (q >= ce || *q == ',')
				return EMA_ERROR(EMA_EINPUT,
						 "%s:%zu: column %zu ('%s') is "
						 "empty", path, lineno, col + 1,
						 h->name[col]);
			v = strtod(q, &end);
			q = end;
			while (q < ce && ema_rec_is_blank(*q))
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

