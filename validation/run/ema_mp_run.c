/* ema_mp_run.c - one simulation case on the MPFR path (ema_mp_run.h).
 *
 * The MPFR model at the working precision, its equilibrium start, the
 * tolerance atol_i = atol_scale rtol scale_i (the scales of
 * ema_mp_model_scales, the rule of ema_scales.h), one drive over
 * [0, t_end] by the first registered MPFR stepper with a sample at every
 * t = n / f_s (a step end point), and the samples converted to the
 * absolute frame and rounded to the nearest doubles into the ema_case.
 */
#include "ema_mp_run.h"
#include "ema_limits.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "ema_error.h"
#include "ema_mp_model.h"
#include "ema_mp_ode.h"

/* --solver mpfr: samples (nearest doubles, absolute frame) into c. */
typedef struct mp_sim {
	ema_case *c;
	size_t cap;
	mpfr_t x, ws, ews;	/* temporary, omega_s, eta omega_s */
} mp_sim;

static int mp_on_sample(void *ctx, mpfr_srcptr t, mpfr_srcptr y, mpfr_srcptr f)
{
	mp_sim *s = ctx;
	ema_case *c = s->c;
	size_t n = c->ns;

	if (n >= s->cap)
		return EMA_ERROR(EMA_ECONFIG, "simulate: more samples than expected");
	c->t[n] = mpfr_get_d(t, MPFR_RNDN);
	for (int i = 0; i < EMA_NDOF; i++) {
		/* absolute positions and velocities: add the nominal motion (§1) */
		mpfr_srcptr rate = i == 5 ? s->ews : s->ws;
		int moving = i >= 5;
		mpfr_set(s->x, y + i, MPFR_RNDN);
		if (moving)
			mpfr_fma(s->x, rate, t, s->x, MPFR_RNDN);
		c->q[EMA_NDOF * n + i] = mpfr_get_d(s->x, MPFR_RNDN);
		mpfr_set(s->x, y + EMA_NDOF + i, MPFR_RNDN);
		if (moving)
			mpfr_add(s->x, s->x, rate, MPFR_RNDN);
		c->v[EMA_NDOF * n + i] = mpfr_get_d(s->x, MPFR_RNDN);
		c->a[EMA_NDOF * n + i] = mpfr_get_d(f + EMA_NDOF + i, MPFR_RNDN);
	}
	c->ns++;
	return 0;
}

int ema_mp_case_run(const ema_params *p, const ema_derived *d, long bits,
		    ema_case *c)
{
	const ema_mp_stepper_type *type = ema_mp_steppers[0];
	ema_mp_model *m = NULL;
	mpfr_ptr y = NULL;
	mpfr_t t0, t1;
	mp_sim s;
	double scale[EMA_NSTATE];
	struct timespec a, b;
	int rc;

	clock_gettime(CLOCK_MONOTONIC, &a);
	memset(c, 0, sizeof *c);
	c->p = *p;
	c->d = *d;
	c->method = type->name;
	c->rtol = p->rtol;
	c->t_end = p->t_end;
	s.c = c;
	if ((rc = ema_sample_count(p->t_end, p->sample_rate, "simulate", &s.cap))) {
		c->status = rc;		/* bounded before the cast (ema_limits.h) */
		return rc;
	}
	c->t = malloc(s.cap * sizeof(double));
	c->q = malloc(s.cap * EMA_NDOF * sizeof(double));
	c->v = malloc(s.cap * EMA_NDOF * sizeof(double));
	c->a = malloc(s.cap * EMA_NDOF * sizeof(double));
	mpfr_inits2((mpfr_prec_t)bits, t0, t1, s.x, s.ws, s.ews, (mpfr_ptr)0);
	mpfr_set_d(s.ws, d->omega_s, MPFR_RNDN);
	mpfr_mul_d(s.ews, s.ws, d->eta, MPFR_RNDN);
	if (!c->t || !c->q || !c->v || !c->a) {
		rc = EMA_ERROR(EMA_ENOMEM, "simulate: out of memory");
		goto out;
	}
	rc = ema_mp_model_create(&m, p, d, (mpfr_prec_t)bits, EMA_MP_PARAMS_BINARY64);
	if (!rc && !(y = ema_mp_vec_new(EMA_MP_NSTATE, (mpfr_prec_t)bits)))
		rc = EMA_ERROR(EMA_ENOMEM, "simulate: out of memory");
	if (!rc)
		rc = ema_mp_model_initial(m, y);
	if (rc)
		goto out;
	ema_mp_model_residual(m, &c->eq_force, &c->eq_torque, NULL);
	for (int i = 0; i < EMA_NSTATE; i++)
		c->y0[i] = mpfr_get_d(y + i, MPFR_RNDN);
	ema_mp_model_scales(m, scale);
	for (int i = 0; i < EMA_NSTATE; i++)
		c->atol[i] = p->atol_scale * p->rtol * scale[i];
	mpfr_set_zero(t0, 1);
	mpfr_set_d(t1, p->t_end, MPFR_RNDN);
	{
		ema_tol tol = { p->rtol, c->atol };
		ema_mp_drive_opts o = { .t0 = t0, .t1 = t1, .h0 = 1e-6,
					.sample_rate = p->sample_rate,
					.on_sample = mp_on_sample, .ctx = &s };
		rc = ema_mp_drive(type, ema_mp_model_system(m), &tol, &o, y, &c->st);
	}
out:
	clock_gettime(CLOCK_MONOTONIC, &b);
	c->wall_s = (double)(b.tv_sec - a.tv_sec) + 1e-9 * (double)(b.tv_nsec - a.tv_nsec);
	c->status = rc;
	ema_mp_vec_free(y, EMA_MP_NSTATE);
	ema_mp_model_free(m);
	mpfr_clears(t0, t1, s.x, s.ws, s.ews, (mpfr_ptr)0);
	return rc;
}

