/* ema_gsl.h - GSL errors into the error record, never abort().
 *
 * GSL's default error handler prints and calls abort() on any error a
 * GSL function detects (a singular matrix in gsl_linalg_LU_solve, a
 * domain error in a special function).  Library code must not abort:
 * ema_gsl_install() replaces the handler by one that records the error in
 * the per-thread ema_error record (status EMA_ENOCONV, or EMA_ENOMEM for
 * GSL_ENOMEM, with GSL's reason, file and line) and returns, so the GSL
 * function returns its error code to the caller, which handles it.
 *
 * The handler is installed when the library is loaded (a constructor in
 * ema_error.c, which every part of the library links), so a program
 * linking libemaref never reaches GSL's abort.  A program that wants its
 * own handler may call gsl_set_error_handler() after that.
 */
#ifndef EMA_GSL_H
#define EMA_GSL_H

/* Install the recording handler; returns nothing, cannot fail. */
void ema_gsl_install(void);
/* The handler itself (gsl_error_handler_t). */
void ema_gsl_handler(const char *reason, const char *file, int line, int gsl_errno);

#endif
