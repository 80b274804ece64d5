/* ema_quad.c - quadrature components of the exact harmonics
 * (ema_quad.h).
 *
 * Two ways, chosen by the stepper type object (type->nodes), never by a
 * stepper's name:
 *  - augmented (type->nodes NULL, e.g. rk45): the system handed to the
 *    driver gets EMA_QUAD_N extra components whose derivative is the
 *    integrand inside the window and zero outside; which applies is
 *    decided per segment in the wrapper's segment callback (both window
 *    ends are driver stops), never from t.  They must not influence the
 *    steps: each component's atol is EMA_QUAD_ATOL = 1e200, so
 *    (err_q / scale_q)^2 underflows to exactly 0 for any |err_q| < 1e38,
 *    and since the error norm is an RMS over all 64 components
 *    (4 x 16), the state's rtol and atol are halved: every scaled state
 *    error doubles exactly (a power of 2), its square quadruples exactly,
 *    and sum/64 equals the plain run's sum/16 bit for bit.  The steps are
 *    therefore exactly those of the plain run (tests/test_harm_methods.c).
 *  - nodes (type->nodes set, e.g. radau5's Radau IIA): the stepper's
 *    solution for a component Q' = g(t, y) is known in closed form,
 *    Q(t1) = Q(t0) + h sum_i b_i g(t0 + c_i h, y(t0 + c_i h)), so the
 *    components are that quadrature on the dense output of every step,
 *    summed with Neumaier's compensation; the steps are trivially the
 *    plain ones.  Augmenting such a stepper (force_augment, for
 *    measurement) cannot be compensated (radau5 maps rtol and sets its
 *    Newton tolerance from it) and dilutes its norms.
 * The MPFR reference generator appends its Fourier integrals the first
 * way for the same reason (its stepper has no nodes; ema_reference.c).
 */
#include "ema_quad.h"

#include <math.h>
#include <string.h>

#include "ema_error.h"
#include "ema_sum.h"

#define EMA_TWO_PI 6.283185307179586476925286766559005768

_Static_assert(EMA_QUAD_DIM == 4 * EMA_NSTATE,
	       "the exact norm compensation needs 4 x EMA_NSTATE components");

size_t ema_quad_index(int ch, int h)
{
	return 2 * ((size_t)ch * EMA_QUAD_NHARM + (size_t)h);
}

/* exp(-2 pi i k u), k = 1 .. EMA_QUAD_NHARM, u = (t - t_a) f_b, the phase
 * reduced exactly to whole cycles as in ema_harm.c */
static void kernels(double t, double t_a, double f_b, double *cr, double *ci)
{
	const double u = (t - t_a) * f_b;

	for (int k = 1; k <= EMA_QUAD_NHARM; k++) {
		double v = k * u, ang = EMA_TWO_PI * (v - nearbyint(v));
		cr[k - 1] = cos(ang);
		ci[k - 1] = -sin(ang);
	}
}

/* the integrands x_ch exp(-i w_h (t - t_a)) into g[EMA_QUAD_N] */
void ema_quad_integrands(const ema_quad *q, double t, const double *x,
			    double *g)
{
	double cr[EMA_QUAD_NHARM], ci[EMA_QUAD_NHARM];

	kernels(t, q->t_a, q->f_b, cr, ci);
	for (int ch = 0; ch < EMA_NDOF; ch++)
		for (int h = 0; h < EMA_QUAD_NHARM; h++) {
			double *p = g + ema_quad_index(ch, h);
			p[0] = x[ch] * cr[h];
			p[1] = x[ch] * ci[h];
		}
}

static int quad_rhs(void *p, double t, const double *y, double *f)
{
	ema_quad *q = p;
	int rc = q->in->rhs(q->in->params, t, y, f);

	if (rc)
		return rc;
	if (q->in_window)
		ema_quad_integrands(q, t, q->direct ? f + EMA_NDOF : y + EMA_NDOF,
				f + EMA_NSTATE);
	else
		memset(f + EMA_NSTATE, 0, EMA_QUAD_N * sizeof(double));
	return EMA_OK;
}

/* d(integrand)/dy: the kernel times the velocity's unit row or times the
 * model Jacobian's acceleration row; zero columns for the components */
static int quad_jac(void *p, double t, const double *y, double *J)
{
	ema_quad *q = p;
	const size_t n = EMA_QUAD_DIM;
	double cr[EMA_QUAD_NHARM], ci[EMA_QUAD_NHARM];
	int rc = q->in->jac(q->in->params, t, y, q->J);

	if (rc)
		return rc;
	memset(J, 0, n * n * sizeof(double));
	for (size_t i = 0; i < EMA_NSTATE; i++)
		memcpy(J + i * n, q->J + i * EMA_NSTATE, EMA_NSTATE * sizeof(double));
	if (!q->in_window)
		return EMA_OK;
	kernels(t, q->t_a, q->f_b, cr, ci);
	for (int ch = 0; ch < EMA_NDOF; ch++)
		for (int h = 0; h < EMA_QUAD_NHARM; h++) {
			double *r0 = J + (EMA_NSTATE + ema_quad_index(ch, h)) * n;
			double *r1 = r0 + n;
			if (q->direct) {
				const double *a = q->J + (EMA_NDOF + (size_t)ch) * EMA_NSTATE;
				for (size_t j = 0; j < EMA_NSTATE; j++) {
					r0[j] = a[j] * cr[h];
					r1[j] = a[j] * ci[h];
				}
			} else {
				r0[EMA_NDOF + ch] = cr[h];
				r1[EMA_NDOF + ch] = ci[h];
			}
		}
	return EMA_OK;
}

/* the window switch, per segment: both window ends are stops */
static int quad_segment(void *p, double t0, double t1)
{
	ema_quad *q = p;

	q->in_window = t0 >= q->t_a && t1 <= q->t_b;
	return q->in->segment ? q->in->segment(q->in->params, t0, t1) : EMA_OK;
}

static double quad_next_event(void *p, double t)
{
	ema_quad *q = p;

	return q->in->next_event(q->in->params, t);
}

static int quad_check(void *p, double t, const double *y)
{
	ema_quad *q = p;

	return q->in->check(q->in->params, t, y);
}

static int quad_switches(void *p, double t, const double *y, double *g)
{
	ema_quad *q = p;

	return q->in->switches(q->in->params, t, y, g);
}

/* The augmented system of the model's system in (the top). */
static ema_system quad_system(const ema_system *in, ema_quad *q)
{
	ema_system s = *in;

	s.dim = EMA_QUAD_DIM;
	s.n_passive = EMA_QUAD_DIM - in->dim;	/* quad_rhs reads the state only */
	s.params = q;
	s.rhs = quad_rhs;
	s.jac = in->jac ? quad_jac : NULL;
	s.segment = quad_segment;
	s.next_event = in->next_event ? quad_next_event : NULL;
	s.check = in->check ? quad_check : NULL;
	s.switches = in->switches ? quad_switches : NULL;
	return s;
}


int ema_quad_setup(ema_quad *q, const ema_stepper_type *type,
		   const ema_system *in, double t_a, double t_b, double f_b,
		   int direct, int force_augment, ema_tol *tol, double *qatol,
		   ema_system *aug)
{
	memset(q, 0, sizeof *q);
	q->in = in;
	q->t_a = t_a;
	q->t_b = t_b;
	q->f_b = f_b;
	q->direct = direct;
	if (type->nodes && !force_augment) {
		q->nodes = type->nodes;
		return EMA_QUAD_NODES;
	}
	{
		/* the exact norm compensation of the top for a stepper without
		 * nodes; for one with nodes (measurements only) the norms are
		 * diluted */
		const double f = type->nodes ? 1.0 : 0.5;
		for (int i = 0; i < EMA_QUAD_DIM; i++)
			qatol[i] = i < EMA_NSTATE ? f * tol->atol[i] : EMA_QUAD_ATOL;
		tol->rtol = f * tol->rtol;
		tol->atol = qatol;
	}
	*aug = quad_system(in, q);
	return EMA_QUAD_AUGMENTED;
}

int ema_quad_step(ema_quad *q, double t0, double t1,
		  int (*eval)(void *ctx, double t, double *x), void *ctx)
{
	const double hs = t1 - t0;
	double g[EMA_QUAD_N], x[EMA_NDOF];
	int rc;

	for (int i = 0; i < q->nodes->n; i++) {
		/* a node at c = 1 is the step end exactly */
		double t = q->nodes->c[i] == 1.0 ? t1 : t0 + q->nodes->c[i] * hs;
		if ((rc = eval(ctx, t, x)))
			return rc;
		ema_quad_integrands(q, t, x, g);
		for (size_t k = 0; k < EMA_QUAD_N; k++)
			ema_neumaier(&q->qsum[k], &q->qcomp[k],
				     hs * q->nodes->b[i] * g[k]);
	}
	return EMA_OK;
}

void ema_quad_integral(const ema_quad *q, const double *yq, int ch, int h,
		       double *re, double *im)
{
	const size_t k = ema_quad_index(ch, h);

	if (q->nodes) {
		*re = q->qsum[k] + q->qcomp[k];
		*im = q->qsum[k + 1] + q->qcomp[k + 1];
	} else {
		*re = yq[k];
		*im = yq[k + 1];
	}
}
