/* ema_uq_gcal.c - the global calibration over the spall's whole valid
 * position and the assumed parameters, from the scan's best points
 * (ema_uq_gcal.h states the method, the groups and the rule). */
#include "ema_uq_study.h"
#include "ema_uq_out_gcal.h"

#include "ema_calib.h"
#include "ema_error.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* the direction of a channel: 0 x, 1 y, 2 z and theta */
static int direction(int ch)
{
	return ch < 2 ? 0 : ch < 4 ? 1 : 2;
}

static const char *const dir_name[3] = { "x", "y", "z/theta" };

static void add_datum(uq_gcal *G, const char *source, int rig, int ch, double D, double u_D,
		      double u_num)
{
	int dir = direction(ch);
	uq_gcal_group *g = NULL;
	for (size_t i = 0; i < G->ng; i++)
		if (!strcmp(G->g[i].source, source) && direction(G->g[i].rep) == dir)
			g = &G->g[i];
	if (!g) {
		if (G->ng == UQ_GCAL_MAXG)
			return;
		g = &G->g[G->ng++];
		memset(g, 0, sizeof *g);
		g->source = source;
		g->rig = rig;
		g->rep = ch;
		snprintf(g->name, sizeof g->name, "%s FC %s", source, dir_name[dir]);
	}
	if (g->nd == UQ_GCAL_MAXD)
		return;
	g->ch[g->nd] = ch;
	g->D[g->nd] = D;
	g->u_D[g->nd] = u_D;
	g->u_num[g->nd++] = u_num;
}

static void build_groups(uq_study *s, uq_gcal *G)
{
	for (int ch = 0; ch < EMA_NDOF; ch++) {
		double v;
		ema_expdata_prov pv;
		if (ema_expdata_sim_has_fc(s->ed, ema_channel_names[ch]) &&
		    !ema_expdata_sim_fc(s->ed, ema_channel_names[ch], &v, &pv))
			add_datum(G, "paper", 0, ch, v, 0.5 * ema_uq_last_unit(pv.printed),
				  s->u_num[EMA_UQ_Q_FC(ch)]);
	}
	enum ema_expdata_reading def = ema_expdata_table2_default(s->ed);
	for (int a = 0; a < 2; a++)
		for (size_t i = 0; i < ema_expdata_table2_nrows(s->ed); i++) {
			const char *name = ema_expdata_table2_row_name(s->ed, i);
			int ch = ema_expdata_channel_index(name);
			double fc, rate[3];
			ema_expdata_prov pr[3];
			if (ch < 0 || ema_expdata_table2_fc(s->ed, name, a ? !def : def, &fc) ||
			    ema_expdata_table2_row(s->ed, name, rate, pr))
				continue;
			/* FC sums three printed percentages */
			double up = 0;
			for (int h = 0; h < 3; h++)
				up += 0.5 * ema_uq_last_unit(pr[h].printed) / 100;
			add_datum(G, a ? "rig-alt" : "rig", 1, ch, fc, up, s->u_num[EMA_UQ_Q_FC(ch)]);
		}
}

/* the fitted parameters: s_f, theta_pr, then the most influential
 * continuous ranges (not the spall's angle and crossing, which s_f
 * replaces) */
static void choose_params(uq_study *s, uq_gcal *G)
{
	G->np = 0;
	G->par[G->np] = -1;
	int pr = ema_ranges_position(&s->R);
	if (pr >= 0) {	/* the unit coordinate of the hypothesis's set */
		snprintf(G->names[G->np], sizeof G->names[0], "spall.position (%s; spall.angle, "
			 "spall.crossing)", ema_pos_set_name(s->R.r[pr].pos_set));
		G->lo[G->np] = 0;
		G->hi[G->np++] = 1;
	} else {
		snprintf(G->names[G->np], sizeof G->names[0], "spall.arc_coordinate (spall.angle, "
			 "spall.crossing)");
		G->lo[G->np] = s->scan.s_lo;
		G->hi[G->np++] = s->scan.s_hi;
	}
	double tlo = s->base.theta_pr, thi = s->base.theta_pr;
	for (size_t i = 0; i < s->R.n; i++)
		if (!strcmp(s->R.r[i].key, "geometry.return_tube_angle") && !s->R.r[i].rig_only) {
			tlo = s->R.r[i].lo;
			thi = s->R.r[i].hi;
		}
	if (thi > tlo) {
		G->par[G->np] = -2;
		snprintf(G->names[G->np], sizeof G->names[0], "geometry.return_tube_angle");
		G->lo[G->np] = tlo;
		G->hi[G->np++] = thi;
	}
	double w[EMA_RANGES_MAX];
	int cand[EMA_RANGES_MAX];
	size_t nc = 0;
	for (size_t i = 0; i < s->k; i++) {
		size_t ri = (size_t)s->idx[i];
		const ema_range *r = &s->R.r[ri];
		if (r->dist == EMA_DIST_DISCRETE || r->param < 0 || !(r->hi > r->lo) ||
		    !strcmp(r->key, "spall.angle") ||
		    !strcmp(r->key, "spall.crossing") || !strcmp(r->key, "geometry.return_tube_angle"))
			continue;
		double v = 0;
		for (int ch = 0; ch < EMA_NDOF; ch++) {
			int q = EMA_UQ_Q_FC(ch);
			if (s->mor)
				v += s->mor[q * s->k + i].mu_star;
			else if (s->loc[ri].done && isfinite(s->loc[ri].e[q]))
				v += fabs(s->loc[ri].e[q]);
		}
		w[nc] = v;
		cand[nc++] = (int)ri;
	}
	ema_uq_sort_desc(w, cand, nc);
	size_t extra = s->o->calib_params > G->np ? s->o->calib_params - G->np : 0;
	for (size_t i = 0; i < nc && i < extra && G->np < UQ_GCAL_MAXP; i++) {
		const ema_range *r = &s->R.r[cand[i]];
		if (!(w[i] > 0))
			break;
		G->par[G->np] = cand[i];
		snprintf(G->names[G->np], sizeof G->names[0], "%s", r->key);
		G->lo[G->np] = r->lo;
		G->hi[G->np++] = r->hi;
	}
}

typedef struct gctx {
	uq_study *s;
	uq_gcal *G;
	uq_gcal_group *g;
	double q[UQ_NQ];
} gctx;

static double par_value(const uq_gcal *G, const uq_study *s, size_t i, double u)
{
	if (G->par[i] >= 0)
		return ema_range_value(&s->R.r[G->par[i]], u);
	return G->lo[i] + u * (G->hi[i] - G->lo[i]);
}

static int gcal_params(uq_study *s, const uq_gcal *G, const uq_gcal_group *g, const double *u,
		       ema_params *p)
{
	*p = s->base;
	int rc = 0;
	char set[64];
	if (g->rig) {
		snprintf(set, sizeof set, "operation.speed_rpm=%.17g", s->rig_speed);
		if ((rc = ema_params_set(p, set, "uq calibration")))
			return rc;
	}
	/* theta_pr first: the arc coordinate maps to an angle through it */
	for (size_t i = 0; i < G->np && !rc; i++)
		if (G->par[i] == -2)
			rc = ema_params_set_number(p, "geometry.return_tube_angle",
						   par_value(G, s, i, u[i]), "uq calibration");
	for (size_t i = 0; i < G->np && !rc; i++)
		if (G->par[i] >= 0)
			rc = ema_range_set(&s->R.r[G->par[i]], p, par_value(G, s, i, u[i]),
					   "uq calibration");
	int pr = ema_ranges_position(&s->R);
	for (size_t i = 0; i < G->np && !rc; i++)
		if (G->par[i] == -1)
			rc = pr >= 0 ? ema_range_set(&s->R.r[pr], p, u[i], "uq calibration")
				     : ema_spall_set_arc(p, par_value(G, s, i, u[i]), "uq calibration");
	return rc;
}

static double group_objective(const uq_gcal_group *g, const double *q)
{
	double f = 0;
	for (size_t d = 0; d < g->nd; d++) {
		double r = (q[EMA_UQ_Q_FC(g->ch[d])] - g->D[d]) / fmax(fabs(g->D[d]), 0.1);
		f += r * r;
	}
	return f;
}

static double gcal_objective(void *ctx, const double *u)
{
	gctx *x = ctx;
	ema_params p;
	if (gcal_params(x->s, x->G, x->g, u, &p)) {
		ema_error_clear();
		return NAN;
	}
	if (ema_uq_eval_point(x->s, &p, x->q))
		return NAN;
	return group_objective(x->g, x->q);
}

/* the best scan points of a group as unit starts (distinct: no two
 * within 3 base steps of each other in one slice), taken from the points
 * inside the hypothesis's position set; *best_f is the best of those, and
 * g's scan_min/scan_max the FC range of its channel over them (the whole
 * scan without a position range) */
static size_t scan_starts(const uq_study *s, const uq_gcal *G, uq_gcal_group *g,
			  size_t want, double *U, double *best_f)
{
	const uq_scan *sc = &s->scan;
	int pr = ema_ranges_position(&s->R);
	size_t *ord = malloc((sc->npt ? sc->npt : 1) * sizeof *ord), nu = 0;
	double *f = malloc((sc->npt ? sc->npt : 1) * sizeof *f);
	size_t chosen[16];
	*best_f = NAN;
	if (!ord || !f) {
		free(ord);
		free(f);
		return 0;
	}
	size_t n = 0;
	g->scan_min = INFINITY;
	g->scan_max = -INFINITY;
	for (size_t i = 0; i < sc->npt; i++) {
		double q[UQ_NQ];
		if (pr >= 0) {	/* outside the hypothesis's set: not its space */
			ema_params ps = s->base;
			ps.theta_pr = sc->theta[sc->pt[i].slice];
			const ema_range *r = &s->R.r[pr];
			if (isnan(ema_pos_unit(&ps, r->pos_set, r->pos_window, sc->pt[i].s_f)))
				continue;
		}
		double fc = sc->pt[i].fc[g->rep];
		if (isfinite(fc)) {
			g->scan_min = fmin(g->scan_min, fc);
			g->scan_max = fmax(g->scan_max, fc);
		}
		for (int ch = 0; ch < EMA_NDOF; ch++)
			q[EMA_UQ_Q_FC(ch)] = sc->pt[i].fc[ch];
		double v = group_objective(g, q);
		if (!isfinite(v))
			continue;
		f[i] = v;
		ord[n++] = i;
	}
	for (size_t a = 1; a < n; a++)	/* by objective */
		for (size_t b = a; b > 0 && f[ord[b]] < f[ord[b - 1]]; b--) {
			size_t t = ord[b];
			ord[b] = ord[b - 1];
			ord[b - 1] = t;
		}
	if (n)
		*best_f = f[ord[0]];
	for (size_t a = 0; a < n && nu < want && nu < 16; a++) {
		const uq_scan_point *p = &sc->pt[ord[a]];
		/* the position's unit coordinate in the hypothesis's set at the
		 * slice's theta_pr (a scan point outside the set starts nothing) */
		double upos = NAN;
		if (pr >= 0) {
			ema_params ps = s->base;
			ps.theta_pr = sc->theta[p->slice];
			const ema_range *r = &s->R.r[pr];
			if (isnan(upos = ema_pos_unit(&ps, r->pos_set, r->pos_window, p->s_f)))
				continue;
		}
		int near = 0;
		for (size_t c = 0; c < nu; c++) {
			const uq_scan_point *o = &sc->pt[chosen[c]];
			near |= o->slice == p->slice && fabs(o->s_f - p->s_f) < 3 * sc->base_step;
		}
		if (near)
			continue;
		chosen[nu] = ord[a];
		for (size_t i = 0; i < G->np; i++) {
			double v;
			if (G->par[i] == -1)
				v = pr >= 0 ? upos : (p->s_f - G->lo[i]) / (G->hi[i] - G->lo[i]);
			else if (G->par[i] == -2)
				v = (sc->theta[p->slice] - G->lo[i]) / (G->hi[i] - G->lo[i]);
			else
				v = ema_range_unit(&s->R.r[G->par[i]], s->R.r[G->par[i]].nominal);
			U[nu * G->np + i] = isfinite(v) ? fmin(fmax(v, 0), 1) : 0.5;
		}
		nu++;
	}
	free(ord);
	free(f);
	return nu;
}

int ema_uq_gcal_run(uq_study *s, uq_gcal *G)
{
	memset(G, 0, sizeof *G);
	if (!s->scan.done)
		return EMA_ERROR(EMA_ECONFIG, "uq: the global calibration starts from the spall scan "
				 "(--method scan,calibrate)");
	build_groups(s, G);
	choose_params(s, G);
	G->size_tol = 1e-3;
	G->max_iter = s->o->quick ? 20 : s->alt_hyp ? 60 : 120;
	size_t want = s->o->quick ? 1 : s->alt_hyp ? 2 : 3;
	for (size_t gi = 0; gi < G->ng; gi++) {
		uq_gcal_group *g = &G->g[gi];
		double U[16 * UQ_GCAL_MAXP];
		g->starts = scan_starts(s, G, g, want, U, &g->start_f);
		if (!g->starts)
			continue;
		gctx x = { .s = s, .G = G, .g = g };
		ema_calib_opts co = { .refine = g->starts, .max_iter = G->max_iter,
				      .size_tol = G->size_tol, .step = 0.05, .f_tol = 1e-3 };
		ema_calib_result res;
		size_t e0 = s->evals;
		ema_uq_say(s, "global calibration %s: %zu parameters from %zu scan points", g->name,
			   G->np, g->starts);
		int rc = ema_calib_minimise_from(G->np, gcal_objective, &x, &co, U, g->starts, g->u, &res);
		if (rc)
			return rc;
		g->f = res.f;
		g->converged = res.converged;
		g->size = res.size;
		g->refined = res.refined;
		g->n_converged = res.n_converged;
		g->n_agree = res.n_agree;
		gcal_objective(&x, g->u);	/* the quantities at the best point */
		g->evals = s->evals - e0;
		for (size_t i = 0; i < G->np; i++)
			g->val[i] = par_value(G, s, i, g->u[i]);
		{	/* the position of the best point */
			ema_params pb;
			ema_derived d;
			g->s_f = NAN;
			if (!gcal_params(s, G, g, g->u, &pb) && !ema_params_derive(&pb, &d))
				g->s_f = d.s_f;
			ema_error_clear();
		}
		double th = s->base.theta_pr;
		for (size_t i = 0; i < G->np; i++)
			if (G->par[i] == -2)
				th = g->val[i];
		if (isfinite(g->s_f))
			ema_spall_from_arc(g->s_f, th, &g->phi_f, &g->k_f);
		else
			g->phi_f = NAN;
		g->reachable_all = 1;
		for (size_t d = 0; d < g->nd; d++) {
			g->S[d] = x.q[EMA_UQ_Q_FC(g->ch[d])];
			double un = isfinite(g->u_num[d]) ? g->u_num[d] : 0;
			g->reachable[d] = isfinite(g->S[d]) &&
					  fabs(g->S[d] - g->D[d]) <= 2 * sqrt(un * un + g->u_D[d] * g->u_D[d]);
			g->reachable_all &= g->reachable[d];
		}
		g->done = 1;
	}
	G->done = 1;
	return 0;
}
