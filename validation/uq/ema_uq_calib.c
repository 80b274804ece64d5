/* ema_uq_calib.c - the study's calibration of the assumed parameters to
 * the published FC (multi-start Nelder-Mead in the box, ema_calib.h) and
 * its ASME V&V 20 table (the published quantities, their data
 * uncertainty u_D, u_num, u_input and the verdicts); ema_uq.h describes
 * both. */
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
	for (size_t a = 1; a < nc; a++)
		for (size_t b = a; b > 0 && w[b] > w[b - 1]; b--) {
			double tw = w[b];
			int tc = cand[b];
			w[b] = w[b - 1];
			cand[b] = cand[b - 1];
			w[b - 1] = tw;
			cand[b - 1] = tc;
		}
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

/* ---- the V&V 20 table ---------------------------------------------- */

static double half_unit(const char *printed)
{
	if (!printed)
		return 0;
	const char *dot = strchr(printed, '.');
	int dec = 0;
	if (dot)
		for (const char *p = dot + 1; *p >= '0' && *p <= '9'; p++)
			dec++;
	return 0.5 * pow(10, -dec);
}

static vv_row *add_row(uq_study *s, const char *q, const char *src, enum vv_kind k,
		       int ch, int h, int rig, double D, double u_D)
{
	if (s->nrows == UQ_MAX_ROWS)
		return NULL;
	vv_row *r = &s->rows[s->nrows++];
	memset(r, 0, sizeof *r);
	snprintf(r->quantity, sizeof r->quantity, "%s", q);
	r->source = src;
	r->kind = k;
	r->ch = ch;
	r->h = h;
	r->rig = rig;
	r->D = D;
	r->u_D = u_D;
	r->calib = -1;
	return r;
}

static int build_rows(uq_study *s)
{
	double fb, v;
	ema_expdata_prov pv;
	char q[48];
	if (!ema_expdata_sim_fb(s->ed, &fb, &pv))
		add_row(s, "f_b", "paper (simulated)", VV_FB, 0, 0, 0, fb, half_unit(pv.printed));
	if (!ema_expdata_rig_fb(s->ed, &fb, &pv))
		add_row(s, "f_b", "rig (observed; model at 180 rpm)", VV_FB, 0, 0, 0, fb, half_unit(pv.printed));
	for (int ch = 0; ch < EMA_NDOF; ch++)
		if (ema_expdata_sim_has_fc(s->ed, ema_channel_names[ch]) &&
		    !ema_expdata_sim_fc(s->ed, ema_channel_names[ch], &v, &pv)) {
			snprintf(q, sizeof q, "FC %s", ema_channel_names[ch]);
			vv_row *r = add_row(s, q, "paper (simulated)", VV_FC, ch, 0, 0, v, half_unit(pv.printed));
			if (r)
				r->calib = 0;
		}
	enum ema_expdata_reading def = ema_expdata_table2_default(s->ed);
	for (size_t i = 0; i < ema_expdata_table2_nrows(s->ed); i++) {
		const char *name = ema_expdata_table2_row_name(s->ed, i);
		int ch = ema_expdata_channel_index(name);
		double fa, fo, rate[3];
		ema_expdata_prov pr[3];
		if (ch < 0 || ema_expdata_table2_fc(s->ed, name, def, &fa) ||
		    ema_expdata_table2_fc(s->ed, name, !def, &fo) ||
		    ema_expdata_table2_row(s->ed, name, rate, pr))
			continue;
		/* FC: half the spread of the two readings and the printed
		 * precision of the three cells it sums */
		double up = 0;
		for (int h = 0; h < 3; h++)
			up += half_unit(pr[h].printed) / 100;
		snprintf(q, sizeof q, "FC %s", name);
		vv_row *r = add_row(s, q, "rig (Table 2, default reading)", VV_FC, ch, 0, 1, fa,
				    hypot(0.5 * fabs(fa - fo), up));
		if (r)
			r->calib = 1;
		for (int h = 0; h < 3; h++) {
			/* the other reading takes the cell as the signed term of
			 * Eq. (34): rate = -t for h = 1, 2 and +t for h = 3 */
			double alt = h < 2 ? -rate[h] : rate[h];
			snprintf(q, sizeof q, "rate %s %s", name, ema_expdata_table2_column(s->ed, h + 1));
			add_row(s, q, "rig (Table 2, increase rate %)", VV_RATE, ch, h, 1, rate[h],
				hypot(0.5 * fabs(rate[h] - alt), half_unit(pr[h].printed)));
		}
	}
	return 0;
}

static double row_u_num(const uq_study *s, const vv_row *r)
{
	switch (r->kind) {
	case VV_FB:
		return s->u_num[EMA_UQ_Q_FB];
	case VV_FC:
		return s->u_num[EMA_UQ_Q_FC(r->ch)];
	case VV_RATE: {
		int n = EMA_UQ_Q_P(0, r->ch, r->h), f = EMA_UQ_Q_P(1, r->ch, r->h);
		double pn = s->q0[n], pf = s->q0[f];
		return 100 * hypot(s->u_num[f] / fabs(pn), pf * s->u_num[n] / (pn * pn));
	}
	}
	return NAN;
}

static void finish_rows(uq_study *s)
{
	for (size_t i = 0; i < s->nrows; i++) {
		vv_row *r = &s->rows[i];
		r->S = ema_uq_row_value(r, r->rig ? s->q0_rig : s->q0);
		r->E = r->S - r->D;
		r->u_num = row_u_num(s, r);
		/* u_input: the propagation's standard deviation of the row's
		 * value; for the rig's rows plus the rig speed's (uniform over
		 * its range, linearised) */
		r->u_input = NAN;
		if (s->nmc) {
			double *v = malloc(s->nmc * sizeof *v);
			ema_moments m;
			if (v) {
				for (size_t k = 0; k < s->nmc; k++)
					v[k] = ema_uq_row_value(r, s->mc_Q + k * UQ_NQ);
				ema_gsa_moments(v, s->nmc, 1, 0, &m);
				r->u_input = m.sd;
				r->lo = m.min;
				r->hi = m.max;
				free(v);
			}
		} else {
			r->lo = r->hi = r->S;
		}
		if (r->rig && s->rig_range >= 0 && isfinite(r->u_input)) {
			const ema_range *sp = &s->R.r[s->rig_range];
			double hq[UQ_NQ];
			for (size_t q = 0; q < UQ_NQ; q++)
				hq[q] = s->q0_rig[q] + s->drig[q];	/* value at +1 rpm */
			double d = ema_uq_row_value(r, hq) - r->S;
			r->u_input = hypot(r->u_input, d * (sp->hi - sp->lo) / sqrt(12.0));
		}
		double un = isfinite(r->u_num) ? r->u_num : 0, ui = isfinite(r->u_input) ? r->u_input : 0;
		r->u_val = sqrt(un * un + ui * ui + r->u_D * r->u_D);
		if (isfinite(r->S) && fabs(r->E) <= 2 * r->u_val)
			r->verdict = "consistent";
		else {
			int outside = s->nmc && (r->D < r->lo || r->D > r->hi);
			if (outside && r->calib >= 0 && s->cal[r->calib].done) {
				const uq_calib *c = &s->cal[r->calib];
				for (size_t t = 0; t < c->nt; t++)
					if (c->tq[t] == EMA_UQ_Q_FC(r->ch) && c->reproduced[t])
						outside = 0;
			}
			r->verdict = outside ? "model-form or specification error indicated: "
					       "outside the model's whole range over the assumed parameters"
					     : "model-form or specification error indicated";
		}
	}
}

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

double ema_uq_row_value(const vv_row *r, const double *q)
{
	switch (r->kind) {
	case VV_FB:
		return q[EMA_UQ_Q_FB];
	case VV_FC:
		return q[EMA_UQ_Q_FC(r->ch)];
	case VV_RATE: {
		double pn = q[EMA_UQ_Q_P(0, r->ch, r->h)], pf = q[EMA_UQ_Q_P(1, r->ch, r->h)];
		return pn != 0 ? 100 * (pf - pn) / pn : NAN;
	}
	}
	return NAN;
}

void ema_uq_vv20(uq_study *s)
{
	build_rows(s);
	finish_rows(s);
}
