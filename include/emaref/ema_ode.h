/* ema_ode.h - the system interface, the stepper type object and the driver.
 *
 * Everything in solvers/ integrates any system handed to it through
 * ema_system and knows nothing of ball screws.  The layout follows GSL's
 * ode-initval2: a stepper type object (name, order, alloc, step, dense
 * output, free), a step-size controller kept apart from the step, and a
 * driver written once for every stepper.
 *
 * Piecewise-smooth systems.  A system may have known switching times
 * ("events", the tstops of DifferentialEquations.jl).  The driver asks
 * next_event() for them, steps exactly onto each one, calls segment(t0, t1)
 * before integrating the segment between two consecutive stops (the system
 * then evaluates every right-hand side with that segment's structure, its
 * end point included: the left limit), and restarts the stepper there, so
 * no stage straddles an event and a carried FSAL derivative is recomputed.
 * segment(NAN, NAN) asks the system to decide its structure from t on every
 * evaluation instead (used only by the paper's fixed-step setup).
 *
 * The MPFR integrators have the same shape over MPFR vectors
 * (ema_mp_ode.h) and share ema_tol, ema_stats and ema_quad_nodes with it.
 *
 * Ownership: the driver allocates nothing the caller must free; steppers
 * are allocated by type->alloc and freed by type->free (NULL accepted).
 */
#ifndef EMA_ODE_H
#define EMA_ODE_H

#include "ema_export.h"
#include <stddef.h>

#include "ema_system.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Work counters, one record for every integrator, double and MPFR
 * (ema_mp_ode.h).  Every stepper and driver fills those that apply to it
 * and leaves the others 0. */
typedef struct ema_stats {
	unsigned long steps;		/* accepted steps */
	unsigned long rejected;		/* rejected step attempts */
	unsigned long rhs_evals;	/* right-hand sides inside steps */
	unsigned long sample_evals;	/* right-hand sides for outputs */
	unsigned long jac_evals;
	unsigned long lu_decomps;
	unsigned long newton_iters;
	unsigned long events;		/* event times stepped onto */
	unsigned long crossings;	/* switching zeros stepped onto */
	double h_min_used, h_max_used;
	/* MPFR driver: the root finder's re-steps on the dense output and
	 * their right-hand sides (not in rhs_evals), the most iterations for
	 * one zero */
	unsigned long root_steps, root_rhs_evals;
	int root_iter_max;
	/* variable-order steppers: the extrapolation column (order 2 column
	 * for GBS) of the accepted steps, smallest, largest and mean */
	int column_min, column_max;
	double column_mean;
} ema_stats;

/* s += p for the statistics of two pieces of one run (counts summed,
 * extremes and the mean column combined). */
EMAREF_API void ema_stats_add(ema_stats *s, const ema_stats *p);

/* Tolerances: error_i is scaled by atol[i] + rtol * max(|y_i|, |ynew_i|).
 * The same record serves the MPFR integrators. */
typedef struct ema_tol {
	double rtol;
	const double *atol;	/* dim values, owned by the caller */
} ema_tol;

/* A stepper's natural quadrature: the nodes c_i in (0, 1] and weights b_i
 * of the quadrature its step applies to a component whose derivative does
 * not depend on the state's own components (Q' = g(t, y)), so that
 * Q(t1) = Q(t0) + h sum_i b_i g(t0 + c_i h, y(t0 + c_i h)) with y from
 * the step's dense output is exactly the solution the stepper would give
 * for Q as an extra component (e.g. Radau IIA for radau5: the collocation
 * polynomial is the dense output).  NULL in a type object: the stepper has
 * none that its dense output reproduces, so such integrals ride along as
 * extra ODE components (validation/run/ema_quad.h). */
typedef struct ema_quad_nodes {
	int n;
	const double *c, *b;
} ema_quad_nodes;

/* Weighted RMS norm of err against the scale built from y0 and y1. */
EMAREF_API double ema_err_norm(size_t n, const double *err, const double *y0,
			       const double *y1, const ema_tol *tol);

typedef struct ema_stepper_type {
	const char *name;
	int order;		/* order of the propagated solution */
	int err_order;		/* order of the error estimate's lower member */
	int (*alloc)(void **state, size_t dim);
	/* One attempt from (t, y) of size h.  On success returns 0, writes
	 * y_new and *err, the error norm (accept when <= 1), and keeps what
	 * complete(), dense output and accept() need.  Never modifies y.  Returns
	 * EMA_ERETRY when the step could not be formed (e.g. Newton did not
	 * converge): retry smaller.  Other negative values are fatal. */
	int (*step)(void *state, const ema_system *sys, const ema_tol *tol,
		    double t, double h, const double *y, double *y_new,
		    double *err, ema_stats *st);
	/* Optional (NULL: nothing to do): the work only an attempt that will
	 * be accepted needs, done after step() and before accept() -- see
	 * ema_step_accept().  dop853: the FSAL stage and the dense output's
	 * three extra stages, so that a rejected attempt costs 11 right-hand
	 * sides, as in DOP853.  Returns 0, EMA_ERETRY (the caller treats the
	 * attempt as rejected) or a fatal error. */
	int (*complete)(void *state, const ema_system *sys, ema_stats *st);
	/* the attempt just made is accepted: its dense output becomes current */
	void (*accept)(void *state);
	/* y(t) for t in the last accepted step, from its dense output */
	void (*dense)(void *state, double t, double *y);
	/* forget carried information (FSAL derivative, Jacobian) at an event */
	void (*reset)(void *state);
	/* new step size after an attempt of size h with error norm err */
	double (*propose)(void *state, double h, double err, int accepted);
	void (*free)(void *state);
	/* its natural quadrature, or NULL (ema_quad_nodes above) */
	const ema_quad_nodes *nodes;
} ema_stepper_type;

/* A view of the last accepted step, handed to step observers. */
typedef struct ema_step_view {
	double t0, t1;
	const ema_stepper_type *type;
	void *state;
	const ema_system *sys;
} ema_step_view;

/* Accept the attempt just made: T->complete (when the type has one), then
 * T->accept.  Every caller of step() that accepts an attempt goes through
 * this.  Returns complete()'s result; the attempt is accepted only on 0. */
EMAREF_API int ema_step_accept(const ema_stepper_type *T, void *state,
			       const ema_system *sys, ema_stats *st);

/* y(t) at t in [v->t0, v->t1] from the step's dense output. */
EMAREF_API void ema_step_eval(const ema_step_view *v, double t, double *y);

typedef struct ema_drive_opts {
	double t0, t1;
	double h0;		/* first step; 0 = automatic (Hairer's hinit) */
	double hmax;		/* 0 = t1 - t0 */
	double hmin_rel;	/* underflow when h < hmin_rel * |t| (0 = 16 eps) */
	unsigned long max_steps;	/* 0 = 100 000 000 */
	/* fixed-step mode: h = fixed_h, no error control, no event
	 * alignment; the system decides its structure from t (segment(NAN,NAN)) */
	int fixed;
	double fixed_h;
	/* extra stop times, sorted; stepped onto like events */
	const double *tstops;
	size_t n_tstops;
	/* samples at t = n / sample_rate in [t0, t1) (sample_rate 0 = none);
	 * on_sample receives y and dy/dt evaluated in the sample's segment */
	double sample_rate;
	int (*on_sample)(void *ctx, double t, const double *y,
			 const double *dydt);
	/* after every accepted step */
	int (*on_step)(void *ctx, const ema_step_view *v);
	/* 1: ignore the system's switching functions */
	int no_switches;
	/* at every stop time (events and tstops), after the segment closes */
	int (*on_stop)(void *ctx, double t, const double *y);
	void *ctx;
} ema_drive_opts;

/* Integrate sys from o->t0 to o->t1.  y holds y(t0) on entry and y(t1)
 * on success.  Returns 0, or EMA_EDIVERGE (non-finite state or the
 * system's check failed), EMA_ESTEP (step-size underflow), EMA_EMAXSTEP,
 * or an error from a callback; the message names time and quantity.
 * st is zeroed first. */
EMAREF_API int ema_drive(const ema_stepper_type *type, const ema_system *sys,
			 const ema_tol *tol, const ema_drive_opts *o, double *y,
			 ema_stats *st);

/* Look up a stepper by name ("rk45", "radau5", ...); NULL if unknown. */
EMAREF_API const ema_stepper_type *ema_stepper_lookup(const char *name);
/* NULL-terminated list of the registered steppers. */
EMAREF_API extern const ema_stepper_type *const ema_steppers[];

#ifdef __cplusplus
}
#endif

#endif
