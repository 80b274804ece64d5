/* ema_record_priv.h - what the three files of the CSV record reader share
 * (validation/spectral/: ema_record.c the reading, the lines and the
 * assembly, ema_record_rows.c the header row, the channel selection and the
 * data rows, ema_record_grid.c the checks of the time and frequency
 * columns): the header and abscissa-column types and the functions one
 * file calls in another.  Not installed; not part of the library's
 * interface.
 */
#ifndef EMA_RECORD_PRIV_H
#define EMA_RECORD_PRIV_H

#include "ema_record.h"

#include <stddef.h>

typedef struct header {
	size_t ncol;
	char **name;
} header;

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

/* ---- ema_record.c: text helpers ---------------------------------------- */

/* A NUL-terminated copy of the n bytes at s (NULL when out of memory). */
char *ema_rec_dupn(const char *s, size_t n);
/* 1 for a space or a tab. */
int ema_rec_is_blank(char c);
/* End of the line starting at p (at '\n' or the NUL), and the content end
 * without a trailing '\r'. */
const char *ema_rec_line_end(const char *p, const char **content_end);
/* 1 for a line to skip: blank, or a '#' comment. */
int ema_rec_line_is_skipped(const char *p, const char *e);

/* ---- ema_record_rows.c: the table -------------------------------------- */

/* Frees the names of h (not h itself). */
void ema_rec_header_free(header *h);
/* 1 when every comma-separated field of [p, e) is a number. */
int ema_rec_row_is_numeric(const char *p, const char *e);
/* The column names of the header line [p, e) (line lineno of path) into h,
 * or col1 .. colN when headerless. */
int ema_rec_parse_header(const char *path, size_t lineno, const char *p,
			 const char *e, int headerless, header *h);
/* Column list of h for messages, into buf. */
const char *ema_rec_column_list(const header *h, char *buf, size_t n);
/* map[col] = channel index, -1 skipped, -2 abscissa.  Fills r->names. */
int ema_rec_select_columns(const char *path, const header *h,
			   const char *list, int tcol, int *map,
			   ema_record *r);
/* The data rows from p on (at most cap) into r->data, the abscissa into
 * tcolv and the line numbers into lines; xi (and q0, the first column of a
 * headerless file, when not NULL) collect the printed units. */
int ema_rec_parse_rows(const char *path, const char *p, const header *h,
		       const int *map, size_t cap, double max_abs,
		       ema_record *r, double *tcolv, size_t *lines,
		       size_t lineno, xinfo *xi, xinfo *q0);

/* ---- ema_record_grid.c: the abscissa ----------------------------------- */

/* Rate from the time column and the uniform-grid check (ema_record.h). */
int ema_rec_check_time(const char *path, const double *t,
		       const size_t *lines, size_t n, double tol,
		       const char *tname, const xinfo *xi, ema_record *r);
/* Frequency column checks: spacing statistics (ema_record.h). */
int ema_rec_check_freq(const char *path, const double *f, size_t n,
		       const xinfo *xi, ema_record *r);

#endif
