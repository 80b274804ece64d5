/* ema_conf_out.c - the outputs of a conformance run (ema_conformance.h):
 * conformance.json (schema emaref-conformance/1); conformance.md and
 * conformance.html through ema_doc (validation/output/, whose tables refuse
 * a misshapen row) with the verdict first ("conforms on N of M cases, at
 * least d digits"), then the case x quantity table and, per failing case,
 * the place of each failing quantity's worst error and the ingredients the
 * case is sensitive to (the suite's mutation study); JUnit XML (one
 * testcase per case and quantity) for a candidate's own CI. */
#include "ema_conformance.h"

#include "ema_doc.h"
#include "ema_error.h"
#include "ema_io.h"
#include "ema_json.h"
#include "ema_results.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

json_t *ema_conf_json(const ema_conf_result *r)
{
	json_t *j = json_object(), *cases = json_array();

	json_object_set_new(j, "schema", json_string(EMA_CONF_SCHEMA));
	for (size_t i = 0; i < r->n; i++) {
		const ema_conf_case_res *c = &r->cases[i];
		json_t *qs = json_array();
		for (int q = 0; q < EMA_CONF_NQ; q++) {
			const ema_conf_qres *x = &c->q[q];
			if (!x->asked)
				continue;
			json_array_append_new(qs, json_pack("{s:s,s:s,s:o,s:o,s:o,s:s,s:o,s:s}",
				"name", ema_conf_q_name(q), "status", ema_conf_status_name(x->status),
				"digits", ema_json_finite(x->digits), "max_abs",
				ema_json_finite(x->max_abs), "margin", ema_json_finite(x->margin),
				"where", x->where,
				"pass", x->status == EMA_CONF_PASS ? json_true()
					: x->status == EMA_CONF_NOT_ATTEMPTED ? json_null() : json_false(),
				"message", x->message));
		}
		json_t *sens = c->sens_known ? json_array() : json_null();
		for (size_t k = 0; c->sens_known && k < c->n_sens; k++)
			json_array_append_new(sens, json_pack("{s:s,s:s,s:s,s:o}", "mutant",
				c->sens[k].mutant, "ingredient", c->sens[k].ingredient, "quantity",
				ema_conf_q_name(c->sens[k].q), "margin",
				ema_json_finite(c->sens[k].margin)));
		json_array_append_new(cases, json_pack("{s:s,s:s,s:s,s:o,s:f,s:i,s:s,s:o,s:s}",
			"id", c->id, "description", c->description, "status",
			ema_conf_status_name(c->status), "quantities", qs, "wall_time_s", c->wall_s,
			"candidate_exit", c->exit_code, "candidate_log", c->stderr_file,
			"sensitive_to", sens, "sensitivity_note", c->sens_note));
	}
	json_object_set_new(j, "cases", cases);
	json_object_set_new(j, "summary", json_pack("{s:I,s:I,s:I,s:I,s:I,s:o,s:b,s:i}",
		"cases", (json_int_t)r->n, "passed", (json_int_t)r->passed, "failed",
		(json_int_t)r->failed, "not_attempted", (json_int_t)r->not_attempted, "errors",
		(json_int_t)r->errors, "min_digits",
		r->passed + r->failed ? ema_json_finite(r->min_digits) : json_null(),
		"require", r->require, "exit_code", ema_conf_exit_code(r)));
	return j;
}

static void verdict(const ema_conf_result *r, char *buf, size_t n)
{
	size_t att = r->n - r->not_attempted;
	if (att == 0)
		snprintf(buf, n, "not attempted: the candidate wrote no output for any of the %zu cases",
			 r->n);
	else
		snprintf(buf, n, "conforms on %zu of %zu cases, at least %.1f digits (%zu failed, "
			 "%zu not attempted, %zu unusable)", r->passed, r->n, r->min_digits, r->failed,
			 r->not_attempted, r->errors);
}

/* one cell of the case x quantity table */
static void cell(ema_table *t, const ema_conf_qres *x)
{
	if (!x->asked)
		ema_table_cell(t, "-");
	else if (x->status == EMA_CONF_PASS && !isfinite(x->digits))	/* the outcome */
		ema_table_cell(t, "pass");
	else if (x->status == EMA_CONF_PASS)
		ema_table_cell(t, "pass %.1f", x->digits);
	else if (x->status == EMA_CONF_FAIL && isfinite(x->digits))
		ema_table_cell(t, "**FAIL** %.1f", x->digits);
	else if (x->status == EMA_CONF_FAIL)
		ema_table_cell(t, "**FAIL**");
	else
		ema_table_cell(t, "%s", ema_conf_status_name(x->status));
}

static int failing(ema_conf_status s)
{
	return s == EMA_CONF_FAIL || s == EMA_CONF_ERROR;
}

/* A failing case: where each failing quantity's worst error is, and what
 * the case is sensitive to. */
static void doc_failing_case(ema_doc *d, const ema_conf_case_res *c)
{
	ema_table *t;
	char cap[160];

	ema_doc_h3(d, "%s (%s)", c->id, ema_conf_status_name(c->status));
	ema_doc_p(d, "%s.", c->description);
	snprintf(cap, sizeof cap, "%s: the worst error of each failing quantity", c->id);
	t = ema_doc_table(d, 5, cap);
	ema_table_cell(t, "quantity");
	ema_table_cell(t, "status");
	ema_table_cell(t, "worst item (largest |d| / limit), where");
	ema_table_cell(t, "its |d| / limit");
	ema_table_cell(t, "max |d| of any item");
	ema_table_end_row(t);
	for (int q = 0; q < EMA_CONF_NQ; q++) {
		const ema_conf_qres *x = &c->q[q];
		if (!failing(x->status))
			continue;
		ema_table_cell(t, "%s", ema_conf_q_name(q));
		ema_table_cell(t, "%s", ema_conf_status_name(x->status));
		ema_table_cell(t, "%s", x->where[0] ? x->where : "-");
		if (isfinite(x->margin))
			ema_table_cell(t, "%.3g", x->margin);
		else
			ema_table_cell(t, "-");
		if (isfinite(x->max_abs))
			ema_table_cell(t, "%.3g", x->max_abs);
		else
			ema_table_cell(t, "-");
		ema_table_end_row(t);
	}
	for (int q = 0; q < EMA_CONF_NQ; q++)
		if (failing(c->q[q].status) && c->q[q].message[0])
			ema_doc_li(d, "%s: %s", ema_conf_q_name(q), c->q[q].message);
	if (!c->sens_known) {
		ema_doc_p(d, "Sensitive to: %s.", c->sens_note);
		return;
	}
	if (c->n_sens == 0) {
		ema_doc_p(d, "Sensitive to: none of the mutation study's ingredients (%s).",
			  c->sens_note);
		return;
	}
	snprintf(cap, sizeof cap, "%s is sensitive to (the mutants it catches)", c->id);
	t = ema_doc_table(d, 4, cap);
	ema_table_cell(t, "mutant");
	ema_table_cell(t, "ingredient");
	ema_table_cell(t, "caught first by");
	ema_table_cell(t, "times its limit");
	ema_table_end_row(t);
	for (size_t k = 0; k < c->n_sens; k++) {
		ema_table_cell(t, "%s", c->sens[k].mutant);
		ema_table_cell(t, "%s", c->sens[k].ingredient);
		ema_table_cell(t, "%s", ema_conf_q_name(c->sens[k].q));
		if (isfinite(c->sens[k].margin))
			ema_table_cell(t, "%.3g", c->sens[k].margin);
		else
			ema_table_cell(t, "-");
		ema_table_end_row(t);
	}
	ema_table_note(t, "Sensitivity %s.", c->sens_note);
}

/* The report's document: the verdict first, the case x quantity table,
 * then each failing or unusable case. */
static ema_doc *doc_build(const ema_conf_result *r)
{
	ema_doc *d = ema_doc_new("emaref conformance");
	ema_table *t;
	char v[512];

	if (!d)
		return NULL;
	verdict(r, v, sizeof v);
	ema_doc_p(d, "**Verdict: %s.**", v);
	ema_doc_p(d, "Per case and quantity: pass or FAIL and the significant correct digits "
		  "(emaref compare's, capped by the reference's own agreeing digits); - not asked "
		  "by the case.");
	t = ema_doc_table(d, 2 + EMA_CONF_NQ, "Cases and quantities");
	ema_table_cell(t, "case");
	ema_table_cell(t, "status");
	for (int q = 0; q < EMA_CONF_NQ; q++)
		ema_table_cell(t, "%s", ema_conf_q_name(q));
	ema_table_end_row(t);
	for (size_t i = 0; i < r->n; i++) {
		const ema_conf_case_res *c = &r->cases[i];
		ema_table_cell(t, "%s", c->id);
		ema_table_cell(t, "%s", ema_conf_status_name(c->status));
		for (int q = 0; q < EMA_CONF_NQ; q++)
			cell(t, &c->q[q]);
		ema_table_end_row(t);
	}
	ema_doc_h2(d, "Failing and unusable cases");
	if (!r->failed && !r->errors)
		ema_doc_p(d, "None.");
	for (size_t i = 0; i < r->n; i++)
		if (failing(r->cases[i].status))
			doc_failing_case(d, &r->cases[i]);
	return d;
}

/* text for HTML and XML */
static void esc(FILE *f, const char *s)
{
	for (; *s; s++)
		switch (*s) {
		case '<': fputs("&lt;", f); break;
		case '>': fputs("&gt;", f); break;
		case '&': fputs("&amp;", f); break;
		case '"': fputs("&quot;", f); break;
		default: fputc(*s, f);
		}
}

/* commit a written output, or abort it when a write failed */
static int finish(ema_out *o, const char *path)
{
	if (ferror(o->f)) {
		ema_out_abort(o);
		return EMA_ERROR(EMA_EIO, "%s: write failed", path);
	}
	return ema_out_commit(o);
}

static int write_junit(const ema_conf_result *r, const char *path)
{
	ema_out o;
	size_t tests = 0, fails = 0, skipped = 0, errors = 0;
	int rc;

	for (size_t i = 0; i < r->n; i++)
		for (int q = 0; q < EMA_CONF_NQ; q++) {
			const ema_conf_qres *x = &r->cases[i].q[q];
			if (!x->asked)
				continue;
			tests++;
			fails += x->status == EMA_CONF_FAIL;
			skipped += x->status == EMA_CONF_NOT_ATTEMPTED;
			errors += x->status == EMA_CONF_ERROR;
		}
	if ((rc = ema_out_open(&o, path)))
		return rc;
	fprintf(o.f, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites>\n"
		"<testsuite name=\"emaref-conformance\" tests=\"%zu\" failures=\"%zu\" "
		"errors=\"%zu\" skipped=\"%zu\">\n", tests, fails, errors, skipped);
	for (size_t i = 0; i < r->n; i++) {
		const ema_conf_case_res *c = &r->cases[i];
		for (int q = 0; q < EMA_CONF_NQ; q++) {
			const ema_conf_qres *x = &c->q[q];
			if (!x->asked)
				continue;
			fprintf(o.f, "  <testcase classname=\"%s\" name=\"%s\" time=\"%.3f\">", c->id,
				ema_conf_q_name(q), c->wall_s);
			if (x->status == EMA_CONF_FAIL || x->status == EMA_CONF_ERROR) {
				fprintf(o.f, "<%s message=\"", x->status == EMA_CONF_FAIL ? "failure"
								: "error");
				esc(o.f, x->message);
				fprintf(o.f, "\"/>");
			} else if (x->status == EMA_CONF_NOT_ATTEMPTED) {
				fprintf(o.f, "<skipped message=\"");
				esc(o.f, x->message);
				fprintf(o.f, "\"/>");
			}
			fprintf(o.f, "</testcase>\n");
		}
	}
	fprintf(o.f, "</testsuite>\n</testsuites>\n");
	return finish(&o, path);
}

int ema_conf_write(const ema_conf_result *r, const char *dir, const char *junit)
{
	char p[4200];
	ema_doc *d;
	json_t *j;
	int rc;

	if ((rc = ema_mkdir_p(dir)))
		return rc;
	j = ema_conf_json(r);
	snprintf(p, sizeof p, "%s/conformance.json", dir);
	rc = ema_json_write(j, p);
	json_decref(j);
	if (rc)
		return rc;
	if (!(d = doc_build(r)) || ema_doc_failed(d)) {
		ema_doc_free(d);
		return EMA_ERROR(EMA_ENOMEM, "out of memory while building the conformance report");
	}
	snprintf(p, sizeof p, "%s/conformance.md", dir);
	if (!(rc = ema_doc_write_md(d, p))) {
		snprintf(p, sizeof p, "%s/conformance.html", dir);
		rc = ema_doc_write_html(d, p);
	}
	ema_doc_free(d);
	if (rc)
		return rc;
	return junit ? write_junit(r, junit) : 0;
}
