/* ema_error.h - one error enum and one place that records what went wrong.
 *
 * Every failure in the library passes ema_error_set(), which records the
 * status, the source file and line that detected it, and a message a user
 * can act on ("spall.width = 0.004 m must be smaller than ...").  Library
 * code never prints or exits; the command-line front end reads the record
 * with ema_error_message() and maps the status to an exit code with
 * ema_exit_code().  The record is per thread.
 */
#ifndef EMA_ERROR_H
#define EMA_ERROR_H

#include "ema_export.h"
#include <stdarg.h>

#ifdef __cplusplus
extern "C" {
#endif

enum ema_status {
	EMA_OK = 0,
	EMA_ECONFIG = -1,	/* bad configuration value or usage */
	EMA_ENOMEM = -2,	/* allocation failed */
	EMA_EIO = -3,		/* file could not be read or written */
	EMA_EINPUT = -4,	/* malformed input data (CSV, JSON) */
	EMA_EDIVERGE = -5,	/* state not finite or outside the physical range */
	EMA_ESTEP = -6,		/* step size underflow */
	EMA_ENOCONV = -7,	/* an iteration (Newton, root finder) did not converge */
	EMA_ERETRY = -8,	/* a step attempt failed; retry with a smaller step */
	EMA_EMAXSTEP = -9,	/* step budget exhausted */
	EMA_ETOL = -10,		/* a comparison found a quantity out of tolerance */
	EMA_EWRITE = -11	/* an output could not be written (disk full, ...) */
};

/* Name of a status, never NULL. */
EMAREF_API const char *ema_strerror(int status);

/* Record status, the detecting file and line and a printf-style message;
 * returns status so that callers can write `return EMA_ERROR(...)`. */
EMAREF_API int ema_error_set(int status, const char *file, int line, const char *fmt, ...)
	__attribute__((format(printf, 4, 5)));
EMAREF_API int ema_error_vset(int status, const char *file, int line, const char *fmt,
			      va_list ap);
#define EMA_ERROR(status, ...) \
	ema_error_set((status), __FILE__, __LINE__, __VA_ARGS__)

/* The last recorded message ("" if none), its status, and where it was set. */
EMAREF_API const char *ema_error_message(void);
EMAREF_API int ema_error_status(void);
EMAREF_API const char *ema_error_where(void);
EMAREF_API void ema_error_clear(void);

/* Process exit code for a status: 0 success, 1 the computation failed
 * (divergence, step-size underflow, no convergence, out of tolerance, an
 * output that could not be written),
 * 2 usage, configuration or input error. */
EMAREF_API int ema_exit_code(int status);

#ifdef __cplusplus
}
#endif

#endif
