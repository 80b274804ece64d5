/* ema_report_summary.c - the first screen of the paper-case report
 * (issues 11, 24): the rows of the V&V 20 table of the uncertainty report
 * (reports/uncertainty/uq.json "vv20", the primary hypothesis's), each
 * S +- u_val with u_num apart, D +- u_D and the verdict decided there
 * (ema_vv20.h: one rule, one place), the verdict count and the one-sentence
 * conclusion generated from the rows (ema_vv20_conclude, as uq.md does);
 * then the paper's harmonic pattern and a link to the verification report.
 * Without the uncertainty report the screen says so and shows no verdict.
 */
#include "ema_report_priv.h"
#include "ema_error.h"
#include "ema_vv20.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static const char *jstr(json_t *o, const char *k)
{
	const char *v = json_string_value(json_object_get(o, k));
	return v ? v : "?";
}

static double jnum(json_t *o, const char *k)
{
	json_t *v = json_object_get(o, k);
	return json_is_number(v) ? json_number_value(v) : NAN;
}

/* The first screen from the V&V 20 rows of the uncertainty report (the
 * primary hypothesis's; every verdict is decided there, ema_vv20.h):
 * S +- u_val, u_num apart, D +- u_D, the verdict; the count and the
 * generated conclusion.  0, or -1 when there are no rows. */
static int vv20_screen(report *r, ema_doc *doc, json_t *sum)
{
	char path[1200], sent[2400], a[64], c[32], d[64];
	const char *q[64], *src[64], *v[64];
	int prim[64];
	size_t n = 0, cnt[3], i;
	json_t *row, *rows;
	if (r->o->uq)
		snprintf(path, sizeof path, "%s", r->o->uq);
	else
		snprintf(path, sizeof path, "%s/../uncertainty/uq.json", r->o->out);
	json_t *uq = json_load_file(path, 0, NULL);
	rows = uq ? json_object_get(uq, "vv20") : NULL;
	if (!json_array_size(rows) || !json_object_get(json_array_get(rows, 0), "primary")) {
		ema_doc_p(doc, "No verdict: the verdicts are the V&V 20 table of the uncertainty report "
			  "(%s, written by `emaref uq`; `make reports` runs it before this report), which "
			  "is missing or of an older schema. The model's values against the published "
			  "ones are in the sections below.", path);
		json_object_set_new(sum, "source", json_string(path));
		json_object_set_new(sum, "rows", json_null());
		json_decref(uq);
		return -1;
	}
	json_array_foreach(rows, i, row)
		if (json_is_true(json_object_get(row, "primary")) && n < 64) {
			q[n] = jstr(row, "quantity");
			src[n] = jstr(row, "source");
			v[n] = jstr(row, "verdict");
			prim[n++] = 1;
		}
	ema_vv20_conclude(n, q, src, v, prim, cnt, sent, sizeof sent);
	ema_doc_p(doc, "%s", sent);
	n = 0;
	ema_table *t = ema_doc_table(doc, 6, "Every published datum against the model (V&V 20, "
				     "primary hypothesis)");
	static const char *const hd[6] = { "quantity", "source", "S ± u_val", "u_num",
					   "D ± u_D", "verdict" };
	for (int k = 0; k < 6; k++)
		ema_table_cell(t, "%s", hd[k]);
	ema_table_end_row(t);
	json_t *out = json_array();
	json_array_foreach(rows, i, row) {
		if (!json_is_true(json_object_get(row, "primary")) || n == 64)
			continue;
		q[n] = jstr(row, "quantity");
		src[n] = jstr(row, "source");
		v[n] = jstr(row, "verdict");
		prim[n] = 1;
		ema_table_cell(t, "%s", q[n]);
		ema_table_cell(t, "%s", src[n]);
		ema_table_cell(t, "%s", ema_vv20_pm(jnum(row, "S"), jnum(row, "u_val"), a, sizeof a));
		snprintf(c, sizeof c, "%.2g", jnum(row, "u_num"));
		ema_table_cell(t, "%s", c);
		ema_table_cell(t, "%s", ema_vv20_pm(jnum(row, "D"), jnum(row, "u_D"), d, sizeof d));
		ema_table_cell(t, "%s", v[n]);
		ema_table_end_row(t);
		json_array_append(out, row);
		n++;
	}
	ema_table_note(t, "%zu inconsistent, %zu not discriminating, %zu consistent; hypothesis %s. "
		       "Each row is decided by the uncertainty report (%s, revision %s): inconsistent "
		       "if |E| > 2 u_val, else not discriminating if |D| <= 2 u_val or |S| <= "
		       "2 sqrt(u_num^2 + u_input^2), else consistent. S is the datum's own processing "
		       "(FFT peaks of the record experimental_data/processing.json states); S_exact and "
		       "the causes are in the validation section below.", cnt[0], cnt[1], cnt[2],
		       jstr(json_array_get(out, 0), "hypothesis"), path, jstr(uq, "revision"));
	json_object_set_new(sum, "source", json_string(path));
	json_object_set_new(sum, "rows", out);
	json_object_set_new(sum, "conclusion", json_string(sent));
	json_object_set_new(sum, "counts", json_pack("{s:I,s:I,s:I}", "inconsistent",
		(json_int_t)cnt[0], "not discriminating", (json_int_t)cnt[1], "consistent",
		(json_int_t)cnt[2]));
	json_decref(uq);
	return 0;
}

int ema_report_section_summary(report *r, ema_doc *doc, json_t *res)
{
	json_t *sum = json_object();
	int sign[3], nmatch = 0;

	ema_doc_h2(doc, "Summary: the published numbers against the model");
	vv20_screen(r, doc, sum);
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
		ema_doc_p(doc, "The paper's harmonic pattern with the spall (%s, simulated) holds in the "
			  "exact harmonics of %d of %d channels (each change larger than its u_num).",
			  pat, nmatch, EMA_NDOF);
		json_object_set_new(sum, "pattern", json_pack("{s:s,s:i}", "published", pat,
			"channels_holding", nmatch));
	}
	ema_error_clear();
	if (r->o->quick)
		ema_doc_p(doc, "QUICK MODE: each case runs %g s instead of the paper's 10 s.",
			  r->t_end);
	ema_doc_link(doc, "../verification/verification.html",
		     "The verification report: order of accuracy, solution verification and "
		     "u_num of every quantity");
	json_object_set_new(res, "summary", sum);
	return EMA_OK;
}
