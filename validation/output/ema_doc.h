/* ema_doc.h - a small document model rendered both as Markdown and as
 * self-contained, well-formed HTML (XHTML polyglot: every element closed,
 * text escaped), for the reports.
 *
 * A document is a list of blocks: headings, paragraphs, bullet items
 * (consecutive items form one list), tables and figures.  Text is given
 * as plain text and escaped for each output; `code` spans in backquotes
 * are rendered as <code> in HTML.
 *
 * Ownership: ema_doc_new() allocates, ema_doc_free() (NULL accepted)
 * releases the document and every table in it.
 */
#ifndef EMA_DOC_H
#define EMA_DOC_H

#include <stddef.h>

typedef struct ema_doc ema_doc;
typedef struct ema_table ema_table;

ema_doc *ema_doc_new(const char *title);
void ema_doc_free(ema_doc *d);

void ema_doc_h2(ema_doc *d, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
void ema_doc_h3(ema_doc *d, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
void ema_doc_p(ema_doc *d, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
void ema_doc_li(ema_doc *d, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* An image (relative path) with a caption. */
void ema_doc_figure(ema_doc *d, const char *src, const char *caption);

/* A paragraph that is one link (href relative or absolute). */
void ema_doc_link(ema_doc *d, const char *href, const char *fmt, ...)
	__attribute__((format(printf, 3, 4)));

/* A table of ncol columns; the first row is the header.  Every row is
 * ncol calls of ema_table_cell() followed by ema_table_end_row(). */
ema_table *ema_doc_table(ema_doc *d, int ncol, const char *caption);
/* Append one cell to the open row. */
void ema_table_cell(ema_table *t, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* Close the open row; a row of other than ncol cells marks the table
 * misshapen, and both writers then refuse the document. */
void ema_table_end_row(ema_table *t);
/* EMA_OK, or EMA_EINPUT naming the table's caption, the row and its width
 * when a row is not ncol cells wide, a row is left open or there is no
 * header row. */
int ema_table_check(const ema_table *t);
/* A note printed under the table. */
void ema_table_note(ema_table *t, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* 1 when an allocation failed at some point (the document is incomplete). */
int ema_doc_failed(const ema_doc *d);

/* Write the document atomically; EMA_EINPUT (nothing written) when a
 * table is misshapen (ema_table_check). */
int ema_doc_write_md(const ema_doc *d, const char *path);
int ema_doc_write_html(const ema_doc *d, const char *path);

#endif
