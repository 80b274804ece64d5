/* ema_radau5_priv.h - what the two files of the RADAU5 stepper share
 * (solvers/: ema_radau5.c, the step, controller, dense output and type
 * object; ema_radau5_newton.c, the coefficients and the Jacobian with the
 * factorisations and solves of the iteration matrices): the options with
 * [R5]'s defaults, the stepper's state, and the prototypes of the linear
 * algebra.  Not installed; not part of the library's interface.
 */
#ifndef EMA_RADAU5_PRIV_H
#define EMA_RADAU5_PRIV_H

#include "ema_radau5.h"

#include <stddef.h>

#include <gsl/gsl_matrix.h>
#include <gsl/gsl_permutation.h>
#include <gsl/gsl_vector.h>

/* ---- options with [R5]'s defaults ------------------------------------ */

/* Maximal number of Newton iterations per step (R5 IWORK(3)). */
#define RADAU_NIT 7
/* Safety factor of the step-size controller (R5 WORK(2)). */
#define RADAU_SAFE 0.9
/* Step ratio bounds 0.2 <= h_new/h <= 8 (R5 WORK(8), WORK(9)), written as
 * the bounds of quot = h/h_new. */
#define RADAU_FACL 5.0
#define RADAU_FACR 0.125
/* Jacobian reuse: after an accepted step whose Newton contraction rate
 * theta is <= RADAU_THET the Jacobian is kept for the next step (R5
 * WORK(3), 0.001); otherwise it is recomputed at the new point. */
#define RADAU_THET 0.001
/* LU reuse: when theta <= RADAU_THET and the controller's ratio
 * h_new/h lies in [RADAU_QUOT1, RADAU_QUOT2] the step size is left
 * unchanged so that the LU factors can be reused (R5 WORK(5), WORK(6)). */
#define RADAU_QUOT1 1.0
#define RADAU_QUOT2 1.2
/* Upper bound of the Newton stopping tolerance fnewt, the kappa of
 * [HW §IV.8] (R5 WORK(4): max(10 uround/rtol, min(0.03, sqrt(rtol)))). */
#define RADAU_FNEWT_MAX 0.03
/* A contraction rate at or above this value means divergence (R5). */
#define RADAU_THETA_DIVERGE 0.99
/* Step-size factor after a Newton failure without a better estimate, and
 * after a rejection of the very first step (R5). */
#define RADAU_FAIL_FAC 0.5
#define RADAU_FIRST_REJECT_FAC 0.1
/* Floors of R5: the error norm used by the controller, and the previous
 * error of Gustafsson's controller. */
#define RADAU_ERR_FLOOR 1e-10
#define RADAU_ERRACC_FLOOR 1e-2
/* Finite-difference column step sqrt(eps max(1e-5, |y_j|)) (R5). */
#define RADAU_FD_FLOOR 1e-5

/* ---- state ----------------------------------------------------------- */

typedef struct radau_state {
	size_t n;
	ema_radau_coef k;

	/* f(t_f0, y_f0), reused while step() is called from the same point */
	double *f0, *y_f0, t_f0;
	int f0_ok;

	/* the current attempt */
	double *z[3];		/* stage increments Y_i - y0 */
	double *w[3];		/* transformed increments T^-1 Z */
	double *f[3];		/* stage right-hand sides */
	double *yw, *fw;	/* a state and its rhs (stages, FD, estimate) */
	double *e, *f2e;	/* error estimate, sum dd_i z_i / h */
	double *scal;		/* Newton scale atol + rtol |y0| (internal tol) */
	double *ynew;
	double t_try, h_try;
	int pending;		/* an attempt succeeded and was not accepted */
	int failed;		/* the last attempt returned EMA_ERETRY */
	double h_fail;		/* size suggested after that failure */
	int newt;		/* Newton iterations of the last attempt */
	double theta;		/* its contraction rate */
	double faccon;		/* eta = theta/(1-theta), carried over [HW §IV.8] */

	/* Jacobian and iteration matrices */
	gsl_matrix *jac, *e1;
	gsl_permutation *p1, *p2;
	gsl_vector *v1;
	gsl_matrix_complex *e2;
	gsl_vector_complex *v2;
	int jac_ok;		/* jac may be used at the next step's y0 */
	int jac_fresh;		/* jac was evaluated at the current y0 */
	int lu_ok;
	double h_lu;		/* step size of the factors in e1, e2 */

	/* the last accepted step: collocation polynomial in Newton form */
	double *cont;		/* 4n */
	double xsol, hsol;
	int extrap_ok;		/* cont may seed Newton (no reset since) */
	int first_ever;		/* no step accepted since alloc */
	int first_seg;		/* no step accepted since alloc or reset */

	/* controller */
	int ctrl_reject;	/* the last attempt was rejected or failed */
	int have_gus;
	double hacc, erracc;	/* Gustafsson: last accepted h and error */
} radau_state;

/* ---- linear algebra (ema_radau5_newton.c) ---------------------------- */

/* df/dy at (t, y) into s->jac (s->f0 = f(t, y) when differenced); 0 or
 * the right-hand side's or sys->jac's error. */
int ema_radau_jacobian(radau_state *s, const ema_system *sys, double t,
		       const double *y, ema_stats *st);
/* Factor E1 and E2 for step size h; 0, or 1 when singular. */
int ema_radau_decomp(radau_state *s, double h, ema_stats *st);
/* x := E1^-1 x; 0 or nonzero on a GSL failure. */
int ema_radau_solve_real(radau_state *s, double *x);
/* xr + i xi := E2^-1 (xr + i xi); 0 or nonzero on a GSL failure. */
int ema_radau_solve_complex(radau_state *s, double *xr, double *xi);

#endif
