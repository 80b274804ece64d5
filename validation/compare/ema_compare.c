/* ema_compare.c - candidate results against emaref's references (see
 * ema_compare.h for the formats, the measures and the pass rule).
 *
 * Method.  The reference is read first (its samples CSV fully, as doubles:
 * the *_f64 columns of a shipped reference solution, which are the nearest
 * doubles of its certified decimals), then the candidate is streamed line
 * by line and checked as it is read, so every malformed field is reported
 * with its line and column.  The significant-digit measure is the
 * "mixed error" of the IVP Test Set (F. Mazzia, C. Magherini, Test Set for
 * IVP Solvers, release 2.4, §I.4): scd = -log10 max_i |d_i| / (atol/rtol
 * + |ref_i|).  The readers of the reference and of the candidate are in
 * ema_compare_read.c; what the two files share is in ema_compare_priv.h.
 */
#include "ema_compare_priv.h"

#include "ema_csv.h"
#include "ema_error.h"
#include "ema_json.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

const char *ema_cmp_quantity_name(enum ema_cmp_quantity q)
{
	switch (q) {
	case EMA_CMP_SAMPLES: return "samples";
	case EMA_CMP_HARMONICS: return "harmonics";
	case EMA_CMP_FC: return "fc";
	default: return "auto";
	}
}

int ema_cmp_quantity_parse(const char *s, enum ema_cmp_quantity *q)
{
	static const enum ema_cmp_quantity all[] = {
		EMA_CMP_AUTO, EMA_CMP_SAMPLES, EMA_CMP_HARMONICS, EMA_CMP_FC };
	for (size_t i = 0; i < sizeof all / sizeof all[0]; i++)
		if (!strcmp(s, ema_cmp_quantity_name(all[i]))) {
			*q = all[i];
			return 0;
		}
	return EMA_ERROR(EMA_ECONFIG, "--quantity %s: must be samples, harmonics, fc or auto", s);
}

void ema_cmp_opts_default(ema_cmp_opts *o)
{
	o->quantity = EMA_CMP_AUTO;
	o->tol_rel = 1e-6;
	o->tol_abs = 0;
	o->tol_rms = 1e-5;
	o->scd_ratio = 0;
	o->ref_case = "normal";
	o->subset = 0;
	o->window = 0;
	o->fft = 0;
}

/* ---- measures ------------------------------------------------------- */

static void measure(ema_cmp_item *it, const double *ref, const double *cand,
		    const double *t, size_t n, double rms, int is_fc,
		    const ema_cmp_opts *o)
{
	double peak = 0, mixed = 0, ratio;
	size_t worst = 0;

	ratio = o->scd_ratio > 0 ? o->scd_ratio : is_fc ? 1.0 : rms;
	it->count = n;
	it->abs_err = 0;
	it->pass = 1;
	it->margin = -1;
	for (size_t i = 0; i < n; i++) {
		double d = fabs(cand[i] - ref[i]);
		double la = o->tol_abs, lr = o->tol_rel * fabs(ref[i]);
		double lq = is_fc ? 0 : o->tol_rms * rms;
		double lim = fmax(la, fmax(lr, lq));
		double den = ratio + fabs(ref[i]);
		double m = lim > 0 ? d / lim : d > 0 ? INFINITY : 0;
		if (d > lim)
			it->pass = 0;
		if (m > it->margin) {	/* the value nearest to failing decides */
			it->margin = m;
			it->limit = lim;
			snprintf(it->decided_by, sizeof it->decided_by, "%s",
				 lim == lq && lq > 0 ? "rms" : lim == lr && lr > 0 ? "rel" : "abs");
		}
		if (d > it->abs_err || i == 0) {
			it->abs_err = d;
			worst = i;
		}
		peak = fmax(peak, fabs(ref[i]));
		if (d > 0)
			mixed = fmax(mixed, den > 0 ? d / den : INFINITY);
	}
	it->ref = ref[worst];
	it->cand = cand[worst];
	it->t_worst = t ? t[worst] : NAN;
	it->rel_err = it->abs_err == 0 ? 0 : it->abs_err / peak;
	it->rms = is_fc ? NAN : rms;
	it->rms_err = is_fc ? NAN : it->abs_err == 0 ? 0 : it->abs_err / rms;
	it->ratio = ratio;
	it->digits = mixed == 0 ? EMA_CMP_DIGITS_MAX
		     : isfinite(mixed) ? fmin(EMA_CMP_DIGITS_MAX, -log10(mixed))
				       : -EMA_CMP_DIGITS_MAX;
}

static int result_new(ema_cmp_result **res, size_t nmax)
{
	*res = calloc(1, sizeof **res);
	if (!*res || !((*res)->items = calloc(nmax, sizeof(ema_cmp_item)))) {
		free(*res);
		*res = NULL;
		return EMA_ERROR(EMA_ENOMEM, "out of memory");
	}
	return 0;
}

/* A position is taken for co-moving when adding the nominal motion leaves
 * at most this fraction of its error. */
#define COMOVING_FRACTION 1e-3

/* 1 when column q (z_n, theta_s, theta_m or their velocities) of the
 * candidate matches the reference within COMOVING_FRACTION of its error
 * once the nominal motion of MODEL_SPEC §1 is added: a co-moving candidate. */
static int comoving(const cmp_ref *r, int q, const double *cand, size_t n,
		    const ema_cmp_item *it)
{
	static const int cols[] = { 5, 6, 7, 13, 14, 15 };
	double rate, e = 0;
	int k = -1;

	for (int i = 0; i < 6; i++)
		if (cols[i] == q)
			k = i;
	if (k < 0 || !isfinite(r->eta) || !isfinite(r->omega_s))
		return 0;
	rate = (k % 3 == 0 ? r->eta : 1.0) * r->omega_s;
	for (size_t i = 0; i < n; i++) {
		double m = k < 3 ? rate * r->t[i] : rate;
		e = fmax(e, fabs(cand[i] + m - r->col[q][i]));
	}
	return e <= COMOVING_FRACTION * it->abs_err;
}

static int cmp_samples(cmp_ref *r, const char *cand, const ema_cmp_opts *o,
		       ema_cmp_result **res)
{
	cand_samples c = { 0 };
	int rc;

	c.path = cand;
	c.r = r;
	if ((rc = ema_cmp_ref_samples(r)))
		return rc;
	c.nmax = r->n;
	if (o->window > 0) {	/* the reference's samples with t < window */
		c.nmax = 0;
		while (c.nmax < r->n && r->t[c.nmax] < o->window)
			c.nmax++;
		if (c.nmax == 0)
			return EMA_ERROR(EMA_EINPUT, "--window %.17g: no reference sample before it "
					 "(the first is at t = %.17g s)", o->window, r->t[0]);
	}
	if ((rc = ema_cmp_comment_header(cand, c.chdr, sizeof c.chdr)) ||
	    (rc = ema_csv_each(cand, ema_cmp_cand_row, &c)))
		goto out;
	if (c.nf == 0) {
		rc = EMA_ERROR(EMA_EINPUT, "%s: empty file (expected a header row and samples)", cand);
		goto out;
	}
	if (c.n == 0) {
		rc = EMA_ERROR(EMA_EINPUT, "%s: a header but no sample rows", cand);
		goto out;
	}
	if (c.n < EMA_CMP_MIN_ROWS) {
		rc = EMA_ERROR(EMA_EINPUT, "%s: %zu sample row%s; a samples comparison needs "
			       "at least %d (a trajectory, not a point)", cand, c.n,
			       c.n == 1 ? "" : "s", EMA_CMP_MIN_ROWS);
		goto out;
	}
	if (c.n < c.nmax) {	/* every reference sample is required */
		rc = EMA_ERROR(EMA_EINPUT, "%s: %zu sample rows (t = %.17g .. %.17g s), but the reference "
			       "%s has %zu (to t = %.17g s%s): every reference sample is required", cand,
			       c.n, r->t[0], r->t[c.n - 1], r->samples, c.nmax, r->t[c.nmax - 1],
			       o->window > 0 ? ", before --window" : "");
		goto out;
	}
	if (!o->subset) {	/* and every reference column */
		char miss[1024] = "";
		size_t k = 0, nm = 0;
		for (int q = 0; q < NQ; q++)
			if (r->col[q] && c.qcol[q] < 0) {
				if (k < sizeof miss - 64)
					k += (size_t)snprintf(miss + k, sizeof miss - k, "%s%s",
							      nm ? ", " : "", ema_column_name(q));
				nm++;
			}
		if (nm) {
			rc = EMA_ERROR(EMA_EINPUT, "%s: %zu column%s of the reference missing (%s): every "
				       "reference column is required (--subset compares only those given)",
				       cand, nm, nm == 1 ? "" : "s", miss);
			goto out;
		}
	}
	if ((rc = result_new(res, NQ)))
		goto out;
	snprintf((*res)->ref_file, sizeof (*res)->ref_file, "%s", r->samples);
	(*res)->n_rows = c.n;
	(*res)->n_ignored = c.ignored;
	for (int q = 0; q < NQ; q++) {
		ema_cmp_item *it;
		double s = 0;
		if (c.qcol[q] < 0)
			continue;
		it = &(*res)->items[(*res)->n++];
		snprintf(it->name, sizeof it->name, "%s", ema_column_name(q));
		for (size_t i = 0; i < c.n; i++)
			s += r->col[q][i] * r->col[q][i];
		measure(it, r->col[q], c.col[q], r->t, c.n, sqrt(s / (double)c.n), 0, o);
		if (!it->pass)
			it->comoving = comoving(r, q, c.col[q], c.n, it);
	}
out:
	for (int q = 0; q < NQ; q++)
		free(c.col[q]);
	return rc;
}

static int cmp_tables(cmp_ref *r, const char *cand, int fc, const ema_cmp_opts *o,
		      ema_cmp_result **res)
{
	cand_table c = { 0 };
	int rc;

	if (fc ? !r->fc_any : !r->harm_any)
		return EMA_ERROR(EMA_EINPUT, "%s: the reference has no %s: %s",
				 r->json[0] ? r->json : r->samples, fc ? "FC" : "exact harmonics",
				 fc ? r->why_no_fc : r->why_no_harm);
	c.path = cand;
	c.fc = fc;
	if (ema_cmp_ends_with(cand, ".csv")) {
		if ((rc = ema_csv_each(cand, ema_cmp_table_row, &c)))
			return rc;
		if (!c.header)
			return EMA_ERROR(EMA_EINPUT, "%s: empty file (expected the header '%s')",
					 cand, fc ? "channel,fc" : "channel,P1,P2,P3");
	} else if ((rc = ema_cmp_cand_json(cand, fc, o, &c)))
		return rc;
	if ((rc = result_new(res, EMA_NDOF * EMA_NHARM)))
		return rc;
	snprintf((*res)->ref_file, sizeof (*res)->ref_file, "%s", fc ? r->fc_file : r->harm_file);
	for (int ch = 0; !o->subset && ch < EMA_NDOF; ch++)
		if ((fc ? r->fc_have[ch] : r->harm_have[ch]) && !c.have[ch]) {
			ema_cmp_free(*res);
			*res = NULL;
			return EMA_ERROR(EMA_EINPUT, "%s: channel %s of the reference is missing: every "
					 "reference channel is required (--subset compares only those "
					 "given)", cand, ema_channel_names[ch]);
		}
	for (int ch = 0; ch < EMA_NDOF; ch++) {
		if (!c.have[ch])
			continue;
		if (fc ? !r->fc_have[ch] : !r->harm_have[ch]) {
			ema_cmp_free(*res);
			*res = NULL;
			return EMA_ERROR(EMA_EINPUT, "%s: channel %s: the reference %s has no %s for it",
					 cand, ema_channel_names[ch], r->json,
					 fc ? "FC" : "harmonics");
		}
		if (fc) {
			ema_cmp_item *it = &(*res)->items[(*res)->n++];
			snprintf(it->name, sizeof it->name, "%s", ema_channel_names[ch]);
			measure(it, &r->fc[ch], &c.F[ch], NULL, 1, NAN, 1, o);
			continue;
		}
		double s = 0;
		for (int h = 0; h < EMA_NHARM; h++)
			s += r->P[ch][h] * r->P[ch][h];
		for (int h = 0; h < EMA_NHARM; h++) {
			ema_cmp_item *it = &(*res)->items[(*res)->n++];
			snprintf(it->name, sizeof it->name, "%s P%d", ema_channel_names[ch], h + 1);
			measure(it, &r->P[ch][h], &c.P[ch][h], NULL, 1, sqrt(s / 2), 0, o);
		}
	}
	return 0;
}

/* The quantity a candidate holds, from its form. */
static int detect(const char *cand, enum ema_cmp_quantity *q)
{
	char h[4096];
	int rc;

	if (ema_cmp_is_dir(cand)) {
		*q = EMA_CMP_SAMPLES;
		return 0;
	}
	if (ema_cmp_ends_with(cand, ".csv")) {
		if ((rc = ema_cmp_csv_header(cand, h, sizeof h)))
			return rc;
		for (char *s = h; *s; s++)
			*s = (char)tolower((unsigned char)*s);
		*q = strstr(h, "channel") ? (strstr(h, "fc") ? EMA_CMP_FC : EMA_CMP_HARMONICS)
					  : EMA_CMP_SAMPLES;
		return 0;
	}
	json_t *j = ema_cmp_load_json(cand);
	if (!j)
		return ema_error_status();
	*q = EMA_CMP_HARMONICS;
	if (!json_object_get(j, "harmonics") && !json_object_get(j, "cases") &&
	    !json_object_get(j, "exact")) {
		if (json_object_get(j, "fc"))
			*q = EMA_CMP_FC;
		else {
			const char *k;
			json_t *v;
			json_object_foreach(j, k, v) {
				if (json_is_number(v))
					*q = EMA_CMP_FC;
				break;
			}
		}
	}
	json_decref(j);
	return 0;
}

static int check_opts(const ema_cmp_opts *o)
{
	if (!(o->tol_rel >= 0) || !(o->tol_abs >= 0) || !(o->tol_rms >= 0) ||
	    !isfinite(o->tol_rel + o->tol_abs + o->tol_rms))
		return EMA_ERROR(EMA_ECONFIG, "tolerances must be finite and >= 0");
	if (!(o->window >= 0) || !isfinite(o->window))
		return EMA_ERROR(EMA_ECONFIG, "--window %g: must be a finite number >= 0", o->window);
	return 0;
}

int ema_cmp_ref_open(const char *ref, const ema_cmp_opts *o, ema_cmp_ref **out)
{
	ema_cmp_opts dflt;
	cmp_ref *r;
	int rc;

	*out = NULL;
	if (!o) {
		ema_cmp_opts_default(&dflt);
		o = &dflt;
	}
	if (!ema_cmp_is_dir(ref) && access(ref, R_OK) != 0)
		return EMA_ERROR(EMA_EIO, "%s: cannot open the reference for reading", ref);
	if (!(r = malloc(sizeof *r)))
		return EMA_ERROR(EMA_ENOMEM, "out of memory");
	if ((rc = ema_cmp_ref_load(ref, o, r))) {
		ema_cmp_ref_close(r);
		return rc;
	}
	*out = r;
	return 0;
}

void ema_cmp_ref_close(ema_cmp_ref *r)
{
	if (!r)
		return;
	ema_cmp_ref_free(r);
	json_decref(r->params);
	free(r);
}

/* The candidate's parameters and case, when it carries them (a run
 * directory, a JSON document with a parameter table), checked against the
 * reference's; 0, or EMA_EINPUT naming the first difference.  *checked: 1
 * when they were compared. */
static int check_params(cmp_ref *r, const char *cand, const ema_cmp_opts *o,
			char *cand_case, size_t n, int *checked)
{
	char p[PATHN];
	json_t *j, *cp;
	int rc = 0;

	*checked = 0;
	cand_case[0] = '\0';
	if (ema_cmp_is_dir(cand)) {
		snprintf(p, sizeof p, "%s/run.json", cand);
		if (access(p, R_OK) != 0)
			snprintf(p, sizeof p, "%s/results.json", cand);
	} else if (ema_cmp_ends_with(cand, ".json"))
		snprintf(p, sizeof p, "%s", cand);
	else
		return 0;
	if (access(p, R_OK) != 0)
		return 0;
	if (!(j = ema_cmp_load_json(p)))
		return ema_error_status();
	cp = ema_cmp_doc_params(j, o->ref_case, cand_case, n);
	if (cp && r->params) {
		rc = ema_cmp_params_same(r->params, r->json, r->case_name, cp, p, cand_case);
		*checked = rc == 0;
	} else if (*cand_case && *r->case_name && strcmp(cand_case, r->case_name))
		rc = ema_cmp_params_same(NULL, r->json, r->case_name, NULL, p, cand_case);
	json_decref(j);
	return rc;
}

int ema_cmp_run_ref(ema_cmp_ref *r, const char *cand, const ema_cmp_opts *o,
		    ema_cmp_result **res)
{
	ema_cmp_opts dflt;
	enum ema_cmp_quantity q;
	char cpath[PATHN];
	int rc;

	*res = NULL;
	if (!o) {
		ema_cmp_opts_default(&dflt);
		o = &dflt;
	}
	if ((rc = check_opts(o)))
		return rc;
	if (access(cand, R_OK) != 0)
		return EMA_ERROR(EMA_EIO, "%s: cannot open the candidate for reading", cand);
	char ccase[16];
	int checked;
	if ((rc = check_params(r, cand, o, ccase, sizeof ccase, &checked)))
		return rc;
	q = o->quantity;
	if (q == EMA_CMP_AUTO && (rc = detect(cand, &q)))
		return rc;
	snprintf(cpath, sizeof cpath, "%s", cand);
	if (ema_cmp_is_dir(cand)) {
		if (q == EMA_CMP_SAMPLES)
			snprintf(cpath, sizeof cpath, "%s/samples.csv", cand);
		else {
			snprintf(cpath, sizeof cpath, "%s/run.json", cand);
			if (access(cpath, R_OK) != 0)
				snprintf(cpath, sizeof cpath, "%s/results.json", cand);
		}
	}
	if (q == EMA_CMP_SAMPLES)
		rc = cmp_samples(r, cpath, o, res);
	else
		rc = cmp_tables(r, cpath, q == EMA_CMP_FC, o, res);
	if (!rc) {
		ema_cmp_result *x = *res;
		x->quantity = q;
		x->opts = *o;
		snprintf(x->ref_kind, sizeof x->ref_kind, "%s", r->kind);
		snprintf(x->cand_file, sizeof x->cand_file, "%s", cpath);
		snprintf(x->ref_case, sizeof x->ref_case, "%s", r->case_name);
		snprintf(x->cand_case, sizeof x->cand_case, "%s", ccase);
		x->params_checked = checked;
		x->all_pass = 1;
		x->min_digits = EMA_CMP_DIGITS_MAX;
		for (size_t i = 0; i < x->n; i++) {
			if (!x->items[i].pass) {
				x->all_pass = 0;
				x->n_fail++;
			}
			x->min_digits = fmin(x->min_digits, x->items[i].digits);
		}
		if (x->n == 0) {
			ema_cmp_free(x);
			*res = NULL;
			rc = EMA_ERROR(EMA_EINPUT, "%s: nothing to compare", cpath);
		}
	}
	return rc;
}

int ema_cmp_run(const char *ref, const char *cand, const ema_cmp_opts *o,
		ema_cmp_result **res)
{
	ema_cmp_ref *r;
	int rc;

	*res = NULL;
	if (o && (rc = check_opts(o)))
		return rc;
	if (access(cand, R_OK) != 0)
		return EMA_ERROR(EMA_EIO, "%s: cannot open the candidate for reading", cand);
	if ((rc = ema_cmp_ref_open(ref, o, &r)))
		return rc;
	rc = ema_cmp_run_ref(r, cand, o, res);
	ema_cmp_ref_close(r);
	return rc;
}

void ema_cmp_free(ema_cmp_result *r)
{
	if (!r)
		return;
	free(r->items);
	free(r);
}


json_t *ema_cmp_json(const ema_cmp_result *r)
{
	json_t *j = json_object(), *items = json_array(), *tol = json_object();

	json_object_set_new(j, "schema", json_string(EMA_COMPARE_SCHEMA));
	json_object_set_new(j, "quantity", json_string(ema_cmp_quantity_name(r->quantity)));
	json_object_set_new(j, "reference", json_pack("{s:s,s:s}", "kind", r->ref_kind,
						       "file", r->ref_file));
	json_object_set_new(j, "candidate", json_string(r->cand_file));
	json_object_set_new(j, "case", json_pack("{s:s,s:s,s:b}", "reference", r->ref_case,
						  "candidate", r->cand_case,
						  "parameters_checked", r->params_checked));
	json_object_set_new(tol, "rel", json_real(r->opts.tol_rel));
	json_object_set_new(tol, "abs", json_real(r->opts.tol_abs));
	json_object_set_new(tol, "rms", json_real(r->opts.tol_rms));
	json_object_set_new(tol, "rule", json_string(
		"pass when every |cand - ref| <= max(abs, rel |ref|, rms RMS) (rms not for fc)"));
	json_object_set_new(j, "tolerance", tol);
	json_object_set_new(j, "digits_rule", json_pack("{s:s,s:o}", "definition",
		"-log10 max |cand - ref| / (atol/rtol + |ref|) (IVP Test Set mixed error), capped at 17",
		"atol_over_rtol", r->opts.scd_ratio > 0 ? json_real(r->opts.scd_ratio)
			: json_string("RMS of the quantity (samples, harmonics); 1 for fc")));
	if (r->quantity == EMA_CMP_SAMPLES) {
		json_object_set_new(j, "rows_compared", json_integer((json_int_t)r->n_rows));
		json_object_set_new(j, "rows_ignored", json_integer((json_int_t)r->n_ignored));
	}
	for (size_t i = 0; i < r->n; i++) {
		const ema_cmp_item *it = &r->items[i];
		json_t *o = json_object();
		json_object_set_new(o, "name", json_string(it->name));
		json_object_set_new(o, "count", json_integer((json_int_t)it->count));
		json_object_set_new(o, "reference", ema_json_finite(it->ref));
		json_object_set_new(o, "candidate", ema_json_finite(it->cand));
		if (isfinite(it->t_worst))
			json_object_set_new(o, "t_worst", json_real(it->t_worst));
		json_object_set_new(o, "abs_error", ema_json_finite(it->abs_err));
		json_object_set_new(o, "rel_error", ema_json_finite(it->rel_err));
		json_object_set_new(o, "rms", ema_json_finite(it->rms));
		json_object_set_new(o, "rms_error", ema_json_finite(it->rms_err));
		json_object_set_new(o, "atol_over_rtol", ema_json_finite(it->ratio));
		json_object_set_new(o, "digits", json_real(it->digits));
		json_object_set_new(o, "pass", json_boolean(it->pass));
		json_object_set_new(o, "decided_by", json_string(it->decided_by));
		json_object_set_new(o, "limit", ema_json_finite(it->limit));
		json_object_set_new(o, "margin", ema_json_finite(it->margin));
		if (it->comoving)
			json_object_set_new(o, "hint", json_string(
				"matches once the nominal motion is added: the candidate is co-moving"));
		json_array_append_new(items, o);
	}
	json_object_set_new(j, "items", items);
	json_object_set_new(j, "all_pass", json_boolean(r->all_pass));
	json_object_set_new(j, "n_fail", json_integer((json_int_t)r->n_fail));
	json_object_set_new(j, "min_digits", json_real(r->min_digits));
	return j;
}
