/* ema_gsl.c - GSL's error handler replaced by one that records (ema_gsl.h). */
#include "ema_gsl.h"
#include "ema_error.h"

#include <gsl/gsl_errno.h>

void ema_gsl_handler(const char *reason, const char *file, int line, int gsl_errno)
{
	ema_error_set(gsl_errno == GSL_ENOMEM ? EMA_ENOMEM : EMA_ENOCONV,
		      file ? file : "gsl", line, "GSL error %d (%s) at %s:%d: %s",
		      gsl_errno, gsl_strerror(gsl_errno), file ? file : "?", line,
		      reason ? reason : "");
}

void ema_gsl_install(void)
{
	gsl_set_error_handler(ema_gsl_handler);
}
