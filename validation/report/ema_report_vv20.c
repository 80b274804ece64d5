/* ema_report_vv20.c - the report's validation section: the ASME V&V 20
 * verdict of every published quantity, read from the uncertainty report
 * of record (reports/uncertainty/uq.json, written by `emaref uq`; its
 * "vv20" array), with a link to that report.  Without it the section says
 * so and names the command: the verdict needs the input uncertainty,
 * which only the study computes. */
#include "ema_report_priv.h"

#include "ema_doc.h"

#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

static const char *num(json_t *o, const char *k, char *buf)
{
	json_t *v = json_object_get(o, k);
	if (json_is_number(v))
		snprintf(buf, 32, "%.4g", json_number_value(v));
	else
		snprintf(buf, 32, "-");
	return buf;
}

void ema_report_section_validation(report *r, ema_doc *doc, json_t *res)
{
	char path[1200], b[6][32];
	json_t *out = json_object();
	if (r->o->uq)
		snprintf(path, sizeof path, "%s", r->o->uq);
	else
		snprintf(path, sizeof path, "%s/../uncertainty/uq.json", r->o->out);
	json_t *uq = json_load_file(path, 0, NULL);
	json_t *rows = uq ? json_object_get(uq, "vv20") : NULL;
	ema_doc_h2(doc, "Validation (ASME V&V 20)");
	json_object_set_new(out, "source", json_string(path));
	if (!json_is_array(rows) || !json_array_size(rows)) {
		ema_doc_p(doc, "No uncertainty report at %s: the validation verdict (E = S - D against "
			  "u_val = sqrt(u_num^2 + u_input^2 + u_D^2)) needs the input uncertainty of the "
			  "assumed parameters, which `emaref uq` computes (`make reports` writes it to "
			  "reports/uncertainty/).", path);
		json_object_set_new(out, "rows", json_null());
		json_object_set_new(res, "validation", out);
		json_decref(uq);
		return;
	}
	const char *cmd = json_string_value(json_object_get(uq, "command"));
	const char *date = json_string_value(json_object_get(uq, "date"));
	ema_doc_p(doc, "Every published quantity against the model with its whole uncertainty: S the model "
		  "at the nominal parameters, D the published value, E = S - D, u_val from the "
		  "numerical (u_num), input (u_input: the assumed parameters over their ranges) and "
		  "data (u_D) uncertainties. |E| <= 2 u_val is consistent; otherwise a model-form or "
		  "specification error is indicated. From the uncertainty report (`%s`, %s).",
		  cmd ? cmd : "emaref uq", date ? date : "date not recorded");
	ema_table *t = ema_doc_table(doc, 7, "V&V 20 verdict of every published quantity");
	const char *hd[7] = { "quantity", "source", "S (model)", "D (published)", "E = S - D",
			      "u_val", "verdict" };
	for (int i = 0; i < 7; i++)
		ema_table_cell(t, "%s", hd[i]);
	ema_table_end_row(t);
	size_t i, consistent = 0;
	json_t *row, *jr = json_array();
	json_array_foreach(rows, i, row) {
		const char *q = json_string_value(json_object_get(row, "quantity"));
		const char *src = json_string_value(json_object_get(row, "source"));
		const char *v = json_string_value(json_object_get(row, "verdict"));
		ema_table_cell(t, "%s", q ? q : "?");
		ema_table_cell(t, "%s", src ? src : "?");
		ema_table_cell(t, "%s", num(row, "S", b[0]));
		ema_table_cell(t, "%s", num(row, "D", b[1]));
		ema_table_cell(t, "%s", num(row, "E", b[2]));
		ema_table_cell(t, "%s", num(row, "u_val", b[3]));
		ema_table_cell(t, "%s", v ? v : "?");
		ema_table_end_row(t);
		consistent += v && !strcmp(v, "consistent");
		json_array_append(jr, row);
	}
	ema_table_note(t, "%zu of %zu quantities consistent.", consistent, json_array_size(rows));
	ema_doc_link(doc, "../uncertainty/uq.html",
		     "The uncertainty report: ranges of the assumed parameters, sensitivities, Sobol "
		     "indices, propagation, identifiability, calibration");
	json_object_set_new(out, "rows", jr);
	json_object_set_new(out, "consistent", json_integer((json_int_t)consistent));
	json_object_set_new(res, "validation", out);
	json_decref(uq);
}
