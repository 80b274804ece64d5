/* ema_events.c - closed-form event times (MODEL_SPEC §7) and the ball set
 * of a segment (§4, §6).
 *
 * Every event is t = (phase + k theta)/omega_bs for an integer k; the
 * phases come from ema_params_derive().  ema_event_next() evaluates that
 * one formula for each kind, so the same (kind, k) always gives the same
 * double and "strictly after t" is decided without rounding ambiguity.
 * The ball set of a segment is decided at its mid point, where no event
 * can be close: the set then holds for the closed segment, end points
 * included (the left limit at the right end).
 */
#include "ema_model.h"

#include <math.h>

static const char *const event_names[EMA_EV_NKIND] = {
	"ball enters", "ball leaves", "ball reaches the spall",
	"impact starts", "impact ends", "ball leaves the spall",
	"the release reaches the depth cap", "the release leaves the depth cap"
};

const char *ema_event_name(enum ema_event_kind k)
{
	return (unsigned)k < EMA_EV_NKIND ? event_names[k] : "unknown";
}

static double event_phase(const ema_derived *d, int kind)
{
	switch (kind) {
	case EMA_EV_ENTER: return d->ph_enter;
	case EMA_EV_LEAVE: return d->ph_leave;
	case EMA_EV_SPALL_IN: return d->ph_spall_in;
	case EMA_EV_IMPACT: return d->ph_impact;
	case EMA_EV_IMPACT_END: return d->ph_impact_end;
	case EMA_EV_SPALL_OUT: return d->ph_spall_out;
	case EMA_EV_CAP_IN: return d->ph_cap_in;
	default: return d->ph_cap_out;
	}
}

double ema_event_next(const ema_derived *d, enum ema_fault fault, double t,
		      enum ema_event_kind *kind)
{
	const int nk = fault == EMA_FAULT_SPALL ? EMA_EV_NKIND : 2;
	double best = INFINITY;
	int best_kind = EMA_EV_ENTER;

	for (int k = 0; k < nk; k++) {
		double ph = event_phase(d, k), m, tm;

		if (isnan(ph))
			continue;	/* the depth cap does not act */
		m = floor((t * d->omega_bs - ph) / d->theta) - 1.0;
		tm = (ph + m * d->theta) / d->omega_bs;

		while (tm <= t) {
			m += 1.0;
			tm = (ph + m * d->theta) / d->omega_bs;
		}
		if (tm < best) {
			best = tm;
			best_kind = k;
		}
	}
	if (kind)
		*kind = (enum ema_event_kind)best_kind;
	return best;
}

void ema_ballset_at(const ema_derived *d, enum ema_fault fault, double t,
		    ema_ballset *bs)
{
	/* the last ball to enter did so at t_ref = k theta/omega_bs (the
	 * "enter" event formula, phase 0); it is ball i = 0 */
	double k = floor(t * d->omega_bs / d->theta);
	double psi;

	bs->t_ref = (d->ph_enter + k * d->theta) / d->omega_bs;
	if (bs->t_ref > t) {	/* rounding put t just before that entry */
		k -= 1.0;
		bs->t_ref = (d->ph_enter + k * d->theta) / d->omega_bs;
	}
	psi = d->omega_bs * (t - bs->t_ref);
	bs->M = (int)ceil((d->loaded_arc - psi) / d->theta);
	bs->spall_ball = -1;
	bs->impact = 0;
	if (fault != EMA_FAULT_SPALL)
		return;
	{	/* §6: the ball whose centre lies within half a span of s_f */
		double i = floor((d->s_f - psi) / d->theta + 0.5);
		double s = psi + i * d->theta;
		if (i >= 0 && i < bs->M && fabs(s - d->s_f) < 0.5 * d->span_f)
			bs->spall_ball = (int)i;
	}
	{	/* Eq. (28): the ball that crossed s_f less than t_f ago;
		 * omega_bs t_f is the impact's arc, (end - start) mod theta
		 * because t_f < T_b */
		double arc = d->ph_impact_end - d->ph_impact;
		double i = ceil((d->s_f - psi) / d->theta);
		double s = psi + i * d->theta;

		if (arc < 0)
			arc += d->theta;
		if (i >= 0 && i < bs->M && s - d->s_f < arc)
			bs->impact = 1;
	}
}
