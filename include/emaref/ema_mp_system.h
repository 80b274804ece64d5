/* ema_mp_system.h - the MPFR system interface: what the MPFR model hands
 * to an MPFR integrator, beside ema_system.h for doubles.
 *
 * The MPFR model (reference/ema_mp_model.h) includes this header and
 * nothing of solvers/; the MPFR integrators (solvers/ema_mp_ode.h)
 * integrate any system handed to them through it.  The callbacks mirror
 * ema_system's over vectors of MPFR numbers, and the events are described
 * in solvers/ema_ode.h and ema_mp_ode.h.
 *
 * Vectors are arrays of __mpfr_struct (element i is y + i), owned by the
 * caller and initialised at a precision of its choice (normally the
 * integrator's working precision); ema_mp_vec_new / ema_mp_vec_free
 * allocate and release them.
 */
#ifndef EMA_MP_SYSTEM_H
#define EMA_MP_SYSTEM_H

#include "ema_export.h"
#include <stddef.h>
#include <mpfr.h>

#include "ema_system.h"		/* the double system this one mirrors */

#ifdef __cplusplus
extern "C" {
#endif

/* A system y' = f(t, y) in MPFR.  All callbacks return 0 or a negative
 * ema_status (the error recorded). */
typedef struct ema_mp_system {
	size_t dim;
	void *params;
	/* dy/dt at (t, y), dim values written to dydt */
	int (*rhs)(void *params, mpfr_srcptr t, mpfr_srcptr y, mpfr_ptr dydt);
	/* optional: fix the piecewise structure for t in [t0, t1] (t1 may be
	 * +Inf); every rhs until the next call uses it, end points included */
	int (*segment)(void *params, mpfr_srcptr t0, mpfr_srcptr t1);
	/* optional: smallest switching time strictly greater than t into
	 * t_next (+Inf if none); a pure function of t */
	int (*next_event)(void *params, mpfr_srcptr t, mpfr_ptr t_next);
	/* optional state events: nswitch (any number) switching
	 * functions of the current segment, written to g[0..nswitch-1]; each
	 * must be continuous in t along a solution inside a segment, and the
	 * right-hand side smooth wherever every g_i != 0.  nswitch = 0 or
	 * switches = NULL: none. */
	size_t nswitch;
	int (*switches)(void *params, mpfr_srcptr t, mpfr_srcptr y, mpfr_ptr g);
} ema_mp_system;

/* n values at prec bits, all +0 (NULL on failure); free them (NULL
 * accepted). */
EMAREF_API mpfr_ptr ema_mp_vec_new(size_t n, mpfr_prec_t prec);
EMAREF_API void ema_mp_vec_free(mpfr_ptr v, size_t n);

#ifdef __cplusplus
}
#endif

#endif
