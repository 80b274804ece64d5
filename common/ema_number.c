/* ema_number.c - the strict decimal number reader of ema_number.h. */
#include "ema_number.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

/* A decimal number as written in a configuration ("-1.5e-3", "inf",
 * "nan"), not the hexadecimal floats strtod() also reads ("0x1p3"). */
static int decimal_text(const char *s)
{
	if (*s == '+' || *s == '-')
		s++;
	if (strcasecmp(s, "inf") == 0 || strcasecmp(s, "infinity") == 0 ||
	    strcasecmp(s, "nan") == 0)
		return 1;
	return s[strspn(s, "0123456789.eE+-")] == '\0';
}

enum ema_number_class ema_number_parse(const char *s, double *v)
{
	char *end;
	double x;

	*v = 0;
	if (!s)
		return EMA_NUMBER_SYNTAX;
	errno = 0;
	x = strtod(s, &end);
	if (end == s || *end != '\0' || !decimal_text(s))
		return EMA_NUMBER_SYNTAX;
	*v = x;
	if (errno == ERANGE)
		return isfinite(x) ? EMA_NUMBER_UNDERFLOW : EMA_NUMBER_OVERFLOW;
	if (isnan(x))
		return EMA_NUMBER_NAN;
	if (isinf(x))
		return EMA_NUMBER_INF;
	return EMA_NUMBER_OK;
}
