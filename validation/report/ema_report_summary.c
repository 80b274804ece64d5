/* ema_report_summary.c - the table at the top of the paper-case report
 * (issue 11): one row per published number (f_b of the paper and of the
 * rig; FC of y_n, y_s, theta_m from the paper's simulation; FC of y_s,
 * z_s, y_n, z_n from the rig's Table 2; the paper's harmonic pattern) with
 * the model's value +- u_num, the published value, the difference and the
 * verdict of the report's agreement rule (EMA_REPORT_AGREE), then a link
 * to the verification report.
 *
 * u_num of an FC value: when the verification report's summary
 * (verification.json, schema of `emaref verify`) is readable, its u_num
 * for that FC plus |this report's value - verify's value| (the two runs'
 * settings differ; the sum bounds this report's error if verify's bound
 * holds); otherwise this report's own |FC(rtol) - FC(rtol/100)|.  Which
 * one was used is stated under the table and in results.json.  f_b is a
 * closed form (MODEL_SPEC §3): no integration error.
 */
#include "ema_report_priv.h"
#include "ema_error.h"
#include "ema_json.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* The verification summary's {value, u_num} of "FC <channel>", or 0. */
static int verify_fc(json_t *vj, const char *ch, double *v, double *u)
{
	json_t *s = json_object_get(vj, "summary"), *e;
	char q[64];
	size_t i;

	snprintf(q, sizeof q, "FC %s", ch);
	json_array_foreach(s, i, e) {
		const char *name = json_string_value(json_object_get(e, "quantity"));
		json_t *jv = json_object_get(e, "value"), *ju = json_object_get(e, "u_num");
		if (name && !strcmp(name, q) && json_is_number(jv) && json_is_number(ju)) {
			*v = json_number_value(jv);
			*u = json_number_value(ju);
			return 1;
		}
	}
	return 0;
}

static const char *verdict(double model, double ref)
{
	return ema_report_agrees(model, ref) ? "reproduced" : "not reproduced";
}

static void row(ema_table *t, json_t *rows, const char *quantity, double model, double u,
		const char *how, double ref, const char *source)
{
	char a[32], b[32];

	ema_table_cell(t, "%s", quantity);
	if (isfinite(u))
		ema_table_cell(t, "%.6g ± %.2g", model, u);
	else
		ema_table_cell(t, "%.10g (%s)", model, how);
	ema_table_cell(t, "%s (%s)", ema_report_num(ref, a), source);
	ema_table_cell(t, "%s (%s)", ema_report_num(model - ref, a), ema_report_pct(model, ref, b));
	ema_table_cell(t, "%s", verdict(model, ref));
	ema_table_end_row(t);
	json_array_append_new(rows, json_pack("{s:s,s:f,s:o,s:s,s:f,s:s,s:f,s:s}",
		"quantity", quantity, "model", model,
		"u_num", ema_json_finite(u), "u_num_source", how,
		"published", ref, "source", source, "difference", model - ref,
		"verdict", verdict(model, ref)));
}

int ema_report_section_summary(report *r, ema_doc *doc, json_t *res)
{
	static const char *const sim_ch[] = { "y_n", "y_s", "theta_m" };
	static const char *const rig_ch[] = { "y_s", "z_s", "y_n", "z_n" };
	const double fb = r->run[0].c.d.f_b;
	enum ema_expdata_reading def = ema_expdata_table2_default(r->x);
	json_t *sum = json_object(), *rows = json_array(), *vj = NULL;
	char vpath[1024], src[96], how[2048];
	double fp = NAN, fr = NAN;
	int sign[3], nmatch = 0;
	ema_table *t;

	/* the verification report of record beside this one */
	if (r->o->verification)
		snprintf(vpath, sizeof vpath, "%s", r->o->verification);
	else
		snprintf(vpath, sizeof vpath, "%s/../verification/verification.json", r->o->out);
	vj = json_load_file(vpath, 0, NULL);
	if (vj && !json_is_array(json_object_get(vj, "summary"))) {
		json_decref(vj);
		vj = NULL;
	}
	if (vj)
		snprintf(how, sizeof how, "u_num of FC from the verification report (%s, %s, "
			 "revision %s): its u_num plus |this report's FC - its FC|", vpath,
			 json_is_true(json_object_get(vj, "quick")) ? "quick variant" : "full settings",
			 json_string_value(json_object_get(vj, "revision")) ?
			 json_string_value(json_object_get(vj, "revision")) : "not recorded");
	else
		snprintf(how, sizeof how, "u_num of FC from this report, |FC(rtol %g) - "
			 "FC(rtol %g)|: no verification report at %s", r->run[0].c.rtol,
			 r->rtol_fine, vpath);

	ema_doc_h2(doc, "Summary: the published numbers against the model");
	t = ema_doc_table(doc, 5, "Every published number, the model's value and the verdict");
	ema_table_cell(t, "published quantity"); ema_table_cell(t, "model ± u_num");
	ema_table_cell(t, "published (source)"); ema_table_cell(t, "model - published");
	ema_table_cell(t, "verdict");
	ema_table_end_row(t);
	ema_expdata_sim_fb(r->x, &fp, NULL);
	ema_expdata_rig_fb(r->x, &fr, NULL);
	row(t, rows, "f_b (Hz)", fb, NAN, "closed form, no integration", fp, "paper, simulated");
	row(t, rows, "f_b (Hz)", fb, NAN, "closed form, no integration", fr, "rig, measured");
	for (int k = 0; k < 7; k++) {
		const char *ch = k < 3 ? sim_ch[k] : rig_ch[k - 3];
		int chi = 0;
		double ref = NAN, u, vv, uv;
		char q[64];
		for (int c = 0; c < EMA_NDOF; c++)
			if (!strcmp(ema_channel_names[c], ch))
				chi = c;
		if (k < 3) {
			ema_expdata_sim_fc(r->x, ch, &ref, NULL);
			snprintf(src, sizeof src, "paper, simulated");
		} else {
			ema_expdata_table2_fc(r->x, ch, def, &ref);
			snprintf(src, sizeof src, "rig, Table 2, %s", ema_expdata_reading_name(def));
		}
		ema_error_clear();
		if (vj && verify_fc(vj, ch, &vv, &uv))
			u = uv + fabs(r->fc[W_EXACT][chi] - vv);
		else
			u = r->u_fc[chi];
		snprintf(q, sizeof q, "FC %s", ch);
		row(t, rows, q, r->fc[W_EXACT][chi], u,
		    vj ? "verification report" : "this report", ref, src);
	}
	if (ema_expdata_harmonic_change(r->x, EMA_EXPDATA_SIMULATED, sign, NULL) == EMA_OK) {
		char pat[64];
		for (int ch = 0; ch < EMA_NDOF; ch++) {
			int m = 1;
			for (int h = 0; h < 3; h++) {
				double d = r->run[1].P[W_EXACT][ch][h] - r->run[0].P[W_EXACT][ch][h];
				double u = r->u_P[0][ch][h] + r->u_P[1][ch][h];
				m &= (d > 0 ? 1 : -1) == sign[h] && fabs(d) > u;
			}
			nmatch += m;
		}
		snprintf(pat, sizeof pat, "P_1 %s, P_2 %s, P_3 %s", sign[0] < 0 ? "falls" : "rises",
			 sign[1] < 0 ? "falls" : "rises", sign[2] < 0 ? "falls" : "rises");
		ema_table_cell(t, "harmonic pattern with the spall");
		ema_table_cell(t, "holds in %d of %d channels", nmatch, EMA_NDOF);
		ema_table_cell(t, "%s (paper, simulated)", pat);
		ema_table_cell(t, "%d channel(s) without it", EMA_NDOF - nmatch);
		ema_table_cell(t, "%s", nmatch == EMA_NDOF ? "reproduced" :
			       nmatch ? "partly reproduced" : "not reproduced");
		ema_table_end_row(t);
		json_array_append_new(rows, json_pack("{s:s,s:i,s:s,s:s}", "quantity",
			"harmonic pattern", "channels_holding", nmatch, "published", pat, "verdict",
			nmatch == EMA_NDOF ? "reproduced" : nmatch ? "partly reproduced" :
			"not reproduced"));
	}
	ema_error_clear();
	ema_table_note(t, "Agreement rule: a number is reproduced when the model's value has its "
		       "sign and lies within %.0f %% of it; the pattern, when every channel shows "
		       "all three changes, each larger than its u_num (sum of the normal and "
		       "faulty cases'). Model values: exact harmonics (MODEL_SPEC §10). %s.",
		       100 * EMA_REPORT_AGREE, how);
	if (r->o->quick)
		ema_doc_p(doc, "QUICK MODE: each case runs %g s instead of the paper's 10 s.",
			  r->t_end);
	ema_doc_link(doc, "../verification/verification.html",
		     "The verification report: order of accuracy, solution verification and "
		     "u_num of every quantity");
	json_object_set_new(sum, "rows", rows);
	json_object_set_new(sum, "u_num_source", json_string(how));
	json_object_set_new(res, "summary", sum);
	json_decref(vj);
	return EMA_OK;
}
