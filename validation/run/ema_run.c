/* ema_run.c - one simulation case end to end (ema_run.h).
 *
 * The exact harmonics: over [t_a, t_b = t_a + K T_b], t_a = t_settle, the
 * driver is handed both window ends as stop times, so every step lies
 * inside or outside the window and every event is a step boundary; on each
 * step in the window the integrand is integrated against
 * exp(-2 pi i h f_b (t - t_a)) by Gauss-Legendre quadrature on the step's
 * dense output (ema_harm.c).  By default the integrand is the velocity and
 * the acceleration coefficient follows by parts,
 *   int a e^{-i w (t - t_a)} dt = [v e^{-i w (t - t_a)}] + i w int v e^{...} dt,
 * where e^{-i w (t_b - t_a)} = 1 because the window holds whole periods:
 *   c_h(a) = 2 (v(t_b) - v(t_a)) / (K T_b) + i w_h c_h(v),  w_h = 2 pi h f_b.
 * This is the same integral without a model evaluation at each node (the
 * nodes would cost more right-hand sides than the integration itself).
 * With opts.harm_direct the accelerations are evaluated at the nodes
 * (the model at the dense state, in the step's segment); the tests check
 * that both agree.
 *
 * Two ways to evaluate those integrals (opts.harm_method; the quadrature
 * components are the module ema_quad.h, which asks the stepper type for
 * its nodes):
 *
 *   dense       Gauss-Legendre quadrature of each step's dense output, as
 *               above: as accurate as the dense output (order 4 for rk45,
 *               the order-3 collocation polynomial for radau5).
 *
 *   quadrature  quadrature components: the 2 x 8 x 3 integrals
 *               Q_{ch,h} = int x_ch(t) exp(-i w_h (t - t_a)) dt are solved
 *               with the state as extra ODE components, so they carry the
 *               integrator's own order at step points (5 for both).
 *               - rk45 (and dop853, whose error norm scales the same
 *                 way, ema_dop853.c): the system handed to the driver is augmented to
 *                 EMA_QUAD_DIM = 64 components.  Their derivative is the
 *                 integrand inside the window and zero outside; which
 *                 applies is decided per segment in the wrapper's segment
 *                 callback (both window ends are driver stops), never from
 *                 t.  They must not influence the steps: each q atol is
 *                 EMA_QUAD_ATOL = 1e200, so (err_q / scale_q)^2 underflows
 *                 to exactly 0 for any |err_q| < 1e38, and since the error
 *                 norm is an RMS over all 64 components (4 x 16), the
 *                 state's rtol and atol are halved: every scaled state
 *                 error doubles exactly (a power of 2), its square
 *                 quadruples exactly, and sum/64 equals the plain run's
 *                 sum/16 bit for bit.  The steps are therefore exactly
 *                 those of the plain run (tests/test_harm_methods.c
 *                 compares step counts and the sampled states bit for bit).
 *               - radau5: that compensation is impossible (its Newton
 *                 tolerance is set from rtol, not from the norm), so
 *                 augmenting would dilute its Newton and error norms and
 *                 change the steps.  But for components whose
 *                 derivative does not depend on themselves the augmented
 *                 collocation solution is known in closed form:
 *                 Q(t1) = Q(t0) + h sum_i b_i g(t0 + c_i h, Y_i), the Radau
 *                 IIA quadrature of the integrand at the stage values Y_i,
 *                 which the collocation polynomial (the dense output)
 *                 interpolates.  So the radau5 quadrature components are
 *                 that 3-point quadrature on the dense output at the
 *                 collocation nodes, summed with Neumaier's compensation;
 *                 the steps are trivially the plain ones.
 *                 opts.harm_augment forces the (diluted) augmented system
 *                 for measurement: at rtol = 100 DBL_EPSILON it is 2e-5
 *                 from the reference where the node quadrature is 4e-8.
 *               Not available in the fixed-step setup (no window stops).
 *
 * Measured (paper case, t_settle = 0.25 s plus 1 and 4 periods, normal
 * and faulty, rtol 1e-8 .. 1e-13, largest relative error over the 24
 * harmonics against rk45 at 1e-14 with quadrature, which is within 1e-9
 * of rk45 1e-14 dense and 0.6 .. 4e-8 of radau5 at 100 DBL_EPSILON):
 *   - rk45: quadrature is 10 to 150 times more accurate than dense wherever
 *     the dense output limits (e.g. 4 periods, rtol 1e-10: 1.5e-8 against
 *     2.2e-6; normal, 1 period, 1e-11: 7e-9 against 2.2e-7); where rk45's
 *     step solution limits (faulty, 1 period; rtol 1e-8) both are equal
 *     within a factor 1.7;
 *   - radau5: both agree to 2e-10 at 100 DBL_EPSILON.  For the velocity
 *     (linear in y) the integral of the collocation polynomial is its
 *     Radau quadrature up to the kernel's variation over a step, so it is
 *     superconvergent too: radau5's erratic accuracy (2e-6 at 1e-12, 5e-8
 *     at 1e-13, normal) is that of its step solution, not of its dense
 *     output, and neither method removes it;
 *   - integrand: the velocity by parts is as accurate as the acceleration
 *     for rk45 and much more so for radau5 (rtol 1e-10: 3e-6 against
 *     1.4e-5 normal, 7e-8 against 1.3e-5 faulty): the acceleration at the
 *     stages amplifies their stage-order-3 error through the contact
 *     stiffness (~5e8 s^-2), the velocity is a state component.
 * Default (EMA_HARM_AUTO): quadrature with the velocity integrand; it
 * costs rk45 10 to 20 % more time (64-component vectors and three
 * kernels per right-hand side in the window) and radau5 nothing
 * measurable.  The fixed-step setup uses dense.
 */
#include "ema_run.h"
#include "ema_error.h"
#include "ema_harm.h"
#include "ema_tolerance.h"
#include "ema_jitter.h"
#include "ema_quad.h"
#include "ema_sum.h"
#include "ema_limits.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define EMA_TWO_PI 6.283185307179586476925286766559005768

_Static_assert(EMA_NHARM == EMA_QUAD_NHARM, "one harmonic count");

typedef struct run_ctx {
	ema_case *c;
	ema_model *m;
	const ema_case_opts *o;
	ema_harm *harm;
	const ema_step_view *view;	/* current step (harmonic eval) */
	double *ybuf, *fbuf;
	double next_progress;
	double v_a[EMA_NDOF], v_b[EMA_NDOF];	/* velocities at t_a, t_b */
	/* quadrature method */
	int quad;		/* 0 dense, else an ema_quad_mode */
	ema_quad qs;
	double covered, covered_c;	/* window length covered by steps */
} run_ctx;

static const char *const harm_method_names[] = { "none", "dense", "quadrature" };

const char *ema_harm_method_name(int method)
{
	return method > 0 && method <= EMA_HARM_QUADRATURE ?
	       harm_method_names[method] : harm_method_names[0];
}

const char *ema_harm_method_text(int method)
{
	if (method == EMA_HARM_QUADRATURE)
		return "quadrature components: the Fourier integrals solved "
		       "with the state (rk45: augmented system, same steps; "
		       "radau5: Radau IIA quadrature at the collocation nodes), "
		       "at the integrator's order at step points (MODEL_SPEC §10)";
	return "Gauss-Legendre quadrature of the Fourier integrals on every "
	       "step's dense output (MODEL_SPEC §10)";
}

static double now_s(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

const ema_stepper_type *ema_case_stepper(const char *method, int *fixed)
{
	*fixed = 0;
	if (strcmp(method, "rk45-fixed") == 0) {
		*fixed = 1;
		return ema_stepper_lookup("rk45");
	}
	return ema_stepper_lookup(method);
}

int ema_sweep_method_default(ema_params *p)
{
	const int i = ema_param_index("solver.method");

	ema_params def;

	if (i < 0)
		return 0;
	/* given by --set, or by a file that chooses another method than the
	 * built-in default (a file restating the defaults, reference/paper.ini,
	 * is the defaults: the same sweep) */
	ema_params_default(&def);
	if (p->origin_of[i] >= 0 && (p->origin_line[i] <= 0 || strcmp(p->method, def.method)))
		return 0;
	snprintf(p->method, sizeof p->method, "%s", EMA_SWEEP_METHOD);
	return 1;
}

static int on_sample(void *ctx, double t, const double *y, const double *f)
{
	run_ctx *r = ctx;
	ema_case *c = r->c;
	size_t k = c->ns;

	if (!c->t)
		return EMA_OK;
	c->t[k] = t;
	ema_model_absolute(r->m, t, y, c->q + 8 * k, c->v + 8 * k);
	memcpy(c->a + 8 * k, f + EMA_NDOF, EMA_NDOF * sizeof(double));
	c->ns = k + 1;
	return EMA_OK;
}

/* velocities at t from the current step's dense output */
static int harm_eval_v(void *ctx, double t, double *out)
{
	run_ctx *r = ctx;

	ema_step_eval(r->view, t, r->ybuf);
	memcpy(out, r->ybuf + EMA_NDOF, EMA_NDOF * sizeof(double));
	return EMA_OK;
}

/* accelerations at t: the model at the dense state */
static int harm_eval_a(void *ctx, double t, double *out)
{
	run_ctx *r = ctx;
	int rc;

	ema_step_eval(r->view, t, r->ybuf);
	if ((rc = ema_model_rhs(r->m, t, r->ybuf, r->fbuf)))
		return rc;
	r->c->st.sample_evals++;
	memcpy(out, r->fbuf + EMA_NDOF, EMA_NDOF * sizeof(double));
	return EMA_OK;
}

static int on_step(void *ctx, const ema_step_view *v)
{
	run_ctx *r = ctx;

	if (r->o->progress && v->t1 >= r->next_progress) {
		r->o->progress(r->o->progress_ctx, v->t1, r->c->t_end);
		r->next_progress = v->t1 + 0.01 * r->c->t_end;
	}
	if (!r->c->harm_method || v->t1 <= r->c->harm_ta ||
	    v->t0 >= r->c->harm_tb)
		return EMA_OK;
	r->view = v;
	if (r->harm)
		return ema_harm_add(r->harm, v->t0, v->t1,
				    r->o->harm_direct ? harm_eval_a : harm_eval_v, r);
	ema_neumaier(&r->covered, &r->covered_c, v->t1 - v->t0);
	if (r->quad == EMA_QUAD_NODES)
		return ema_quad_step(&r->qs, v->t0, v->t1, r->o->harm_direct ?
				     harm_eval_a : harm_eval_v, r);
	return EMA_OK;
}

static int on_stop(void *ctx, double t, const double *y)
{
	run_ctx *r = ctx;

	if (t == r->c->harm_ta)
		memcpy(r->v_a, y + EMA_NDOF, sizeof r->v_a);
	if (t == r->c->harm_tb)
		memcpy(r->v_b, y + EMA_NDOF, sizeof r->v_b);
	return EMA_OK;
}

/* amplitudes and phases of the acceleration harmonics (see the top) */
static void harm_finish(run_ctx *r, const double *yq)
{
	ema_case *c = r->c;
	const double KT = c->harm_tb - c->harm_ta;
	const double scale = 2.0 * c->d.f_b / c->harm_K;	/* 2 / (K T_b) */

	for (int ch = 0; ch < EMA_NDOF; ch++)
		for (int h = 0; h < EMA_NHARM; h++) {
			double re, im, w = EMA_TWO_PI * (h + 1) * c->d.f_b;
			if (r->harm) {
				ema_harm_coeff(r->harm, (size_t)ch, h + 1, &re, &im);
			} else {
				ema_quad_integral(&r->qs, yq, ch, h, &re, &im);
				re *= scale;
				im *= scale;
			}
			if (!r->o->harm_direct) {
				double jr = -w * im + 2.0 * (r->v_b[ch] - r->v_a[ch]) / KT;
				im = w * re;
				re = jr;
			}
			c->P[ch][h] = hypot(re, im);
			c->phase[ch][h] = atan2(im, re);
		}
}

int ema_case_run(const ema_params *p, const ema_case_opts *o, ema_case *c)
{
	ema_params q = *p;
	ema_derived d;
	int rc;

	if ((rc = ema_params_derive(&q, &d))) {
		memset(c, 0, sizeof *c);
		c->p = *p;
		c->status = rc;
		snprintf(c->message, sizeof c->message, "%s", ema_error_message());
		return rc;
	}
	return ema_case_run_derived(&q, &d, o, c);
}

int ema_case_run_derived(const ema_params *p, const ema_derived *d,
			 const ema_case_opts *o, ema_case *c)
{
	const ema_stepper_type *type;
	ema_drive_opts dopt;
	ema_tol tol;
	run_ctx r;
	ema_system qsys;
	const ema_system *sys;
	double scale[EMA_NSTATE], tstops[2], t_start;
	double ybuf[EMA_QUAD_DIM], fbuf[EMA_QUAD_DIM], qatol[EMA_QUAD_DIM];
	double y[EMA_QUAD_DIM];
	ema_model *m = NULL;
	ema_jitter jit = { 0 };
	int rc;

	memset(c, 0, sizeof *c);
	memset(&r, 0, sizeof r);
	c->p = *p;
	c->d = *d;
	if ((rc = ema_model_create_derived(&m, p, d)))
		goto fail;
	type = ema_case_stepper(p->method, &c->fixed);
	if (!type) {
		/* the allowed values: the registry's names and the fixed setup */
		char names[256] = "";
		for (size_t i = 0; ema_steppers[i]; i++) {
			size_t len = strlen(names);
			snprintf(names + len, sizeof names - len, "%s, ", ema_steppers[i]->name);
		}
		rc = EMA_ERROR(EMA_ECONFIG, "solver.method = %s has no double-precision "
			       "integrator here (allowed: %srk45-fixed)", p->method, names);
		goto fail;
	}
	c->method = c->fixed ? "rk45-fixed" : type->name;
	c->t_end = o->t_end > 0 ? o->t_end : p->t_end;
	c->rtol = p->rtol;
	c->h_fixed = p->fixed_step;
	ema_model_scales(m, scale);
	ema_tolerance_atol(p->atol_scale, p->rtol, scale, EMA_NSTATE, c->atol);
	tol.rtol = c->rtol;
	tol.atol = c->atol;
	sys = ema_model_system(m);
	if (o->jitter_ulps > 0) {	/* the rounding-floor measurement */
		if ((rc = ema_jitter_init(&jit, sys, o->jitter_ulps, o->jitter_seed)))
			goto fail;
		sys = &jit.sys;
	}

	if (o->keep_samples) {
		size_t n;	/* bounded before the cast (ema_limits.h) */
		if ((rc = ema_sample_count(c->t_end, p->sample_rate, "run", &n)))
			goto fail;
		c->t = malloc(n * sizeof(double));
		c->q = malloc(n * 8 * sizeof(double));
		c->v = malloc(n * 8 * sizeof(double));
		c->a = malloc(n * 8 * sizeof(double));
		if (!c->t || !c->q || !c->v || !c->a) {
			rc = EMA_ERROR(EMA_ENOMEM, "cannot store %zu samples", n);
			goto fail;
		}
	}
	r.c = c;
	r.m = m;
	r.o = o;
	r.ybuf = ybuf;
	r.fbuf = fbuf;
	memset(&dopt, 0, sizeof dopt);
	dopt.t0 = o->y_start ? o->t_start : 0.0;
	dopt.t1 = c->t_end;
	dopt.fixed = c->fixed;
	dopt.fixed_h = c->h_fixed;
	dopt.sample_rate = o->no_samples ? 0.0 : p->sample_rate;
	dopt.on_sample = on_sample;
	dopt.on_step = on_step;
	dopt.on_stop = on_stop;
	dopt.no_switches = o->no_switches;
	dopt.ctx = &r;
	if (o->harmonics) {
		int K, method = o->harm_method;
		double ta, te;

		if (method < EMA_HARM_AUTO || method > EMA_HARM_QUADRATURE) {
			rc = EMA_ERROR(EMA_ECONFIG, "harmonics method %d is not one of "
				       "auto (0), dense (1), quadrature (2)", method);
			goto fail;
		}
		if (method == EMA_HARM_AUTO)
			method = c->fixed ? EMA_HARM_DENSE : EMA_HARM_QUADRATURE;
		if (method == EMA_HARM_QUADRATURE && c->fixed) {
			rc = EMA_ERROR(EMA_ECONFIG, "harmonics method quadrature needs "
				       "the window ends as step stops, which the "
				       "fixed-step setup (%s) has not: use dense",
				       c->method);
			goto fail;
		}
		ema_error_clear();
		if (o->harm_one_period && o->keep_samples) {
			rc = EMA_ERROR(EMA_ECONFIG, "harmonics over one period from the "
				       "start: the run's end follows from f_b, so the "
				       "samples cannot be kept");
			goto fail;
		}
		if (o->harm_one_period) {
			/* not through ema_harm_window: (t0 + T) - t0 may round
			 * below T_b by more than its tolerance at large t0 */
			K = 1;
			ta = dopt.t0;
			c->t_end = dopt.t1 = ta + 1.0 / c->d.f_b;
		}
		if (o->harm_one_period ||
		    ema_harm_window(p->t_settle, c->t_end, c->d.T_b, &K, &ta,
				    &te) == EMA_OK) {
			if (o->max_periods > 0 && K > o->max_periods)
				K = o->max_periods;
			if (method == EMA_HARM_DENSE) {
				rc = ema_harm_alloc(&r.harm, EMA_NDOF, EMA_NHARM,
						    c->d.f_b, ta, K, o->gl_nodes);
				if (rc)
					goto fail;
				ema_harm_get_window(r.harm, &c->harm_ta, &c->harm_tb);
			} else {
				/* the window as ema_harm_alloc sets it */
				c->harm_ta = ta;
				c->harm_tb = ta + K / c->d.f_b;
			}
			c->harm_K = K;
			c->harm_method = method;
			tstops[0] = c->harm_ta;
			tstops[1] = c->harm_tb;
			dopt.tstops = tstops;
			dopt.n_tstops = c->harm_tb < c->t_end ? 2 : 1;
		}
	}
	if (c->harm_method == EMA_HARM_QUADRATURE) {
		r.quad = ema_quad_setup(&r.qs, type, sys, c->harm_ta, c->harm_tb,
					c->d.f_b, o->harm_direct, o->harm_augment,
					&tol, qatol, &qsys);
		if (r.quad == EMA_QUAD_AUGMENTED)
			sys = &qsys;
	}
	if (o->y_start)
		memcpy(c->y0, o->y_start, sizeof c->y0);
	else if ((rc = ema_model_initial(m, c->y0)))
		goto fail;
	else
		ema_model_residual(m, &c->eq_force, &c->eq_torque);
	memset(y, 0, sizeof y);		/* Q = 0 */
	memcpy(y, c->y0, sizeof c->y0);
	memcpy(ybuf, y, sizeof ybuf);
	if (c->harm_ta <= dopt.t0)	/* the window starts at t0 */
		memcpy(r.v_a, y + EMA_NDOF, sizeof r.v_a);
	t_start = now_s();
	rc = ema_drive(type, sys, &tol, &dopt, y, &c->st);
	c->wall_s = now_s() - t_start;
	if (rc == EMA_OK && c->harm_tb >= c->t_end)	/* ends at t1 */
		memcpy(r.v_b, y + EMA_NDOF, sizeof r.v_b);
	if (rc == EMA_OK)
		memcpy(c->y_end, y, sizeof c->y_end);
	c->ball_evals = ema_model_ball_evals(m);
	if (rc)
		goto fail;
	if (c->harm_method) {
		if (r.harm) {
			rc = ema_harm_check(r.harm);
		} else {
			double cov = r.covered + r.covered_c, KT = c->harm_K / c->d.f_b;
			if (fabs(cov - KT) > 64 * DBL_EPSILON *
			    (fabs(c->harm_tb) + fabs(c->harm_ta)))
				rc = EMA_ERROR(EMA_ECONFIG, "harmonics: the steps covered "
					       "%.17g s of the window [%.17g, %.17g] s "
					       "(%.17g s)", cov, c->harm_ta, c->harm_tb, KT);
		}
		if (rc)
			goto fail;
		harm_finish(&r, y + EMA_NSTATE);
		c->harm_ok = 1;
	}
	ema_harm_free(r.harm);
	ema_jitter_free(&jit);
	ema_model_free(m);
	return EMA_OK;
fail:
	c->status = rc;
	snprintf(c->message, sizeof c->message, "%s", ema_error_message());
	if (m)
		c->ball_evals = ema_model_ball_evals(m);
	ema_harm_free(r.harm);
	ema_jitter_free(&jit);
	ema_model_free(m);
	return rc;
}

void ema_case_free(ema_case *c)
{
	if (!c)
		return;
	free(c->t);
	free(c->q);
	free(c->v);
	free(c->a);
	c->t = c->q = c->v = c->a = NULL;
	c->ns = 0;
}
