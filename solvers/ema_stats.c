/* ema_stats.c - combining the work counters of two pieces of a run
 * (ema_ode.h). */
#include "ema_ode.h"

#include <math.h>

void ema_stats_add(ema_stats *s, const ema_stats *p)
{
	double cs = s->column_mean * (double)s->steps +
		    p->column_mean * (double)p->steps;

	if (s->steps == 0) {
		s->column_min = p->column_min;
		s->h_min_used = p->h_min_used;
	} else if (p->steps) {
		s->column_min = p->column_min < s->column_min ? p->column_min : s->column_min;
		s->h_min_used = fmin(s->h_min_used, p->h_min_used);
	}
	s->steps += p->steps;
	s->rejected += p->rejected;
	s->rhs_evals += p->rhs_evals;
	s->sample_evals += p->sample_evals;
	s->jac_evals += p->jac_evals;
	s->lu_decomps += p->lu_decomps;
	s->newton_iters += p->newton_iters;
	s->events += p->events;
	s->crossings += p->crossings;
	s->root_steps += p->root_steps;
	s->root_rhs_evals += p->root_rhs_evals;
	if (p->root_iter_max > s->root_iter_max)
		s->root_iter_max = p->root_iter_max;
	if (p->column_max > s->column_max)
		s->column_max = p->column_max;
	s->h_max_used = fmax(s->h_max_used, p->h_max_used);
	s->column_mean = s->steps ? cs / (double)s->steps : 0;
}
