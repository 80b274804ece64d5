/* ema_rk45.c - the explicit Runge-Kutta pair of Dormand & Prince, 5(4),
 * with first-same-as-last, the PI step-size controller of ema_control.c and
 * the continuous extension of order 4 due to Shampine (1986), in the form
 * of Hairer's DOPRI5 code (CONTD5).
 *
 * References: J. R. Dormand, P. J. Prince, J. Comput. Appl. Math. 6 (1980)
 * 19-26; E. Hairer, S. P. Nørsett, G. Wanner, Solving Ordinary
 * Differential Equations I, 2nd ed., §II.4-II.6 (Table 5.2, dense output
 * §II.6); L. F. Shampine, Math. Comp. 46 (1986) 135-150.
 *
 * FSAL: the last stage k7 = f(t+h, y1) is the first stage of the next
 * step.  reset() (called by the driver at every event) drops it, so the
 * first stage of the next segment is evaluated with that segment's
 * structure.
 */
#include "ema_rk45.h"
#include "ema_control.h"
#include "ema_error.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Table 5.2 of Hairer-Nørsett-Wanner I, exact rationals. */
static const double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
static const double a21 = 1.0 / 5;
static const double a31 = 3.0 / 40, a32 = 9.0 / 40;
static const double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
static const double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187,
		    a53 = 64448.0 / 6561, a54 = -212.0 / 729;
static const double a61 = 9017.0 / 3168, a62 = -355.0 / 33,
		    a63 = 46732.0 / 5247, a64 = 49.0 / 176,
		    a65 = -5103.0 / 18656;
static const double a71 = 35.0 / 384, a73 = 500.0 / 1113, a74 = 125.0 / 192,
		    a75 = -2187.0 / 6784, a76 = 11.0 / 84;
/* e = b - b^ (fifth minus fourth order weights) */
static const double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920,
		    e5 = -17253.0 / 339200, e6 = 22.0 / 525, e7 = -1.0 / 40;
/* Shampine's dense output coefficients (DOPRI5, CONTD5) */
static const double d1 = -12715105075.0 / 11282082432.0,
		    d3 = 87487479700.0 / 32700410799.0,
		    d4 = -10690763975.0 / 1880347072.0,
		    d5 = 701980252875.0 / 199316789632.0,
		    d6 = -1453857185.0 / 822651844.0,
		    d7 = 69997945.0 / 29380423.0;

typedef struct rk45_state {
	size_t n;
	double *k1, *k2, *k3, *k4, *k5, *k6, *k7, *yt;
	double *r1, *r2, *r3, *r4, *r5;	/* dense output of the last step */
	double t_old, h_old;		/* last accepted step */
	double t_try, h_try;		/* last attempt */
	const double *y_try;		/* its start value (caller's storage) */
	double *y_new_try;
	int fsal;			/* k1 holds f(t, y) of the next step */
	ema_control_pi ctl;
	double *block;
} rk45_state;

static int rk45_alloc(void **state, size_t n)
{
	rk45_state *s = calloc(1, sizeof *s);

	if (!s || !(s->block = calloc(13 * n, sizeof(double)))) {
		free(s);
		return EMA_ERROR(EMA_ENOMEM, "rk45: cannot allocate %zu states", n);
	}
	s->n = n;
	double **v[] = { &s->k1, &s->k2, &s->k3, &s->k4, &s->k5, &s->k6,
			 &s->k7, &s->yt, &s->r1, &s->r2, &s->r3, &s->r4, &s->r5 };
	for (size_t i = 0; i < 13; i++)
		*v[i] = s->block + i * n;
	ema_control_pi_init(&s->ctl, 4);
	*state = s;
	return EMA_OK;
}

static void rk45_free(void *state)
{
	rk45_state *s = state;

	if (!s)
		return;
	free(s->block);
	free(s);
}

static int rk45_step(void *state, const ema_system *sys, const ema_tol *tol,
		     double t, double h, const double *y, double *y1,
		     double *err, ema_stats *st)
{
	rk45_state *s = state;
	const size_t n = s->n;
	double *k1 = s->k1, *k2 = s->k2, *k3 = s->k3, *k4 = s->k4,
	       *k5 = s->k5, *k6 = s->k6, *k7 = s->k7, *yt = s->yt;
	void *p = sys->params;
	int rc;

	if (!s->fsal) {
		if ((rc = sys->rhs(p, t, y, k1)))
			return rc;
		st->rhs_evals++;
		s->fsal = 1;
	}
	for (size_t i = 0; i < n; i++)
		yt[i] = y[i] + h * a21 * k1[i];
	if ((rc = sys->rhs(p, t + c2 * h, yt, k2)))
		return rc;
	for (size_t i = 0; i < n; i++)
		yt[i] = y[i] + h * (a31 * k1[i] + a32 * k2[i]);
	if ((rc = sys->rhs(p, t + c3 * h, yt, k3)))
		return rc;
	for (size_t i = 0; i < n; i++)
		yt[i] = y[i] + h * (a41 * k1[i] + a42 * k2[i] + a43 * k3[i]);
	if ((rc = sys->rhs(p, t + c4 * h, yt, k4)))
		return rc;
	for (size_t i = 0; i < n; i++)
		yt[i] = y[i] + h * (a51 * k1[i] + a52 * k2[i] + a53 * k3[i] +
				    a54 * k4[i]);
	if ((rc = sys->rhs(p, t + c5 * h, yt, k5)))
		return rc;
	for (size_t i = 0; i < n; i++)
		yt[i] = y[i] + h * (a61 * k1[i] + a62 * k2[i] + a63 * k3[i] +
				    a64 * k4[i] + a65 * k5[i]);
	/* c6 = c7 = 1: both at t + h exactly */
	if ((rc = sys->rhs(p, t + h, yt, k6)))
		return rc;
	for (size_t i = 0; i < n; i++)
		y1[i] = y[i] + h * (a71 * k1[i] + a73 * k3[i] + a74 * k4[i] +
				    a75 * k5[i] + a76 * k6[i]);
	if ((rc = sys->rhs(p, t + h, y1, k7)))
		return rc;
	st->rhs_evals += 6;
	for (size_t i = 0; i < n; i++)
		yt[i] = h * (e1 * k1[i] + e3 * k3[i] + e4 * k4[i] +
			     e5 * k5[i] + e6 * k6[i] + e7 * k7[i]);
	*err = ema_err_norm(n, yt, y, y1, tol);
	s->t_try = t;
	s->h_try = h;
	s->y_try = y;
	s->y_new_try = y1;
	return EMA_OK;
}

static void rk45_accept(void *state)
{
	rk45_state *s = state;
	const double h = s->h_try;
	const double *y0 = s->y_try, *y1 = s->y_new_try;

	/* CONTD5: y(t0 + th h) = r1 + th (r2 + (1-th) (r3 + th (r4 + (1-th) r5))) */
	for (size_t i = 0; i < s->n; i++) {
		double ydiff = y1[i] - y0[i];
		double bspl = h * s->k1[i] - ydiff;
		s->r1[i] = y0[i];
		s->r2[i] = ydiff;
		s->r3[i] = bspl;
		s->r4[i] = ydiff - h * s->k7[i] - bspl;
		s->r5[i] = h * (d1 * s->k1[i] + d3 * s->k3[i] + d4 * s->k4[i] +
				d5 * s->k5[i] + d6 * s->k6[i] + d7 * s->k7[i]);
	}
	s->t_old = s->t_try;
	s->h_old = h;
	/* FSAL: k7 = f(t + h, y1) starts the next step */
	memcpy(s->k1, s->k7, s->n * sizeof(double));
	s->fsal = 1;
}

static void rk45_dense(void *state, double t, double *y)
{
	rk45_state *s = state;
	const double th = (t - s->t_old) / s->h_old, th1 = 1.0 - th;

	for (size_t i = 0; i < s->n; i++)
		y[i] = s->r1[i] + th * (s->r2[i] + th1 * (s->r3[i] + th *
			(s->r4[i] + th1 * s->r5[i])));
}

static void rk45_reset(void *state)
{
	rk45_state *s = state;

	s->fsal = 0;
}

static double rk45_propose(void *state, double h, double err, int accepted)
{
	rk45_state *s = state;

	return ema_control_pi_propose(&s->ctl, h, err, accepted);
}

const ema_stepper_type ema_rk45_type = {
	.name = "rk45",
	.order = 5,
	.err_order = 4,
	.alloc = rk45_alloc,
	.step = rk45_step,
	.accept = rk45_accept,
	.dense = rk45_dense,
	.reset = rk45_reset,
	.propose = rk45_propose,
	.free = rk45_free,
	.nodes = NULL,		/* quadratures ride along as extra components */
};
