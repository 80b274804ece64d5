/* ema_uq_calib.c - the study's calibration of the assumed parameters to
 * the published FC (multi-start Nelder-Mead in the box, ema_calib.h);
 * ema_uq.h describes it (the V&V 20 table is ema_uq_vv20.c). */
#include "ema_uq_study.h"

#include "ema_calib.h"
#include "ema_error.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- calibration ----------------------------------------------------- */

typedef struct cal_ctx {
	uq_study *s;
	uq_calib *c;
	double q[UQ_NQ];
} cal_ctx;


/* w[0..n) descending, cand carried along (insertion sort: stable, so equal
 * weights keep the ranges file's order) */
void ema_uq_sort_desc(double *w, int *cand, size_t n)
{
	for (size_t a = 1; a < n; a++)
		for (size_t b = a; b > 0 && w[b] > w[b - 1]; b--) {
			double tw = w[b];
			int tc = cand[b];
			w[b] = w[b - 1];
			cand[b] = cand[b - 1];
			w[b - 1] = tw;
			cand[b - 1] = tc;
		}
}

static double cal_objective(void *ctx, const double *u)
{
	cal_ctx *x = ctx;
	uq_calib *c = x->c;
	ema_params p = x->s->base;
	for (size_t i = 0; i < c->np; i++) {
		const ema_range *r = &x->s->R.r[c->par[i]];
		if (ema_range_set(r, &p, ema_range_value(r, u[i]), "uq calibration"))
			return NAN;
	}
	if (ema_uq_eval_point(x->s, &p, x->q))
		return NAN;
	double f = 0;
	for (size_t t = 0; t < c->nt; t++) {
		double d = (x->q[c->tq[t]] - c->D[t]) / fmax(fabs(c->D[t]), 0.1);
		f += d * d;
	}
	return f;
}

/* influence of range ri on the calibration targets */
static double influence(const uq_study *s, const uq_calib *c, size_t ri)
{
	double v = 0;
	for (size_t i = 0; i < s->k && s->mor; i++)
		if ((size_t)s->idx[i] == ri)
			for (size_t t = 0; t < c->nt; t++)
				v += s->mor[c->tq[t] * s->k + i].mu_star / fmax(fabs(c->D[t]), 0.1);
	if (s->mor)
		return v;
	if (!s->loc[ri].done)
		return -1;
	for (size_t t = 0; t < c->nt; t++)
		v += fabs(s->loc[ri].e[c->tq[t]]);
	return v;
}

int ema_uq_calibrate(uq_study *s, uq_calib *c)
{
	/* the most influential continuous paper-scope parameters */
	double w[EMA_RANGES_MAX];
	int cand[EMA_RANGES_MAX];
	size_t nc = 0;
	for (size_t i = 0; i < s->k; i++) {
		size_t ri = (size_t)s->idx[i];
		if (s->R.r[ri].dist == EMA_DIST_DISCRETE)
			continue;
		w[nc] = influence(s, c, ri);
		cand[nc++] = (int)ri;
	}
	ema_uq_sort_desc(w, cand, nc);
	c->np = s->o->calib_params < nc ? s->o->calib_params : nc;
	if (c->np > UQ_CALIB_MAX)
		c->np = UQ_CALIB_MAX;
	memcpy(c->par, cand, c->np * sizeof *c->par);
	cal_ctx x = { .s = s, .c = c };
	ema_calib_opts co = { .starts = s->o->calib_starts, .refine = s->o->quick ? 1 : 3,
			      .max_iter = s->o->quick ? 30 : 150, .size_tol = 1e-3, .step = 0.4 };
	ema_calib_result res;
	size_t e0 = s->evals;
	ema_uq_say(s, "calibration to the %s FC: %zu parameters, %zu starts", c->name, c->np, co.starts);
	int rc = ema_calib_minimise(c->np, cal_objective, &x, &co, c->u, &res);
	if (rc)
		return rc;
	c->f = res.f;
	c->converged = res.converged;
	c->evals = s->evals - e0;
	cal_objective(&x, c->u);	/* the quantities at the best point */
	memcpy(c->q, x.q, sizeof c->q);
	for (size_t i = 0; i < c->np; i++)
		c->val[i] = ema_range_value(&s->R.r[c->par[i]], c->u[i]);
	for (size_t t = 0; t < c->nt; t++) {
		double m = c->q[c->tq[t]], d = c->D[t];
		c->reproduced[t] = isfinite(m) && d != 0 && (m > 0) == (d > 0) &&
				   fabs(m - d) <= UQ_AGREE * fabs(d);
	}
	c->done = 1;
	return 0;
}

/* ---- the calibration targets ------------------------------------- */

void ema_uq_calib_targets(uq_study *s)
{
	uq_calib *c = &s->cal[0];
	c->name = "paper";
	c->what = "the paper's three simulated FC";
	for (int ch = 0; ch < EMA_NDOF && c->nt < 4; ch++) {
		double v;
		if (ema_expdata_sim_has_fc(s->ed, ema_channel_names[ch]) &&
		    !ema_expdata_sim_fc(s->ed, ema_channel_names[ch], &v, NULL)) {
			c->tq[c->nt] = EMA_UQ_Q_FC(ch);
			c->D[c->nt++] = v;
		}
	}
	enum ema_expdata_reading def = ema_expdata_table2_default(s->ed);
	for (int a = 0; a < 2; a++) {
		c = &s->cal[1 + a];
		c->name = a ? "rig-alt" : "rig";
		c->what = a ? "the rig's four FC, other Table 2 reading"
			    : "the rig's four FC, default Table 2 reading";
		for (size_t i = 0; i < ema_expdata_table2_nrows(s->ed) && c->nt < 4; i++) {
			const char *name = ema_expdata_table2_row_name(s->ed, i);
			double v;
			int ch = ema_expdata_channel_index(name);
			if (ch >= 0 && !ema_expdata_table2_fc(s->ed, name, a ? !def : def, &v)) {
				c->tq[c->nt] = EMA_UQ_Q_FC(ch);
				c->D[c->nt++] = v;
			}
		}
	}
}
