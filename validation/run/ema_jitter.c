/* ema_jitter.c - the rounding-floor perturbation (ema_jitter.h). */
#include "ema_jitter.h"
#include "ema_error.h"

#include <float.h>
#include <math.h>
#include <string.h>

static int jit_rhs(void *p, double t, const double *y, double *f)
{
	ema_jitter *j = p;
	const size_t n = j->in->dim;

	for (size_t i = 0; i < n; i++) {
		j->d[i] += j->ulps * DBL_EPSILON * fabs(y[i]) * (2.0 * gsl_rng_uniform(j->rng) - 1.0);
		j->y[i] = y[i] + j->d[i];
	}
	return j->in->rhs(j->in->params, t, j->y, f);
}

static int jit_jac(void *p, double t, const double *y, double *J)
{
	ema_jitter *j = p;

	return j->in->jac(j->in->params, t, y, J);
}

static int jit_segment(void *p, double t0, double t1)
{
	ema_jitter *j = p;

	return j->in->segment(j->in->params, t0, t1);
}

static double jit_next_event(void *p, double t)
{
	ema_jitter *j = p;

	return j->in->next_event(j->in->params, t);
}

static int jit_check(void *p, double t, const double *y)
{
	ema_jitter *j = p;

	return j->in->check(j->in->params, t, y);
}

static int jit_switches(void *p, double t, const double *y, double *g)
{
	ema_jitter *j = p;

	return j->in->switches(j->in->params, t, y, g);
}

int ema_jitter_init(ema_jitter *j, const ema_system *in, double ulps, unsigned long seed)
{
	memset(j, 0, sizeof *j);
	if (in->dim > EMA_JITTER_MAXDIM)
		return EMA_ERROR(EMA_ECONFIG, "jitter: system dimension %zu above %d", in->dim,
				 EMA_JITTER_MAXDIM);
	if (!(ulps > 0) || !isfinite(ulps))
		return EMA_ERROR(EMA_ECONFIG, "jitter: ulps = %g must be positive and finite", ulps);
	if (!(j->rng = gsl_rng_alloc(gsl_rng_mt19937)))
		return EMA_ERROR(EMA_ENOMEM, "jitter: cannot allocate the generator");
	gsl_rng_set(j->rng, seed);
	j->in = in;
	j->ulps = ulps;
	j->sys = *in;
	j->sys.params = j;
	j->sys.rhs = jit_rhs;
	j->sys.jac = in->jac ? jit_jac : NULL;
	j->sys.segment = in->segment ? jit_segment : NULL;
	j->sys.next_event = in->next_event ? jit_next_event : NULL;
	j->sys.check = in->check ? jit_check : NULL;
	j->sys.switches = in->switches ? jit_switches : NULL;
	return EMA_OK;
}

void ema_jitter_free(ema_jitter *j)
{
	if (!j)
		return;
	gsl_rng_free(j->rng);
	j->rng = NULL;
}

double ema_jitter_floor(double q0, const double *q, int n)
{
	double d = 0;

	for (int k = 0; k < n; k++) {
		if (!isfinite(q[k]) || !isfinite(q0))
			return NAN;
		d = fmax(d, fabs(q[k] - q0));
	}
	return EMA_JITTER_FS * d;
}
