/* ema_error.c - the error record of ema_error.h. */
#include "ema_error.h"
#include "ema_gsl.h"

#include <stdio.h>
#include <string.h>

static _Thread_local struct {
	int status;
	char where[256];
	char msg[2048];
} last;

const char *ema_strerror(int status)
{
	switch (status) {
	case EMA_OK: return "success";
	case EMA_ECONFIG: return "configuration error";
	case EMA_ENOMEM: return "out of memory";
	case EMA_EIO: return "input/output error";
	case EMA_EINPUT: return "malformed input";
	case EMA_EDIVERGE: return "divergence";
	case EMA_ESTEP: return "step size underflow";
	case EMA_ENOCONV: return "iteration did not converge";
	case EMA_ERETRY: return "step attempt failed";
	case EMA_EMAXSTEP: return "step budget exhausted";
	case EMA_ETOL: return "out of tolerance";
	case EMA_EWRITE: return "output could not be written";
	default: return "unknown error";
	}
}

int ema_error_vset(int status, const char *file, int line, const char *fmt,
		   va_list ap)
{
	last.status = status;
	snprintf(last.where, sizeof last.where, "%s:%d", file, line);
	vsnprintf(last.msg, sizeof last.msg, fmt, ap);
	return status;
}

int ema_error_set(int status, const char *file, int line, const char *fmt, ...)
{
	va_list ap;

	va_start(ap, fmt);
	ema_error_vset(status, file, line, fmt, ap);
	va_end(ap);
	return status;
}

const char *ema_error_message(void) { return last.msg; }
int ema_error_status(void) { return last.status; }
const char *ema_error_where(void) { return last.where; }

void ema_error_clear(void)
{
	last.status = EMA_OK;
	last.where[0] = '\0';
	last.msg[0] = '\0';
}

int ema_exit_code(int status)
{
	switch (status) {
	case EMA_OK: return 0;
	case EMA_ECONFIG: case EMA_EINPUT: case EMA_EIO: return 2;
	default: return 1;
	}
}

/* Library code never aborts: GSL's abort()ing default handler is replaced
 * when the library is loaded (ema_gsl.h). */
__attribute__((constructor)) static void ema_error_init(void)
{
	ema_gsl_install();
}
