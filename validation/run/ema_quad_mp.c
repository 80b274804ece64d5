/* ema_quad_mp.c - the quadrature components on the MPFR path
 * (ema_mp_quad of ema_quad.h): the Fourier integrals of the eight
 * accelerations appended to the MPFR model's system as 48 extra
 * components, C_hc = int a_c cos(2 pi h (t - t_a)/T_b) dt and S_hc the
 * same with sin, over [t_a, t_b = t_a + K T_b].  Their derivative is the
 * integrand while the current segment lies in the window and 0 outside;
 * both window ends are made events of the augmented system, so every
 * segment lies wholly inside or outside and the choice is made per
 * segment, never from t.  The kernel of harmonic 1 is evaluated in MPFR,
 * those of 2 and 3 by the addition theorem (fmms / fmma, one rounding
 * each).  The components take the error control of the state (their
 * tolerance, acceleration x time, is the velocity scale: the caller's).
 */
#include "ema_quad.h"

#include "ema_error.h"

static int mq_rhs(void *p, mpfr_srcptr t, mpfr_srcptr y, mpfr_ptr f)
{
	ema_mp_quad *q = p;
	int rc = q->in->rhs(q->in->params, t, y, f);

	if (rc)
		return rc;
	if (!q->active) {
		for (size_t i = EMA_NSTATE; i < EMA_MP_QUAD_DIM; i++)
			mpfr_set_zero(f + i, 1);
		return 0;
	}
	/* angle 2 pi (t - t_a)/T_b; harmonics 2, 3 by the addition theorem */
	mpfr_sub(q->ang, t, q->ta, MPFR_RNDN);
	mpfr_mul(q->ang, q->ang, q->w1, MPFR_RNDN);
	mpfr_sin_cos(q->s[1], q->c[1], q->ang, MPFR_RNDN);
	for (int h = 2; h <= EMA_QUAD_NHARM; h++) {
		mpfr_fmms(q->c[h], q->c[h - 1], q->c[1], q->s[h - 1], q->s[1], MPFR_RNDN);
		mpfr_fmma(q->s[h], q->s[h - 1], q->c[1], q->c[h - 1], q->s[1], MPFR_RNDN);
	}
	for (int ch = 0; ch < EMA_NDOF; ch++) {
		mpfr_srcptr acc = f + EMA_NDOF + ch;
		for (int h = 1; h <= EMA_QUAD_NHARM; h++) {
			size_t k = EMA_NSTATE + ema_quad_index(ch, h - 1);
			mpfr_mul(f + k, acc, q->c[h], MPFR_RNDN);
			mpfr_mul(f + k + 1, acc, q->s[h], MPFR_RNDN);
		}
	}
	return 0;
}

static int mq_segment(void *p, mpfr_srcptr t0, mpfr_srcptr t1)
{
	ema_mp_quad *q = p;

	/* t_a, t_b are stops: a segment lies wholly inside or outside */
	q->active = !mpfr_less_p(t0, q->ta) && mpfr_less_p(t0, q->tb);
	return q->in->segment ? q->in->segment(q->in->params, t0, t1) : 0;
}

static int mq_next(void *p, mpfr_srcptr t, mpfr_ptr tn)
{
	ema_mp_quad *q = p;
	int rc = 0;

	if (q->in->next_event)
		rc = q->in->next_event(q->in->params, t, tn);
	else
		mpfr_set_inf(tn, 1);
	if (rc)
		return rc;
	if (mpfr_less_p(t, q->ta) && mpfr_less_p(q->ta, tn))
		mpfr_set(tn, q->ta, MPFR_RNDN);
	if (mpfr_less_p(t, q->tb) && mpfr_less_p(q->tb, tn))
		mpfr_set(tn, q->tb, MPFR_RNDN);
	return 0;
}

/* the model's switching functions on the state part of the vector */
static int mq_switches(void *p, mpfr_srcptr t, mpfr_srcptr y, mpfr_ptr g)
{
	ema_mp_quad *q = p;

	return q->in->switches(q->in->params, t, y, g);
}

int ema_mp_quad_init(ema_mp_quad *q, const ema_mp_stepper_type *type,
		     const ema_mp_system *in, mpfr_prec_t prec, double t_a,
		     mpfr_srcptr Tb, int K)
{
	if (type->nodes)
		return EMA_ERROR(EMA_ECONFIG, "quadrature components: the MPFR stepper "
				 "%s has quadrature nodes, which the MPFR path does not use "
				 "yet (only appended components)", type->name);
	if (in->dim != EMA_NSTATE || K < 1)
		return EMA_ERROR(EMA_ECONFIG, "quadrature components: system of "
				 "dimension %zu (want %d), %d periods (want >= 1)",
				 in->dim, EMA_NSTATE, K);
	q->in = in;
	mpfr_inits2(prec, q->ta, q->tb, q->Tb, q->w1, q->ang, (mpfr_ptr)0);
	for (int h = 0; h <= EMA_QUAD_NHARM; h++)
		mpfr_inits2(prec, q->c[h], q->s[h], (mpfr_ptr)0);
	q->init = 1;
	mpfr_set(q->Tb, Tb, MPFR_RNDN);
	mpfr_const_pi(q->w1, MPFR_RNDN);
	mpfr_mul_2ui(q->w1, q->w1, 1, MPFR_RNDN);
	mpfr_div(q->w1, q->w1, q->Tb, MPFR_RNDN);
	mpfr_set_d(q->ta, t_a, MPFR_RNDN);
	mpfr_mul_ui(q->tb, q->Tb, (unsigned long)K, MPFR_RNDN);
	mpfr_add(q->tb, q->tb, q->ta, MPFR_RNDN);
	q->active = 0;
	q->sys = (ema_mp_system){ EMA_MP_QUAD_DIM, q, mq_rhs, mq_segment, mq_next,
				  in->nswitch, in->switches ? mq_switches : NULL };
	return 0;
}

void ema_mp_quad_clear(ema_mp_quad *q)
{
	if (!q || !q->init)
		return;
	mpfr_clears(q->ta, q->tb, q->Tb, q->w1, q->ang, (mpfr_ptr)0);
	for (int h = 0; h <= EMA_QUAD_NHARM; h++)
		mpfr_clears(q->c[h], q->s[h], (mpfr_ptr)0);
	q->init = 0;
}
