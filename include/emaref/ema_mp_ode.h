/* ema_mp_ode.h - the stepper type object and the driver over MPFR
 * vectors: the shape of ema_ode.h for the integrators that run at a
 * run-time working precision.
 *
 * The type object has the fields of ema_stepper_type, over vectors of
 * __mpfr_struct (common/ema_mp_system.h), with the one ema_tol and the one
 * ema_stats of ema_ode.h; alloc also takes the working precision, and
 * dense returns a status because it may evaluate the right-hand side (a
 * re-step, for a method without an interpolant).  The driver, written
 * once for every MPFR stepper, steps exactly onto every event time of the
 * system, every caller's tstop and every sample time t = n / sample_rate,
 * so samples are step end points and carry no interpolation error, and
 * locates state events (zeros of the system's switching functions) on the
 * stepper's dense output (ema_mp_drive below).
 *
 * Ownership: the driver allocates the stepper with type->alloc at the
 * precision of y and frees it before returning; the caller owns y, the
 * tolerances and the stop times.
 */
#ifndef EMA_MP_ODE_H
#define EMA_MP_ODE_H

#include "ema_export.h"
#include <stddef.h>
#include <mpfr.h>

#include "ema_mp_system.h"
#include "ema_ode.h"		/* ema_tol, ema_stats, ema_quad_nodes */

#ifdef __cplusplus
extern "C" {
#endif

typedef struct ema_mp_stepper_type {
	const char *name;
	int order;		/* order of the propagated solution; 0 = variable */
	int err_order;		/* of the error estimate's lower member; 0 = variable */
	/* a stepper for dimension dim at prec bits */
	int (*alloc)(void **state, size_t dim, mpfr_prec_t prec);
	/* One attempt from (t, y) of size h (h_d: h as a double).  On
	 * success returns 0, writes y_new and *err (accept when <= 1) and
	 * keeps what dense output and accept() need: t and y must stay
	 * unchanged until the next attempt.  Never modifies y.  Other
	 * return values are the right-hand side's status. */
	int (*step)(void *state, const ema_mp_system *sys, const ema_tol *tol,
		    mpfr_srcptr t, mpfr_srcptr h, double h_d, mpfr_srcptr y,
		    mpfr_ptr y_new, double *err, ema_stats *st);
	/* the attempt just made is accepted: its dense output becomes current
	 * and the stepper's own statistics (columns) are counted in st,
	 * whose steps already include it */
	void (*accept)(void *state, ema_stats *st);
	/* y(t) for t in the interval of the last attempt, which was
	 * accepted (before the next attempt), from its dense output;
	 * right-hand sides it needs are counted in st->root_rhs_evals.
	 * Returns 0 or the right-hand side's status. */
	int (*dense)(void *state, mpfr_srcptr t, mpfr_ptr y, ema_stats *st);
	/* forget carried information */
	void (*reset)(void *state);
	/* new step size after an attempt of size h with error norm err */
	double (*propose)(void *state, double h, double err, int accepted);
	void (*free)(void *state);
	/* its natural quadrature, or NULL (ema_ode.h) */
	const ema_quad_nodes *nodes;
} ema_mp_stepper_type;

/* A view of the last accepted step, handed to step observers. */
typedef struct ema_mp_step_view {
	mpfr_srcptr t0, t1;
	const ema_mp_stepper_type *type;
	void *state;
	const ema_mp_system *sys;
	ema_stats *st;
} ema_mp_step_view;

/* y(t) at t in [v->t0, v->t1] from the step's dense output. */
EMAREF_API int ema_mp_step_eval(const ema_mp_step_view *v, mpfr_srcptr t, mpfr_ptr y);

typedef struct ema_mp_drive_opts {
	mpfr_srcptr t0, t1;	/* integrate over [t0, t1] (t1 > t0) */
	double h0;		/* first step (0: (t1 - t0) / 64 capped by hmax) */
	double hmax;		/* 0: t1 - t0 */
	unsigned long max_steps;	/* 0: 10 000 000 */
	/* extra stop times, sorted, n_tstops values (stepped onto like
	 * events, and counted in events as ema_drive counts them) */
	mpfr_srcptr tstops;
	size_t n_tstops;
	/* samples at t = n / sample_rate in [t0, sample_end) (sample_end NULL:
	 * t1; 0 rate = none): on_sample receives y and dy/dt evaluated in the
	 * segment that starts at t (a sample exactly on an event belongs to
	 * the later segment) */
	double sample_rate;
	mpfr_srcptr sample_end;
	int (*on_sample)(void *ctx, mpfr_srcptr t, mpfr_srcptr y,
			 mpfr_srcptr dydt);
	/* after every accepted step, before y moves to its end */
	int (*on_step)(void *ctx, const ema_mp_step_view *v);
	void *ctx;
	/* optional: called on landing on a located zero of switching function
	 * i at t (dir = +1 rising, -1 falling), with ctx */
	int (*on_crossing)(void *ctx, mpfr_srcptr t, int i, int dir);
	/* 1: ignore the system's switching functions (to measure what locating
	 * them is worth) */
	int no_switches;
} ema_mp_drive_opts;

/* Integrate sys from o->t0 to o->t1 with type at the precision of y[0].
 * y holds y(t0) on entry and y(t1) on success.  Event times strictly
 * inside (t0, t1), tstops and sample times are stepped onto exactly;
 * segment() is called for each interval between consecutive stops.
 *
 * State events.  After each accepted step (t, y) -> (t + H, y1) the
 * switching functions are evaluated at the step end (with the segment's
 * structure, the left limit); where g_i changed sign the step is
 * discarded and the zero is located in (t, t + H) by the Illinois
 * variant of regula falsi on G(s) = g_i(s, y(s)), y(s) from the step's
 * dense output (for GBS a fixed-column re-step from (t, y) to s: one
 * before the zero is as accurate as the accepted step, one past it
 * straddles the zero only by s - zero).  The iteration stops when the
 * bracket is below 2^-(prec-8) max(|t|, H) or |G| below 2^-(prec-16) of
 * its end values: the zero of G is found to working precision, and its
 * distance from the exact crossing time is that of the solution.  The
 * earliest zero of all components that changed sign becomes a stop (the
 * first point of the bracket past the zero), is stepped onto under the
 * usual error control, and the integration restarts there with the
 * component's new sign.  Limitation: an even number of zeros of one g_i
 * inside one step (a graze) is not seen.
 *
 * Returns 0, EMA_ECONFIG (bad interval or options), EMA_ESTEP (step
 * underflow), EMA_EMAXSTEP, EMA_EDIVERGE (a non-finite value), or a
 * callback's status.  st is zeroed first. */
EMAREF_API int ema_mp_drive(const ema_mp_stepper_type *type, const ema_mp_system *sys,
			    const ema_tol *tol, const ema_mp_drive_opts *o, mpfr_ptr y,
			    ema_stats *st);

/* Look up an MPFR stepper by name ("mpfr-gbs"); NULL if unknown. */
EMAREF_API const ema_mp_stepper_type *ema_mp_stepper_lookup(const char *name);
/* NULL-terminated list of the registered MPFR steppers. */
EMAREF_API extern const ema_mp_stepper_type *const ema_mp_steppers[];

#ifdef __cplusplus
}
#endif

#endif
