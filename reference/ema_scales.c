/* ema_scales.c - tolerance scales of the state (ema_scales.h). */
#include "ema_scales.h"

#include <math.h>

#define NDOF 8
#define THS 6			/* theta~_s, theta~_m: the two angles */
#define THM 7

void ema_tol_scales(const ema_params *p, const ema_derived *d,
		    const double *q_eq, double *scale)
{
	const double jump = p->F_p / d->n_loaded / d->k_lin;
	const double w = sqrt(d->k_lin / p->m_n);
	double q[NDOF], ang;

	for (int i = 0; i < NDOF; i++)
		q[i] = q_eq ? q_eq[i] :
		       (i == THS || i == THM) ? d->delta_p / d->eta : d->delta_p;
	ang = fmax(fmax(fabs(q[THS]), fabs(q[THM])), jump / d->eta);
	for (int i = 0; i < NDOF; i++) {
		double s = (i == THS || i == THM) ? ang : fmax(fabs(q[i]), jump);
		scale[i] = s;
		scale[NDOF + i] = s * w;
	}
}
