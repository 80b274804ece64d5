/* ema_uq_model.c - the quantity vector and its evaluation (ema_uq_model.h). */
#include "ema_uq_model.h"

#include "ema_error.h"
#include "ema_spec.h"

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

int ema_uq_eval(const ema_params *p0, const ema_uq_eval_opts *o, double *q,
		char *msg, size_t nmsg, ema_uq_stats *st)
{
	double t_settle = o && o->t_settle > 0 ? o->t_settle : 0.25;
	int K = o && o->periods > 0 ? o->periods : 1;
	for (size_t i = 0; i < EMA_UQ_NQ; i++)
		q[i] = NAN;
	if (msg && nmsg)
		msg[0] = '\0';
	int rc = 0;
	for (int fault = 0; fault < 2 && !rc; fault++) {
		ema_params p = *p0;
		ema_derived d;
		ema_case c;
		char set[64];
		snprintf(set, sizeof set, "model.fault=%s", fault ? "spall" : "none");
		if ((rc = ema_params_set(&p, set, "uq")) || (rc = ema_params_derive(&p, &d))) {
			snprintf(msg, nmsg, "%s", ema_error_message());
			break;
		}
		p.t_settle = t_settle;
		ema_case_opts co = { .t_end = t_settle + (K + 0.5) * d.T_b, .harmonics = 1,
				     .max_periods = K };
		rc = ema_case_run(&p, &co, &c);
		if (st) {
			st->rhs_evals += c.st.rhs_evals + c.st.sample_evals;
			st->steps += c.st.steps;
			st->wall_s += c.wall_s;
		}
		if (rc) {
			snprintf(msg, nmsg, "%s case: %s", fault ? "faulty" : "normal", c.message);
		} else if (!c.harm_ok) {
			rc = EMA_ERROR(EMA_ECONFIG, "%s case: no exact harmonics", fault ? "faulty" : "normal");
			snprintf(msg, nmsg, "%s", ema_error_message());
		} else {
			q[EMA_UQ_Q_FB] = c.d.f_b;
			for (int ch = 0; ch < EMA_NDOF; ch++)
				for (int h = 0; h < EMA_NHARM; h++)
					q[EMA_UQ_Q_P(fault, ch, h)] = c.P[ch][h];
		}
		ema_case_free(&c);
	}
	if (!rc)
		for (int ch = 0; ch < EMA_NDOF; ch++) {
			double pn[3], pf[3], fc;
			for (int h = 0; h < 3; h++) {
				pn[h] = q[EMA_UQ_Q_P(0, ch, h)];
				pf[h] = q[EMA_UQ_Q_P(1, ch, h)];
			}
			q[EMA_UQ_Q_FC(ch)] = ema_spec_fc(pn, pf, &fc) ? NAN : fc;
		}
	ema_error_clear();
	return rc;
}

int ema_uq_point(const ema_params *base, const ema_ranges *R, const int *idx,
		 size_t nr, const double *u, ema_params *p, const char *origin)
{
	*p = *base;
	for (size_t i = 0; i < nr; i++) {
		const ema_range *r = &R->r[idx[i]];
		int rc = ema_range_set(r, p, ema_range_value(r, u[i]), origin);
		if (rc)
			return rc;
	}
	return 0;
}
