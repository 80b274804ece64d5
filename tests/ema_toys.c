/* ema_toys.c - the shared toy problems (ema_toys.h). */
#include "ema_toys.h"

#include <math.h>

int ema_toy_kink_rhs(void *p, double t, const double *y, double *f)
{
	(void)p; (void)t;
	f[0] = 1.0 + 2.0 * fmax(y[0] - 0.5, 0.0);
	return 0;
}

int ema_toy_kink_switch(void *p, double t, const double *y, double *g)
{
	(void)p; (void)t;
	g[0] = y[0] - 0.5;
	return 0;
}
