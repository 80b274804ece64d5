/* ema_system.h - the system interface: what a model hands to an integrator.
 *
 * The models in reference/ include this header and nothing of solvers/; the
 * integrators in solvers/ integrate any system handed to them through it.
 * Piecewise-smooth systems and their events are described in ema_ode.h.
 * The MPFR counterpart is ema_mp_system.h.
 */
#ifndef EMA_SYSTEM_H
#define EMA_SYSTEM_H

#include "ema_export.h"
#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct ema_system {
	size_t dim;
	void *params;
	/* dy/dt at (t, y); 0 or a negative ema_status */
	int (*rhs)(void *params, double t, const double *y, double *dydt);
	/* optional: df/dy, row-major dim x dim; NULL = finite differences */
	int (*jac)(void *params, double t, const double *y, double *dfdy);
	/* optional: fix the piecewise structure for t in [t0, t1] */
	int (*segment)(void *params, double t0, double t1);
	/* optional: smallest switching time strictly greater than t, or
	 * INFINITY; must be a pure function of t */
	double (*next_event)(void *params, double t);
	/* optional: EMA_EDIVERGE (with a message naming the quantity) when y
	 * has left the system's physical range at t */
	int (*check)(void *params, double t, const double *y);
	/* optional state events: nswitch (any number) switching
	 * functions g_i(t, y) of the current segment; the right-hand side is
	 * smooth wherever every g_i != 0.  The driver locates a sign change
	 * inside an accepted step on the step's dense output, discards the
	 * step and steps exactly onto the zero instead (opts.no_switches
	 * turns this off). */
	size_t nswitch;
	int (*switches)(void *params, double t, const double *y, double *g);
	/* optional: the last n_passive of the dim components are read by no
	 * right-hand side (their derivative is a function of the others and
	 * t, e.g. quadrature components): a stepper may leave their values
	 * at intermediate stages uncomputed and interpolate them linearly
	 * in its dense output (dop853 does); their step-end values are
	 * exact; 0 = none */
	size_t n_passive;
} ema_system;

#ifdef __cplusplus
}
#endif

#endif
