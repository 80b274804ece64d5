/* ema_hyp.c - the model-form hypotheses: the scan, the propagation and the
 * global calibration within each reading of the text (ema_hyp.h), the
 * verdict of every published FC under each, and their part of uq.json and
 * of the report. */
#include "ema_uq_out_hyp.h"

#include "ema_error.h"
#include "ema_uq_out_gcal.h"
#include "ema_vv20.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static json_t *num(double v)
{
	return isfinite(v) ? json_real(v) : json_null();
}

/* FC over the scan's points within +-15 deg of phi_f = 0 (+y) and pi (-y),
 * and the fraction of points where the pattern holds */
static void summarise(uq_hyp *h)
{
	const uq_scan *sc = &h->scan;
	const double half = 15 * M_PI / 180;
	for (int w = 0; w < 2; w++)
		for (int ch = 0; ch < UQ_SCAN_NCH; ch++) {
			h->win[w][ch].min = INFINITY;
			h->win[w][ch].max = -INFINITY;
			h->win[w][ch].n = 0;
		}
	for (int ch = 0; ch < UQ_SCAN_NCH; ch++) {
		size_t yes = 0, all = 0;
		for (size_t i = 0; i < sc->npt; i++) {
			const uq_scan_point *p = &sc->pt[i];
			double v = p->fc[ch];
			if (p->pattern[ch] >= 0) {
				all++;
				yes += p->pattern[ch] == 1;
			}
			if (!isfinite(v))
				continue;
			for (int w = 0; w < 2; w++) {
				double d = w ? M_PI - fabs(p->phi_f) : fabs(p->phi_f);
				if (d > half)
					continue;
				uq_window *x = &h->win[w][ch];
				x->min = fmin(x->min, v);
				x->max = fmax(x->max, v);
				x->n++;
			}
		}
		h->pattern_fraction[ch] = all ? (double)yes / (double)all : NAN;
	}
}

/* one alternative: a setting (or none) and a location */
typedef struct hyp_alt {
	const char *name, *why;
	char set[64];
	enum ema_pos_set pos;
} hyp_alt;

/* the hypotheses other than the primary, each changing one choice */
static int alternatives(const uq_study *s, enum ema_pos_set prim, hyp_alt *alt)
{
	int n = 0;
	ema_derived d;
	ema_params q = s->base;
	if (ema_ranges_position(&s->R) >= 0) {
		static const char *const why[EMA_POS_NSET] = {
			("the paper does not say where the simulated spall sits: every valid position "
			 "on the loaded arc"),
			"the rig's cut \"in the y direction\" read as +y (phi_f = 0)",
			"the rig's cut \"in the y direction\" read as -y (phi_f = pi): the same words"
		};
		static const char *const name[EMA_POS_NSET] = {
			"spall anywhere on the loaded arc", "spall at +y (+-15 deg)",
			"spall at -y (+-15 deg)"
		};
		for (int k = 0; k < EMA_POS_NSET; k++)
			if (k != (int)prim) {
				alt[n].name = name[k];
				alt[n].why = why[k];
				alt[n].set[0] = 0;
				alt[n++].pos = (enum ema_pos_set)k;
			}
	}
	if (q.profile != EMA_PROFILE_CONSISTENT) {
		alt[n].name = "consistent errata profile";
		snprintf(alt[n].set, sizeof alt[n].set, "model.profile=consistent");
		alt[n].pos = prim;
		alt[n++].why = "MODEL_SPEC 12's profile that repairs the printed equations' "
			       "inconsistencies";
	}
	if (ema_params_derive(&q, &d) == 0 && !(s->base.h_f < INFINITY)) {
		alt[n].name = "spall depth capped at delta_p";
		snprintf(alt[n].set, sizeof alt[n].set, "spall.depth=%.17g", d.delta_p);
		alt[n].pos = prim;
		alt[n++].why = "a shallow cut: the released deformation capped at the preload "
			       "deformation";
	}
	return n;
}

static const char *pos_words(const uq_hyp *h)
{
	if (!h->has_pos)
		return "the ranges' spall.angle and spall.crossing";
	switch (h->pos) {
	case EMA_POS_ANYWHERE: return "spall anywhere on the loaded arc";
	case EMA_POS_PLUS_Y: return "spall at +y (+-window on every valid crossing)";
	case EMA_POS_MINUS_Y: return "spall at -y (+-window on every valid crossing)";
	case EMA_POS_NSET: break;
	}
	return "?";
}

/* The primary: the paper profile, no depth cap, the spall at +y (the
 * configuration as given otherwise).  Why +y rather than anywhere: it is
 * MODEL_SPEC §6's default (phi_f = 0, the middle turn), the one the
 * paper's y-channel results are computed for, and the reading of the rig's
 * "in the y direction" that matches it; "anywhere" adds a place the text
 * never names, and -y is the same words read the other way. */
static void describe_primary(const uq_study *s, uq_hyp *h)
{
	int deflt = s->base.profile == EMA_PROFILE_PAPER && !(s->base.h_f < INFINITY);
	int pr = ema_ranges_position(&s->R);
	h->has_pos = pr >= 0;
	h->pos = pr >= 0 ? s->R.r[pr].pos_set : EMA_POS_ANYWHERE;
	int plus = h->has_pos && h->pos == EMA_POS_PLUS_Y;
	snprintf(h->name, sizeof h->name, "%s%s", deflt ? "paper errata profile, no depth cap"
							: "the configuration as given",
		 plus ? ", spall at +y" : "");
	snprintf(h->choice, sizeof h->choice, "model.profile=%s, spall.depth=%s; %s",
		 ema_profile_name(s->base.profile), s->base.h_f < INFINITY ? "capped" : "inf",
		 pos_words(h));
	snprintf(h->reason, sizeof h->reason, "%s%s", deflt
		 ? "the paper's equations and Eq. (30) as printed (MODEL_SPEC 12's default profile, "
		   "no cap): the reading that adds nothing to the text"
		 : "the study's configuration, as the user gave it",
		 plus ? "; +y: MODEL_SPEC 6's default phi_f = 0, the reading of the rig's cut \"in the "
			"y direction\" that matches it" : "");
	h->primary = 1;
}

/* the FC columns of n quantity rows Q into h's propagation */
static int keep_prop(uq_hyp *h, const double *Q, size_t n, const char *design)
{
	free(h->prop_fc);
	h->prop_fc = malloc((n ? n : 1) * UQ_SCAN_NCH * sizeof *h->prop_fc);
	if (!h->prop_fc)
		return EMA_ERROR(EMA_ENOMEM, "the propagation of hypothesis '%s'", h->name);
	h->nprop = n;
	h->prop_design = design;
	for (size_t r = 0; r < n; r++)
		for (int ch = 0; ch < UQ_SCAN_NCH; ch++)
			h->prop_fc[r * UQ_SCAN_NCH + ch] = Q[r * UQ_NQ + EMA_UQ_Q_FC(ch)];
	for (int ch = 0; ch < UQ_SCAN_NCH; ch++) {
		ema_gsa_moments(h->prop_fc, n, UQ_SCAN_NCH, (size_t)ch, &h->mom[ch]);
		h->prop_pattern[ch] = ema_uq_pattern_fraction(Q, n, ch);
	}
	return 0;
}

/* the continuous range whose key an alternative's setting "key=value"
 * sets (a number), or -1 */
static int held_range(const uq_study *s, const char *set)
{
	const char *eq = strchr(set, '=');
	if (!eq)
		return -1;
	for (size_t i = 0; i < s->R.n; i++) {
		const ema_range *r = &s->R.r[i];
		size_t n = (size_t)(eq - set);
		if (r->param >= 0 && r->dist != EMA_DIST_DISCRETE && strlen(r->key) == n &&
		    !strncmp(r->key, set, n))
			return (int)i;
	}
	return -1;
}

/* an alternative's QMC propagation over every assumed range (the study's
 * base and ranges are the hypothesis's when called) */
static int propagate(uq_study *s, uq_hyp *h, size_t n)
{
	size_t k = s->k;
	double *U = malloc(n * k * sizeof *U), *Q = malloc(n * UQ_NQ * sizeof *Q);
	int rc = 0;
	if (!U || !Q) {
		rc = EMA_ERROR(EMA_ENOMEM, "QMC design of %zu points", n);
		goto out;
	}
	if ((rc = ema_gsa_qmc_design(k, n, U)))
		goto out;
	ema_uq_say(s, "propagation within '%s': %zu QMC points", h->name, n);
	if ((rc = ema_uq_eval_batch(s, "propagation", NULL, U, n, Q, NULL)))
		goto out;
	rc = keep_prop(h, Q, n, "QMC (GSL's Sobol sequence) over every assumed range, the "
		       "position in the hypothesis's set");
out:
	free(U);
	free(Q);
	return rc;
}

/* the hypothesis's own nominal point: the base, with the spall moved to the
 * middle of the set's interval nearest the base's position when the base
 * lies outside the set */
static int hyp_nominal(uq_study *s, const uq_hyp *h, ema_params *p)
{
	*p = s->base;
	int pr = ema_ranges_position(&s->R);
	if (pr < 0 || isfinite(s->R.r[pr].nominal))
		return 0;
	double a[EMA_POS_MAXINT], b[EMA_POS_MAXINT];
	size_t n;
	ema_params q = *p;
	ema_derived d;
	int rc = ema_params_derive(&q, &d);
	if (!rc)
		rc = ema_pos_intervals(p, h->pos, s->R.r[pr].pos_window, a, b, &n);
	if (rc)
		return rc;
	size_t best = 0;
	for (size_t i = 1; i < n; i++)
		if (fabs((a[i] + b[i]) / 2 - d.s_f) < fabs((a[best] + b[best]) / 2 - d.s_f))
			best = i;
	return ema_spall_set_arc(p, (a[best] + b[best]) / 2, "uq hypothesis");
}

int ema_uq_hypotheses(uq_study *s)
{
	hyp_alt alt[UQ_HYP_MAX];
	int pr = ema_ranges_position(&s->R), rc = 0;
	enum ema_pos_set prim = pr >= 0 ? s->R.r[pr].pos_set : EMA_POS_ANYWHERE;
	int na = alternatives(s, prim, alt);
	uq_hyp *h = &s->hyp[0];
	memset(h, 0, sizeof *h);
	describe_primary(s, h);
	h->scan = s->scan;	/* borrowed: the study's */
	h->gcal = s->gcal;
	for (int ch = 0; ch < UQ_SCAN_NCH; ch++)
		h->q0_fc[ch] = s->q0[EMA_UQ_Q_FC(ch)];
	summarise(h);
	/* the primary's propagation is the study's */
	if (s->nmc && (rc = keep_prop(h, s->mc_Q, s->nmc, s->mc_Q == s->sob_Q
				      ? "the study's propagation (the Sobol rows A and B)"
				      : "the study's propagation (QMC)")))
		return rc;
	h->done = 1;
	s->nhyp = 1;
	/* an alternative's propagation: half the primary's points, at most
	 * --samples (the primary's may be the 2N Sobol rows), at least 16 */
	size_t nalt = s->nmc / 2 < s->o->samples ? s->nmc / 2 : s->o->samples;
	if (nalt < 16)
		nalt = 16;
	for (int i = 0; i < na && s->nhyp < UQ_HYP_MAX; i++) {
		h = &s->hyp[s->nhyp];
		memset(h, 0, sizeof *h);
		snprintf(h->name, sizeof h->name, "%s", alt[i].name);
		h->has_pos = pr >= 0;
		h->pos = alt[i].pos;
		snprintf(h->choice, sizeof h->choice, "%s%s%s", alt[i].set, alt[i].set[0] ? "; " : "",
			 pos_words(h));
		snprintf(h->reason, sizeof h->reason, "%s", alt[i].why);
		h->own_scan = alt[i].set[0] != 0;
		ema_params base = s->base;
		if (alt[i].set[0] && (rc = ema_params_set(&s->base, alt[i].set, "uq hypothesis")))
			return rc;
		/* a range of the parameter the hypothesis sets is held at the
		 * hypothesis's value within it (the depth cap is not sampled or
		 * fitted away by its own range); restored after */
		int held = held_range(s, alt[i].set);
		ema_range keep_r;
		if (held >= 0) {
			ema_range *r = &s->R.r[held];
			keep_r = *r;
			r->lo = r->hi = r->nominal = strtod(strchr(alt[i].set, '=') + 1, NULL);
		}
		if (pr >= 0)
			ema_range_position_select(&s->R.r[pr], h->pos, &s->base);
		ema_uq_say(s, "hypothesis '%s' (%s)", h->name, h->choice);
		double q[UQ_NQ];
		ema_params p0;
		int st = hyp_nominal(s, h, &p0);
		ema_error_clear();
		if (!st && ema_uq_eval_point(s, &p0, q) == 0)
			for (int ch = 0; ch < UQ_SCAN_NCH; ch++)
				h->q0_fc[ch] = q[EMA_UQ_Q_FC(ch)];
		else
			for (int ch = 0; ch < UQ_SCAN_NCH; ch++)
				h->q0_fc[ch] = NAN;
		uq_scan keep = s->scan;
		uq_gcal keepg = s->gcal;
		s->alt_hyp = 1;
		if (h->own_scan)
			rc = ema_uq_scan(s, &s->scan);
		if (!rc && (s->o->methods & EMA_UQ_CALIBRATE))
			rc = ema_uq_gcal_run(s, &s->gcal);
		if (!rc && s->nmc)
			rc = propagate(s, h, nalt);
		s->alt_hyp = 0;
		h->scan = s->scan;
		h->gcal = s->gcal;
		s->scan = keep;
		s->gcal = keepg;
		s->base = base;
		if (held >= 0)
			s->R.r[held] = keep_r;
		if (pr >= 0)
			ema_range_position_select(&s->R.r[pr], prim, &s->base);
		s->nhyp++;
		if (rc)
			return rc;
		summarise(h);
		h->done = 1;
	}
	return 0;
}

void ema_uq_hypotheses_vv20(uq_study *s)
{
	for (size_t i = 0; i < s->nhyp; i++) {
		uq_hyp *h = &s->hyp[i];
		h->nvv = 0;
		h->count[0] = h->count[1] = h->count[2] = 0;
		if (!h->nprop)
			continue;
		double *v = malloc(h->nprop * sizeof *v);
		if (!v)
			continue;
		for (size_t ri = 0; ri < s->nrows && h->nvv < UQ_HYP_ROWS; ri++) {
			const vv_row *r = &s->rows[ri];
			if (r->kind != VV_FC)
				continue;
			uq_hyp_vv *x = &h->vv[h->nvv++];
			int q = EMA_UQ_Q_FC(r->ch);
			double skew, exk, h95 = NAN;
			for (size_t k = 0; k < h->nprop; k++)
				v[k] = h->prop_fc[k * UQ_SCAN_NCH + r->ch];
			x->row = (int)ri;
			x->far_from_normal = ema_vv20_far_from_normal(v, h->nprop, &skew, &exk, &h95) == 1;
			x->S = h->mom[r->ch].mean;
			x->u_input = h->mom[r->ch].sd;
			if (r->rig) {	/* at the rig's speed: the nominal point's change */
				x->S += s->q0_rig[q] - s->q0[q];
				x->u_input = hypot(x->u_input, s->drig[q] * s->rig_speed_u);
				if (x->far_from_normal)
					h95 = hypot(h95, 2 * s->drig[q] * s->rig_speed_u);
			}
			x->h95 = h95;
			ema_vv20 w = { .S = x->S, .D = r->D, .u_num = r->u_num_exact,
				       .u_input = x->u_input, .u_D = r->u_D,
				       .h95 = x->far_from_normal ? h95 : NAN };
			ema_vv20_decide(&w);
			x->u_val = w.u_val;
			x->E = w.E;
			x->verdict = w.verdict;
			h->count[!strcmp(w.verdict, EMA_VV20_INCONSISTENT) ? 0
				 : !strcmp(w.verdict, EMA_VV20_NOT_DISCRIMINATING) ? 1 : 2]++;
		}
		free(v);
	}
}

void ema_uq_hypotheses_free(uq_study *s)
{
	for (size_t i = 0; i < s->nhyp; i++) {
		if (i && s->hyp[i].own_scan)	/* [0] and the location ones borrow */
			uq_scan_free(&s->hyp[i].scan);
		free(s->hyp[i].prop_fc);
		s->hyp[i].prop_fc = NULL;
	}
	s->nhyp = 0;
}

/* a hypothesis's propagation and its verdicts */
static json_t *prop_json(const uq_study *s, const uq_hyp *h)
{
	if (!h->nprop)
		return json_pack("{s:I,s:s}", "points", (json_int_t)0, "why",
				 "no propagation in this study (--method without mc or sobol)");
	json_t *fc = json_object(), *pf = json_object(), *vv = json_array();
	for (int ch = 0; ch < UQ_SCAN_NCH; ch++) {
		const ema_moments *m = &h->mom[ch];
		json_object_set_new(fc, ema_channel_names[ch],
				    json_pack("{s:o,s:o,s:o,s:o,s:o,s:o,s:I}", "mean", num(m->mean),
					      "sd", num(m->sd), "q025", num(m->q025), "q975", num(m->q975),
					      "min", num(m->min), "max", num(m->max), "n", (json_int_t)m->n));
		json_object_set_new(pf, ema_channel_names[ch], num(h->prop_pattern[ch]));
	}
	for (size_t i = 0; i < h->nvv; i++) {
		const uq_hyp_vv *x = &h->vv[i];
		const vv_row *r = &s->rows[x->row];
		json_t *o = json_pack("{s:s,s:s,s:o,s:o,s:o,s:o,s:o,s:o,s:o,s:b,s:s}", "quantity",
				      r->quantity, "source", r->source, "S", num(x->S), "D", num(r->D),
				      "E", num(x->E), "u_num", num(r->u_num_exact), "u_input",
				      num(x->u_input), "u_D", num(r->u_D), "u_val", num(x->u_val),
				      "far_from_normal", x->far_from_normal, "verdict", x->verdict);
		json_object_set_new(o, "h95", num(x->h95));
		json_array_append_new(vv, o);
	}
	return json_pack("{s:s,s:I,s:s,s:o,s:o,s:s,s:o,s:{s:I,s:I,s:I}}", "design", h->prop_design,
			 "points", (json_int_t)h->nprop, "over", "every assumed range of scope paper at "
			 "180 rpm, spall.position within the hypothesis's set", "fc", fc,
			 "pattern_fraction", pf, "verdict_rule", "ema_vv20.h; S = the propagated mean "
			 "of the exact FC (rig rows: plus the nominal point's change to the rig's "
			 "speed), u_input its sd (rig rows: with the speed calibration's), u_num and "
			 "u_D those of the study's row", "verdicts", vv, "verdict_counts",
			 "inconsistent", (json_int_t)h->count[0], "not_discriminating",
			 (json_int_t)h->count[1], "consistent", (json_int_t)h->count[2]);
}

json_t *ema_uq_hypotheses_json(const uq_study *s)
{
	json_t *a = json_array();
	for (size_t i = 0; i < s->nhyp; i++) {
		const uq_hyp *h = &s->hyp[i];
		const uq_scan *sc = &h->scan;
		json_t *ext = json_object(), *win = json_object(), *nom = json_object();
		json_t *pf = json_object();
		for (int ch = 0; ch < UQ_SCAN_NCH; ch++) {
			const char *c = ema_channel_names[ch];
			json_object_set_new(nom, c, num(h->q0_fc[ch]));
			json_object_set_new(ext, c, json_pack("{s:o,s:o}", "min", num(sc->ext[ch].min),
							      "max", num(sc->ext[ch].max)));
			json_object_set_new(pf, c, num(h->pattern_fraction[ch]));
			json_t *w = json_object();
			for (int k = 0; k < 2; k++)
				json_object_set_new(w, k ? "minus_y" : "plus_y",
						    json_pack("{s:o,s:o,s:I}", "min", num(h->win[k][ch].min),
							      "max", num(h->win[k][ch].max),
							      "points", (json_int_t)h->win[k][ch].n));
			json_object_set_new(win, c, w);
		}
		size_t nreg = sc->nreg;
		json_t *scan = json_pack("{s:s,s:o,s:o,s:o,s:o,s:I,s:I,s:f,s:f,s:I}", "over",
					 "the spall's whole valid arc x theta_pr (the scan), other "
					 "parameters at the base", "nominal_fc", nom, "fc_range", ext,
					 "cut_windows_15deg", win, "pattern_fraction", pf,
					 "pattern_regions", (json_int_t)nreg, "points", (json_int_t)sc->npt,
					 "base_step_rad", sc->base_step, "refine_step_rad", sc->refine_step,
					 "theta_pr_slices", (json_int_t)sc->nslice);
		json_t *o = json_pack("{s:s,s:s,s:b,s:s,s:s,s:o,s:o}", "name", h->name, "choice",
				      h->choice, "primary", h->primary, "reason", h->reason, "location",
				      h->has_pos ? ema_pos_set_name(h->pos) : "the ranges' angle and crossing",
				      "scan", scan, "propagation", prop_json(s, h));
		json_object_set_new(o, "calibration", h->gcal.done ? ema_uq_gcal_json(s, &h->gcal)
								  : json_null());
		json_array_append_new(a, o);
	}
	return a;
}

/* the verdict per published number under each hypothesis */
static void doc_verdicts(const uq_study *s, ema_doc *d)
{
	const uq_hyp *h0 = &s->hyp[0];
	if (!s->nhyp || !h0->nvv)
		return;
	size_t nc = 2 + s->nhyp;
	ema_table *t = ema_doc_table(d, nc, "Verdict per published number under each hypothesis "
				     "(S +- u_val: the propagated mean of the exact FC)");
	ema_table_cell(t, "%s", "quantity (source)");
	ema_table_cell(t, "%s", "D");
	for (size_t i = 0; i < s->nhyp; i++)
		ema_table_cell(t, "%s%s (N = %zu)", s->hyp[i].name, s->hyp[i].primary ? ", primary"
										: "", s->hyp[i].nprop);
	ema_table_end_row(t);
	for (size_t k = 0; k < h0->nvv; k++) {
		const vv_row *r = &s->rows[h0->vv[k].row];
		char b[64];
		ema_table_cell(t, "%s (%s)", r->quantity, r->source);
		ema_table_cell(t, "%.4g", r->D);
		for (size_t i = 0; i < s->nhyp; i++) {
			const uq_hyp *h = &s->hyp[i];
			const uq_hyp_vv *x = NULL;
			for (size_t j = 0; j < h->nvv; j++)
				if (h->vv[j].row == h0->vv[k].row)
					x = &h->vv[j];
			if (x)
				ema_table_cell(t, "%s: %s", ema_vv20_pm(x->S, x->u_val, b, sizeof b),
					       x->verdict);
			else
				ema_table_cell(t, "%s", "-");
		}
		ema_table_end_row(t);
	}
	ema_table_cell(t, "%s", "counts (inconsistent / not discriminating / consistent)");
	ema_table_cell(t, "%s", "");
	for (size_t i = 0; i < s->nhyp; i++)
		ema_table_cell(t, "%zu / %zu / %zu", s->hyp[i].count[0], s->hyp[i].count[1],
			       s->hyp[i].count[2]);
	ema_table_end_row(t);
	ema_table_note(t, "Each hypothesis's QMC propagation over every assumed range, the spall's "
		       "position sampled in its set (spall.position); the rule of ema_vv20.h with "
		       "S the propagated mean (the rig's rows shifted by the nominal point's change "
		       "to the rig's speed), u_input its sd, u_num and u_D the study's. The V&V 20 "
		       "table above evaluates S at the nominal point as processed.");
}

void ema_uq_hypotheses_doc(const uq_study *s, ema_doc *d)
{
	ema_doc_h2(d, "Model-form hypotheses");
	ema_doc_p(d, "Where the text admits distinct readings each is a hypothesis; the scan over the "
		  "spall's whole arc, the propagation and the global calibration run within each. "
		  "The rig's cut \"in the y direction\" is read both ways (+y and -y: the spall's "
		  "position sampled within 15 deg of each on every valid crossing), beside the "
		  "spall anywhere on the arc.");
	ema_table *t = ema_doc_table(d, 7, "Hypotheses: FC y_n and FC z_n over the scan, and the "
				     "calibrated groups reachable");
	const char *hd[7] = { "hypothesis", "primary", "nominal FC y_n", "FC y_n over the arc",
			      "FC y_n at +y / -y", "FC z_n over the arc", "groups reachable" };
	for (int i = 0; i < 7; i++)
		ema_table_cell(t, "%s", hd[i]);
	ema_table_end_row(t);
	for (size_t i = 0; i < s->nhyp; i++) {
		const uq_hyp *h = &s->hyp[i];
		size_t reach = 0;
		for (size_t g = 0; g < h->gcal.ng; g++)
			reach += h->gcal.g[g].done && h->gcal.g[g].reachable_all;
		ema_table_cell(t, "%s", h->name);
		ema_table_cell(t, "%s", h->primary ? "yes" : "no");
		ema_table_cell(t, "%.4g", h->q0_fc[3]);
		ema_table_cell(t, "[%.3g, %.3g]", h->scan.ext[3].min, h->scan.ext[3].max);
		ema_table_cell(t, "[%.3g, %.3g] / [%.3g, %.3g]", h->win[0][3].min, h->win[0][3].max,
			       h->win[1][3].min, h->win[1][3].max);
		ema_table_cell(t, "[%.3g, %.3g]", h->scan.ext[5].min, h->scan.ext[5].max);
		ema_table_cell(t, "%zu of %zu", reach, h->gcal.ng);
		ema_table_end_row(t);
	}
	for (size_t i = 0; i < s->nhyp; i++)
		if (s->hyp[i].primary)
			ema_doc_p(d, "Primary: %s (%s), because %s.", s->hyp[i].name, s->hyp[i].choice,
				  s->hyp[i].reason);
	doc_verdicts(s, d);
}
