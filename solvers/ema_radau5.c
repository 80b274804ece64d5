/* ema_radau5.c - three-stage Radau IIA (order 5, stiffly accurate,
 * L-stable) as an ema_stepper_type.
 *
 * References:
 *   [HW]  E. Hairer, G. Wanner, Solving Ordinary Differential Equations II,
 *         Stiff and Differential-Algebraic Problems, 2nd ed., Springer 1996,
 *         §IV.5 (Radau IIA, Table 5.6), §IV.8 (implementation of implicit
 *         Runge-Kutta methods: the simplified Newton iteration on the
 *         transformed system, its convergence control and stopping
 *         criterion, starting values, (8.19)-(8.20) the error estimate,
 *         Gustafsson's predictive step-size controller).  Equation numbers
 *         other than (8.19)-(8.20) are not quoted here: the text is cited
 *         by section.
 *   [R5]  E. Hairer, G. Wanner, RADAU5 (Fortran, version of 1996 and later),
 *         whose defaults and heuristics are followed here (not its code).
 *   [Gu]  K. Gustafsson, Control-theoretic techniques for stepsize
 *         selection in implicit Runge-Kutta methods, ACM TOMS 20 (1994).
 *
 * The method.  With stage increments Z_i = Y_i - y0 the stage equations
 * are Z = h (A (x) I) F(Z), F_i = f(t + c_i h, y0 + Z_i).  A^-1 has one real
 * eigenvalue gamma and a complex pair alpha +- i beta; with
 * T^-1 A^-1 T = Lambda and W = (T^-1 (x) I) Z the simplified Newton
 * iteration [HW §IV.8] decouples into
 *     (gamma/h I - J) dW1 = (T^-1 F)_1 - gamma/h W1
 *     ((alpha + i beta)/h I - J)(dW2 + i dW3) = (T^-1 F)_{2+i3}
 *                                      - (alpha + i beta)/h (W2 + i W3),
 * one real and one complex n x n LU per step size (GSL linear algebra).
 * The method is stiffly accurate: y1 = y0 + Z3.
 *
 * Coefficients: c, A from sqrt(6) [HW Table IV.5.6]; the eigenvalues of A
 * from the closed-form roots of its characteristic polynomial (cube roots
 * of 9 and 81); the columns of T are eigenvectors of A computed exactly as
 * cross products of two rows of (A - lambda I), normalised as in [R5]; T^-1
 * by the adjugate.  All of this is computed at allocation, not copied as
 * decimals (tests/test_radau5.c compares it with R5's decimals).
 *
 * Departures from [R5], all deliberate:
 *   - tolerances: [R5]'s map rtol -> 0.1 rtol^(2/3) is dropped, the
 *     error estimate is held to the user's (rtol, atol) as given (see
 *     ema_radau5.h for the measurement behind this); the error norm uses the scale atol + rtol max(|y0|,
 *     |y1|) of ema_ode.h instead of [R5]'s atol + rtol |y0| (the Newton
 *     norm keeps |y0|, y1 being unknown there);
 *   - the unit roundoff is DBL_EPSILON (R5's default UROUND is 1e-16);
 *   - the finite-difference column step is the representable difference
 *     (y_j + d) - y_j, which removes the rounding of the increment;
 *   - at an event (reset()) the Newton starting values, the Jacobian, the
 *     LU factors, Gustafsson's history and the contraction estimate are
 *     forgotten, and the next step is treated like a first step for the
 *     second error estimate (the solution may have a kink there);
 *   - the step-size decisions are split between step() (Newton failure:
 *     a suggested size, read by propose() after EMA_ERETRY) and propose()
 *     (error control); the driver chooses the size actually used;
 *   - a singular iteration matrix is an EMA_ERETRY with h halved (R5
 *     gives up after five in a row; here the driver's underflow test does).
 *
 * Files: this one holds the step (the Newton iteration, the error
 * estimate), the acceptance with the collocation polynomial, the dense
 * output, the controller, the state's allocation and the type object;
 * ema_radau5_newton.c the coefficients and the Jacobian with the
 * factorisations and solves of E1 and E2; ema_radau5_priv.h the options
 * and the state they share.
 */
#include "ema_radau5_priv.h"
#include "ema_error.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* ---- state: free, reset, alloc --------------------------------------- */

static void radau_free(void *vs)
{
	radau_state *s = vs;

	if (!s)
		return;
	free(s->f0);
	if (s->jac) gsl_matrix_free(s->jac);
	if (s->e1) gsl_matrix_free(s->e1);
	if (s->p1) gsl_permutation_free(s->p1);
	if (s->p2) gsl_permutation_free(s->p2);
	if (s->v1) gsl_vector_free(s->v1);
	if (s->e2) gsl_matrix_complex_free(s->e2);
	if (s->v2) gsl_vector_complex_free(s->v2);
	free(s);
}

static void radau_reset(void *vs)
{
	radau_state *s = vs;

	s->f0_ok = 0;
	s->pending = 0;
	s->failed = 0;
	s->jac_ok = 0;
	s->jac_fresh = 0;
	s->lu_ok = 0;
	s->extrap_ok = 0;
	s->first_seg = 1;
	s->ctrl_reject = 0;
	s->have_gus = 0;
	s->faccon = 1.0;
	s->theta = RADAU_THET;
	s->newt = 0;
}

/* Number of n-vectors in the one block of doubles. */
enum { RADAU_NVEC = 2 + 9 + 2 + 2 + 1 + 1 + 4 };

static int radau_alloc(void **state, size_t dim)
{
	radau_state *s;
	double *p;

	*state = NULL;
	if (dim == 0)
		return EMA_ERROR(EMA_ECONFIG, "radau5: system dimension must be at least 1");
	s = calloc(1, sizeof *s);
	if (!s)
		return EMA_ERROR(EMA_ENOMEM, "radau5: cannot allocate the state");
	s->n = dim;
	ema_radau_coefficients(&s->k);
	s->f0 = calloc(RADAU_NVEC * dim, sizeof(double));
	/* GSL's allocators call its error handler on failure; the default
	 * handler aborts, so a NULL here means a custom handler returned */
	s->jac = gsl_matrix_alloc(dim, dim);
	s->e1 = gsl_matrix_alloc(dim, dim);
	s->e2 = gsl_matrix_complex_alloc(dim, dim);
	s->p1 = gsl_permutation_alloc(dim);
	s->p2 = gsl_permutation_alloc(dim);
	s->v1 = gsl_vector_alloc(dim);
	s->v2 = gsl_vector_complex_alloc(dim);
	if (!s->f0 || !s->jac || !s->e1 || !s->e2 || !s->p1 || !s->p2 ||
	    !s->v1 || !s->v2) {
		radau_free(s);
		return EMA_ERROR(EMA_ENOMEM, "radau5: cannot allocate the workspace for dimension %zu", dim);
	}
	p = s->f0 + dim;
	s->y_f0 = p; p += dim;
	for (int i = 0; i < 3; i++) {
		s->z[i] = p; p += dim;
		s->w[i] = p; p += dim;
		s->f[i] = p; p += dim;
	}
	s->yw = p; p += dim;
	s->fw = p; p += dim;
	s->e = p; p += dim;
	s->f2e = p; p += dim;
	s->scal = p; p += dim;
	s->ynew = p; p += dim;
	s->cont = p;
	s->first_ever = 1;
	radau_reset(s);
	*state = s;
	return EMA_OK;
}

/* ---- pieces of the step ---------------------------------------------- */

/* Record a failed attempt: EMA_ERETRY, with h_new suggested to propose(). */
static int radau_fail(radau_state *s, double t, double h, double h_new,
		      const char *why)
{
	s->failed = 1;
	s->h_fail = h_new;
	s->ctrl_reject = 1;
	return EMA_ERROR(EMA_ERETRY, "radau5: %s in the step from t = %.17g with h = %.6g; "
			 "retry with h = %.6g", why, t, h, h_new);
}

/* Right-hand side at a Newton iterate or a trial state: a system that
 * reports the state outside its physical range (EMA_EDIVERGE) there
 * makes the attempt fail (*retry = 1), not the integration. */
static int radau_rhs_trial(const ema_system *sys, double t, const double *y,
			   double *f, ema_stats *st, int *retry)
{
	int rc = sys->rhs(sys->params, t, y, f);

	st->rhs_evals++;
	*retry = rc == EMA_EDIVERGE;
	return rc;
}

static double rms_scaled(size_t n, const double *x, const double *scale)
{
	double sum = 0.0;

	for (size_t i = 0; i < n; i++) {
		double q = x[i] / scale[i];
		sum += q * q;
	}
	return sqrt(sum / (double)n);
}

/* ---- the step -------------------------------------------------------- */

static int radau_step(void *vs, const ema_system *sys, const ema_tol *tol,
		      double t, double h, const double *y, double *y_new,
		      double *err, ema_stats *st)
{
	radau_state *s = vs;
	const ema_radau_coef *k = &s->k;
	const size_t n = s->n;
	const int retry = s->pending || s->failed;
	double rtol_i, ratio, fnewt, fac1, alphn, betan;
	double dynold = 1.0, thqold = 1.0, theta, errn;
	int newt, rc, trial;

	s->pending = 0;
	s->failed = 0;
	if (!(tol->rtol > 10.0 * DBL_EPSILON) || !isfinite(tol->rtol))
		return EMA_ERROR(EMA_ECONFIG, "radau5: rtol = %g must be larger than "
				 "10 DBL_EPSILON = %g", tol->rtol, 10.0 * DBL_EPSILON);
	if (!(h > 0) || !isfinite(h))
		return EMA_ERROR(EMA_ECONFIG, "radau5: step size h = %g must be positive "
				 "and finite", h);
	rtol_i = ema_radau_internal_rtol(tol->rtol);
	ratio = rtol_i / tol->rtol;
	for (size_t i = 0; i < n; i++) {
		double a = tol->atol ? tol->atol[i] : 0.0;

		if (!(a >= 0) || !isfinite(a))
			return EMA_ERROR(EMA_ECONFIG, "radau5: atol[%zu] = %g must be "
					 "finite and >= 0", i, a);
		s->scal[i] = a * ratio + rtol_i * fabs(y[i]);
		if (!(s->scal[i] > 0))
			s->scal[i] = DBL_MIN;	/* pure absolute zero tolerance */
	}
	/* [R5]: Newton tolerance relative to the scale, the kappa of the
	 * stopping criterion of [HW §IV.8] */
	fnewt = fmax(10.0 * DBL_EPSILON / rtol_i, fmin(RADAU_FNEWT_MAX, sqrt(rtol_i)));
	s->t_try = t;
	s->h_try = h;

	if (!s->f0_ok || s->t_f0 != t ||
	    memcmp(s->y_f0, y, n * sizeof(double)) != 0) {
		s->f0_ok = 0;
		rc = sys->rhs(sys->params, t, y, s->f0);
		st->rhs_evals++;
		if (rc)
			return rc;
		memcpy(s->y_f0, y, n * sizeof(double));
		s->t_f0 = t;
		s->f0_ok = 1;
	}

	/* Jacobian: reused from an earlier point unless none is valid or this
	 * is a retry with one that was not evaluated here [R5] */
	if (!s->jac_ok || (retry && !s->jac_fresh)) {
		s->jac_ok = 0;
		if ((rc = ema_radau_jacobian(s, sys, t, y, st)))
			return rc;
		s->jac_ok = 1;
		s->jac_fresh = 1;
		s->lu_ok = 0;
	}
	if (!s->lu_ok || h != s->h_lu) {
		if (ema_radau_decomp(s, h, st))
			return radau_fail(s, t, h, RADAU_FAIL_FAC * h,
					  "the iteration matrix is singular");
	}
	fac1 = k->gamma / h;
	alphn = k->alpha / h;
	betan = k->beta / h;

	/* starting values: the last collocation polynomial extrapolated
	 * [HW §IV.8], or zero at the start and after an event */
	if (s->extrap_ok && t == s->xsol) {
		const double c3q = h / s->hsol;
		const double c1m1 = k->c[0] - 1.0, c2m1 = k->c[1] - 1.0;
		const double *ak1 = s->cont + n, *ak2 = s->cont + 2 * n,
			     *ak3 = s->cont + 3 * n;

		for (int j = 0; j < 3; j++) {
			const double cq = k->c[j] * c3q;
			for (size_t i = 0; i < n; i++)
				s->z[j][i] = cq * (ak1[i] + (cq - c2m1) *
					     (ak2[i] + (cq - c1m1) * ak3[i]));
		}
		for (size_t i = 0; i < n; i++)
			for (int j = 0; j < 3; j++)
				s->w[j][i] = k->ti[j][0] * s->z[0][i] +
					     k->ti[j][1] * s->z[1][i] +
					     k->ti[j][2] * s->z[2][i];
	} else {
		for (int j = 0; j < 3; j++) {
			memset(s->z[j], 0, n * sizeof(double));
			memset(s->w[j], 0, n * sizeof(double));
		}
	}

	/* simplified Newton iteration with the convergence control of
	 * [HW §IV.8] and [R5] */
	s->faccon = pow(fmax(s->faccon, DBL_EPSILON), 0.8);
	theta = RADAU_THET;
	for (newt = 0;;) {
		double dyno;

		if (newt >= RADAU_NIT) {
			s->newt = newt;
			return radau_fail(s, t, h, RADAU_FAIL_FAC * h,
					  "Newton iteration not converged within nit");
		}
		for (int j = 0; j < 3; j++) {
			for (size_t i = 0; i < n; i++)
				s->yw[i] = y[i] + s->z[j][i];
			rc = radau_rhs_trial(sys, t + k->c[j] * h, s->yw,
					     s->f[j], st, &trial);
			if (trial)
				return radau_fail(s, t, h, RADAU_FAIL_FAC * h,
						  "the right-hand side rejected a Newton iterate");
			if (rc)
				return rc;
		}
		/* residuals (T^-1 F) - (Lambda/h) W, overwriting F */
		for (size_t i = 0; i < n; i++) {
			const double a1 = s->f[0][i], a2 = s->f[1][i],
				     a3 = s->f[2][i];
			const double w1 = s->w[0][i], w2 = s->w[1][i],
				     w3 = s->w[2][i];

			s->f[0][i] = k->ti[0][0] * a1 + k->ti[0][1] * a2 +
				     k->ti[0][2] * a3 - fac1 * w1;
			s->f[1][i] = k->ti[1][0] * a1 + k->ti[1][1] * a2 +
				     k->ti[1][2] * a3 - alphn * w2 + betan * w3;
			s->f[2][i] = k->ti[2][0] * a1 + k->ti[2][1] * a2 +
				     k->ti[2][2] * a3 - alphn * w3 - betan * w2;
		}
		if (ema_radau_solve_real(s, s->f[0]) ||
		    ema_radau_solve_complex(s, s->f[1], s->f[2]))
			return radau_fail(s, t, h, RADAU_FAIL_FAC * h,
					  "the linear solve failed");
		newt++;
		st->newton_iters++;
		{
			double sum = 0.0;
			for (int j = 0; j < 3; j++)
				for (size_t i = 0; i < n; i++) {
					double q = s->f[j][i] / s->scal[i];
					sum += q * q;
				}
			dyno = sqrt(sum / (3.0 * (double)n));
		}
		if (!isfinite(dyno)) {
			s->newt = newt;
			return radau_fail(s, t, h, RADAU_FAIL_FAC * h,
					  "Newton increment not finite");
		}
		if (newt > 1 && newt < RADAU_NIT) {
			/* theta_k = ||dW_k|| / ||dW_k-1||, geometric mean of
			 * the last two from the third iterate on [R5] */
			const double thq = dyno / dynold;

			theta = newt == 2 ? thq : sqrt(thq * thqold);
			thqold = thq;
			if (theta < RADAU_THETA_DIVERGE) {
				/* [HW §IV.8]: the error predicted after
				 * the remaining nit - newt iterations,
				 * eta theta^(nit-1-newt) ||dW||, must
				 * reach fnewt, else shrink h at once */
				double dyth;

				s->faccon = theta / (1.0 - theta);
				dyth = s->faccon * dyno *
				       pow(theta, RADAU_NIT - 1 - newt) / fnewt;
				if (dyth >= 1.0) {
					const double qnewt = fmax(1e-4, fmin(20.0, dyth));
					const double hhfac = 0.8 * pow(qnewt,
						-1.0 / (4.0 + RADAU_NIT - 1 - newt));
					s->newt = newt;
					s->theta = theta;
					return radau_fail(s, t, h, hhfac * h,
							  "Newton iteration converges too slowly");
				}
			} else {
				s->newt = newt;
				s->theta = theta;
				return radau_fail(s, t, h, RADAU_FAIL_FAC * h,
						  "Newton iteration diverges");
			}
		}
		dynold = fmax(dyno, DBL_EPSILON);
		for (size_t i = 0; i < n; i++) {
			double w1, w2, w3;

			w1 = s->w[0][i] += s->f[0][i];
			w2 = s->w[1][i] += s->f[1][i];
			w3 = s->w[2][i] += s->f[2][i];
			for (int j = 0; j < 3; j++)
				s->z[j][i] = k->t[j][0] * w1 + k->t[j][1] * w2 +
					     k->t[j][2] * w3;
		}
		/* stopping rule [HW §IV.8]: eta ||dW|| <= kappa tol, with
		 * eta = theta/(1-theta) and kappa tol = fnewt in the scaled
		 * norm */
		if (s->faccon * dyno <= fnewt)
			break;
	}
	s->newt = newt;
	s->theta = theta;

	/* error estimate with stiff filtering [HW (8.20)]:
	 * err = E1^-1 (f(t, y0) + sum dd_i z_i / h) */
	for (size_t i = 0; i < n; i++) {
		s->f2e[i] = (k->dd[0] * s->z[0][i] + k->dd[1] * s->z[1][i] +
			     k->dd[2] * s->z[2][i]) / h;
		s->e[i] = s->f0[i] + s->f2e[i];
		s->ynew[i] = y[i] + s->z[2][i];	/* stiffly accurate */
		/* error scale of ema_ode.h, at the internal tolerance */
		s->scal[i] = (tol->atol ? tol->atol[i] * ratio : 0.0) +
			     rtol_i * fmax(fabs(y[i]), fabs(s->ynew[i]));
		if (!(s->scal[i] > 0))
			s->scal[i] = DBL_MIN;
	}
	if (ema_radau_solve_real(s, s->e))
		return radau_fail(s, t, h, RADAU_FAIL_FAC * h, "the linear solve failed");
	errn = rms_scaled(n, s->e, s->scal);
	if (!(errn < 1.0) && (s->first_seg || retry)) {
		/* the second, doubly filtered estimate on a first step and
		 * after a rejection [HW p. 123], [R5]:
		 * err = E1^-1 (f(t, y0 + err) + sum dd_i z_i / h) */
		for (size_t i = 0; i < n; i++)
			s->yw[i] = y[i] + s->e[i];
		rc = radau_rhs_trial(sys, t, s->yw, s->fw, st, &trial);
		if (rc && !trial)
			return rc;
		if (!rc) {
			for (size_t i = 0; i < n; i++)
				s->e[i] = s->fw[i] + s->f2e[i];
			if (ema_radau_solve_real(s, s->e))
				return radau_fail(s, t, h, RADAU_FAIL_FAC * h,
						  "the linear solve failed");
			errn = rms_scaled(n, s->e, s->scal);
		}
	}
	if (isnan(errn))
		errn = INFINITY;
	memcpy(y_new, s->ynew, n * sizeof(double));
	*err = errn;
	s->pending = 1;
	return EMA_OK;
}

/* The attempt is accepted: build its collocation polynomial (Newton form
 * through s = 0, c2 - 1, c1 - 1, -1 in units of h from t + h, [R5]) and
 * decide whether the Jacobian is kept for the next step. */
static void radau_accept(void *vs)
{
	radau_state *s = vs;
	const size_t n = s->n;
	const double c1 = s->k.c[0], c2 = s->k.c[1];
	const double c1m1 = c1 - 1.0, c2m1 = c2 - 1.0, c1mc2 = c1 - c2;
	double *cont = s->cont;

	for (size_t i = 0; i < n; i++) {
		const double z1 = s->z[0][i], z2 = s->z[1][i], z3 = s->z[2][i];
		const double ak = (z1 - z2) / c1mc2;
		const double acont3 = (ak - z1 / c1) / c2;

		cont[i] = s->ynew[i];
		cont[n + i] = (z2 - z3) / c2m1;
		cont[2 * n + i] = (ak - cont[n + i]) / c1m1;
		cont[3 * n + i] = cont[2 * n + i] - acont3;
	}
	s->xsol = s->t_try + s->h_try;
	s->hsol = s->h_try;
	s->extrap_ok = 1;
	s->pending = 0;
	s->failed = 0;
	s->first_ever = 0;
	s->first_seg = 0;
	s->jac_fresh = 0;
	if (s->theta > RADAU_THET)
		s->jac_ok = 0;	/* slow contraction: new Jacobian next step */
}

static void radau_dense(void *vs, double t, double *y)
{
	const radau_state *s = vs;
	const size_t n = s->n;
	const double c1m1 = s->k.c[0] - 1.0, c2m1 = s->k.c[1] - 1.0;
	const double q = (t - s->xsol) / s->hsol;
	const double *cont = s->cont;

	for (size_t i = 0; i < n; i++)
		y[i] = cont[i] + q * (cont[n + i] + (q - c2m1) *
			(cont[2 * n + i] + (q - c1m1) * cont[3 * n + i]));
}

/* Step size after an attempt of size h with error norm err [R5]:
 * h_new = h / quot, quot = err^(1/4) / fac clamped to [1/8, 5], with
 * fac = min(safe, safe (2 nit + 1) / (newt + 2 nit)) penalising slow Newton
 * convergence; after an accepted step, Gustafsson's predictive factor
 * [HW §IV.8], [Gu] (h_acc/h) (err^2 / err_acc)^(1/4) / safe if that is more
 * cautious; no growth right after a rejection; h kept when the ratio is in
 * [RADAU_QUOT1, RADAU_QUOT2] and the Jacobian is kept, so that the LU
 * factors are reused.  After EMA_ERETRY the size step() suggested; after
 * a rejection of the very first step 0.1 h. */
static double radau_propose(void *vs, double h, double err, int accepted)
{
	radau_state *s = vs;
	const double cfac = RADAU_SAFE * (1.0 + 2.0 * RADAU_NIT);
	const double fac = fmin(RADAU_SAFE, cfac / (s->newt + 2.0 * RADAU_NIT));
	const double errc = fmax(err, RADAU_ERR_FLOOR);
	double quot, hnew, qt;

	if (!accepted && s->failed)
		return s->h_fail;
	quot = fmax(RADAU_FACR, fmin(RADAU_FACL, pow(errc, 0.25) / fac));
	hnew = h / quot;
	if (!accepted) {
		s->ctrl_reject = 1;
		return s->first_ever ? RADAU_FIRST_REJECT_FAC * h : hnew;
	}
	if (s->have_gus) {
		double facgus = (s->hacc / h) *
				pow(errc * errc / s->erracc, 0.25) / RADAU_SAFE;

		facgus = fmax(RADAU_FACR, fmin(RADAU_FACL, facgus));
		quot = fmax(quot, facgus);
		hnew = h / quot;
	}
	s->have_gus = 1;
	s->hacc = h;
	s->erracc = fmax(RADAU_ERRACC_FLOOR, errc);
	if (s->ctrl_reject)
		hnew = fmin(hnew, h);
	s->ctrl_reject = 0;
	qt = hnew / h;
	if (s->theta <= RADAU_THET && qt >= RADAU_QUOT1 && qt <= RADAU_QUOT2)
		hnew = h;
	return hnew;
}

/* The Radau IIA (s = 3) nodes and weights [HW Table IV.5.6], c_{1,2} =
 * (4 -+ sqrt 6)/10, c_3 = 1, b_{1,2} = (16 -+ sqrt 6)/36, b_3 = 1/9: the
 * doubles those expressions give (as ema_radau_coefficients computes c),
 * written exactly in hexadecimal (tests/test_radau5.c checks them).  The
 * collocation polynomial, the dense output, interpolates the stage values
 * at these nodes, so this quadrature of g(t, y(t)) on the dense output is
 * the collocation solution of Q' = g. */
static const double radau_node_c[3] = {
	0x1.3d8b64657caeap-3, 0x1.4a36c0803a6dfp-1, 1.0
};
static const double radau_node_b[3] = {
	0x1.816fcdf1a6a67p-2, 0x1.06648ace491e9p-1, 0x1.c71c71c71c71cp-4
};
static const ema_quad_nodes radau_nodes = { 3, radau_node_c, radau_node_b };

const ema_stepper_type ema_radau5_type = {
	.name = "radau5",
	.order = 5,
	.err_order = 3,
	.alloc = radau_alloc,
	.step = radau_step,
	.accept = radau_accept,
	.dense = radau_dense,
	.reset = radau_reset,
	.propose = radau_propose,
	.free = radau_free,
	.nodes = &radau_nodes,
};
