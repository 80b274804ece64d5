/* ema_quad.h - the quadrature components of the exact harmonics: the
 * 2 x 8 x 3 integrals Q_{ch,h} = int x_ch(t) exp(-i w_h (t - t_a)) dt over
 * the window [t_a, t_b] solved with the state, so that they carry the
 * integrator's own order at step points.  The one module that appends
 * them: it asks the stepper type for its natural quadrature (type->nodes,
 * solvers/ema_ode.h) and either integrates them at those nodes on each
 * step's dense output or appends them to the system as extra components
 * (ema_quad.c explains both and why the steps do not change).
 *
 * Ownership: an ema_quad is the caller's (no allocation); the augmented
 * system it builds points into it and into the model's system.
 */
#ifndef EMA_QUAD_H
#define EMA_QUAD_H

#include <stddef.h>

#include "ema_model.h"
#include "ema_ode.h"

#define EMA_QUAD_NHARM 3
/* quadrature components: Q_{ch,h} (re, im) at EMA_NSTATE + ema_quad_index() */
#define EMA_QUAD_N (2 * EMA_NDOF * EMA_QUAD_NHARM)
#define EMA_QUAD_DIM (EMA_NSTATE + EMA_QUAD_N)
/* absolute tolerance of an appended component: its scaled error squared
 * underflows to exactly 0 (ema_quad.c) */
#define EMA_QUAD_ATOL 1e200

enum ema_quad_mode {
	EMA_QUAD_AUGMENTED = 1,	/* extra ODE components */
	EMA_QUAD_NODES = 2	/* the stepper's quadrature on its dense output */
};

typedef struct ema_quad {
	const ema_system *in;
	double t_a, t_b, f_b;
	int in_window;		/* the current segment lies in [t_a, t_b] */
	int direct;		/* integrand: acceleration (else velocity) */
	double J[EMA_NSTATE * EMA_NSTATE];	/* model Jacobian workspace */
	const ema_quad_nodes *nodes;	/* EMA_QUAD_NODES: the stepper's */
	double qsum[EMA_QUAD_N], qcomp[EMA_QUAD_N];	/* Neumaier sums */
} ema_quad;

/* Prepare q for the stepper type over the model's system in, window
 * [t_a, t_b] (both must be driver stops), f_b the fundamental, direct:
 * the integrand is the acceleration (else the velocity).  Returns
 * EMA_QUAD_NODES, or EMA_QUAD_AUGMENTED (type without nodes, or
 * force_augment) after writing the augmented system to *aug and the
 * compensated tolerance into *tol (its atol then points to qatol,
 * EMA_QUAD_DIM values the caller provides). */
int ema_quad_setup(ema_quad *q, const ema_stepper_type *type,
		   const ema_system *in, double t_a, double t_b, double f_b,
		   int direct, int force_augment, ema_tol *tol, double *qatol,
		   ema_system *aug);

/* EMA_QUAD_NODES: add the quadrature of one accepted step [t0, t1] inside
 * the window; eval(ctx, t, x) gives the integrand's 8 channels at t from
 * the step's dense output.  Returns 0 or eval's status. */
int ema_quad_step(ema_quad *q, double t0, double t1,
		  int (*eval)(void *ctx, double t, double *x), void *ctx);

/* The integral Q_{ch,h} (h = 0 .. 2 for harmonics 1 .. 3): from the
 * appended components yq (EMA_QUAD_AUGMENTED; the state's components
 * EMA_NSTATE.. at t_b) or from the node sums. */
void ema_quad_integral(const ema_quad *q, const double *yq, int ch, int h,
		       double *re, double *im);

/* The integrands x_ch exp(-i w_h (t - t_a)) into g[EMA_QUAD_N]. */
void ema_quad_integrands(const ema_quad *q, double t, const double *x,
			 double *g);
size_t ema_quad_index(int ch, int h);

/* Neumaier's compensated *s += v (*c the compensation). */
void ema_neumaier(double *s, double *c, double v);

#endif
