/* ema_doc.c - Markdown and HTML rendering of a report document.
 *
 * Tables are checked for shape as they are built: a row holds exactly
 * ncol cells and is closed by ema_table_end_row(); a table with a row of
 * another width, a row left open or no header is refused by both writers
 * (issue 11: a 13-column table given 11-cell rows rendered every value
 * under the wrong heading).  Rendering is row by row, never by wrapping a
 * flat list of cells. */
#include "ema_doc.h"
#include "ema_error.h"
#include "ema_io.h"

#include <ctype.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum block_kind { B_H2, B_H3, B_P, B_LI, B_FIG, B_TABLE, B_LINK };

struct ema_table {
	ema_doc *doc;
	int ncol;
	size_t ncell, cap;
	size_t row_start;	/* first cell of the open row */
	size_t nrow;		/* closed rows, the header included */
	char **cell;
	char *caption, *note;
	char shape[256];	/* first shape error, "" if none */
};

typedef struct block {
	enum block_kind kind;
	char *text, *src;
	ema_table *table;
} block;

struct ema_doc {
	char *title;
	block *b;
	size_t n, cap;
	int failed;
};

static char *vfmt(const char *fmt, va_list ap)
{
	va_list aq;
	int n;
	char *s;

	va_copy(aq, ap);
	n = vsnprintf(NULL, 0, fmt, aq);
	va_end(aq);
	if (n < 0 || !(s = malloc((size_t)n + 1)))
		return NULL;
	vsnprintf(s, (size_t)n + 1, fmt, ap);
	return s;
}

ema_doc *ema_doc_new(const char *title)
{
	ema_doc *d = calloc(1, sizeof *d);

	if (d && !(d->title = strdup(title))) {
		free(d);
		return NULL;
	}
	return d;
}

static void table_free(ema_table *t)
{
	if (!t)
		return;
	for (size_t i = 0; i < t->ncell; i++)
		free(t->cell[i]);
	free(t->cell);
	free(t->caption);
	free(t->note);
	free(t);
}

void ema_doc_free(ema_doc *d)
{
	if (!d)
		return;
	for (size_t i = 0; i < d->n; i++) {
		free(d->b[i].text);
		free(d->b[i].src);
		table_free(d->b[i].table);
	}
	free(d->b);
	free(d->title);
	free(d);
}

static block *push(ema_doc *d, enum block_kind k)
{
	if (d->n == d->cap) {
		size_t cap = d->cap ? 2 * d->cap : 64;
		block *nb = realloc(d->b, cap * sizeof *nb);
		if (!nb) {
			d->failed = 1;
			return NULL;
		}
		d->b = nb;
		d->cap = cap;
	}
	memset(&d->b[d->n], 0, sizeof d->b[0]);
	d->b[d->n].kind = k;
	return &d->b[d->n++];
}

static void add_text(ema_doc *d, enum block_kind k, const char *fmt, va_list ap)
{
	block *b = push(d, k);

	if (b && !(b->text = vfmt(fmt, ap)))
		d->failed = 1;
}

#define TEXT_BLOCK(fn, kind) \
void fn(ema_doc *d, const char *fmt, ...) \
{ \
	va_list ap; \
	va_start(ap, fmt); \
	add_text(d, kind, fmt, ap); \
	va_end(ap); \
}
TEXT_BLOCK(ema_doc_h2, B_H2)
TEXT_BLOCK(ema_doc_h3, B_H3)
TEXT_BLOCK(ema_doc_p, B_P)
TEXT_BLOCK(ema_doc_li, B_LI)

void ema_doc_figure(ema_doc *d, const char *src, const char *caption)
{
	block *b = push(d, B_FIG);

	if (b && (!(b->src = strdup(src)) || !(b->text = strdup(caption))))
		d->failed = 1;
}

ema_table *ema_doc_table(ema_doc *d, int ncol, const char *caption)
{
	block *b = push(d, B_TABLE);
	ema_table *t;

	if (!b || !(t = calloc(1, sizeof *t))) {
		d->failed = 1;
		return NULL;
	}
	t->doc = d;
	t->ncol = ncol;
	b->table = t;
	if (!(t->caption = strdup(caption)))
		d->failed = 1;
	if (ncol < 1)
		snprintf(t->shape, sizeof t->shape, "%d columns (at least 1 needed)", ncol);
	return t;
}

static void shape_error(ema_table *t, const char *fmt, ...)
	__attribute__((format(printf, 2, 3)));
static void shape_error(ema_table *t, const char *fmt, ...)
{
	va_list ap;

	if (t->shape[0])
		return;		/* keep the first */
	va_start(ap, fmt);
	vsnprintf(t->shape, sizeof t->shape, fmt, ap);
	va_end(ap);
}

void ema_table_cell(ema_table *t, const char *fmt, ...)
{
	va_list ap;
	char *s;

	if (!t)
		return;
	if (t->ncell - t->row_start == (size_t)t->ncol)
		shape_error(t, "row %zu has more than %d cells (ema_table_end_row missing?)",
			    t->nrow + 1, t->ncol);
	if (t->ncell == t->cap) {
		size_t cap = t->cap ? 2 * t->cap : 64;
		char **nc = realloc(t->cell, cap * sizeof *nc);
		if (!nc) {
			t->doc->failed = 1;
			return;
		}
		t->cell = nc;
		t->cap = cap;
	}
	va_start(ap, fmt);
	s = vfmt(fmt, ap);
	va_end(ap);
	if (s)
		t->cell[t->ncell++] = s;
	else
		t->doc->failed = 1;
}

void ema_table_end_row(ema_table *t)
{
	size_t n;

	if (!t)
		return;
	n = t->ncell - t->row_start;
	if (n != (size_t)t->ncol)
		shape_error(t, "row %zu has %zu cells, the table has %d columns%s",
			    t->nrow + 1, n, t->ncol, t->nrow == 0 ? " (header row)" : "");
	t->nrow++;
	t->row_start = t->ncell;
}

int ema_table_check(const ema_table *t)
{
	const char *cap = t->caption ? t->caption : "";

	if (t->shape[0])
		return EMA_ERROR(EMA_EINPUT, "table \"%s\": %s", cap, t->shape);
	if (t->ncell != t->row_start)
		return EMA_ERROR(EMA_EINPUT, "table \"%s\": row %zu has %zu cells and was "
				 "not closed by ema_table_end_row", cap, t->nrow + 1,
				 t->ncell - t->row_start);
	if (t->nrow == 0)
		return EMA_ERROR(EMA_EINPUT, "table \"%s\": no header row", cap);
	if (t->ncell != t->nrow * (size_t)t->ncol)
		return EMA_ERROR(EMA_EINPUT, "table \"%s\": %zu cells in %zu rows of %d",
				 cap, t->ncell, t->nrow, t->ncol);
	return EMA_OK;
}

/* First shape error of any table of d (message recorded), or EMA_OK. */
static int check_tables(const ema_doc *d)
{
	for (size_t i = 0; i < d->n; i++) {
		int rc;
		if (d->b[i].kind == B_TABLE && (rc = ema_table_check(d->b[i].table)))
			return rc;
	}
	return EMA_OK;
}

void ema_table_note(ema_table *t, const char *fmt, ...)
{
	va_list ap;

	if (!t)
		return;
	va_start(ap, fmt);
	free(t->note);
	t->note = vfmt(fmt, ap);
	va_end(ap);
}

void ema_doc_link(ema_doc *d, const char *href, const char *fmt, ...)
{
	block *b = push(d, B_LINK);
	va_list ap;

	if (!b)
		return;
	va_start(ap, fmt);
	b->text = vfmt(fmt, ap);
	va_end(ap);
	if (!b->text || !(b->src = strdup(href)))
		d->failed = 1;
}

int ema_doc_failed(const ema_doc *d)
{
	return d->failed;
}

/* ---- Markdown ---------------------------------------------------------- */

static void md_cell(FILE *f, const char *s)
{
	for (; *s; s++) {
		if (*s == '|')
			fputs("\\|", f);
		else if (*s == '\n')
			fputc(' ', f);
		else
			fputc(*s, f);
	}
}

static void md_table(FILE *f, const ema_table *t)
{
	if (t->caption && *t->caption)
		fprintf(f, "**%s**\n\n", t->caption);
	for (size_t r = 0; r < t->nrow; r++) {
		for (int c = 0; c < t->ncol; c++) {
			fputs(c == 0 ? "| " : " | ", f);
			md_cell(f, t->cell[r * (size_t)t->ncol + (size_t)c]);
		}
		fputs(" |\n", f);
		if (r == 0) {
			for (int k = 0; k < t->ncol; k++)
				fputs("|---", f);
			fputs("|\n", f);
		}
	}
	if (t->note)
		fprintf(f, "\n%s\n", t->note);
	fputc('\n', f);
}

int ema_doc_write_md(const ema_doc *d, const char *path)
{
	ema_out o;
	int rc = check_tables(d);

	if (rc || (rc = ema_out_open(&o, path)))
		return rc;
	fprintf(o.f, "# %s\n\n", d->title);
	for (size_t i = 0; i < d->n; i++) {
		const block *b = &d->b[i];
		switch (b->kind) {
		case B_H2: fprintf(o.f, "## %s\n\n", b->text); break;
		case B_H3: fprintf(o.f, "### %s\n\n", b->text); break;
		case B_P: fprintf(o.f, "%s\n\n", b->text); break;
		case B_LI:
			fprintf(o.f, "- %s\n", b->text);
			if (i + 1 == d->n || d->b[i + 1].kind != B_LI)
				fputc('\n', o.f);
			break;
		case B_FIG: fprintf(o.f, "![%s](%s)\n\n*%s*\n\n", b->text, b->src, b->text); break;
		case B_TABLE: md_table(o.f, b->table); break;
		case B_LINK: fprintf(o.f, "[%s](%s)\n\n", b->text, b->src); break;
		}
	}
	if (d->failed) {
		ema_out_abort(&o);
		return EMA_ERROR(EMA_ENOMEM, "out of memory while building %s", path);
	}
	return ema_out_commit(&o);
}

/* ---- HTML -------------------------------------------------------------- */

/* The length of the number starting at s ([-+]d[.d][e[-+]d]), or 0. */
static size_t number_len(const char *s)
{
	size_t i = 0;
	if (s[i] == '-' || s[i] == '+')
		i++;
	if (!isdigit((unsigned char)s[i]))
		return 0;
	while (isdigit((unsigned char)s[i]))
		i++;
	if (s[i] == '.' && isdigit((unsigned char)s[i + 1]))
		for (i++; isdigit((unsigned char)s[i]); i++)
			;
	if ((s[i] == 'e' || s[i] == 'E') &&
	    (isdigit((unsigned char)s[i + 1]) ||
	     ((s[i + 1] == '-' || s[i + 1] == '+') && isdigit((unsigned char)s[i + 2])))) {
		i += 2;
		while (isdigit((unsigned char)s[i]))
			i++;
	}
	return i;
}

/* Escape text; `...` becomes <code>...</code>, **...** <strong>...</strong>;
 * a number with an exponent or of six characters or more is one
 * unbreakable token (a line never breaks inside "6.09e-21", issue 24). */
static void html_text(FILE *f, const char *s)
{
	int code = 0, strong = 0;
	const char *start = s;

	for (; *s; s++) {
		size_t n;
		/* a number: not inside a word ("x2", "P_1" stay as they are) */
		/* (only where a line could break inside it: an exponent, or long
		 * enough for overflow-wrap to split it) */
		if ((s == start || !isalnum((unsigned char)s[-1])) && (n = number_len(s)) > 1 &&
		    (n >= 6 || memchr(s, 'e', n) || memchr(s, 'E', n))) {
			fputs("<span class=\"n\">", f);
			fwrite(s, 1, n, f);
			fputs("</span>", f);
			s += n - 1;
			continue;
		}
		switch (*s) {
		case '&': fputs("&amp;", f); break;
		case '<': fputs("&lt;", f); break;
		case '>': fputs("&gt;", f); break;
		case '"': fputs("&quot;", f); break;
		case '`': fputs(code ? "</code>" : "<code>", f); code = !code; break;
		case '*':
			if (s[1] == '*' && !code && (strong || strchr(s + 2, '*'))) {
				fputs(strong ? "</strong>" : "<strong>", f);
				strong = !strong;
				s++;
				break;
			}
			fputc(*s, f);
			break;
		default: fputc(*s, f);
		}
	}
	if (code)
		fputs("</code>", f);
	if (strong)
		fputs("</strong>", f);
}

static void html_table(FILE *f, const ema_table *t)
{
	/* the wrapper scrolls a table wider than the page (screen only) */
	/* ten columns or more: a smaller print font (numbers do not break) */
	fputs(t->ncol >= 10 ? "<div class=\"table-wrap\">\n<table class=\"wide\">\n"
			    : "<div class=\"table-wrap\">\n<table>\n", f);
	if (t->caption && *t->caption) {
		fputs("<caption>", f);
		html_text(f, t->caption);
		fputs("</caption>\n", f);
	}
	for (size_t r = 0; r < t->nrow; r++) {
		if (r == 0)
			fputs("<thead>\n", f);
		else if (r == 1)
			fputs("<tbody>\n", f);
		fputs("<tr>", f);
		for (int c = 0; c < t->ncol; c++) {
			fputs(r == 0 ? "<th>" : "<td>", f);
			html_text(f, t->cell[r * (size_t)t->ncol + (size_t)c]);
			fputs(r == 0 ? "</th>" : "</td>", f);
		}
		fputs("</tr>\n", f);
		if (r == 0)
			fputs("</thead>\n", f);
	}
	if (t->nrow > 1)
		fputs("</tbody>\n", f);
	fputs("</table>\n</div>\n", f);
	if (t->note) {
		fputs("<p class=\"note\">", f);
		html_text(f, t->note);
		fputs("</p>\n", f);
	}
}

static const char css[] =
	"body{font-family:sans-serif;max-width:72em;margin:2em auto;padding:0 1em;"
	"line-height:1.4;color:#222}"
	"table{border-collapse:collapse;margin:1em 0;font-size:90%}"
	"th,td{border:1px solid #bbb;padding:0.2em 0.5em;text-align:right}"
	"th{background:#eee}td:first-child,th:first-child{text-align:left}"
	"caption{font-weight:bold;text-align:left;padding:0.3em 0}"
	"figure{margin:1.5em 0}img{max-width:100%;height:auto}"
	"figcaption{font-style:italic}.note{font-size:85%;color:#555}"
	"code{background:#f4f4f4;padding:0 0.2em}.n{white-space:nowrap}"
	".table-wrap{overflow-x:auto;max-width:100%}"
	"p,li,figcaption{overflow-wrap:anywhere}"
	/* print: no row split across pages, the header repeated, figures
	 * scaled to the page and kept whole, wide tables shrunk to fit */
	"@page{size:A4;margin:14mm}"
	"@media print{body{max-width:none;margin:0;padding:0;font-size:10pt}"
	".table-wrap{overflow:visible}table{font-size:6.5pt;width:100%}table.wide{font-size:5.5pt}"
	"th,td{padding:0.1em 0.2em}th{overflow-wrap:anywhere}"
	"thead{display:table-header-group}tr,th,td{break-inside:avoid;page-break-inside:avoid}"
	"figure{break-inside:avoid;page-break-inside:avoid}"
	"img{max-width:100%;max-height:240mm;height:auto}"
	"h2,h3{break-after:avoid;page-break-after:avoid}"
	"caption{break-after:avoid}a{color:inherit}}";

int ema_doc_write_html(const ema_doc *d, const char *path)
{
	ema_out o;
	int rc = check_tables(d);
	FILE *f;

	if (rc || (rc = ema_out_open(&o, path)))
		return rc;
	f = o.f;
	fputs("<!DOCTYPE html>\n<html xmlns=\"http://www.w3.org/1999/xhtml\" lang=\"en\">\n"
	      "<head>\n<meta charset=\"utf-8\" />\n<title>", f);
	html_text(f, d->title);
	fprintf(f, "</title>\n<style>%s</style>\n</head>\n<body>\n<h1>", css);
	html_text(f, d->title);
	fputs("</h1>\n", f);
	for (size_t i = 0; i < d->n; i++) {
		const block *b = &d->b[i];
		switch (b->kind) {
		case B_H2: case B_H3:
			fputs(b->kind == B_H2 ? "<h2>" : "<h3>", f);
			html_text(f, b->text);
			fputs(b->kind == B_H2 ? "</h2>\n" : "</h3>\n", f);
			break;
		case B_P:
			fputs("<p>", f);
			html_text(f, b->text);
			fputs("</p>\n", f);
			break;
		case B_LI:
			if (i == 0 || d->b[i - 1].kind != B_LI)
				fputs("<ul>\n", f);
			fputs("<li>", f);
			html_text(f, b->text);
			fputs("</li>\n", f);
			if (i + 1 == d->n || d->b[i + 1].kind != B_LI)
				fputs("</ul>\n", f);
			break;
		case B_FIG:
			fputs("<figure><img src=\"", f);
			html_text(f, b->src);
			fputs("\" alt=\"", f);
			html_text(f, b->text);
			fputs("\" /><figcaption>", f);
			html_text(f, b->text);
			fputs("</figcaption></figure>\n", f);
			break;
		case B_TABLE:
			html_table(f, b->table);
			break;
		case B_LINK:
			fputs("<p><a href=\"", f);
			html_text(f, b->src);
			fputs("\">", f);
			html_text(f, b->text);
			fputs("</a></p>\n", f);
			break;
		}
	}
	fputs("</body>\n</html>\n", f);
	if (d->failed) {
		ema_out_abort(&o);
		return EMA_ERROR(EMA_ENOMEM, "out of memory while building %s", path);
	}
	return ema_out_commit(&o);
}
