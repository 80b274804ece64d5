/* ema_hyp.c - the model-form hypotheses: the scan and the global
 * calibration within each reading of the text (ema_hyp.h), and their part
 * of uq.json and of the report. */
#include "ema_uq_out_hyp.h"

#include "ema_error.h"
#include "ema_uq_out_gcal.h"

#include <math.h>
#include <stdio.h>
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

/* the hypotheses other than the primary: name, settings, reason */
static int alternatives(const uq_study *s, char set[][2][64], const char **names,
			const char **why)
{
	int n = 0;
	ema_derived d;
	ema_params q = s->base;
	if (q.profile != EMA_PROFILE_CONSISTENT) {
		names[n] = "consistent errata profile";
		snprintf(set[n][0], sizeof set[0][0], "model.profile=consistent");
		set[n][1][0] = 0;
		why[n++] = "MODEL_SPEC 12's profile that repairs the printed equations' inconsistencies";
	}
	if (ema_params_derive(&q, &d) == 0 && !(s->base.h_f < INFINITY)) {
		names[n] = "spall depth capped at delta_p";
		snprintf(set[n][0], sizeof set[0][0], "spall.depth=%.17g", d.delta_p);
		set[n][1][0] = 0;
		why[n++] = "a shallow cut: the released deformation capped at the preload deformation";
	}
	return n;
}

static void describe_primary(const uq_study *s, uq_hyp *h)
{
	int deflt = s->base.profile == EMA_PROFILE_PAPER && !(s->base.h_f < INFINITY);
	snprintf(h->name, sizeof h->name, "%s", deflt ? "paper errata profile, no depth cap"
						     : "the configuration as given");
	snprintf(h->choice, sizeof h->choice, "model.profile=%s, spall.depth=%s%s",
		 ema_profile_name(s->base.profile), s->base.h_f < INFINITY ? "capped" : "inf",
		 "; spall anywhere on the loaded arc");
	snprintf(h->reason, sizeof h->reason, "%s", deflt
		 ? "the paper's equations as printed (MODEL_SPEC 12's default profile) and Eq. (30) "
		   "as printed (no cap): the reading that adds nothing to the text"
		 : "the study's configuration, as the user gave it");
	h->primary = 1;
}

int ema_uq_hypotheses(uq_study *s)
{
	char set[UQ_HYP_MAX][2][64];
	const char *names[UQ_HYP_MAX], *why[UQ_HYP_MAX];
	int na = alternatives(s, set, names, why), rc = 0;
	uq_hyp *h = &s->hyp[0];
	memset(h, 0, sizeof *h);
	describe_primary(s, h);
	h->scan = s->scan;	/* borrowed: the study's */
	h->gcal = s->gcal;
	for (int ch = 0; ch < UQ_SCAN_NCH; ch++)
		h->q0_fc[ch] = s->q0[EMA_UQ_Q_FC(ch)];
	summarise(h);
	h->done = 1;
	s->nhyp = 1;
	for (int a = 0; a < na && s->nhyp < UQ_HYP_MAX; a++) {
		h = &s->hyp[s->nhyp];
		memset(h, 0, sizeof *h);
		snprintf(h->name, sizeof h->name, "%s", names[a]);
		snprintf(h->choice, sizeof h->choice, "%s; spall anywhere on the loaded arc", set[a][0]);
		snprintf(h->reason, sizeof h->reason, "%s", why[a]);
		ema_params base = s->base;
		if ((rc = ema_params_set(&s->base, set[a][0], "uq hypothesis")))
			return rc;
		ema_uq_say(s, "hypothesis '%s' (%s)", h->name, set[a][0]);
		double q[UQ_NQ];
		if (ema_uq_eval_point(s, &s->base, q) == 0)
			for (int ch = 0; ch < UQ_SCAN_NCH; ch++)
				h->q0_fc[ch] = q[EMA_UQ_Q_FC(ch)];
		else
			for (int ch = 0; ch < UQ_SCAN_NCH; ch++)
				h->q0_fc[ch] = NAN;
		uq_scan keep = s->scan;
		uq_gcal keepg = s->gcal;
		s->alt_hyp = 1;
		rc = ema_uq_scan(s, &s->scan);
		if (!rc && (s->o->methods & EMA_UQ_CALIBRATE))
			rc = ema_uq_gcal_run(s, &s->gcal);
		s->alt_hyp = 0;
		h->scan = s->scan;
		h->gcal = s->gcal;
		s->scan = keep;
		s->gcal = keepg;
		s->base = base;
		s->nhyp++;
		if (rc)
			return rc;
		summarise(h);
		h->done = 1;
	}
	return 0;
}

void ema_uq_hypotheses_free(uq_study *s)
{
	for (size_t i = 1; i < s->nhyp; i++)	/* [0] borrows the study's scan */
		uq_scan_free(&s->hyp[i].scan);
	s->nhyp = 0;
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
		json_t *prop = json_pack("{s:s,s:o,s:o,s:o,s:o,s:I,s:I,s:f,s:f,s:I}", "over",
					 "the spall's whole valid arc x theta_pr (the scan), other "
					 "parameters at the base", "nominal_fc", nom, "fc_range", ext,
					 "cut_windows_15deg", win, "pattern_fraction", pf,
					 "pattern_regions", (json_int_t)nreg, "points", (json_int_t)sc->npt,
					 "base_step_rad", sc->base_step, "refine_step_rad", sc->refine_step,
					 "theta_pr_slices", (json_int_t)sc->nslice);
		json_t *o = json_pack("{s:s,s:s,s:b,s:s,s:o}", "name", h->name, "choice", h->choice,
				      "primary", h->primary, "reason", h->reason, "propagation", prop);
		json_object_set_new(o, "calibration", h->gcal.done ? ema_uq_gcal_json(s, &h->gcal)
								  : json_null());
		json_array_append_new(a, o);
	}
	return a;
}

void ema_uq_hypotheses_doc(const uq_study *s, ema_doc *d)
{
	ema_doc_h2(d, "Model-form hypotheses");
	ema_doc_p(d, "Where the text admits distinct readings each is a hypothesis; the scan over the "
		  "spall's whole arc and the global calibration run within each. The rig's cut \"in "
		  "the y direction\" is read both ways (+y and -y) through the scan's points within "
		  "15 deg of each.");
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
}
