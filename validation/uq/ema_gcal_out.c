/* ema_gcal_out.c - the global calibration in uq.json (`calibration`) and
 * in the report.  Writers only. */
#include "ema_uq_out_gcal.h"

#include "ema_plot.h"

#include <math.h>
#include <stdio.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static json_t *num(double v)
{
	return isfinite(v) ? json_real(v) : json_null();
}

json_t *ema_uq_gcal_json(const uq_study *s, const uq_gcal *G)
{
	(void)s;
	json_t *ps = json_array();
	for (size_t i = 0; i < G->np; i++)
		json_array_append_new(ps, json_pack("{s:s,s:o,s:o}", "parameter", G->names[i],
						    "low", num(G->lo[i]), "high", num(G->hi[i])));
	json_t *gs = json_array();
	for (size_t k = 0; k < G->ng; k++) {
		const uq_gcal_group *g = &G->g[k];
		json_t *data = json_array();
		for (size_t d = 0; d < g->nd; d++)
			json_array_append_new(data, json_pack("{s:s,s:o,s:o,s:o,s:o,s:o,s:b}", "channel",
							      ema_channel_names[g->ch[d]], "D", num(g->D[d]),
							      "u_D", num(g->u_D[d]), "u_num", num(g->u_num[d]),
							      "S", num(g->S[d]),
							      "E", num(g->S[d] - g->D[d]),
							      "reachable", g->done && g->reachable[d]));
		json_t *vals = json_object();
		for (size_t i = 0; i < G->np && g->done; i++)
			json_object_set_new(vals, G->names[i], num(g->val[i]));
		json_t *o = json_pack("{s:s,s:s,s:b,s:o,s:o}", "group", g->name, "source", g->source,
				      "at_rig_speed", g->rig, "data", data, "parameters", vals);
		json_object_set_new(o, "done", json_boolean(g->done));
		json_object_set_new(o, "residual", num(g->f));
		json_object_set_new(o, "best_scan_residual", num(g->start_f));
		json_object_set_new(o, "position", json_pack("{s:o,s:o,s:i}", "s_f", num(g->s_f),
							     "phi_f", num(g->phi_f), "k_f", g->k_f));
		json_object_set_new(o, "converged", json_boolean(g->done && g->converged));
		json_object_set_new(o, "convergence", json_pack("{s:s,s:o,s:f,s:I,s:I,s:I,s:I}",
			"criterion", "Nelder-Mead simplex size (mean vertex distance from the centroid, "
			"in z = asin(2u - 1)) below size_tol within max_iter iterations",
			"final_size", num(g->size), "size_tol", G->size_tol,
			"max_iter", (json_int_t)G->max_iter, "refinements", (json_int_t)g->refined,
			"refinements_converged", (json_int_t)g->n_converged,
			"refinements_at_best", (json_int_t)g->n_agree));
		json_object_set_new(o, "reachable", json_boolean(g->done && g->reachable_all));
		json_object_set_new(o, "evidence", json_pack("{s:o,s:o,s:I,s:I}", "scan_min", num(g->scan_min),
							     "scan_max", num(g->scan_max),
							     "starts", (json_int_t)g->starts,
							     "evaluations", (json_int_t)g->evals));
		json_array_append_new(gs, o);
	}
	return json_pack("{s:s,s:o,s:o,s:s}", "method",
			 "multi-start bounded Nelder-Mead (gsl nmsimplex2, u = (1 + sin z)/2) from the "
			 "spall scan's best distinct points", "parameters", ps, "groups", gs,
			 "reachable_rule", "|S - D| <= 2 sqrt(u_num^2 + u_D^2) for every D of the group");
}

void ema_uq_gcal_doc(const uq_study *s, const uq_gcal *G, ema_doc *d)
{
	(void)s;
	ema_doc_h2(d, "Global calibration");
	ema_doc_p(d, "Fitted over their whole ranges: %zu parameters, the spall's arc coordinate "
		  "among them (so its crossing and angle together). Targets are grouped by "
		  "direction, since under the exact harmonics FC of one direction is one number "
		  "(see the identities). Each group starts a bounded Nelder-Mead from the scan's "
		  "best distinct points inside the hypothesis's position set (the scan FC range is "
		  "over those points too); converged means the simplex size fell below %g within %zu "
		  "iterations. Reachable: |S - D| <= 2 sqrt(u_num^2 + u_D^2) for every datum.",
		  G->np, G->size_tol, G->max_iter);
	ema_table *t = ema_doc_table(d, 8, "The global calibration per target group");
	const char *hd[8] = { "group", "data D", "best S", "phi_f (deg), k_f", "residual",
			      "scan FC range", "converged", "reachable" };
	for (int i = 0; i < 8; i++)
		ema_table_cell(t, "%s", hd[i]);
	ema_table_end_row(t);
	for (size_t k = 0; k < G->ng; k++) {
		const uq_gcal_group *g = &G->g[k];
		char D[128] = "", S[128] = "";
		size_t nD = 0, nS = 0;
		for (size_t i = 0; i < g->nd; i++) {
			nD += (size_t)snprintf(D + nD, sizeof D - nD, "%s%s %.4g", i ? "; " : "",
					       ema_channel_names[g->ch[i]], g->D[i]);
			nS += (size_t)snprintf(S + nS, sizeof S - nS, "%s%.4g", i ? "; " : "", g->S[i]);
			if (nD >= sizeof D || nS >= sizeof S)
				break;
		}
		ema_table_cell(t, "%s", g->name);
		ema_table_cell(t, "%s", D);
		ema_table_cell(t, "%s", g->done ? S : "-");
		ema_table_cell(t, "%.2f, %d", g->phi_f * 180 / M_PI, g->k_f);
		ema_table_cell(t, "%.3g", g->f);
		ema_table_cell(t, "[%.3g, %.3g]", g->scan_min, g->scan_max);
		ema_table_cell(t, "%s", g->done && g->converged ? "yes" : "no");
		ema_table_cell(t, "%s", g->done && g->reachable_all ? "reachable" : "not reachable");
		ema_table_end_row(t);
	}
	ema_doc_figure(d, "figures/calibration.svg", "The globally calibrated FC beside the published "
		       "and the nominal ones.");
}

int ema_uq_gcal_figure(const uq_study *s, const uq_gcal *G, const char *dir)
{
	const char *cats[UQ_GCAL_MAXG * UQ_GCAL_MAXD];
	const char *groups[3] = { "published", "model, nominal", "model, calibrated" };
	char names[UQ_GCAL_MAXG * UQ_GCAL_MAXD][48];
	double v[3 * UQ_GCAL_MAXG * UQ_GCAL_MAXD];
	size_t n = 0;
	for (size_t k = 0; k < G->ng; k++) {
		const uq_gcal_group *g = &G->g[k];
		for (size_t d = 0; d < g->nd && g->done; d++, n++) {
			snprintf(names[n], sizeof names[0], "%s %s", g->source,
				 ema_channel_names[g->ch[d]]);
			cats[n] = names[n];
			v[3 * n] = g->D[d];
			v[3 * n + 1] = (g->rig ? s->q0_rig : s->q0)[EMA_UQ_Q_FC(g->ch[d])];
			v[3 * n + 2] = g->S[d];
		}
	}
	if (!n)
		return 0;
	ema_plot *f;
	int rc = ema_plot_create(&f, "Global calibration: the best FC beside the published ones",
				 NULL, "FC", 1000, 450);
	if (!rc)
		rc = ema_plot_set_bars(f, 0, cats, n, groups, 3, v);
	if (!rc)
		rc = ema_plot_add_command(f, 0, "set xtics rotate by -30 noenhanced");
	if (!rc)
		rc = ema_plot_write(f, dir, "calibration");
	ema_plot_free(f);
	return rc;
}
