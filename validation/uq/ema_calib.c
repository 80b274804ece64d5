/* ema_calib.c - multi-start Nelder-Mead in the unit box (ema_calib.h). */
#include "ema_calib.h"

#include "ema_error.h"
#include "ema_gsa.h"

#include <gsl/gsl_multimin.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct cctx {
	size_t k;
	ema_calib_fn f;
	void *ctx;
	double *u;		/* scratch */
	double *best_u;
	double best;
	size_t evals;
} cctx;

static double eval_u(cctx *c, const double *u)
{
	double v = c->f(c->ctx, u);
	c->evals++;
	if (!isfinite(v))
		v = HUGE_VAL;
	if (v < c->best) {
		c->best = v;
		memcpy(c->best_u, u, c->k * sizeof *u);
	}
	return v;
}

static double eval_z(const gsl_vector *z, void *p)
{
	cctx *c = p;
	for (size_t i = 0; i < c->k; i++)
		c->u[i] = 0.5 * (1 + sin(gsl_vector_get(z, i)));
	return eval_u(c, c->u);
}

/* Nelder-Mead from each of the nr points u0 (rows of k) in the z variables;
 * the best refinement's outcome in res (converged, size, iterations) */
static void refine_from(cctx *c, gsl_multimin_fminimizer *m, gsl_vector *z,
			gsl_vector *step, const ema_calib_opts *o, const double *u0,
			size_t nr, ema_calib_result *res)
{
	size_t k = c->k;
	gsl_multimin_function fn = { .f = eval_z, .n = k, .params = c };
	double best_ref = HUGE_VAL, tol = o->size_tol > 0 ? o->size_tol : 1e-4;
	double *fr_all = malloc((nr ? nr : 1) * sizeof *fr_all);
	for (size_t r = 0; r < nr; r++) {
		for (size_t i = 0; i < k; i++) {
			double v = fmin(fmax(2 * u0[r * k + i] - 1, -1), 1);
			gsl_vector_set(z, i, asin(v));
			gsl_vector_set(step, i, o->step > 0 ? o->step : 0.3);
		}
		gsl_multimin_fminimizer_set(m, &fn, z, step);
		int conv = 0;
		for (size_t it = 0; it < (o->max_iter ? o->max_iter : 200); it++) {
			res->iters++;
			if (gsl_multimin_fminimizer_iterate(m))
				break;
			if (gsl_multimin_test_size(gsl_multimin_fminimizer_size(m), tol) == GSL_SUCCESS) {
				conv = 1;
				break;
			}
		}
		double fr = gsl_multimin_fminimizer_minimum(m);
		if (fr_all)
			fr_all[r] = fr;
		if (fr < best_ref) {
			best_ref = fr;
			res->converged = conv;
			res->size = gsl_multimin_fminimizer_size(m);
		}
		res->refined++;
		res->n_converged += conv;
	}
	/* refinements that ended at the best minimum (to the objective's
	 * relative resolution ftol): independent starts agreeing on it */
	res->n_agree = 0;
	for (size_t r = 0; fr_all && r < nr; r++)
		if (isfinite(fr_all[r]) &&
		    fr_all[r] - best_ref <= (o->f_tol > 0 ? o->f_tol : 1e-6) * fmax(1, fabs(best_ref)))
			res->n_agree++;
	free(fr_all);
}

static int calib_run(size_t k, ema_calib_fn f, void *ctx, const ema_calib_opts *o,
		     const double *given, size_t ngiven, double *u_best,
		     ema_calib_result *res)
{
	memset(res, 0, sizeof *res);
	size_t ns = given ? ngiven : o->starts;
	if (k < 1 || k > 20 || ns < 1)
		return EMA_ERROR(EMA_ECONFIG, "calibration of %zu inputs from %zu starts", k, ns);
	size_t nr = o->refine < ns ? o->refine : ns;
	if (given && nr == 0)
		nr = ns;
	double *S = malloc(ns * k * sizeof *S), *fs = malloc(ns * sizeof *fs);
	double *R0 = malloc(nr * k * sizeof *R0);
	size_t *ord = malloc(ns * sizeof *ord);
	cctx c = { .k = k, .f = f, .ctx = ctx, .best = HUGE_VAL };
	c.u = malloc(k * sizeof *c.u);
	c.best_u = malloc(k * sizeof *c.best_u);
	gsl_vector *z = gsl_vector_alloc(k), *step = gsl_vector_alloc(k);
	gsl_multimin_fminimizer *m = gsl_multimin_fminimizer_alloc(gsl_multimin_fminimizer_nmsimplex2, k);
	int rc = 0;
	if (!S || !fs || !R0 || !ord || !c.u || !c.best_u || !z || !step || !m) {
		rc = EMA_ERROR(EMA_ENOMEM, "calibration of %zu inputs", k);
		goto out;
	}
	if (given)
		memcpy(S, given, ns * k * sizeof *S);
	else if ((rc = ema_gsa_qmc_design(k, ns, S)))
		goto out;
	for (size_t s = 0; s < ns; s++) {
		fs[s] = eval_u(&c, S + s * k);
		ord[s] = s;
	}
	for (size_t a = 1; a < ns; a++)	/* insertion sort of the starts */
		for (size_t b = a; b > 0 && fs[ord[b]] < fs[ord[b - 1]]; b--) {
			size_t t = ord[b];
			ord[b] = ord[b - 1];
			ord[b - 1] = t;
		}
	for (size_t r = 0; r < nr; r++)
		memcpy(R0 + r * k, S + ord[r] * k, k * sizeof *R0);
	refine_from(&c, m, z, step, o, R0, nr, res);
	memcpy(u_best, c.best_u, k * sizeof *u_best);
	res->f = c.best;
	res->evals = c.evals;
out:
	gsl_multimin_fminimizer_free(m);
	gsl_vector_free(z);
	gsl_vector_free(step);
	free(S);
	free(fs);
	free(R0);
	free(ord);
	free(c.u);
	free(c.best_u);
	return rc;
}

int ema_calib_minimise(size_t k, ema_calib_fn f, void *ctx,
		       const ema_calib_opts *o, double *u_best,
		       ema_calib_result *res)
{
	return calib_run(k, f, ctx, o, NULL, 0, u_best, res);
}

int ema_calib_minimise_from(size_t k, ema_calib_fn f, void *ctx,
			    const ema_calib_opts *o, const double *starts,
			    size_t nstarts, double *u_best, ema_calib_result *res)
{
	if (!starts)
		return EMA_ERROR(EMA_ECONFIG, "calibration from no start points");
	return calib_run(k, f, ctx, o, starts, nstarts, u_best, res);
}
