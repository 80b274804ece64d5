/* ema_conf_out.c - the outputs of a conformance run (ema_conformance.h):
 * conformance.json (schema emaref-conformance/1), conformance.md and
 * conformance.html with the verdict first ("conforms on N of M cases, at
 * least d digits"), then the case x quantity table and, per failing case,
 * where its worst error is; JUnit XML (one testcase per case and
 * quantity) for a candidate's own CI. */
#include "ema_conformance.h"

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
		json_array_append_new(cases, json_pack("{s:s,s:s,s:s,s:o,s:f,s:i,s:s,s:s}", "id",
			c->id, "description", c->description, "status",
			ema_conf_status_name(c->status), "quantities", qs, "wall_time_s", c->wall_s,
			"candidate_exit", c->exit_code, "candidate_log", c->stderr_file,
			"sensitive_to", c->sensitive));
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

static void cell(FILE *f, const ema_conf_qres *x, int html)
{
	if (!x->asked)
		fputs(html ? "<td></td>" : " |", f);
	else if (x->status == EMA_CONF_PASS && !isfinite(x->digits))	/* the outcome */
		fputs(html ? "<td class=\"pass\">pass</td>" : " pass |", f);
	else if ((x->status == EMA_CONF_PASS || x->status == EMA_CONF_FAIL) && html)
		fprintf(f, "<td class=\"%s\">%s %.1f</td>", ema_conf_status_name(x->status),
			x->status == EMA_CONF_PASS ? "pass" : "FAIL", x->digits);
	else if (x->status == EMA_CONF_PASS || x->status == EMA_CONF_FAIL)
		fprintf(f, " %s %.1f |", x->status == EMA_CONF_PASS ? "pass" : "FAIL", x->digits);
	else
		fprintf(f, html ? "<td class=\"na\">%s</td>" : " %s |", ema_conf_status_name(x->status));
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

static int write_md(const ema_conf_result *r, const char *path)
{
	ema_out o;
	char v[512];
	int rc;

	if ((rc = ema_out_open(&o, path)))
		return rc;
	verdict(r, v, sizeof v);
	fprintf(o.f, "# emaref conformance\n\n**Verdict: %s.**\n\n", v);
	fprintf(o.f, "Per case and quantity: pass or FAIL and the significant correct digits "
		"(emaref compare's, capped by the reference's own agreeing digits).\n\n");
	fprintf(o.f, "| case | status |");
	for (int q = 0; q < EMA_CONF_NQ; q++)
		fprintf(o.f, " %s |", ema_conf_q_name(q));
	fprintf(o.f, "\n|---|---|");
	for (int q = 0; q < EMA_CONF_NQ; q++)
		fprintf(o.f, "---|");
	fputc('\n', o.f);
	for (size_t i = 0; i < r->n; i++) {
		const ema_conf_case_res *c = &r->cases[i];
		fprintf(o.f, "| %s | %s |", c->id, ema_conf_status_name(c->status));
		for (int q = 0; q < EMA_CONF_NQ; q++)
			cell(o.f, &c->q[q], 0);
		fputc('\n', o.f);
	}
	fprintf(o.f, "\n## Failing and unusable cases\n\n");
	for (size_t i = 0; i < r->n; i++) {
		const ema_conf_case_res *c = &r->cases[i];
		if (c->status != EMA_CONF_FAIL && c->status != EMA_CONF_ERROR)
			continue;
		fprintf(o.f, "- **%s** (%s); a failure here points at: %s\n", c->id, c->description,
			c->sensitive);
		for (int q = 0; q < EMA_CONF_NQ; q++)
			if (c->q[q].status == EMA_CONF_FAIL || c->q[q].status == EMA_CONF_ERROR)
				fprintf(o.f, "  - %s: %s\n", ema_conf_q_name(q), c->q[q].message);
	}
	if (!r->failed && !r->errors)
		fprintf(o.f, "None.\n");
	return finish(&o, path);
}

static int write_html(const ema_conf_result *r, const char *path)
{
	ema_out o;
	char v[512];
	int rc;

	if ((rc = ema_out_open(&o, path)))
		return rc;
	verdict(r, v, sizeof v);
	fprintf(o.f, "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
		"<title>emaref conformance</title><style>body{font-family:sans-serif;margin:2em}"
		"table{border-collapse:collapse}td,th{border:1px solid #999;padding:2px 6px}"
		".pass{background:#cfc}.fail{background:#fcc}.na{color:#777}"
		".verdict{font-size:1.3em;font-weight:bold}.table-wrap{overflow-x:auto;max-width:100%%}"
		"@media print{body{margin:0;font-size:10pt}.table-wrap{overflow:visible}"
		"table{font-size:6.5pt;width:100%%}}</style></head><body>\n"
		"<h1>emaref conformance</h1>\n<p class=\"verdict\" id=\"verdict\">");
	esc(o.f, v);
	fprintf(o.f, "</p>\n<div class=\"table-wrap\"><table id=\"cases\"><tr><th>case</th>"
		"<th>status</th>");
	for (int q = 0; q < EMA_CONF_NQ; q++)
		fprintf(o.f, "<th>%s</th>", ema_conf_q_name(q));
	fprintf(o.f, "</tr>\n");
	for (size_t i = 0; i < r->n; i++) {
		const ema_conf_case_res *c = &r->cases[i];
		fprintf(o.f, "<tr><td title=\"");
		esc(o.f, c->description);
		fprintf(o.f, "\">%s</td><td>%s</td>", c->id, ema_conf_status_name(c->status));
		for (int q = 0; q < EMA_CONF_NQ; q++)
			cell(o.f, &c->q[q], 1);
		fprintf(o.f, "</tr>\n");
	}
	fprintf(o.f, "</table></div>\n<h2>Failing and unusable cases</h2>\n<ul>\n");
	for (size_t i = 0; i < r->n; i++) {
		const ema_conf_case_res *c = &r->cases[i];
		for (int q = 0; q < EMA_CONF_NQ; q++)
			if (c->q[q].status == EMA_CONF_FAIL || c->q[q].status == EMA_CONF_ERROR) {
				fprintf(o.f, "<li><b>%s</b> %s: ", c->id, ema_conf_q_name(q));
				esc(o.f, c->q[q].message);
				fprintf(o.f, " <i>(points at: ");
				esc(o.f, c->sensitive);
				fprintf(o.f, ")</i></li>\n");
			}
	}
	if (!r->failed && !r->errors)
		fprintf(o.f, "<li>None.</li>\n");
	fprintf(o.f, "</ul>\n</body></html>\n");
	return finish(&o, path);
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
	snprintf(p, sizeof p, "%s/conformance.md", dir);
	if ((rc = write_md(r, p)))
		return rc;
	snprintf(p, sizeof p, "%s/conformance.html", dir);
	if ((rc = write_html(r, p)))
		return rc;
	return junit ? write_junit(r, junit) : 0;
}
