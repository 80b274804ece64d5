/* ema_tolerance.c - the tolerance rule (ema_tolerance.h). */
#include "ema_tolerance.h"

void ema_tolerance_atol(double atol_scale, double rtol, const double *scale,
			int n, double *atol)
{
	for (int i = 0; i < n; i++)
		atol[i] = atol_scale * rtol * scale[i];
}
