/* ema_csv.h - the one reader of the comma-separated files emaref reads
 * (samples.csv, the shipped reference CSVs, `emaref compare` candidates):
 * lines split at commas, fields trimmed of blanks and one pair of double
 * quotes, empty lines and '#' comment lines skipped. */
#ifndef EMA_CSV_H
#define EMA_CSV_H

#include <stddef.h>

/* Called for each data line: its 1-based line number and nf fields (the
 * strings live until the next call).  Returns 0 to go on, or an
 * ema_status (recorded with EMA_ERROR) that stops the reading. */
typedef int (*ema_csv_row_fn)(void *ctx, size_t line, int nf, char **f);

/* Call fn for every line of path that is neither empty nor a '#'
 * comment.  The file is read whole first (ema_file_read, at most
 * EMA_FILE_MAX_BYTES).  Returns 0, fn's status, EMA_EIO (cannot open or
 * read, a directory among them, named with the path), EMA_EINPUT (a NUL
 * byte, named with its line; too large) or EMA_ENOMEM. */
int ema_csv_each(const char *path, ema_csv_row_fn fn, void *ctx);

#endif
