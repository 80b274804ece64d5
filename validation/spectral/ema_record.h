/* ema_record.h - measured acceleration records from CSV files.
 *
 * Format: a header row of comma-separated column names (surrounding
 * spaces and double quotes are stripped), then one row per sample with the
 * same number of comma-separated decimal numbers (strtod syntax; NaN and
 * infinities are rejected).  Lines may end in LF or CRLF; empty lines are
 * skipped.  A column named "t" or "time" (case-insensitive) is the time in
 * seconds; every other column is a channel.
 *
 * Sample rate.  With a time column the rate is (n - 1) / (t_{n-1} - t_0)
 * and every t_i must be strictly increasing and lie within
 * spacing_tol / rate of t_0 + i / rate (default spacing_tol 1e-6: the CWRU
 * files' t = n / f_s written in full precision deviate by ~1e-11 of a
 * sample interval).  Without one, the rate must be stated.  With both, they
 * must agree to spacing_tol (relative), so a mis-stated rate is caught.
 *
 * The whole file is read into memory once and parsed in place with strtod
 * (the 244 000-row CWRU file in well under a second).
 *
 * Every malformed input is EMA_EINPUT with the file name, the line number
 * (1 = the header) and, for a bad field, the column number (1-based) and
 * name: non-numbers, ragged rows, non-increasing or non-uniform time, empty
 * files, a header without data, unknown channel names.  A file that cannot
 * be opened or read is EMA_EIO.
 *
 * Ownership: ema_record_read() allocates the record, ema_record_free()
 * frees it and everything it points to (NULL accepted).
 */
#ifndef EMA_RECORD_H
#define EMA_RECORD_H

#include <stddef.h>

typedef struct ema_record_opts {
	double rate;		/* > 0: stated sample rate (Hz); 0: from time */
	const char *channels;	/* comma-separated channel names; NULL or "" =
				 * every non-time column, in file order */
	double spacing_tol;	/* 0 = 1e-6 (fraction of a sample interval) */
} ema_record_opts;

typedef struct ema_record {
	char *path;		/* as given */
	size_t n;		/* samples */
	size_t nchan;		/* selected channels */
	double rate;		/* Hz */
	double t0;		/* time of the first sample (0 without a time
				 * column) */
	int has_time;		/* 1 when the file had a time column */
	char **names;		/* nchan channel names */
	double *data;		/* channel-major: channel c at data + c n */
} ema_record;

/* Read path with options o (NULL = defaults).  Returns 0 and *r, or
 * EMA_EIO / EMA_EINPUT / EMA_ECONFIG / EMA_ENOMEM with *r = NULL. */
int ema_record_read(const char *path, const ema_record_opts *o,
		    ema_record **r);
void ema_record_free(ema_record *r);

/* Samples of channel c (c < r->nchan). */
const double *ema_record_channel(const ema_record *r, size_t c);
/* Index of the channel called name, or -1. */
int ema_record_find(const ema_record *r, const char *name);

#endif
