/* verify_rk8pd.c - GSL's rk8pd on the model's right-hand side: the
 * third-party line of the work-precision section (verify_internal.h). */
#include "verify_internal.h"
#include "ema_limits.h"

#include "ema_error.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- GSL rk8pd on the model's right-hand side (third-party line) ---- */

/* GSL's gsl_odeiv2_step_rk8pd (Prince & Dormand 8(7)) driven by
 * gsl_odeiv2_evolve_apply on ema_model_rhs, as scripts/bench/bench-emaref.c
 * measures it and as solvers/ema_drive.c integrates: restarted at every
 * event of ema_event_next() after ema_model_segment(t_a, t_b) (the step
 * size carried over), atol_i = atol_scale rtol scale_i through GSL's
 * scaled control (D_i = atol_i + rtol |y_i|, GSL's max norm against
 * emaref's RMS norm).  rk8pd has no dense output, so it is stopped on
 * every sample time t_n = n / f_s (t_a <= t_n < t_b in segment [t_a,
 * t_b)); a truncated step keeps the proposal from before the truncation.
 * The acceleration of a sample is the model's right-hand side there.
 * The normal case has no contact crossing, so stopping at events is the
 * whole of the discontinuity handling it needs. */
typedef struct gsl_tp {
	ema_model *m;
	unsigned long nrhs;
	int rc;			/* first model failure */
} gsl_tp;

static int gsl_tp_rhs(double t, const double y[], double dydt[], void *par)
{
	gsl_tp *g = par;
	int rc = ema_model_rhs(g->m, t, y, dydt);

	g->nrhs++;
	if (rc) {
		if (!g->rc)
			g->rc = rc;
		return GSL_EBADFUNC;
	}
	return GSL_SUCCESS;
}

/* Run rk8pd on p (its fault, rtol, atol_scale, sample_rate) over [0,
 * t_end) and write the accelerations at the samples to csv (columns t,
 * a_<channel>, the exchange format of ema_compare.h).  *nrhs: right-hand
 * sides asked for by GSL (the samples' own evaluations not included, as
 * ema_stats.rhs_evals); *wall: wall time of the integration (model set-up
 * and the equilibrium not timed, as ema_case_run).  Returns 0 or an
 * error status. */
int ema_vf_run_rk8pd(const ema_params *p, double t_end, const char *csv, unsigned long *nrhs,
		     double *wall)
{
	const size_t n = EMA_NSTATE;
	gsl_tp g = { 0 };
	gsl_odeiv2_system sys = { gsl_tp_rhs, NULL, n, &g };
	gsl_odeiv2_step *s = gsl_odeiv2_step_alloc(gsl_odeiv2_step_rk8pd, n);
	gsl_odeiv2_control *c = NULL;
	gsl_odeiv2_evolve *e = gsl_odeiv2_evolve_alloc(n);
	gsl_error_handler_t *old = gsl_set_error_handler_off();
	/* GSL has no starting-step estimate: it adapts from 1 us */
	double y[EMA_NSTATE], f[EMA_NSTATE], sc[EMA_NSTATE], t = 0, h = 1e-6, t0;
	size_t ns = 0, k = 0;	/* bounded before the cast (ema_limits.h) */
	int rc = ema_sample_count(t_end, p->sample_rate, "GSL rk8pd", &ns);
	double *a = rc ? NULL : malloc((ns + 1) * EMA_NDOF * sizeof *a);
	FILE *fp = NULL;

	ns -= ns >= 2 ? 2 : ns;		/* ceil(t_end * rate), as before */
	if (rc)
		goto out;
	if (!s || !e || !a) {
		rc = EMA_ERROR(EMA_ENOMEM, "GSL rk8pd: cannot allocate the stepper");
		goto out;
	}
	if ((rc = ema_model_create(&g.m, p)) || (rc = ema_model_initial(g.m, y)))
		goto out;
	ema_model_scales(g.m, sc);
	for (size_t i = 0; i < n; i++)
		sc[i] *= p->atol_scale;	/* eps_abs sc_i = atol_i */
	if (!(c = gsl_odeiv2_control_scaled_new(p->rtol, p->rtol, 1.0, 0.0, sc, n))) {
		rc = EMA_ERROR(EMA_ENOMEM, "GSL rk8pd: cannot allocate the control");
		goto out;
	}
	t0 = ema_vf_now();
	while (t < t_end) {
		double t_b = fmin(ema_event_next(ema_model_derived(g.m), p->fault, t, NULL), t_end);

		if ((rc = ema_model_segment(g.m, t, t_b)))
			goto out;
		gsl_odeiv2_evolve_reset(e);
		gsl_odeiv2_step_reset(s);
		for (;;) {
			double tn = (double)k / p->sample_rate;
			int is_sample = tn < t_b && k < ns;
			double target = is_sample ? tn : t_b;

			while (t < target) {
				double h_in = h, t_prev = t;
				size_t failed = e->failed_steps;
				int st = gsl_odeiv2_evolve_apply(e, c, s, &sys, &t, target, &h, y);
				if (st != GSL_SUCCESS) {
					rc = g.rc ? g.rc : EMA_ERROR(EMA_ESTEP, "GSL rk8pd at rtol %.0e: %s at t = %.12g s",
								    p->rtol, gsl_strerror(st), t);
					goto out;
				}
				if (t == target && h_in > target - t_prev && e->failed_steps == failed)
					h = h_in;
			}
			if (!is_sample)
				break;
			if ((rc = ema_model_rhs(g.m, tn, y, f)))
				goto out;
			memcpy(a + EMA_NDOF * k, f + EMA_NDOF, EMA_NDOF * sizeof *a);
			k++;
		}
		t = t_b;
	}
	*wall = ema_vf_now() - t0;
	*nrhs = g.nrhs;
	if (!(fp = fopen(csv, "w"))) {
		rc = EMA_ERROR(EMA_EIO, "%s: cannot write", csv);
		goto out;
	}
	fprintf(fp, "t");
	for (int i = 0; i < EMA_NDOF; i++)
		fprintf(fp, ",a_%s", ema_channel_names[i]);
	fprintf(fp, "\n");
	for (size_t r = 0; r < k; r++) {
		fprintf(fp, "%.17g", (double)r / p->sample_rate);
		for (int i = 0; i < EMA_NDOF; i++)
			fprintf(fp, ",%.17g", a[EMA_NDOF * r + i]);
		fprintf(fp, "\n");
	}
	if (fclose(fp))
		rc = EMA_ERROR(EMA_EIO, "%s: write failed", csv);
out:
	gsl_set_error_handler(old);
	gsl_odeiv2_evolve_free(e);
	gsl_odeiv2_control_free(c);
	gsl_odeiv2_step_free(s);
	ema_model_free(g.m);
	free(a);
	return rc;
}
