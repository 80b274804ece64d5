/* ema_record.h - measured records from CSV files: acceleration time records
 * and amplitude spectra.
 *
 * Format: optional '#' comment lines (anywhere; skipped, and a comment
 * "# key: value" before the header is kept as metadata, see
 * ema_record_meta), a header row of comma-separated column names
 * (surrounding spaces and double quotes are stripped), then one row per
 * sample with the same number of comma-separated decimal numbers (strtod
 * syntax; NaN and infinities are rejected).  Lines may end in LF or CRLF;
 * empty lines are skipped.  A UTF-8 byte-order mark is removed (and noted in
 * r->bom); UTF-16 is refused.  A NUL byte is an error naming its line.
 *
 * No header.  When every field of the first row is a number, the file has
 * no header row: the row is data, the columns are named col1 .. colN and
 * r->headerless is set.  A time record then has no time column, so its rate
 * must be stated; a spectrum's first column is the frequency.
 *
 * Time records (kind EMA_RECORD_TIME).  A column named "t" or "time"
 * (case-insensitive) is the time in seconds; every other column is a
 * channel.  With a time column the stamps must strictly increase and lie on
 * a uniform grid:
 *   - the printed precision q of the column (6 decimals: q = 1e-6 s; float32
 *     values, detected when every stamp is a float32 value printed to its
 *     digits, add a float32 ulp of the largest |t|, for a value rounded
 *     before its conversion); Q = q/2 (+ that ulp) is the rounding every
 *     stamp may carry.  q is the median over the column's values of the
 *     unit of the last printed digit (a short "0.0" or "0.25" among full
 *     digits is an exact value, not the column's precision);
 *   - each increment t_i - t_{i-1} must equal the median increment within
 *     min(2 Q, dt / 4) + spacing_tol dt (a dropped or repeated sample is
 *     reported at the line where the jump is);
 *   - when every t_i lies within spacing_tol dt of t_0 + i dt, dt =
 *     span / (n - 1), the stamps are exact whatever their printed digits
 *     (the CWRU files' t = n / f_s in full precision deviate by ~1e-11 of
 *     a sample interval; "0.001, 0.002" at 1 kHz) and the rate is 1 / dt;
 *   - otherwise, when spacing_tol dt < Q < dt / 8, t_0 and dt are fitted by
 *     least squares, every residual must be within Q + spacing_tol dt, and
 *     r->rate_fitted is set; any other deviation is an error at the first
 *     line off the grid.
 *   spacing_tol defaults to 1e-6 (a fraction of a sample interval).  The
 *   span must be finite, the rate finite and at most EMA_RECORD_MAX_RATE,
 *   and the stamps must resolve the interval (|t| DBL_EPSILON < dt / 100).
 *   Without a time column the rate must be stated.  With both, they must
 *   agree to spacing_tol plus the printed precision (relative).
 *
 * Spectra (kind EMA_RECORD_SPECTRUM).  A column named "f", "freq",
 * "frequency", "f_hz" or "frequency_hz" (case-insensitive; otherwise the
 * first column) is the frequency in Hz, >= 0 and strictly increasing; every
 * other column is a channel of amplitudes (>= 0).  r->x holds the
 * frequencies, r->uniform is set when every spacing equals the mean within
 * 1e-6 of it plus the printed precision, r->df is the mean spacing and
 * r->df_max the largest.
 *
 * Values.  A channel value with |v| > max_abs (default EMA_RECORD_MAX_ABS,
 * in the channel's unit; far beyond any accelerometer's range in g or
 * m/s^2) is an error naming file, line and column: such a value is a
 * logging fault, and squares of values near 1e154 overflow.
 *
 * Size.  At most max_bytes are read (default EMA_RECORD_MAX_BYTES); a larger
 * input (or an endless one such as /dev/zero) is an error saying so.
 *
 * Every malformed input is EMA_EINPUT with the file name, the line number
 * (1 = the first line of the file) and, for a bad field, the column number
 * (1-based) and name.  A file that cannot be opened or read is EMA_EIO.
 *
 * Entry points: ema_record_read(path) reads a file; ema_record_read_buffer()
 * parses bytes already in memory (the fuzzing harness calls it), with name
 * used in messages.  Both allocate the record; ema_record_free() frees it
 * and everything it points to (NULL accepted).
 */
#ifndef EMA_RECORD_H
#define EMA_RECORD_H

#include "ema_export.h"
#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#define EMA_RECORD_MAX_ABS 1e6			/* default max_abs */
#define EMA_RECORD_MAX_ABS_LIMIT 1e100		/* largest max_abs accepted */
#define EMA_RECORD_MAX_BYTES ((size_t)1 << 30)	/* default max_bytes: 1 GiB */
#define EMA_RECORD_MAX_RATE 1e12		/* Hz */

enum ema_record_kind {
	EMA_RECORD_TIME = 0,	/* time record */
	EMA_RECORD_SPECTRUM = 1	/* amplitude spectrum */
};

typedef struct ema_record_opts {
	double rate;		/* > 0: stated sample rate (Hz); 0: from time */
	const char *channels;	/* comma-separated channel names; NULL or "" =
				 * every non-time column, in file order */
	double spacing_tol;	/* 0 = 1e-6 (fraction of a sample interval) */
	int kind;		/* enum ema_record_kind (0 = time record) */
	double max_abs;		/* 0 = EMA_RECORD_MAX_ABS */
	size_t max_bytes;	/* 0 = EMA_RECORD_MAX_BYTES */
} ema_record_opts;

typedef struct ema_record {
	char *path;		/* as given */
	int kind;		/* enum ema_record_kind */
	size_t n;		/* samples (time) or frequencies (spectrum) */
	size_t nchan;		/* selected channels */
	double rate;		/* Hz (time records) */
	double t0;		/* time of the first sample (0 without a time
				 * column) */
	int has_time;		/* 1 when the file had a time column */
	int rate_fitted;	/* 1: least-squares fit to rounded stamps */
	double time_quantum;	/* Q: the rounding a stamp may carry (s) */
	double max_dev;		/* largest |t_i - grid| in sample intervals */
	double *x;		/* spectrum: n frequencies (Hz); else NULL */
	int uniform;		/* spectrum: uniform spacing */
	double df, df_max;	/* spectrum: mean and largest spacing (Hz) */
	int headerless;		/* 1: no header row (columns col1..) */
	int bom;		/* 1: a UTF-8 byte-order mark was removed */
	char *xname;		/* the time or frequency column's name or NULL */
	char **names;		/* nchan channel names */
	double *data;		/* channel-major: channel c at data + c n */
	size_t nmeta;		/* "# key: value" comments before the header */
	char **meta_key, **meta_val;
} ema_record;

/* Read path with options o (NULL = defaults).  Returns 0 and *r, or
 * EMA_EIO / EMA_EINPUT / EMA_ECONFIG / EMA_ENOMEM with *r = NULL. */
EMAREF_API int ema_record_read(const char *path, const ema_record_opts *o,
			       ema_record **r);
/* The same for len bytes at buf (not necessarily NUL-terminated; may hold
 * NUL bytes, which are an error); name stands for the file in messages. */
EMAREF_API int ema_record_read_buffer(const char *buf, size_t len, const char *name,
				      const ema_record_opts *o, ema_record **r);
EMAREF_API void ema_record_free(ema_record *r);

/* Samples of channel c (c < r->nchan). */
EMAREF_API const double *ema_record_channel(const ema_record *r, size_t c);
/* Index of the channel called name, or -1. */
EMAREF_API int ema_record_find(const ema_record *r, const char *name);
/* Value of the metadata comment "# key: value" (key case-insensitive), or
 * NULL. */
EMAREF_API const char *ema_record_meta(const ema_record *r, const char *key);

#ifdef __cplusplus
}
#endif

#endif
