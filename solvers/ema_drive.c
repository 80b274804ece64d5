/* ema_drive.c - the integration driver of ema_ode.h, written once for
 * every stepper.
 *
 * Stops: the driver merges the system's event times (next_event), the
 * caller's tstops and t1 into a sequence of segments.  Before each segment
 * it calls sys->segment(t_a, t_b) and type->reset(), then steps inside the
 * segment, shortening the last step so that it lands exactly on t_b: no
 * stage straddles a stop.  Samples t_n = n / rate with t_a <= t_n < t_b
 * are taken from the dense output of the step that contains them and the
 * right-hand side is evaluated at the sampled state in that segment, so a
 * sample exactly on an event belongs to the segment that starts there.
 *
 * Fixed-step mode (the paper's setup): h = fixed_h, steps t_k = t0 + k h,
 * no error control, no event alignment, and the system decides its
 * structure from t at every evaluation (segment(NAN, NAN)).
 *
 * State events: when the system has switching functions g_i (points where
 * the right-hand side is only C^1, e.g. a ball losing contact), the signs
 * of g at both ends of every accepted step are compared; on a change the
 * earliest zero is located on the step's dense output by Brent's method
 * (GSL), the step is discarded and the integration steps exactly onto the
 * zero and restarts there.  The zero is found on the dense output of the
 * step that straddled it, so it is as accurate as that output (for rk45
 * about h^5 times the jump in the second derivative); the step onto it
 * straddles at most that sliver of the kink.  A zero within
 * EMA_DRIVE_CROSS_TINY of the step's start is the one just landed on and
 * is not located again.
 *
 * Divergence: after every accepted step the state must be finite and pass
 * sys->check; otherwise EMA_EDIVERGE with the time and the quantity.
 * Step-size underflow (h below hmin_rel |t|) is EMA_ESTEP, except for a
 * step onto a stop that lies closer than that to t: it is taken at the
 * stop's width and leaves the proposed h as it was.
 */
#include "ema_ode.h"
#include "ema_error.h"

#include <float.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_roots.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Default step budget and underflow threshold. */
#define EMA_DRIVE_MAX_STEPS 100000000UL
#define EMA_DRIVE_HMIN_REL (16.0 * DBL_EPSILON)
/* A step that would leave less than this fraction of itself before the
 * stop is stretched onto the stop (avoids a sliver step). */
#define EMA_DRIVE_STRETCH 0.01
/* A switching zero closer than this (relative to |t| and the step) to a
 * step's ends is the boundary itself. */
#define EMA_DRIVE_CROSS_TINY (64.0 * DBL_EPSILON)
/* Brent iterations for a switching zero */
#define EMA_DRIVE_CROSS_ITER 100

double ema_err_norm(size_t n, const double *err, const double *y0,
		    const double *y1, const ema_tol *tol)
{
	double sum = 0.0;

	for (size_t i = 0; i < n; i++) {
		double sk = tol->atol[i] +
			    tol->rtol * fmax(fabs(y0[i]), fabs(y1[i]));
		double q = err[i] / sk;
		sum += q * q;
	}
	return sqrt(sum / (double)n);
}

int ema_step_accept(const ema_stepper_type *T, void *state,
		    const ema_system *sys, ema_stats *st)
{
	int rc = T->complete ? T->complete(state, sys, st) : EMA_OK;

	if (rc == EMA_OK)
		T->accept(state);
	return rc;
}

void ema_step_eval(const ema_step_view *v, double t, double *y)
{
	v->type->dense(v->state, t, y);
}

typedef struct drive_ctx {
	const ema_stepper_type *type;
	const ema_system *sys;
	const ema_drive_opts *o;
	void *state;
	ema_stats *st;
	double *ys, *fs;	/* sample workspace */
	double *gx;		/* switching values of a root search */
	long n_next;		/* index of the next sample */
	double rate;
} drive_ctx;

static double sample_time(const drive_ctx *c, long n)
{
	return (double)n / c->rate;
}

/* Emit the samples with t_a <= t_n < t_b from the step's dense output
 * (use_dense) or from y itself (t_n == t_a only). */
static int emit_samples(drive_ctx *c, double t_a, double t_b, const double *y,
			int use_dense)
{
	const ema_system *sys = c->sys;

	if (c->rate <= 0 || !c->o->on_sample)
		return EMA_OK;
	for (;;) {
		double tn = sample_time(c, c->n_next);
		int rc;

		if (tn >= t_b || tn >= c->o->t1)
			return EMA_OK;
		if (tn < t_a) {	/* before the start: skip */
			c->n_next++;
			continue;
		}
		if (use_dense)
			c->type->dense(c->state, tn, c->ys);
		else if (tn == t_a)
			memcpy(c->ys, y, sys->dim * sizeof(double));
		else
			return EMA_OK;
		if ((rc = sys->rhs(sys->params, tn, c->ys, c->fs)))
			return rc;
		c->st->sample_evals++;
		if ((rc = c->o->on_sample(c->o->ctx, tn, c->ys, c->fs)))
			return rc;
		c->n_next++;
	}
}

static int check_state(const ema_system *sys, double t, const double *y)
{
	for (size_t i = 0; i < sys->dim; i++)
		if (!isfinite(y[i]))
			return EMA_ERROR(EMA_EDIVERGE,
				"state component %zu is %g at t = %.9g s: the "
				"solution diverged", i, y[i], t);
	if (sys->check)
		return sys->check(sys->params, t, y);
	return EMA_OK;
}

/* Hairer's starting step (HNW I §II.4, "Starting step size"). */
static double initial_step(drive_ctx *c, double t, const double *y,
			   const ema_tol *tol, double hmax, double *f0,
			   double *y1, double *f1)
{
	const ema_system *sys = c->sys;
	const size_t n = sys->dim;
	double d0, d1, d2, h0, h1, zero_err;
	int order = c->type->order;

	if (sys->rhs(sys->params, t, y, f0))
		return 1e-6 * hmax;
	c->st->rhs_evals++;
	d0 = ema_err_norm(n, y, y, y, tol);
	d1 = ema_err_norm(n, f0, y, y, tol);
	zero_err = 1e-5;
	h0 = (d0 < zero_err || d1 < zero_err) ? 1e-6 : 0.01 * d0 / d1;
	h0 = fmin(h0, hmax);
	for (size_t i = 0; i < n; i++)
		y1[i] = y[i] + h0 * f0[i];
	if (sys->rhs(sys->params, t + h0, y1, f1))
		return h0;
	c->st->rhs_evals++;
	for (size_t i = 0; i < n; i++)
		f1[i] -= f0[i];
	d2 = ema_err_norm(n, f1, y, y, tol) / h0;
	if (fmax(d1, d2) <= 1e-15)
		h1 = fmax(1e-6, h0 * 1e-3);
	else
		h1 = pow(0.01 / fmax(d1, d2), 1.0 / (order + 1.0));
	return fmin(fmin(100.0 * h0, h1), hmax);
}

static double next_stop(const ema_system *sys, const ema_drive_opts *o,
			double t, size_t *it)
{
	double s = o->t1;

	if (sys->next_event) {
		double e = sys->next_event(sys->params, t);
		if (e < s)
			s = e;
	}
	while (*it < o->n_tstops && o->tstops[*it] <= t)
		(*it)++;
	if (*it < o->n_tstops && o->tstops[*it] < s)
		s = o->tstops[*it];
	return s;
}

typedef struct cross_ctx {
	drive_ctx *c;
	size_t i;
	double *g;
	int rc;
} cross_ctx;

/* g_i at t on the last accepted step's dense output */
static double switch_at(double t, void *p)
{
	cross_ctx *x = p;
	const ema_system *sys = x->c->sys;

	x->c->type->dense(x->c->state, t, x->c->ys);
	if (!x->rc)
		x->rc = sys->switches(sys->params, t, x->c->ys, x->g);
	return x->g[x->i];
}

/* Earliest zero in (t0, t1) of a switching function whose sign differs
 * between g0 (at t0) and g1 (at t1), on the dense output; NAN if none
 * lies clear of the ends. */
static double find_crossing(drive_ctx *c, double t0, double t1,
			    const double *g0, const double *g1, int *rc)
{
	const ema_system *sys = c->sys;
	const double tiny = EMA_DRIVE_CROSS_TINY * fmax(fabs(t0), fabs(t1 - t0));
	double best = NAN;
	cross_ctx x = { c, 0, c->gx, 0 };
	gsl_function F = { switch_at, &x };
	gsl_root_fsolver *s = NULL;
	gsl_error_handler_t *old = gsl_set_error_handler_off();

	for (size_t i = 0; i < sys->nswitch; i++) {
		double a, b, ga, gb, r = NAN;
		if (!((g0[i] < 0 && g1[i] > 0) || (g0[i] > 0 && g1[i] < 0)))
			continue;
		x.i = i;
		a = t0 + tiny;
		b = t1 - tiny;
		if (!(a < b))
			continue;
		ga = switch_at(a, &x);
		gb = switch_at(b, &x);
		if (x.rc || !((ga < 0 && gb > 0) || (ga > 0 && gb < 0)))
			continue;	/* the zero is at an end, or none */
		if (!s && !(s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent))) {
			gsl_set_error_handler(old);
			*rc = EMA_ERROR(EMA_ENOMEM, "driver: no root finder");
			return NAN;
		}
		gsl_root_fsolver_set(s, &F, a, b);
		for (int it = 0; it < EMA_DRIVE_CROSS_ITER; it++) {
			gsl_root_fsolver_iterate(s);
			r = gsl_root_fsolver_root(s);
			if (gsl_root_test_interval(gsl_root_fsolver_x_lower(s),
						   gsl_root_fsolver_x_upper(s),
						   4.0 * DBL_EPSILON * fabs(r), 0.0) == GSL_SUCCESS)
				break;
		}
		if (isfinite(r) && !(r >= best))
			best = r;
	}
	gsl_root_fsolver_free(s);
	gsl_set_error_handler(old);
	if (x.rc)
		*rc = x.rc;
	return best;
}

static int drive_fixed(drive_ctx *c, const ema_tol *tol, double *y,
		       double *ynew)
{
	const ema_system *sys = c->sys;
	const ema_drive_opts *o = c->o;
	const double h = o->fixed_h;
	double t = o->t0, err;
	unsigned long k = 0;
	int rc;

	if (!(h > 0) || !isfinite(h))
		return EMA_ERROR(EMA_ECONFIG, "fixed step %g s must be positive", h);
	if (sys->segment && (rc = sys->segment(sys->params, NAN, NAN)))
		return rc;
	c->type->reset(c->state);
	while (t < o->t1) {
		double t_next = o->t0 + (double)(k + 1) * h;
		double hk;
		ema_step_view v;

		if (t_next > o->t1)
			t_next = o->t1;
		hk = t_next - t;
		if ((rc = c->type->step(c->state, sys, tol, t, hk, y, ynew,
					&err, c->st)) ||
		    (rc = ema_step_accept(c->type, c->state, sys, c->st)))
			return rc;
		c->st->steps++;
		if ((rc = emit_samples(c, t, t_next, y, 1)))
			return rc;
		v = (ema_step_view){ t, t_next, c->type, c->state, sys };
		if (o->on_step && (rc = o->on_step(o->ctx, &v)))
			return rc;
		memcpy(y, ynew, sys->dim * sizeof(double));
		t = t_next;
		k++;
		if ((rc = check_state(sys, t, y)))
			return rc;
		if (k >= (o->max_steps ? o->max_steps : EMA_DRIVE_MAX_STEPS))
			return EMA_ERROR(EMA_EMAXSTEP, "step budget of %lu exhausted at t = %.9g s", k, t);
	}
	return EMA_OK;
}

int ema_drive(const ema_stepper_type *type, const ema_system *sys,
	      const ema_tol *tol, const ema_drive_opts *o, double *y,
	      ema_stats *st)
{
	drive_ctx c = { type, sys, o, NULL, st, NULL, NULL, NULL, 0, o->sample_rate };
	const size_t n = sys->dim;
	const double hmax = o->hmax > 0 ? o->hmax : o->t1 - o->t0;
	const double hmin_rel = o->hmin_rel > 0 ? o->hmin_rel : EMA_DRIVE_HMIN_REL;
	const unsigned long max_steps = o->max_steps ? o->max_steps : EMA_DRIVE_MAX_STEPS;
	const size_t nsw = sys->switches && !o->no_switches ? sys->nswitch : 0;
	double *work, *ynew, *f0, *y1, *f1, *g0, *g1;
	double t = o->t0, h;
	size_t it = 0;
	int rc, use_sw = nsw > 0;

	memset(st, 0, sizeof *st);
	st->h_min_used = INFINITY;
	if (!(o->t1 > o->t0))
		return EMA_ERROR(EMA_ECONFIG, "integration interval [%g, %g] is empty",
				 o->t0, o->t1);
	if ((rc = type->alloc(&c.state, n)))
		return rc;
	work = calloc(6 * n + 3 * nsw, sizeof(double));
	if (!work) {
		type->free(c.state);
		return EMA_ERROR(EMA_ENOMEM, "driver: cannot allocate workspace");
	}
	ynew = work; f0 = work + n; y1 = work + 2 * n; f1 = work + 3 * n;
	c.ys = work + 4 * n; c.fs = work + 5 * n;
	g0 = work + 6 * n; g1 = g0 + nsw; c.gx = g1 + nsw;
	if (c.rate > 0) {
		c.n_next = (long)ceil(o->t0 * c.rate);
		while (c.n_next > 0 && sample_time(&c, c.n_next - 1) >= o->t0)
			c.n_next--;
	}
	if ((rc = check_state(sys, t, y)))
		goto out;
	if (o->fixed) {
		rc = drive_fixed(&c, tol, y, ynew);
		goto out;
	}
	h = 0;
	while (t < o->t1) {
		double t_b = next_stop(sys, o, t, &it), t_goal = t_b;
		int last, sliver, to_cross = 0;

		if (sys->segment && (rc = sys->segment(sys->params, t, t_b)))
			goto out;
		type->reset(c.state);
		if (use_sw && (rc = sys->switches(sys->params, t, y, g0)))
			goto out;
		if (h == 0)
			h = o->h0 > 0 ? o->h0 :
			    initial_step(&c, t, y, tol, hmax, f0, y1, f1);
		do {
			double err, h_try = fmin(h, hmax);
			double t_new;

			last = t + h_try * (1.0 + EMA_DRIVE_STRETCH) >= t_goal;
			if (last)
				h_try = t_goal - t;
			/* a stop closer to t than the floor (two of the system's
			 * events, or an event and a tstop, a rounding apart) is
			 * stepped onto in one step of the stop's width: the width
			 * is the stop's, not a collapse of the error control, and
			 * the controller's h is kept for what follows */
			sliver = last && h_try >= DBL_MIN && h_try < hmin_rel * fabs(t);
			if (!sliver && (h_try < hmin_rel * fabs(t) || h_try < DBL_MIN)) {
				rc = EMA_ERROR(EMA_ESTEP, "step size %.3g s underflows at t = %.12g s",
					       h_try, t);
				goto out;
			}
			rc = type->step(c.state, sys, tol, t, h_try, y, ynew, &err, st);
			if (rc == EMA_OK && !(err <= 1.0)) {
				st->rejected++;
				h = type->propose(c.state, h_try, err, 0);
				last = 0;
				continue;
			}
			if (rc == EMA_OK)
				rc = ema_step_accept(type, c.state, sys, st);
			if (rc == EMA_ERETRY) {
				st->rejected++;
				h = type->propose(c.state, h_try, INFINITY, 0);
				last = 0;
				continue;
			}
			if (rc)
				goto out;
			t_new = last ? t_goal : t + h_try;
			if (use_sw && !to_cross) {
				double tc;
				if ((rc = sys->switches(sys->params, t_new, ynew, g1)))
					goto out;
				tc = find_crossing(&c, t, t_new, g0, g1, &rc);
				if (rc)
					goto out;
				if (isfinite(tc)) {
					/* discard this step; step onto the zero */
					type->reset(c.state);
					t_goal = tc;
					to_cross = 1;
					h = tc - t;
					last = 0;
					continue;
				}
			}
			st->steps++;
			if (h_try < st->h_min_used)
				st->h_min_used = h_try;
			if (h_try > st->h_max_used)
				st->h_max_used = h_try;
			if ((rc = emit_samples(&c, t, t_new, y, 1)))
				goto out;
			if (o->on_step) {
				ema_step_view v = { t, t_new, type, c.state, sys };
				if ((rc = o->on_step(o->ctx, &v)))
					goto out;
			}
			memcpy(y, ynew, n * sizeof(double));
			t = t_new;
			if ((rc = check_state(sys, t, y)))
				goto out;
			if (!sliver)
				h = type->propose(c.state, h_try, err, 1);
			if (st->steps >= max_steps) {
				rc = EMA_ERROR(EMA_EMAXSTEP, "step budget of %lu exhausted at t = %.9g s",
					       max_steps, t);
				goto out;
			}
			if (use_sw && (rc = sys->switches(sys->params, t, y, g0)))
				goto out;
			if (last && to_cross) {
				/* landed on a switching zero: restart, go on */
				st->crossings++;
				type->reset(c.state);
				to_cross = 0;
				t_goal = t_b;
				last = 0;
			}
		} while (!last);
		if (t < o->t1) {
			st->events++;
			if (o->on_stop && (rc = o->on_stop(o->ctx, t, y)))
				goto out;
		}
	}
	rc = EMA_OK;
out:
	free(work);
	type->free(c.state);
	return rc;
}
