/* ema_uq_model.c - the quantity vector and its evaluation (ema_uq_model.h). */
#include "ema_uq_model.h"

#include "ema_error.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static char qnames[EMA_UQ_NQ][32];

static void names_init(void)
{
	if (qnames[0][0])
		return;
	snprintf(qnames[0], sizeof qnames[0], "f_b");
	for (int f = 0; f < 2; f++)
		for (int ch = 0; ch < EMA_NDOF; ch++)
			for (int h = 0; h < EMA_NHARM; h++)
				snprintf(qnames[EMA_UQ_Q_P(f, ch, h)], sizeof qnames[0], "%s_P%d_%s",
					 f ? "faulty" : "normal", h + 1, ema_channel_names[ch]);
	for (int ch = 0; ch < EMA_NDOF; ch++)
		snprintf(qnames[EMA_UQ_Q_FC(ch)], sizeof qnames[0], "fc_%s", ema_channel_names[ch]);
}

const char *ema_uq_qname(size_t q)
{
	names_init();
	return q < EMA_UQ_NQ ? qnames[q] : "?";
}

int ema_uq_qindex(const char *name)
{
	names_init();
	for (size_t q = 0; q < EMA_UQ_NQ; q++)
		if (!strcmp(qnames[q], name))
			return (int)q;
	return -1;
}

void ema_uq_settings(const ema_uq_eval_opts *o, ema_sweep_settings *set)
{
	memset(set, 0, sizeof *set);
	set->cases = 3;
	if (o) {
		set->steady.tol = o->steady_tol;
		set->steady.max_periods = o->max_periods;
	}
}

void ema_uq_from_result(const ema_sweep_result *r, double *q)
{
	for (size_t i = 0; i < EMA_UQ_NQ; i++)
		q[i] = NAN;
	if (r->status)
		return;
	q[EMA_UQ_Q_FB] = r->f_b;
	for (int f = 0; f < 2; f++)
		for (int ch = 0; ch < EMA_NDOF; ch++)
			for (int h = 0; h < EMA_NHARM; h++)
				q[EMA_UQ_Q_P(f, ch, h)] = r->cs[f].P[ch][h];
	for (int ch = 0; ch < EMA_NDOF; ch++)
		q[EMA_UQ_Q_FC(ch)] = r->fc[ch];
}

int ema_uq_eval(const ema_params *p, const ema_uq_eval_opts *o, double *q,
		char *msg, size_t nmsg, ema_uq_stats *st)
{
	ema_sweep_settings set;
	ema_sweep_result r;
	ema_uq_settings(o, &set);
	ema_sweep_run_params(p, &set, 0, &r);
	ema_uq_from_result(&r, q);
	if (msg && nmsg)
		snprintf(msg, nmsg, "%s", r.status ? r.message : "");
	if (st) {
		for (int c = 0; c < 2; c++) {
			st->rhs_evals += r.cs[c].rhs_evals;
			st->steps += r.cs[c].steps;
		}
		st->wall_s += r.wall_s;
	}
	ema_error_clear();
	return r.status;
}

int ema_uq_point(const ema_params *base, const ema_ranges *R, const int *idx,
		 size_t nr, const double *u, ema_params *p, const char *origin)
{
	*p = *base;
	/* the position last: its set is that of the point's own theta_pr and
	 * spall width (ema_pos.h) */
	for (int pass = 0; pass < 2; pass++)
		for (size_t i = 0; i < nr; i++) {
			const ema_range *r = &R->r[idx[i]];
			if ((r->param < 0) != pass)
				continue;
			int rc = ema_range_set(r, p, ema_range_value(r, u[i]), origin);
			if (rc)
				return rc;
		}
	return 0;
}
