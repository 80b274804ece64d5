/* ema_json.c - JSON helpers (ema_json.h). */
#include "ema_json.h"

#include <math.h>

json_t *ema_json_finite(double x)
{
	return isfinite(x) ? json_real(x) : json_null();
}
