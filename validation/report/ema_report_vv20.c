/* ema_report_vv20.c - the V&V 20 verdict rule (ema_vv20.h) and the
 * report's validation section: the ASME V&V 20
 * verdict of every published quantity, read from the uncertainty report
 * of record (reports/uncertainty/uq.json, written by `emaref uq`; its
 * "vv20" array), with a link to that report.  Without it the section says
 * so and names the command: the verdict needs the input uncertainty,
 * which only the study computes. */
#include "ema_report_priv.h"

#include "ema_doc.h"
#include "ema_vv20.h"

#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- the verdict (ema_vv20.h) ------------------------------------------ */

static double z0(double u)
{
	return isfinite(u) ? u : 0;
}

void ema_vv20_decide(ema_vv20 *v)
{
	double un = z0(v->u_num), ui = z0(v->u_input), ud = z0(v->u_D);
	/* the input term of the 2-sigma intervals: 2 u_input, or the central
	 * 95 % interval's half-width of a far-from-normal sample */
	double wi = isfinite(v->h95) ? v->h95 : 2 * ui;
	v->E = v->S - v->D;
	v->u_val = sqrt(un * un + ui * ui + ud * ud);
	v->k_val = sqrt(4 * un * un + wi * wi + 4 * ud * ud);
	v->ratio = v->u_val > 0 ? fabs(v->E) / v->u_val : INFINITY;
	double w_model = sqrt(4 * un * un + wi * wi);
	if (!isfinite(v->S) || !isfinite(v->D)) {
		v->verdict = EMA_VV20_INCONSISTENT;
		v->why = isfinite(v->S) ? "no datum" : "no model value";
		v->ratio = NAN;
	} else if (fabs(v->E) > v->k_val) {
		v->verdict = EMA_VV20_INCONSISTENT;
		v->why = "|E| > 2 u_val";
	} else if (fabs(v->D) <= v->k_val) {
		v->verdict = EMA_VV20_NOT_DISCRIMINATING;
		v->why = "|D| <= 2 u_val: the datum is not distinguishable from 0";
	} else if (fabs(v->S) <= w_model) {
		v->verdict = EMA_VV20_NOT_DISCRIMINATING;
		v->why = "|S| <= 2 sqrt(u_num^2 + u_input^2): the model value is not "
			 "distinguishable from 0";
	} else {
		v->verdict = EMA_VV20_CONSISTENT;
		v->why = "|E| <= 2 u_val, D and S both resolved from 0";
	}
}

static int cmp_d(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;
	return (x > y) - (x < y);
}

int ema_vv20_far_from_normal(const double *x, size_t n, double *skew, double *exkurt,
			     double *h95)
{
	double *v = malloc((n ? n : 1) * sizeof *v);
	size_t m = 0;
	*skew = *exkurt = *h95 = NAN;
	if (!v)
		return -1;
	for (size_t i = 0; i < n; i++)
		if (isfinite(x[i]))
			v[m++] = x[i];
	if (m < 8) {
		free(v);
		return -1;
	}
	double mean = 0, m2 = 0, m3 = 0, m4 = 0;
	for (size_t i = 0; i < m; i++)
		mean += v[i];
	mean /= m;
	for (size_t i = 0; i < m; i++) {
		double d = v[i] - mean, d2 = d * d;
		m2 += d2;
		m3 += d2 * d;
		m4 += d2 * d2;
	}
	m2 /= m;
	m3 /= m;
	m4 /= m;
	*skew = m2 > 0 ? m3 / pow(m2, 1.5) : 0;
	*exkurt = m2 > 0 ? m4 / (m2 * m2) - 3 : 0;
	qsort(v, m, sizeof *v, cmp_d);
	/* the 2.5 and 97.5 % order statistics (nearest rank) */
	size_t lo = (size_t)floor(0.025 * (double)(m - 1) + 0.5);
	size_t hi = (size_t)floor(0.975 * (double)(m - 1) + 0.5);
	*h95 = 0.5 * (v[hi] - v[lo]);
	free(v);
	return fabs(*skew) > 1 || fabs(*exkurt) > 2;
}

const char *ema_vv20_pm(double S, double u, char *buf, size_t n)
{
	if (!isfinite(S))
		snprintf(buf, n, "-");
	else if (!isfinite(u) || !(u > 0))
		snprintf(buf, n, "%.6g ± %s", S, isfinite(u) ? "0" : "-");
	else {
		int dec = 1 - (int)floor(log10(u));
		if (dec < 0)
			dec = 0;
		if (dec > 12)
			snprintf(buf, n, "%.10g ± %.2g", S, u);
		else
			snprintf(buf, n, "%.*f ± %.*f", dec, S, dec, u);
	}
	return buf;
}

static void list(char *buf, size_t nb, size_t n, const char *const *quantity,
		 const char *const *source, const char *const *verdict, const int *primary,
		 const char *which)
{
	size_t l = strlen(buf), k = 0;
	for (size_t i = 0; i < n && l + 1 < nb; i++) {
		if ((primary && !primary[i]) || !verdict[i] || strcmp(verdict[i], which))
			continue;
		if (k++ < 4)	/* four named, the rest counted: one readable sentence */
			snprintf(buf + l, nb - l, "%s%s, %s", k > 1 ? "; " : "", quantity[i], source[i]);
		l = strlen(buf);
	}
	if (k > 4 && l + 1 < nb)
		snprintf(buf + l, nb - l, "; and %zu more", k - 4);
}

void ema_vv20_conclude(size_t n, const char *const *quantity, const char *const *source,
		       const char *const *verdict, const int *primary, size_t count[3],
		       char *buf, size_t nb)
{
	static const char *const word[3] = { EMA_VV20_INCONSISTENT, EMA_VV20_NOT_DISCRIMINATING,
					     EMA_VV20_CONSISTENT };
	size_t all = 0;
	count[0] = count[1] = count[2] = 0;
	for (size_t i = 0; i < n; i++) {
		if (primary && !primary[i])
			continue;
		all++;
		for (int w = 0; w < 3; w++)
			count[w] += verdict[i] && !strcmp(verdict[i], word[w]);
	}
	buf[0] = 0;
	if (!all) {
		snprintf(buf, nb, "No comparison was made.");
		return;
	}
	if (count[0]) {
		snprintf(buf, nb, "The model is inconsistent with %zu of the %zu comparisons (", count[0],
			 all);
		list(buf, nb, n, quantity, source, verdict, primary, word[0]);
		size_t l = strlen(buf);
		snprintf(buf + l, nb - l, "); %zu cannot tell it right or wrong and %zu %s consistent.",
			 count[1], count[2], count[2] == 1 ? "is" : "are");
	} else if (!count[2]) {
		snprintf(buf, nb, "None of the %zu comparisons discriminates: the published data, with "
			 "their uncertainties, cannot tell the model right or wrong.", all);
	} else {
		snprintf(buf, nb, "No comparison contradicts the model; %zu of %zu discriminate and are "
			 "consistent (", count[2], all);
		list(buf, nb, n, quantity, source, verdict, primary, word[2]);
		size_t l = strlen(buf);
		snprintf(buf + l, nb - l, "), the other %zu cannot tell it right or wrong.", count[1]);
	}
}

/* ---- the report's section -------------------------------------------------- */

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
	ema_doc_p(doc, "Every comparison of a published datum with the model, with its whole "
		  "uncertainty (the table the summary at the top reads): S the model at the nominal "
		  "parameters processed as the datum was, S_exact its exact harmonics, D the datum, "
		  "E = S - D, u_val = sqrt(u_num^2 + u_input^2 + u_D^2), ratio |E|/u_val. Verdict, in "
		  "this order: inconsistent if |E| > 2 u_val; not discriminating if |D| <= 2 u_val or "
		  "|S| <= 2 sqrt(u_num^2 + u_input^2); else consistent. From the uncertainty report "
		  "(`%s`, %s).", cmd ? cmd : "emaref uq", date ? date : "date not recorded");
	ema_table *t = ema_doc_table(doc, 8, "V&V 20 verdict of every comparison");
	const char *hd[8] = { "quantity", "source", "S", "S_exact", "D", "u_val", "verdict",
			      "cause" };
	for (int i = 0; i < 8; i++)
		ema_table_cell(t, "%s", hd[i]);
	ema_table_end_row(t);
	size_t i, cnt[3] = { 0, 0, 0 };
	json_t *row, *jr = json_array();
	json_array_foreach(rows, i, row) {
		const char *q = json_string_value(json_object_get(row, "quantity"));
		const char *src = json_string_value(json_object_get(row, "source"));
		const char *v = json_string_value(json_object_get(row, "verdict"));
		const char *c = json_string_value(json_object_get(row, "cause"));
		ema_table_cell(t, "%s", q ? q : "?");
		ema_table_cell(t, "%s", src ? src : "?");
		ema_table_cell(t, "%s", num(row, "S", b[0]));
		ema_table_cell(t, "%s", num(row, "S_exact", b[1]));
		ema_table_cell(t, "%s", num(row, "D", b[2]));
		ema_table_cell(t, "%s", num(row, "u_val", b[3]));
		ema_table_cell(t, "%s", v ? v : "?");
		ema_table_cell(t, "%s", c ? c : "");
		ema_table_end_row(t);
		cnt[0] += v && !strcmp(v, EMA_VV20_INCONSISTENT);
		cnt[1] += v && !strcmp(v, EMA_VV20_NOT_DISCRIMINATING);
		cnt[2] += v && !strcmp(v, EMA_VV20_CONSISTENT);
		json_array_append(jr, row);
	}
	ema_table_note(t, "%zu inconsistent, %zu not discriminating, %zu consistent of %zu.", cnt[0],
		       cnt[1], cnt[2], json_array_size(rows));
	ema_doc_link(doc, "../uncertainty/uq.html",
		     "The uncertainty report: ranges of the assumed parameters, sensitivities, Sobol "
		     "indices, propagation, identifiability, calibration");
	json_object_set_new(out, "rows", jr);
	json_object_set_new(out, "consistent", json_integer((json_int_t)cnt[2]));
	json_object_set_new(res, "validation", out);
	json_decref(uq);
}
