/* ema_radau5.h - the three-stage Radau IIA method of order 5 (RADAU5 of
 * Hairer & Wanner), an implicit, L-stable integrator independent of the
 * explicit rk45.
 *
 * ema_radau5_type ("radau5") is a stepper of ema_ode.h: simplified Newton
 * iterations on the transformed stage equations (one real and one complex
 * n x n LU per step size), the stiffly filtered error estimate of
 * HW II (8.20), Gustafsson's predictive step-size controller in propose(),
 * and the collocation polynomial as dense output.  The Jacobian is
 * sys->jac when the system provides one, else forward differences.
 *
 * Tolerance convention (issue 10).  RADAU5 does not use the user's
 * tolerances as given: its error estimate is of order 3 (h^4 locally)
 * while the solution is of order 5, and it tightens rtol to
 * 0.1 rtol^(2/3).  Measured on the paper case against the shipped MPFR
 * reference (largest |d|/RMS of the 8 accelerations, `emaref verify`
 * section 2; the filter and Newton variants with temporary builds, see
 * the issue-10 report), that map makes the
 * error fall like rtol^0.7 and leaves it 7 to 110 times that of rk45 at
 * rtol 1e-8 .. 1e-12 (1.0e-4 .. 1.6e-7 against 1.4e-5 .. 1.4e-9).  The
 * stiff filter of HW (8.20) is not the cause (the unfiltered estimate
 * h/gamma (f0 + sum dd_i z_i / h) gives the same errors within 30 %), nor
 * is the Newton stopping rule (fnewt / 1000: within a factor 1.4), nor a
 * step cap (none is set; h stays below 1.1e-3 s).  With the error estimate held
 * to (rtol, atol) as given the error falls like rtol^1.07 and is 2 to 14
 * times below rk45's from 1e-6 to 1e-12 (1.0e-10 at 1e-12), at about
 * three times rk45's right-hand sides at 1e-12.  So
 * ema_radau_internal_rtol(rtol) = rtol now and
 * ema_radau_internal_atol(atol, rtol) = atol; both remain so that every
 * report states the tolerance the estimate is held to.
 *
 * Ownership: type->alloc allocates the whole workspace (GSL matrices and
 * permutations included); type->free (NULL accepted) releases it.  The
 * step allocates nothing.
 */
#ifndef EMA_RADAU5_H
#define EMA_RADAU5_H

#include "ema_export.h"
#include "ema_ode.h"

#ifdef __cplusplus
extern "C" {
#endif

EMAREF_API extern const ema_stepper_type ema_radau5_type;

/* The tolerance the error estimate is held to: rtol itself (RADAU5's
 * 0.1 rtol^(2/3) dropped, see above), for rtol > 10 DBL_EPSILON (the step
 * rejects smaller rtol with EMA_ECONFIG). */
EMAREF_API double ema_radau_internal_rtol(double rtol);
/* atol * ema_radau_internal_rtol(rtol) / rtol: the internal absolute
 * tolerance, keeping the user's ratio atol/rtol. */
EMAREF_API double ema_radau_internal_atol(double atol, double rtol);

/* The method's coefficients as computed at allocation from sqrt(6) and
 * the cube roots of 9 and 81 (exposed for the unit tests).  T^-1 A^-1 T =
 * [[gamma, 0, 0], [0, alpha, -beta], [0, beta, alpha]]; the first column
 * of T has unit 2-norm and its third row is (t31, 1, 0), the normalisation
 * of the RADAU5 code. */
typedef struct ema_radau_coef {
	double c[3];		/* nodes (4 -+ sqrt 6)/10, 1 */
	double a[3][3];		/* Radau IIA matrix; b = a[2] */
	double gamma;		/* real eigenvalue of A^-1 */
	double alpha, beta;	/* complex pair alpha +- i beta of A^-1 */
	double t[3][3], ti[3][3];	/* T and T^-1 */
	double dd[3];		/* error-estimate weights, HW II (8.19) / gamma0 */
} ema_radau_coef;

EMAREF_API void ema_radau_coefficients(ema_radau_coef *k);

#ifdef __cplusplus
}
#endif

#endif
