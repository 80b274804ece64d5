/* ema_radau5_newton.c - the coefficients of the three-stage Radau IIA
 * method and the linear algebra of its simplified Newton iteration (see
 * ema_radau5.c for the method and its references [HW], [R5]): c, A, the
 * eigenvalues gamma, alpha +- i beta of A^-1, T and T^-1 and the
 * error-estimate weights computed from sqrt(6) and the cube roots of 9 and
 * 81 (ema_radau_coefficients); the internal tolerances; the Jacobian
 * (sys->jac or forward differences); the LU factorisations of E1 =
 * gamma/h I - J and E2 = (alpha + i beta)/h I - J and the solves with them
 * (GSL).  The step that uses them is in ema_radau5.c, the state in
 * ema_radau5_priv.h.
 */
#include "ema_radau5_priv.h"
#include "ema_error.h"

#include <complex.h>
#include <float.h>
#include <math.h>
#include <string.h>

#include <gsl/gsl_linalg.h>

/* ---- coefficients ---------------------------------------------------- */

/* Null vector of the rank-2 complex 3x3 matrix A - lambda I: the cross
 * product of its first two rows is orthogonal (bilinearly, no conjugate)
 * to both rows and hence to the third. */
static void null_vector(const double (*a)[3], double complex lambda,
			double complex *v)
{
	double complex r0[3], r1[3];

	for (int j = 0; j < 3; j++) {
		r0[j] = a[0][j] - (j == 0 ? lambda : 0);
		r1[j] = a[1][j] - (j == 1 ? lambda : 0);
	}
	v[0] = r0[1] * r1[2] - r0[2] * r1[1];
	v[1] = r0[2] * r1[0] - r0[0] * r1[2];
	v[2] = r0[0] * r1[1] - r0[1] * r1[0];
}

void ema_radau_coefficients(ema_radau_coef *k)
{
	const double s6 = sqrt(6.0);
	const double q81 = cbrt(81.0), q9 = cbrt(9.0);
	/* eigenvalues of A [R5]: u real, ar +- i ai complex; those of A^-1
	 * are their reciprocals */
	const double u = (6.0 + q81 - q9) / 30.0;
	const double ar = (12.0 - q81 + q9) / 60.0;
	const double ai = (q81 + q9) * sqrt(3.0) / 60.0;
	const double cno = ar * ar + ai * ai;
	double complex v[3];
	double nrm, det;

	/* [HW Table IV.5.6] */
	k->c[0] = (4.0 - s6) / 10.0;
	k->c[1] = (4.0 + s6) / 10.0;
	k->c[2] = 1.0;
	k->a[0][0] = (88.0 - 7.0 * s6) / 360.0;
	k->a[0][1] = (296.0 - 169.0 * s6) / 1800.0;
	k->a[0][2] = (-2.0 + 3.0 * s6) / 225.0;
	k->a[1][0] = (296.0 + 169.0 * s6) / 1800.0;
	k->a[1][1] = (88.0 + 7.0 * s6) / 360.0;
	k->a[1][2] = (-2.0 - 3.0 * s6) / 225.0;
	k->a[2][0] = (16.0 - s6) / 36.0;
	k->a[2][1] = (16.0 + s6) / 36.0;
	k->a[2][2] = 1.0 / 9.0;

	k->gamma = 1.0 / u;
	k->alpha = ar / cno;
	k->beta = ai / cno;

	/* first column: real eigenvector, unit 2-norm, positive last entry */
	null_vector(k->a, u, v);
	nrm = sqrt(creal(v[0]) * creal(v[0]) + creal(v[1]) * creal(v[1]) +
		   creal(v[2]) * creal(v[2]));
	if (creal(v[2]) < 0)
		nrm = -nrm;
	for (int i = 0; i < 3; i++)
		k->t[i][0] = creal(v[i]) / nrm;
	/* columns 2, 3: t2 + i t3 is the eigenvector of A for ar + i ai
	 * (of A^-1 for alpha - i beta), last entry 1; then A^-1 t2 =
	 * alpha t2 + beta t3 and A^-1 t3 = -beta t2 + alpha t3, the block
	 * [[alpha, -beta], [beta, alpha]] of Lambda */
	null_vector(k->a, ar + ai * I, v);
	for (int i = 0; i < 3; i++) {
		double complex w = v[i] / v[2];
		k->t[i][1] = creal(w);
		k->t[i][2] = i == 2 ? 0.0 : cimag(w);
	}
	k->t[2][1] = 1.0;

	/* T^-1 = adj(T) / det(T) */
	{
		const double (*t)[3] = (const double (*)[3])k->t;
		double adj[3][3];

		for (int i = 0; i < 3; i++)
			for (int j = 0; j < 3; j++) {
				int r0 = (j + 1) % 3, r1 = (j + 2) % 3;
				int c0 = (i + 1) % 3, c1 = (i + 2) % 3;
				/* cofactor C_ji, cyclic indices carry the sign */
				adj[i][j] = t[r0][c0] * t[r1][c1] -
					    t[r0][c1] * t[r1][c0];
			}
		det = t[0][0] * adj[0][0] + t[0][1] * adj[1][0] +
		      t[0][2] * adj[2][0];
		for (int i = 0; i < 3; i++)
			for (int j = 0; j < 3; j++)
				k->ti[i][j] = adj[i][j] / det;
	}

	/* [HW (8.19)]: yhat - y1 = gamma0 h f(x0, y0) + sum e_i z_i with
	 * gamma0 = 1/gamma and e = gamma0 (-13 - 7 sqrt 6, -13 + 7 sqrt 6,
	 * -1) / 3; dd = e / gamma0 */
	k->dd[0] = -(13.0 + 7.0 * s6) / 3.0;
	k->dd[1] = (-13.0 + 7.0 * s6) / 3.0;
	k->dd[2] = -1.0 / 3.0;
}

double ema_radau_internal_rtol(double rtol)
{
	return rtol;
}

double ema_radau_internal_atol(double atol, double rtol)
{
	return atol * (ema_radau_internal_rtol(rtol) / rtol);
}

/* ---- the iteration matrices ------------------------------------------ */

/* df/dy at (t, y) into s->jac: sys->jac, or forward differences against
 * s->f0 = f(t, y) with column steps sqrt(eps max(1e-5, |y_j|)) [R5]. */
int ema_radau_jacobian(radau_state *s, const ema_system *sys, double t,
		       const double *y, ema_stats *st)
{
	const size_t n = s->n, tda = s->jac->tda;
	double *J = s->jac->data;
	int rc;

	st->jac_evals++;
	if (sys->jac) {
		/* row-major dim x dim: gsl_matrix_alloc gives tda = dim */
		return sys->jac(sys->params, t, y, J);
	}
	memcpy(s->yw, y, n * sizeof(double));
	for (size_t j = 0; j < n; j++) {
		const double ysafe = y[j];
		double delt = sqrt(DBL_EPSILON * fmax(RADAU_FD_FLOOR, fabs(ysafe)));

		s->yw[j] = ysafe + delt;
		delt = s->yw[j] - ysafe;	/* the step actually taken */
		rc = sys->rhs(sys->params, t, s->yw, s->fw);
		st->rhs_evals++;
		if (rc)
			return rc;
		for (size_t i = 0; i < n; i++)
			J[i * tda + j] = (s->fw[i] - s->f0[i]) / delt;
		s->yw[j] = ysafe;
	}
	return EMA_OK;
}

/* Factor E1 = gamma/h I - J and E2 = (alpha + i beta)/h I - J.  Returns 0,
 * or 1 when a pivot is zero or not finite (singular or overflowed matrix).
 * The complex entries are written through the interleaved (re, im) data
 * layout that GSL documents for gsl_matrix_complex. */
int ema_radau_decomp(radau_state *s, double h, ema_stats *st)
{
	const size_t n = s->n;
	const double fac1 = s->k.gamma / h;
	const double alphn = s->k.alpha / h, betan = s->k.beta / h;
	const gsl_matrix *J = s->jac;
	int sig;

	s->lu_ok = 0;
	for (size_t i = 0; i < n; i++) {
		double *r1 = s->e1->data + i * s->e1->tda;
		double *r2 = s->e2->data + 2 * i * s->e2->tda;
		const double *rj = J->data + i * J->tda;

		for (size_t j = 0; j < n; j++) {
			r1[j] = -rj[j];
			r2[2 * j] = -rj[j];
			r2[2 * j + 1] = 0.0;
		}
		r1[i] += fac1;
		r2[2 * i] += alphn;
		r2[2 * i + 1] = betan;
	}
	st->lu_decomps++;	/* one count per real + complex pair */
	if (gsl_linalg_LU_decomp(s->e1, s->p1, &sig) ||
	    gsl_linalg_complex_LU_decomp(s->e2, s->p2, &sig))
		return 1;
	for (size_t i = 0; i < n; i++) {
		double d1 = s->e1->data[i * s->e1->tda + i];
		const double *d2 = s->e2->data + 2 * (i * s->e2->tda + i);

		if (!(fabs(d1) > 0) || !isfinite(d1) ||
		    !(fabs(d2[0]) + fabs(d2[1]) > 0) ||
		    !isfinite(d2[0]) || !isfinite(d2[1]))
			return 1;
	}
	s->lu_ok = 1;
	s->h_lu = h;
	return 0;
}

/* x := E1^-1 x (x of length n).  0 or nonzero on a GSL failure. */
int ema_radau_solve_real(radau_state *s, double *x)
{
	int rc;

	memcpy(s->v1->data, x, s->n * sizeof(double));	/* stride 1 */
	rc = gsl_linalg_LU_svx(s->e1, s->p1, s->v1);
	memcpy(x, s->v1->data, s->n * sizeof(double));
	return rc;
}

/* xr + i xi := E2^-1 (xr + i xi). */
int ema_radau_solve_complex(radau_state *s, double *xr, double *xi)
{
	double *d = s->v2->data;	/* stride 1: (re, im) pairs */
	int rc;

	for (size_t i = 0; i < s->n; i++) {
		d[2 * i] = xr[i];
		d[2 * i + 1] = xi[i];
	}
	rc = gsl_linalg_complex_LU_svx(s->e2, s->p2, s->v2);
	for (size_t i = 0; i < s->n; i++) {
		xr[i] = d[2 * i];
		xi[i] = d[2 * i + 1];
	}
	return rc;
}
