/* ema_quad.h - the quadrature components of the exact harmonics: the
 * 2 x 8 x 3 integrals Q_{ch,h} = int x_ch(t) exp(-i w_h (t - t_a)) dt over
 * the window [t_a, t_b] solved with the state, so that they carry the
 * integrator's own order at step points.  The one module that appends
 * them: it asks the stepper type for its natural quadrature (type->nodes,
 * solvers/ema_ode.h) and either integrates them at those nodes on each
 * step's dense output or appends them to the system as extra components
 * (ema_quad.c explains both and why the steps do not change).
 *
 * The MPFR path (ema_mp_quad, ema_quad_mp.c) appends the Fourier
 * integrals of the accelerations, C + i S = int a_ch exp(+i w_h (t - t_a))
 * dt with the kernel in MPFR, as extra components for a stepper without
 * natural quadrature (every registered MPFR stepper: the GBS extrapolation
 * has no interpolant to put nodes on); the component layout is the
 * double one (ema_quad_index).
 *
 * Ownership: an ema_quad is the caller's (no allocation); the augmented
 * system it builds points into it and into the model's system.  An
 * ema_mp_quad's MPFR numbers are initialised by ema_mp_quad_init and
 * released by ema_mp_quad_clear (a zeroed record accepted).
 */
#ifndef EMA_QUAD_H
#define EMA_QUAD_H

#include <stddef.h>

#include <mpfr.h>

#include "ema_model.h"
#include "ema_mp_ode.h"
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

/* ---- MPFR ---------------------------------------------------------- */

#define EMA_MP_QUAD_DIM (EMA_NSTATE + EMA_QUAD_N)

typedef struct ema_mp_quad {
	const ema_mp_system *in;	/* the model's system, dimension 16 */
	ema_mp_system sys;		/* the augmented one, EMA_MP_QUAD_DIM */
	int active;			/* the current segment lies in the window */
	int init;
	mpfr_t ta, tb, Tb, w1, ang;	/* window, period, 2 pi / T_b */
	mpfr_t c[EMA_QUAD_NHARM + 1], s[EMA_QUAD_NHARM + 1];	/* kernels */
} ema_mp_quad;

/* Append the integrals over [t_a, t_a + K T_b] (window ends are made
 * events of the augmented system, so they are stops) to the model's
 * system in, at prec bits, for the stepper type.  Returns 0, or
 * EMA_ECONFIG for a stepper with natural quadrature nodes (not
 * implemented on the MPFR path), a system of another dimension, or K < 1. */
int ema_mp_quad_init(ema_mp_quad *q, const ema_mp_stepper_type *type,
		     const ema_mp_system *in, mpfr_prec_t prec, double t_a,
		     mpfr_srcptr Tb, int K);
void ema_mp_quad_clear(ema_mp_quad *q);

#endif
