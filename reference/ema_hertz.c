/* ema_hertz.c - the Hertz constant of MODEL_SPEC.md §3.1: both point
 * contacts of a ball (screw and nut) from the curvatures, the elliptic
 * parameter found by Brent's method (GSL), combined in series
 * (ema_params.h, ema_hertz_constant()).
 */
#include "ema_params_table.h"
#include "ema_error.h"

#include <float.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_roots.h>
#include <gsl/gsl_sf_ellint.h>
#include <math.h>

/* ---- §3.1 Hertz constant -------------------------------------------- */

/* Search interval of the elliptic parameter m.  Below M_LO the residual
 * ((2-m)E - 2(1-m)K)/(mE) ~ 3m/8 is computed as a difference of O(1)
 * numbers with relative error ~ DBL_EPSILON/m^2, so the series is used
 * instead; M_HI keeps k = sqrt(m) below 1 for GSL. */
#define M_LO cbrt(DBL_EPSILON)
#define M_HI (1.0 - DBL_EPSILON)
#define HERTZ_MAX_ITER 200
#define HERTZ_RTOL (4 * DBL_EPSILON)

static double ellipticity_residual(double m, void *params)
{
	double F = *(const double *)params;
	double k = sqrt(m);
	double K = gsl_sf_ellint_Kcomp(k, GSL_PREC_DOUBLE);
	double E = gsl_sf_ellint_Ecomp(k, GSL_PREC_DOUBLE);

	return ((2 - m) * E - 2 * (1 - m) * K) / (m * E) - F;
}

/* One point contact: Q = K delta^(3/2); curvatures as in §3.1. */
static int contact_constant(double kx, double ky, double Eprime,
			    gsl_root_fsolver *s, double *Kc)
{
	double sum = kx + ky, F = fabs(kx - ky) / sum, m, K, E;
	int iter, st = GSL_CONTINUE;

	if (F <= 0)
		m = 0;
	else if (ellipticity_residual(M_LO, &F) >= 0)
		m = 8 * F / 3;			/* series: F = 3m/8 + O(m^2) */
	else if (ellipticity_residual(M_HI, &F) <= 0)
		return EMA_ERROR(EMA_ECONFIG,
				 "Hertz contact of §3.1 degenerate (curvature difference "
				 "F(rho) = %.17g): geometry.conformity_screw and "
				 "geometry.conformity_nut are too close to 0.5", F);
	else {
		gsl_function fn;
		fn.function = ellipticity_residual;
		fn.params = &F;
		gsl_root_fsolver_set(s, &fn, M_LO, M_HI);
		for (iter = 0; iter < HERTZ_MAX_ITER && st == GSL_CONTINUE; iter++) {
			gsl_root_fsolver_iterate(s);
			st = gsl_root_test_interval(gsl_root_fsolver_x_lower(s),
						    gsl_root_fsolver_x_upper(s),
						    0, HERTZ_RTOL);
		}
		if (st != GSL_SUCCESS)
			return EMA_ERROR(EMA_ENOCONV,
					 "Hertz constant: Brent's method found no "
					 "elliptic parameter for F(rho) = %.17g in %d "
					 "iterations", F, HERTZ_MAX_ITER);
		m = gsl_root_fsolver_root(s);
	}
	K = gsl_sf_ellint_Kcomp(sqrt(m), GSL_PREC_DOUBLE);
	E = gsl_sf_ellint_Ecomp(sqrt(m), GSL_PREC_DOUBLE);
	*Kc = (PI * M_SQRT2 / 3) * Eprime / sqrt(1 - m) * sqrt(E / sum) /
	      (K * sqrt(K));
	return EMA_OK;
}

int ema_hertz_constant(const ema_params *p, double *k_n)
{
	double R_b = p->d_b / 2, ca = cos(p->alpha);
	double rc_s = p->d_s / 2 - R_b * ca, rc_n = p->d_s / 2 + R_b * ca;
	double Eprime = p->E / (1 - p->nu * p->nu);
	double K_s = 0, K_n = 0;
	gsl_root_fsolver *s;
	gsl_error_handler_t *old;
	int rc;

	if (!(rc_s > 0))
		return EMA_ERROR(EMA_ECONFIG,
				 "[geometry] ball_diameter = %.17g m: the screw contact "
				 "lies on or beyond the axis (pitch_diameter = %.17g m)",
				 p->d_b, p->d_s);
	s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
	if (!s)
		return EMA_ERROR(EMA_ENOMEM, "Hertz constant: out of memory");
	/* library code must not abort: report GSL failures as statuses */
	old = gsl_set_error_handler_off();
	rc = contact_constant(1 / R_b + ca / rc_s,
			      1 / R_b - 1 / (p->f_s * p->d_b), Eprime, s, &K_s);
	if (rc == EMA_OK)
		rc = contact_constant(1 / R_b - ca / rc_n,
				      1 / R_b - 1 / (p->f_n * p->d_b), Eprime, s, &K_n);
	gsl_set_error_handler(old);
	gsl_root_fsolver_free(s);
	if (rc != EMA_OK)
		return rc;
	/* series combination: delta = delta_s + delta_n at the same Q */
	{
		double a = cbrt(K_s), b = cbrt(K_n);
		double u = 1 / (a * a) + 1 / (b * b);
		*k_n = 1 / (u * sqrt(u));
	}
	if (!isfinite(*k_n) || !(*k_n > 0))
		return EMA_ERROR(EMA_ECONFIG,
				 "Hertz constant of §3.1 is not finite and positive "
				 "(%.17g N/m^1.5): check [geometry] and [material]", *k_n);
	return EMA_OK;
}
