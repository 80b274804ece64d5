/* ema_mp_drive.c - the MPFR integration driver of ema_mp_ode.h, written
 * once for every MPFR stepper.
 *
 * Stops: the system's event times, the caller's tstops, the sample times
 * and t1 (and a located switching zero, below).  A step that would pass
 * the next stop by less than 1 % is stretched onto it (ODEX: land on the
 * stop when 1.01 h would pass it), so every stop is a step end point and
 * samples carry no interpolation error.  After each event or tstop the
 * system's segment() is called for the interval up to the next one.  A
 * stop within rounding of t (a window end computed otherwise than an
 * event time beside it) is snapped onto without a step.
 *
 * State events: the zeros of the switching functions are located by the
 * Illinois modification of regula falsi (Dowell & Jarratt, BIT 11 (1971)
 * 168-174: bracketing, superlinear, order about 1.44) on the stepper's
 * dense output, at working precision (ema_mp_ode.h, ema_mp_drive).
 *
 * Only the error norm and step sizes are doubles; every time and state is
 * MPFR at the precision of y.  All temporaries are allocated once per
 * call, at that precision.
 */
#include "ema_mp_ode.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>

#include "ema_error.h"

#define ROOT_MAXIT 200		/* Illinois iterations before taking the bracket */
#define ROOT_TBITS 8		/* bracket below 2^-(prec - 8) max(|t|, H) */
#define ROOT_GBITS 16		/* |G| below 2^-(prec - 16) of its end values */

typedef struct mp_drive {
	const ema_mp_stepper_type *type;
	const ema_mp_system *sys;
	const ema_mp_drive_opts *o;
	void *state;
	ema_stats *st;
	size_t dim;
	mpfr_prec_t prec;
	size_t itstop;		/* next tstop index */
	mpfr_ptr yn, yr, fz;	/* step end, dense value, sample derivative */
	size_t nsw;		/* switching functions (0: none) */
	mpfr_ptr g0, g1, gr;	/* switching values at t, t + H, a trial */
	mpfr_t hstep, tnext, tev, tsamp, tstop, rem, tmp;
	mpfr_t ra, rb, rs, fa, fb, fs, tcr, tnew, rtmp, best;
	int *s0;		/* signs at t (0: not yet known) */
} mp_drive;

int ema_mp_step_eval(const ema_mp_step_view *v, mpfr_srcptr t, mpfr_ptr y)
{
	return v->type->dense(v->state, t, y, v->st);
}

static int drive_init(mp_drive *c)
{
	mpfr_prec_t p = c->prec;
	size_t ns = c->nsw ? c->nsw : 1;

	c->yn = ema_mp_vec_new(c->dim, p);
	c->yr = ema_mp_vec_new(c->dim, p);
	c->fz = ema_mp_vec_new(c->dim, p);
	c->g0 = ema_mp_vec_new(ns, p);
	c->g1 = ema_mp_vec_new(ns, p);
	c->gr = ema_mp_vec_new(ns, p);
	c->s0 = calloc(ns, sizeof *c->s0);
	mpfr_inits2(p, c->hstep, c->tnext, c->tev, c->tsamp, c->tstop, c->rem,
		    c->tmp, c->ra, c->rb, c->rs, c->fa, c->fb, c->fs, c->tcr,
		    c->tnew, c->rtmp, c->best, (mpfr_ptr)0);
	if (!c->yn || !c->yr || !c->fz || !c->g0 || !c->g1 || !c->gr || !c->s0)
		return EMA_ERROR(EMA_ENOMEM, "mpfr driver: out of memory");
	return 0;
}

static void drive_clear(mp_drive *c)
{
	size_t ns = c->nsw ? c->nsw : 1;

	ema_mp_vec_free(c->yn, c->dim);
	ema_mp_vec_free(c->yr, c->dim);
	ema_mp_vec_free(c->fz, c->dim);
	ema_mp_vec_free(c->g0, ns);
	ema_mp_vec_free(c->g1, ns);
	ema_mp_vec_free(c->gr, ns);
	free(c->s0);
	mpfr_clears(c->hstep, c->tnext, c->tev, c->tsamp, c->tstop, c->rem,
		    c->tmp, c->ra, c->rb, c->rs, c->fa, c->fb, c->fs, c->tcr,
		    c->tnew, c->rtmp, c->best, (mpfr_ptr)0);
	c->type->free(c->state);
}

/* Sample time n / rate into c->tsamp. */
static void sample_time(mp_drive *c, unsigned long n, double rate)
{
	mpfr_set_ui(c->tsamp, n, MPFR_RNDN);
	mpfr_div_d(c->tsamp, c->tsamp, rate, MPFR_RNDN);
}

static int emit_sample(mp_drive *c, mpfr_srcptr t, mpfr_srcptr y)
{
	const ema_mp_system *sys = c->sys;
	int rc = sys->rhs(sys->params, t, y, c->fz);

	c->st->sample_evals++;
	if (rc)
		return rc;
	return c->o->on_sample ? c->o->on_sample(c->o->ctx, t, y, c->fz) : 0;
}

/* The next stop after t: the system's next event or the next tstop,
 * capped at t1, into c->tev; *is_stop = 0 when capped.  Then
 * segment(t, stop). */
static int next_stop(mp_drive *c, mpfr_srcptr t, int *is_stop)
{
	const ema_mp_system *sys = c->sys;
	const ema_mp_drive_opts *o = c->o;
	int rc = 0;

	if (sys->next_event) {
		rc = sys->next_event(sys->params, t, c->tev);
		if (rc)
			return rc;
	} else {
		mpfr_set_inf(c->tev, 1);
	}
	while (c->itstop < o->n_tstops && !mpfr_greater_p(o->tstops + c->itstop, t))
		c->itstop++;
	if (c->itstop < o->n_tstops && mpfr_less_p(o->tstops + c->itstop, c->tev)) {
		mpfr_set(c->tev, o->tstops + c->itstop, MPFR_RNDN);
	}
	if (mpfr_less_p(c->tev, o->t1)) {
		*is_stop = 1;
	} else {
		mpfr_set(c->tev, o->t1, MPFR_RNDN);
		*is_stop = 0;
	}
	if (sys->segment)
		rc = sys->segment(sys->params, t, c->tev);
	return rc;
}

static int sign_of(mpfr_srcptr x)
{
	int s = mpfr_sgn(x);

	return s > 0 ? 1 : s < 0 ? -1 : 0;
}

/* G(s) = g_i(s, y(s)) on the last attempt's dense output, into out. */
static int root_G(mp_drive *c, mpfr_srcptr s, int i, mpfr_ptr out)
{
	const ema_mp_system *sys = c->sys;
	int rc = c->type->dense(c->state, s, c->yr, c->st);

	if (rc)
		return rc;
	rc = sys->switches(sys->params, s, c->yr, c->gr);
	if (rc)
		return rc;
	mpfr_set(out, c->gr + i, MPFR_RNDN);
	return 0;
}

/* The zero of G_i in (t, tn), G(t) = g0[i] and G(tn) = g1[i] of opposite
 * signs, by Illinois regula falsi; into c->best a point at the zero or
 * just past it (the end of the final bracket on the side of tn). */
static int locate_zero(mp_drive *c, mpfr_srcptr t, mpfr_srcptr tn, int i)
{
	ema_stats *st = c->st;
	double span = fmax(fabs(mpfr_get_d(t, MPFR_RNDN)),
			   mpfr_get_d(tn, MPFR_RNDN) - mpfr_get_d(t, MPFR_RNDN));
	double tol_t = ldexp(span, ROOT_TBITS - (int)c->prec);
	double tol_g = ldexp(fmax(fabs(mpfr_get_d(c->g0 + i, MPFR_RNDN)),
				  fabs(mpfr_get_d(c->g1 + i, MPFR_RNDN))),
			     ROOT_GBITS - (int)c->prec);
	int sb = sign_of(c->g1 + i), side = 0, it, rc;

	mpfr_set(c->ra, t, MPFR_RNDN);
	mpfr_set(c->fa, c->g0 + i, MPFR_RNDN);
	mpfr_set(c->rb, tn, MPFR_RNDN);
	mpfr_set(c->fb, c->g1 + i, MPFR_RNDN);
	mpfr_set(c->best, tn, MPFR_RNDN);
	for (it = 1; it <= ROOT_MAXIT; it++) {
		int sg;
		/* s = b - fb (b - a) / (fb - fa) */
		mpfr_sub(c->rs, c->rb, c->ra, MPFR_RNDN);
		mpfr_mul(c->rs, c->rs, c->fb, MPFR_RNDN);
		mpfr_sub(c->rtmp, c->fb, c->fa, MPFR_RNDN);
		mpfr_div(c->rs, c->rs, c->rtmp, MPFR_RNDN);
		mpfr_sub(c->rs, c->rb, c->rs, MPFR_RNDN);
		if (!mpfr_number_p(c->rs) || !mpfr_greater_p(c->rs, c->ra) ||
		    !mpfr_less_p(c->rs, c->rb)) {
			mpfr_add(c->rs, c->ra, c->rb, MPFR_RNDN);
			mpfr_div_2ui(c->rs, c->rs, 1, MPFR_RNDN);
			if (!mpfr_greater_p(c->rs, c->ra) || !mpfr_less_p(c->rs, c->rb))
				break;	/* bracket at the last bit */
		}
		rc = root_G(c, c->rs, i, c->fs);
		if (rc)
			return rc;
		sg = sign_of(c->fs);
		if (sg == 0 || fabs(mpfr_get_d(c->fs, MPFR_RNDN)) <= tol_g) {
			mpfr_set(c->rb, c->rs, MPFR_RNDN);
			break;
		}
		if (sg == sb) {
			mpfr_set(c->rb, c->rs, MPFR_RNDN);
			mpfr_set(c->fb, c->fs, MPFR_RNDN);
			if (side == -1)
				mpfr_div_2ui(c->fa, c->fa, 1, MPFR_RNDN);
			side = -1;
		} else {
			mpfr_set(c->ra, c->rs, MPFR_RNDN);
			mpfr_set(c->fa, c->fs, MPFR_RNDN);
			if (side == 1)
				mpfr_div_2ui(c->fb, c->fb, 1, MPFR_RNDN);
			side = 1;
		}
		mpfr_sub(c->rtmp, c->rb, c->ra, MPFR_RNDN);
		if (mpfr_get_d(c->rtmp, MPFR_RNDN) <= tol_t)
			break;
	}
	if (it > st->root_iter_max)
		st->root_iter_max = it > ROOT_MAXIT ? ROOT_MAXIT : it;
	mpfr_set(c->best, c->rb, MPFR_RNDN);
	return 0;
}

/* Signs of the switching functions at (t, y) into c->s0 (0 if exactly 0). */
static int switch_signs(mp_drive *c, size_t nsw, mpfr_srcptr t, mpfr_srcptr y)
{
	int rc;

	if (!nsw)
		return 0;
	rc = c->sys->switches(c->sys->params, t, y, c->g0);
	if (rc)
		return rc;
	for (size_t i = 0; i < nsw; i++)
		c->s0[i] = sign_of(c->g0 + i);
	return 0;
}

/* The first sample index n with n / rate >= t0 into *n, its time in
 * c->tsamp (guarded against the double ceil overshooting either way). */
static void first_sample(mp_drive *c, mpfr_srcptr t0, double rate,
			 unsigned long *n)
{
	double x = ceil(mpfr_get_d(t0, MPFR_RNDN) * rate);

	*n = x > 0 ? (unsigned long)x : 0;
	sample_time(c, *n, rate);
	while (mpfr_less_p(c->tsamp, t0))
		sample_time(c, ++*n, rate);
	while (*n > 0) {
		mpfr_set_ui(c->tmp, *n - 1, MPFR_RNDN);
		mpfr_div_d(c->tmp, c->tmp, rate, MPFR_RNDN);
		if (mpfr_less_p(c->tmp, t0))
			break;
		sample_time(c, --*n, rate);
	}
}

int ema_mp_drive(const ema_mp_stepper_type *type, const ema_mp_system *sys,
		 const ema_tol *tol, const ema_mp_drive_opts *o, mpfr_ptr y,
		 ema_stats *st)
{
	mp_drive c = { 0 };
	mpfr_t t;
	double span, hmax, h, hnew = 0, err;
	unsigned long max_steps = o->max_steps ? o->max_steps : 10000000UL;
	unsigned long nsamp = 0;
	int is_stop = 0, have_samp = 0, snapped, rc = 0;
	mpfr_srcptr send = o->sample_end ? o->sample_end : o->t1;
	size_t nsw = sys->switches && !o->no_switches ? sys->nswitch : 0;
	int pending = 0, icr = -1, scr = 0;	/* a located zero at c.tcr */

	*st = (ema_stats){0};
	st->h_min_used = INFINITY;
	if (!mpfr_less_p(o->t0, o->t1))
		return EMA_ERROR(EMA_ECONFIG, "mpfr driver: t1 = %.17g must exceed t0 = %.17g",
				 mpfr_get_d(o->t1, MPFR_RNDN), mpfr_get_d(o->t0, MPFR_RNDN));
	for (size_t i = 1; i < o->n_tstops; i++)
		if (mpfr_less_p(o->tstops + i, o->tstops + i - 1))
			return EMA_ERROR(EMA_ECONFIG, "mpfr driver: tstops not sorted at %zu", i);
	c.type = type;
	c.sys = sys;
	c.o = o;
	c.st = st;
	c.dim = sys->dim;
	c.prec = mpfr_get_prec(y);
	c.nsw = nsw;
	if ((rc = type->alloc(&c.state, c.dim, c.prec)))
		return rc;
	mpfr_init2(t, c.prec);
	if ((rc = drive_init(&c)))
		goto out;
	type->reset(c.state);
	mpfr_set(t, o->t0, MPFR_RNDN);
	span = mpfr_get_d(o->t1, MPFR_RNDN) - mpfr_get_d(o->t0, MPFR_RNDN);
	hmax = o->hmax > 0 ? fmin(o->hmax, span) : span;
	h = o->h0 > 0 ? fmin(o->h0, hmax) : fmin(span / 64, hmax);

	rc = next_stop(&c, t, &is_stop);
	if (!rc)
		rc = switch_signs(&c, nsw, t, y);
	if (rc)
		goto out;
	if (o->sample_rate > 0) {
		first_sample(&c, o->t0, o->sample_rate, &nsamp);
		have_samp = mpfr_less_p(c.tsamp, send);
		if (have_samp && mpfr_equal_p(c.tsamp, t)) {
			if ((rc = emit_sample(&c, t, y)))
				goto out;
			sample_time(&c, ++nsamp, o->sample_rate);
			have_samp = mpfr_less_p(c.tsamp, send);
		}
	}

	while (mpfr_less_p(t, o->t1)) {
		int hit;
		mpfr_set(c.tstop, c.tev, MPFR_RNDN);
		if (have_samp && mpfr_less_p(c.tsamp, c.tstop))
			mpfr_set(c.tstop, c.tsamp, MPFR_RNDN);
		if (pending && mpfr_less_p(c.tcr, c.tstop))
			mpfr_set(c.tstop, c.tcr, MPFR_RNDN);
		if (st->steps >= max_steps) {
			rc = EMA_ERROR(EMA_EMAXSTEP,
				       "mpfr driver: %lu steps reached at t = %.17g s",
				       max_steps, mpfr_get_d(t, MPFR_RNDN));
			goto out;
		}
		/* land on the stop when 1.01 h would pass it */
		mpfr_sub(c.rem, c.tstop, t, MPFR_RNDN);
		snapped = 0;
		if (!(mpfr_get_d(c.rem, MPFR_RNDN) >
		      ldexp(fmax(fabs(mpfr_get_d(t, MPFR_RNDN)), span), 8 - (int)c.prec))) {
			/* a stop within rounding of t: snap onto it */
			for (size_t i = 0; i < c.dim; i++)
				mpfr_set(c.yn + i, y + i, MPFR_RNDN);
			hit = 1;
			snapped = 1;
			goto landed;
		}
		if (1.01 * h >= mpfr_get_d(c.rem, MPFR_RNDN)) {
			mpfr_set(c.hstep, c.rem, MPFR_RNDN);
			hit = 1;
		} else {
			mpfr_set_d(c.hstep, h, MPFR_RNDN);
			hit = 0;
		}
		{
			double hd = mpfr_get_d(c.hstep, MPFR_RNDN);
			double tabs = fabs(mpfr_get_d(t, MPFR_RNDN));
			int accepted;
			if (!(hd > ldexp(fmax(tabs, span), 8 - (int)c.prec))) {
				rc = EMA_ERROR(EMA_ESTEP,
					       "mpfr driver: step size %.3g s underflows at t = %.17g s",
					       hd, mpfr_get_d(t, MPFR_RNDN));
				goto out;
			}
			rc = type->step(c.state, sys, tol, t, c.hstep, hd, y, c.yn,
					&err, st);
			if (rc)
				goto out;
			accepted = err <= 1.0;
			hnew = fmin(type->propose(c.state, hd, err, accepted), hmax);
			if (!accepted) {
				h = hnew;
				continue;
			}
		}
		for (size_t i = 0; i < c.dim; i++)
			if (!mpfr_number_p(c.yn + i)) {
				rc = EMA_ERROR(EMA_EDIVERGE,
					       "mpfr driver: component %zu not finite at t = %.17g s",
					       i, mpfr_get_d(t, MPFR_RNDN));
				goto out;
			}
landed:
		if (hit)
			mpfr_set(c.tnew, c.tstop, MPFR_RNDN);
		else
			mpfr_add(c.tnew, t, c.hstep, MPFR_RNDN);
		if (nsw) {
			/* state events: a sign change of g_i across the step */
			int landing = pending && hit && mpfr_equal_p(c.tnew, c.tcr);
			int found = -1, sfound = 0;
			rc = sys->switches(sys->params, c.tnew, c.yn, c.g1);
			if (rc)
				goto out;
			for (size_t i = 0; i < nsw; i++) {
				int s1 = sign_of(c.g1 + i);
				if ((landing && (int)i == icr) || c.s0[i] == 0 || s1 == 0 ||
				    s1 == c.s0[i])
					continue;
				if (snapped) {
					/* no step to search: the zero is at t to
					 * working precision */
					mpfr_set(c.best, t, MPFR_RNDN);
				} else if ((rc = locate_zero(&c, t, c.tnew, (int)i))) {
					goto out;
				}
				if (found < 0 || mpfr_less_p(c.best, c.tnext)) {
					mpfr_set(c.tnext, c.best, MPFR_RNDN);
					found = (int)i;
					sfound = s1;
				}
			}
			if (found >= 0) {
				/* discard the step; the zero becomes a stop */
				double tiny = ldexp(fmax(fabs(mpfr_get_d(t, MPFR_RNDN)), span),
						    16 - (int)c.prec);
				mpfr_sub(c.rem, c.tnext, t, MPFR_RNDN);
				if (mpfr_get_d(c.rem, MPFR_RNDN) <= tiny) {
					/* the zero is at t to working precision */
					c.s0[found] = sfound;
					pending = 0;
				} else {
					mpfr_set(c.tcr, c.tnext, MPFR_RNDN);
					pending = 1;
					icr = found;
					scr = sfound;
				}
				h = fmin(h, hnew);
				continue;
			}
			/* new signs and values at the step end (G(t) of the next
			 * location); the landed component takes its new sign, and a
			 * value of the other sign there (the zero is within the
			 * bracket) is taken as 0 */
			for (size_t i = 0; i < nsw; i++) {
				int s1 = sign_of(c.g1 + i);
				mpfr_set(c.g0 + i, c.g1 + i, MPFR_RNDN);
				if (landing && (int)i == icr) {
					c.s0[i] = scr;
					if (s1 != scr)
						mpfr_set_zero(c.g0 + i, 1);
				} else if (s1 != 0) {
					c.s0[i] = s1;
				}
			}
			if (landing) {
				pending = 0;
				st->crossings++;
				if (o->on_crossing) {
					rc = o->on_crossing(o->ctx, c.tnew, icr, scr);
					if (rc)
						goto out;
				}
			}
		}
		if (!snapped) {
			double hd = mpfr_get_d(c.hstep, MPFR_RNDN);
			st->steps++;
			type->accept(c.state, st);
			st->h_min_used = fmin(st->h_min_used, hd);
			st->h_max_used = fmax(st->h_max_used, hd);
			if (o->on_step) {
				ema_mp_step_view v = { t, c.tnew, type, c.state, sys, st };
				if ((rc = o->on_step(o->ctx, &v)))
					goto out;
			}
		}
		for (size_t i = 0; i < c.dim; i++)
			mpfr_set(y + i, c.yn + i, MPFR_RNDN);
		mpfr_set(t, c.tnew, MPFR_RNDN);
		/* a clipped step must not shrink the next proposal */
		if (!snapped)
			h = hit ? fmax(hnew, fmin(h, hmax)) : hnew;
		if (hit && is_stop && mpfr_equal_p(t, c.tev)) {
			st->events++;	/* an event or a tstop, as ema_drive counts */
			rc = next_stop(&c, t, &is_stop);
			if (!rc)
				rc = switch_signs(&c, nsw, t, y);
			if (rc)
				goto out;
		}
		if (have_samp && mpfr_equal_p(t, c.tsamp)) {
			if ((rc = emit_sample(&c, t, y)))
				goto out;
			sample_time(&c, ++nsamp, o->sample_rate);
			have_samp = mpfr_less_p(c.tsamp, send);
		}
	}
out:
	mpfr_clear(t);
	drive_clear(&c);
	return rc;
}
