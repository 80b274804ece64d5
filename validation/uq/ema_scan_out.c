/* ema_scan_out.c - the scan's and the identities' parts of uq.json, uq.md
 * and uq.html, and the scan's figures (FC y_n and FC z_n over the spall's
 * position, one curve per crossing, the pattern regions marked).  Writers
 * only. */
#include "ema_uq_out_scan.h"

#include "ema_error.h"
#include "ema_plot.h"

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

static json_t *where_json(const uq_scan *sc, size_t i)
{
	const uq_scan_point *p = &sc->pt[i];
	return json_pack("{s:f,s:f,s:i,s:f}", "s_f", p->s_f, "phi_f", p->phi_f, "k_f", p->k_f,
			 "theta_pr", sc->theta[p->slice]);
}

json_t *ema_uq_scan_json(const uq_study *s)
{
	const uq_scan *sc = &s->scan;
	json_t *th = json_array();
	for (size_t i = 0; i < sc->nslice; i++)
		json_array_append_new(th, json_real(sc->theta[i]));
	json_t *grid = json_pack("{s:s,s:f,s:f,s:f,s:o,s:I,s:s}",
				 "coordinate", "s_f = ((phi_f - phi_en) mod 2 pi) + 2 pi k_f, rad "
				 "(MODEL_SPEC 6), over [Delta_f/2, Phi - Delta_f/2]",
				 "s_f_low", sc->s_lo, "s_f_high", sc->s_hi, "base_step_rad", sc->base_step,
				 "theta_pr", th, "base_points", (json_int_t)sc->base_points,
				 "normal_case", "once per theta_pr slice (it does not depend on the spall)");
	json_t *ref = json_pack("{s:I,s:I,s:f,s:f,s:b,s:s}", "points_added", (json_int_t)sc->added,
				"rounds", (json_int_t)sc->rounds, "target_step_rad", sc->refine_step,
				"finest_step_rad", sc->finest, "complete", sc->complete,
				"features", "the sign of each channel's FC and whether the paper's "
				"pattern (P1, P2 fall, P3 rises) holds in it, bisected between base "
				"neighbours that differ");
	json_t *reg = json_array();
	for (size_t i = 0; i < sc->nreg; i++) {
		const uq_scan_region *r = &sc->reg[i];
		json_t *sl = json_pack("{s:f}", "geometry.return_tube_angle", sc->theta[r->slice]);
		json_array_append_new(reg, json_pack("{s:s,s:i,s:f,s:f,s:f,s:f,s:o}", "channel",
						     ema_channel_names[r->ch], "k_f", r->k_f,
						     "phi_f_low", r->phi_lo, "phi_f_high", r->phi_hi,
						     "s_f_low", r->s_lo, "s_f_high", r->s_hi,
						     "slice", sl));
	}
	json_t *ext = json_object();
	for (int ch = 0; ch < UQ_SCAN_NCH; ch++) {
		const uq_scan_extreme *e = &sc->ext[ch];
		json_t *o = json_object();
		json_object_set_new(o, "min", num(e->min));
		json_object_set_new(o, "max", num(e->max));
		json_t *at = json_object();
		if (isfinite(e->min)) {
			json_object_set_new(at, "min", where_json(sc, e->at_min));
			json_object_set_new(at, "max", where_json(sc, e->at_max));
		}
		json_object_set_new(o, "at", at);
		json_object_set_new(ext, ema_channel_names[ch], o);
	}
	json_t *j = json_pack("{s:o,s:o,s:o,s:o,s:I,s:I,s:f}", "grid", grid, "refinement", ref,
			      "pattern_regions", reg, "extremes", ext,
			      "points", (json_int_t)sc->npt, "failed", (json_int_t)sc->failed,
			      "wall_time_s", sc->wall_s);
	return j;
}

json_t *ema_uq_identities_json(const uq_study *s)
{
	return json_pack("{s:o,s:o,s:o,s:o,s:I,s:s}", "max_abs_fc_y_s_minus_y_n", num(s->ident_y),
			 "max_rel_fc_y_s_minus_y_n", num(s->ident_y_rel),
			 "max_spread_fc_z_s_z_n_theta_s_theta_m", num(s->ident_z),
			 "max_rel_spread_fc_z_theta", num(s->ident_z_rel),
			 "points", (json_int_t)s->ident_n, "reason", EMA_UQ_IDENTITY_REASON);
}

/* FC of channel ch over phi_f, one series per crossing, slice sl */
static int fig_scan_channel(const uq_study *s, ema_plot *f, int panel, int ch, size_t sl)
{
	const uq_scan *sc = &s->scan;
	double *x = malloc((sc->npt ? sc->npt : 1) * sizeof *x);
	double *y = malloc((sc->npt ? sc->npt : 1) * sizeof *y);
	int rc = 0;
	if (!x || !y) {
		free(x);
		free(y);
		return EMA_ERROR(EMA_ENOMEM, "scan figure");
	}
	for (int k = 0; k < 5 && !rc; k++) {
		size_t n = 0;
		for (size_t i = 0; i < sc->npt; i++) {
			const uq_scan_point *p = &sc->pt[i];
			if (p->slice != sl || p->k_f != k)
				continue;
			x[n] = p->phi_f * 180 / M_PI;
			y[n++] = p->fc[ch];
		}
		/* by phi_f (the arc order wraps from 180 to -180 deg) */
		for (size_t a = 1; a < n; a++)
			for (size_t b = a; b > 0 && x[b] < x[b - 1]; b--) {
				double tx = x[b], ty = y[b];
				x[b] = x[b - 1];
				y[b] = y[b - 1];
				x[b - 1] = tx;
				y[b - 1] = ty;
			}
		if (!n)
			continue;
		char lab[32];
		snprintf(lab, sizeof lab, "k_f = %d", k);
		rc = ema_plot_add_series(f, panel, lab, x, y, n, EMA_PLOT_LINES);
	}
	/* the pattern regions of this channel and slice, as markers */
	for (size_t i = 0; i < sc->nreg && !rc; i++) {
		const uq_scan_region *r = &sc->reg[i];
		if (r->ch != ch || r->slice != sl)
			continue;
		double xs[2] = { r->phi_lo * 180 / M_PI, r->phi_hi * 180 / M_PI };
		double ys[2] = { 0, 0 };
		rc = ema_plot_add_series(f, panel, i == 0 ? "pattern holds" : NULL, xs, ys, 2,
					 EMA_PLOT_LINES);
	}
	free(x);
	free(y);
	return rc;
}

int ema_uq_scan_figures(const uq_study *s, const char *dir)
{
	const uq_scan *sc = &s->scan;
	/* the slice nearest the base theta_pr */
	size_t sl = 0;
	for (size_t i = 1; i < sc->nslice; i++)
		if (fabs(sc->theta[i] - s->base.theta_pr) < fabs(sc->theta[sl] - s->base.theta_pr))
			sl = i;
	static const int chs[2] = { 3, 5 };	/* y_n, z_n */
	static const char *const names[2] = { "scan-fc-y_n", "scan-fc-z_n" };
	int rc = 0;
	for (int c = 0; c < 2 && !rc; c++) {
		char title[160];
		snprintf(title, sizeof title, "FC %s over the spall position, return tube at %.4g pi "
			 "(pattern regions: bars on the zero line)", c ? "z n" : "y n", sc->theta[sl] / M_PI);
		ema_plot *f;
		if ((rc = ema_plot_create(&f, title, "phi_f (deg, from +y)", "FC", 900, 450)))
			return rc;
		rc = fig_scan_channel(s, f, 0, chs[c], sl);
		if (!rc)
			rc = ema_plot_add_command(f, 0, "set key outside right");
		if (!rc)
			rc = ema_plot_write(f, dir, names[c]);
		ema_plot_free(f);
	}
	return rc;
}

static const char *chname(int ch)
{
	return ema_channel_names[ch];
}

void ema_uq_scan_doc(const uq_study *s, ema_doc *d)
{
	const uq_scan *sc = &s->scan;
	const double deg = M_PI / 180;
	ema_doc_h2(d, "The spall's position: global scan");
	ema_doc_p(d, "The spall centre's arc coordinate s_f over its whole valid range [%.4f, %.4f] rad "
		  "(MODEL_SPEC 6: every valid pair of angle and crossing is one s_f) at a base step of "
		  "%.3g deg, x %zu return-tube angles theta_pr; the normal case once per theta_pr. Every "
		  "change of an FC sign or of the paper's pattern between base neighbours was bisected "
		  "to %.3g deg: %zu base points, %zu added in %zu rounds, finest step %.3g deg%s. %zu "
		  "points failed. A change hidden between two base neighbours with equal features "
		  "is below the base step's resolution.",
		  sc->s_lo, sc->s_hi, sc->base_step / deg, sc->nslice, sc->refine_step / deg,
		  sc->base_points, sc->added, sc->rounds, sc->finest / deg,
		  sc->complete ? "" : " (not every change reached the step)", sc->failed);
	ema_table *t = ema_doc_table(d, 5, "FC over the scan: the extremes and where");
	ema_table_cell(t, "channel");
	ema_table_cell(t, "min FC");
	ema_table_cell(t, "at (phi_f deg, k_f, theta_pr/pi)");
	ema_table_cell(t, "max FC");
	ema_table_cell(t, "at (phi_f deg, k_f, theta_pr/pi)");
	ema_table_end_row(t);
	for (int ch = 0; ch < UQ_SCAN_NCH; ch++) {
		const uq_scan_extreme *e = &sc->ext[ch];
		ema_table_cell(t, "%s", chname(ch));
		if (!isfinite(e->min)) {
			for (int i = 0; i < 4; i++)
				ema_table_cell(t, "-");
			ema_table_end_row(t);
			continue;
		}
		const uq_scan_point *a = &sc->pt[e->at_min], *b = &sc->pt[e->at_max];
		ema_table_cell(t, "%.4g", e->min);
		ema_table_cell(t, "%.2f, %d, %.4g", a->phi_f / deg, a->k_f, sc->theta[a->slice] / M_PI);
		ema_table_cell(t, "%.4g", e->max);
		ema_table_cell(t, "%.2f, %d, %.4g", b->phi_f / deg, b->k_f, sc->theta[b->slice] / M_PI);
		ema_table_end_row(t);
	}
	size_t shown = 0;
	for (size_t i = 0; i < sc->nreg; i++)
		shown += sc->reg[i].ch == 2 || sc->reg[i].ch == 3;
	if (!sc->nreg) {
		ema_doc_p(d, "The paper's pattern (P1 and P2 fall, P3 rises) holds nowhere in the scan.");
	} else {
		ema_doc_p(d, "The paper's pattern holds in %zu regions over all channels; those of "
			  "y_s and y_n (%zu) are listed, all in uq.json `spall_scan.pattern_regions`.",
			  sc->nreg, shown);
		ema_table *r = ema_doc_table(d, 5, "Regions where P1, P2 fall and P3 rises (y_s, y_n)");
		ema_table_cell(r, "channel");
		ema_table_cell(r, "theta_pr/pi");
		ema_table_cell(r, "k_f");
		ema_table_cell(r, "phi_f from (deg)");
		ema_table_cell(r, "phi_f to (deg)");
		ema_table_end_row(r);
		for (size_t i = 0; i < sc->nreg; i++) {
			const uq_scan_region *g = &sc->reg[i];
			if (g->ch != 2 && g->ch != 3)
				continue;
			ema_table_cell(r, "%s", chname(g->ch));
			ema_table_cell(r, "%.4g", sc->theta[g->slice] / M_PI);
			ema_table_cell(r, "%d", g->k_f);
			ema_table_cell(r, "%.2f", g->phi_lo / deg);
			ema_table_cell(r, "%.2f", g->phi_hi / deg);
			ema_table_end_row(r);
		}
	}
	/* the conclusion: where the pattern holds in y_n, the largest FC y_n */
	double ext_deg = 0;
	size_t nyn = 0;
	for (size_t i = 0; i < sc->nreg; i++)
		if (sc->reg[i].ch == 3) {
			ext_deg += (sc->reg[i].phi_hi - sc->reg[i].phi_lo) / deg;
			nyn++;
		}
	const uq_scan_extreme *ey = &sc->ext[3];
	if (isfinite(ey->max)) {
		const uq_scan_point *b = &sc->pt[ey->at_max];
		ema_doc_p(d, "Conclusion of the scan: the paper's pattern holds in y_n in %zu regions "
			  "(%.1f deg of phi_f in all, over every slice and crossing); the largest FC y_n "
			  "found is %.4g at phi_f = %.2f deg, k_f = %d, theta_pr = %.4g pi, the smallest %.4g.",
			  nyn, ext_deg, ey->max, b->phi_f / deg, b->k_f, sc->theta[b->slice] / M_PI, ey->min);
	}
	ema_doc_figure(d, "figures/scan-fc-y_n.svg", "FC y_n over the spall's angle, one curve per "
		       "crossing, at the theta_pr slice nearest the base value.");
	ema_doc_figure(d, "figures/scan-fc-z_n.svg", "FC z_n over the spall's angle, one curve per "
		       "crossing.");
}

void ema_uq_identities_doc(const uq_study *s, ema_doc *d)
{
	ema_doc_h2(d, "Structural identities of the exact harmonics");
	ema_doc_p(d, "Over the %zu points of this study with both FC: the largest |FC y_s - FC y_n| is "
		  "%.3g (%.3g relative), the largest spread within FC z_s, z_n, theta_s, theta_m %.3g "
		  "(%.3g relative).", s->ident_n, s->ident_y, s->ident_y_rel, s->ident_z, s->ident_z_rel);
	ema_doc_p(d, "%s", EMA_UQ_IDENTITY_REASON);
}
