/* ema_steady.c - a case run to its detected periodic steady state
 * (ema_steady.h). */
#include "ema_steady.h"
#include "ema_error.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

double ema_steady_change(const double *y0, const double *y1,
			 const double *scale, double eta)
{
	double dm = 0.0;

	for (int i = 0; i < EMA_NSTATE; i++) {
		int b = i < EMA_NDOF ? 0 : EMA_NDOF, j = i - b;
		double d;

		if (j == EMA_THM)	/* the gauge: theta~_m enters through j = 6 */
			continue;
		d = y1[i] - y0[i];
		if (j == EMA_ZN)
			d -= (y1[b + EMA_ZS] - y0[b + EMA_ZS]) +
			     eta * (y1[b + EMA_THS] - y0[b + EMA_THS]);
		else if (j == EMA_THS)
			d -= y1[b + EMA_THM] - y0[b + EMA_THM];
		d = fabs(d) / scale[i];
		if (!(d <= dm))		/* NaN propagates */
			dm = d;
	}
	return dm;
}

static void stats_add(ema_stats *s, const ema_stats *a, int first)
{
	s->steps += a->steps;
	s->rejected += a->rejected;
	s->rhs_evals += a->rhs_evals;
	s->sample_evals += a->sample_evals;
	s->jac_evals += a->jac_evals;
	s->lu_decomps += a->lu_decomps;
	s->newton_iters += a->newton_iters;
	s->events += a->events;
	s->crossings += a->crossings;
	if (first || a->h_min_used < s->h_min_used)
		s->h_min_used = a->h_min_used;
	if (first || a->h_max_used > s->h_max_used)
		s->h_max_used = a->h_max_used;
}

/* The periods start at t_off + k T_b, t_off the middle of the longest gap
 * between consecutive events in (0, T_b]: every event repeats each T_b,
 * and a period boundary within rounding of an event time would make the
 * driver step onto the event with a step of a few ulps (step-size
 * underflow), so the boundaries stay as far from the events as can be. */
static double quiet_phase(const ema_derived *d, enum ema_fault fault, double T)
{
	double prev = 0.0, best = 0.0, mid = 0.5 * T, first = -1.0;

	for (int n = 0; n < 10000; n++) {
		double e = ema_event_next(d, fault, prev, NULL);
		if (!(e > prev))
			break;
		if (first < 0)
			first = e;
		if (e > T) {
			/* the gap across T wraps to the one before the first event */
			double gap = e - prev;
			if (gap > best)
				mid = fmod(prev + 0.5 * gap, T);
			break;
		}
		if (e - prev > best && prev > 0.0) {
			best = e - prev;
			mid = prev + 0.5 * best;
		}
		prev = e;
	}
	if (!(mid > 0.0))
		mid = 0.5 * (first > 0 ? first : T);
	return mid;
}

static int fail(ema_steady *s, int rc)
{
	s->status = rc;
	snprintf(s->message, sizeof s->message, "%s", ema_error_message());
	return rc;
}

int ema_steady_run(const ema_params *p, const ema_steady_opts *o,
		   ema_steady *s)
{
	static const ema_steady_opts defaults;
	ema_params q = *p;
	ema_model *m = NULL;
	double scale[EMA_NSTATE], y[EMA_NSTATE], t = 0.0, T, eta, t_off;
	int maxp, minp, rc;

	if (!o)
		o = &defaults;
	memset(s, 0, sizeof *s);
	maxp = o->max_periods > 0 ? o->max_periods : 200;
	minp = o->min_periods > 0 ? o->min_periods : 2;
	s->tol = o->tol > 0 ? o->tol : p->atol_scale * p->rtol;
	if ((rc = ema_model_create(&m, p)))
		return fail(s, rc);
	ema_model_scales(m, scale);
	T = 1.0 / ema_model_derived(m)->f_b;
	eta = ema_model_derived(m)->eta;
	t_off = quiet_phase(ema_model_derived(m), p->fault, T);
	s->t_phase = t_off;
	ema_model_free(m);
	/* settle to t_off, far from every event (see quiet_phase) */
	{
		ema_case_opts co = { 0 };
		co.no_samples = 1;
		co.t_end = t_off;
		rc = ema_case_run(&q, &co, &s->c);
		stats_add(&s->st, &s->c.st, 1);
		s->ball_evals += s->c.ball_evals;
		s->wall_s += s->c.wall_s;
		if (rc) {
			s->status = rc;
			snprintf(s->message, sizeof s->message, "%s", s->c.message);
			return rc;
		}
		memcpy(y, s->c.y_end, sizeof y);
		t = t_off;
	}

	for (int k = 1; k <= maxp; k++) {
		ema_case_opts co = { 0 };
		double change;

		co.harmonics = 1;
		co.max_periods = 1;
		co.harm_one_period = 1;
		co.no_samples = 1;
		co.t_start = t;
		co.y_start = y;
		/* the window [t, t + T]: the case runner puts it at t_settle */
		q.t_settle = t;
		co.t_end = t + T;
		ema_case_free(&s->c);
		rc = ema_case_run(&q, &co, &s->c);
		stats_add(&s->st, &s->c.st, 0);
		s->ball_evals += s->c.ball_evals;
		s->wall_s += s->c.wall_s;
		s->periods = k;
		if (rc) {
			s->status = rc;
			snprintf(s->message, sizeof s->message, "%s", s->c.message);
			return rc;
		}
		if (!s->c.harm_ok || s->c.harm_K != 1)
			return fail(s, EMA_ERROR(EMA_ECONFIG, "steady state: period %d "
						 "[%.17g, %.17g] s gave no harmonics",
						 k, t, t + T));
		change = ema_steady_change(s->c.y0, s->c.y_end, scale, eta);
		s->change = change;
		s->t_settle = t;
		if (o->progress)
			o->progress(o->progress_ctx, k, change);
		if (!isfinite(change))
			return fail(s, EMA_ERROR(EMA_EDIVERGE, "steady state: the state "
						 "change over period %d is not finite", k));
		if (k >= minp && change <= s->tol)
			return EMA_OK;
		memcpy(y, s->c.y_end, sizeof y);
		t = t_off + k * T;
	}
	return fail(s, EMA_ERROR(EMA_ENOCONV, "steady state: no periodic steady "
				 "state within %d periods (%.6g s): the state change "
				 "over the last period is %.3g of the scales, above "
				 "the tolerance %.3g", maxp, t, s->change, s->tol));
}
