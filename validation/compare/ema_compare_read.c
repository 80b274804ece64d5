/* ema_compare_read.c - the readers of ema_compare (see ema_compare.h for
 * the formats): the reference (a shipped reference solution, a run, a
 * report's results.json or a bare samples CSV) read first, its samples as
 * doubles (the *_f64 columns, the nearest doubles of its certified
 * decimals) converted from the co-moving to the absolute frame; then the
 * candidate (samples CSV, harmonics or FC as CSV or JSON) streamed line by
 * line and checked as it is read, so every malformed field is reported
 * with its line and column.
 */
#include "ema_compare_priv.h"

#include "ema_csv.h"
#include "ema_error.h"
#include "ema_json.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <unistd.h>

/* ---- files ---------------------------------------------------------- */

int ema_cmp_is_dir(const char *p)
{
	struct stat sb;
	return stat(p, &sb) == 0 && S_ISDIR(sb.st_mode);
}

int ema_cmp_ends_with(const char *s, const char *suf)
{
	size_t n = strlen(s), m = strlen(suf);
	return n >= m && !strcasecmp(s + n - m, suf);
}

/* dirname(file) + "/" + name */
static int sibling(char *buf, size_t n, const char *file, const char *name)
{
	const char *slash = strrchr(file, '/');
	int k = slash ? snprintf(buf, n, "%.*s/%s", (int)(slash - file), file, name)
		      : snprintf(buf, n, "%s", name);
	if (k < 0 || (size_t)k >= n)
		return EMA_ERROR(EMA_EIO, "%s: path too long", file);
	return 0;
}

/* A CSV row callback: fields f[0..nf-1] (trimmed, NUL-terminated) of the
 * line with number line (1-based, comment lines counted). */

/* a hexadecimal float as strtod() reads it: [blanks][sign]0x... */
static int is_hex(const char *s)
{
	while (*s == ' ' || *s == '\t')
		s++;
	if (*s == '+' || *s == '-')
		s++;
	return s[0] == '0' && (s[1] == 'x' || s[1] == 'X');
}

/* x as the shortest decimal that reads back to it, or a JSON text */
static void value_text(json_t *x, char *buf, size_t n)
{
	if (json_is_number(x)) {
		double v = json_number_value(x);
		for (int p = 1; p <= 17; p++) {
			snprintf(buf, n, "%.*g", p, v);
			if (strtod(buf, NULL) == v)
				return;
		}
		return;
	}
	char *t = json_dumps(x, JSON_ENCODE_ANY);
	snprintf(buf, n, "%s", t ? t : "?");
	free(t);
}

static int parse_num(const char *path, size_t line, int col, const char *cname,
		     const char *s, double *v)
{
	char *e;

	if (!*s)
		return EMA_ERROR(EMA_EINPUT, "%s:%zu: column %d (%s): empty field, expected a number",
				 path, line, col, cname);
	if (is_hex(s))	/* strtod() reads "0x1p-3"; configuration does not */
		return EMA_ERROR(EMA_EINPUT, "%s:%zu: column %d (%s): '%s': hexadecimal floats are "
				 "not accepted (write the number in decimal, as in configuration)",
				 path, line, col, cname, s);
	*v = strtod(s, &e);
	if (*e || !isfinite(*v))
		return EMA_ERROR(EMA_EINPUT, "%s:%zu: column %d (%s): '%s' is not a finite number",
				 path, line, col, cname, s);
	return 0;
}

json_t *ema_cmp_load_json(const char *path)
{
	/* a key given twice is an error, not "the last one wins" */
	json_t *j = ema_json_load(path, JSON_REJECT_DUPLICATES, 0);

	if (j && !json_is_object(j)) {
		json_decref(j);
		EMA_ERROR(EMA_EINPUT, "%s: the top level is not a JSON object", path);
		return NULL;
	}
	return j;
}

/* ---- the reference -------------------------------------------------- */

void ema_cmp_ref_free(cmp_ref *r)
{
	free(r->t);
	r->t = NULL;
	for (int q = 0; q < NQ; q++) {
		free(r->col[q]);
		r->col[q] = NULL;
	}
	r->n = r->ncap = 0;
	r->hdr = 0;
	r->tcol = -1;
}

static double jnum(json_t *o, const char *key)
{
	json_t *v = json_object_get(o, key);
	if (json_is_object(v))
		v = json_object_get(v, "value");
	return json_is_number(v) ? json_number_value(v) : NAN;
}

/* Read a table {channel: [P1,P2,P3]} (harm) or {channel: x} (fc) from obj,
 * described as what in file path; unknown channels and non-numbers are
 * EMA_EINPUT; null values are skipped. */
static int read_table(const char *path, const char *what, json_t *obj, int fc,
		      int have[EMA_NDOF], double P[EMA_NDOF][EMA_NHARM],
		      double F[EMA_NDOF], int *any)
{
	const char *key;
	json_t *v;

	*any = 0;
	if (!json_is_object(obj))
		return EMA_ERROR(EMA_EINPUT, "%s: %s is not an object of channels", path, what);
	json_object_foreach(obj, key, v) {
		int ch = ema_channel_index(key);
		if (ch < 0)
			return EMA_ERROR(EMA_EINPUT, "%s: %s.%s: unknown channel (channels: x_s x_n y_s y_n z_s z_n theta_s theta_m)",
					 path, what, key);
		if (json_is_null(v))
			continue;
		if (fc) {
			if (!json_is_number(v) || !isfinite(json_number_value(v)))
				return EMA_ERROR(EMA_EINPUT, "%s: %s.%s: expected a finite number",
						 path, what, key);
			F[ch] = json_number_value(v);
		} else {
			if (!json_is_array(v) || json_array_size(v) != EMA_NHARM)
				return EMA_ERROR(EMA_EINPUT, "%s: %s.%s: expected an array [P1, P2, P3] of 3 numbers",
						 path, what, key);
			for (int h = 0; h < EMA_NHARM; h++) {
				json_t *x = json_array_get(v, (size_t)h);
				if (!json_is_number(x) || !isfinite(json_number_value(x)))
					return EMA_ERROR(EMA_EINPUT, "%s: %s.%s[%d]: expected a finite number",
							 path, what, key, h);
				P[ch][h] = json_number_value(x);
			}
		}
		have[ch] = 1;
		*any = 1;
	}
	return 0;
}

static json_t *jpath(json_t *j, const char *a, const char *b, const char *c)
{
	json_t *v = json_object_get(j, a);
	if (v && b)
		v = json_object_get(v, b);
	if (v && c)
		v = json_object_get(v, c);
	return v;
}

/* Harmonics of a shipped reference solution file into have/P; 0 when it
 * has none (any = 0). */
static int refsol_harm(const char *path, json_t *j, int have[EMA_NDOF],
		       double P[EMA_NDOF][EMA_NHARM], int *any)
{
	json_t *ex = jpath(j, "harmonics", "exact", NULL);
	*any = 0;
	if (!ex || (json_is_object(ex) && json_object_size(ex) == 0))
		return 0;
	return read_table(path, "harmonics.exact", ex, 0, have, P, NULL, any);
}

/* The file name of the other case of reference solution path (document j,
 * this case normal or not): its "companion" key when it has one, else the
 * base name with "normal" and "faulty" exchanged (reference-normal.json ->
 * reference-faulty.json, harmonics-faulty.json -> harmonics-normal.json). */
static int companion(const char *path, json_t *j, int normal, char *name, size_t n)
{
	const char *c = json_string_value(json_object_get(j, "companion"));
	const char *base = strrchr(path, '/'), *from = normal ? "normal" : "faulty";
	const char *hit;

	if (c) {
		if (strchr(c, '/') || strlen(c) >= n)
			return EMA_ERROR(EMA_EINPUT, "%s: companion '%s': must be a file name beside it",
					 path, c);
		snprintf(name, n, "%s", c);
		return 0;
	}
	base = base ? base + 1 : path;
	if (!(hit = strstr(base, from)) || strlen(base) >= n) {
		snprintf(name, n, "%s", "(no companion: the file name holds no case)");
		return 0;
	}
	snprintf(name, n, "%.*s%s%s", (int)(hit - base), base, normal ? "faulty" : "normal",
		 hit + strlen(from));
	return 0;
}

/* the case of a fault value */
static const char *fault_case(const char *fault)
{
	return !fault ? "" : !strcmp(fault, "none") || !strcmp(fault, "normal") ? "normal"
		: !strcmp(fault, "spall") || !strcmp(fault, "faulty") ? "faulty" : "";
}

json_t *ema_cmp_doc_params(json_t *doc, const char *results_case, char *case_name, size_t n)
{
	json_t *p = jpath(doc, "params", "parameters", NULL);
	const char *schema = json_string_value(json_object_get(doc, "schema"));
	const char *cs = json_string_value(json_object_get(doc, "case"));

	if (!p)
		p = jpath(doc, "parameters", "parameters", NULL);
	if (!p && json_object_get(jpath(doc, "parameters", NULL, NULL), "model.fault"))
		p = json_object_get(doc, "parameters");
	if (!json_is_object(p))
		p = NULL;
	case_name[0] = '\0';
	if (schema && !strncmp(schema, "emaref-report/", 14))
		snprintf(case_name, n, "%s", results_case ? fault_case(results_case) : "");
	else if (cs)
		snprintf(case_name, n, "%s", fault_case(cs));
	if (!case_name[0] && p) {
		json_t *v = json_object_get(json_object_get(p, "model.fault"), "value");
		snprintf(case_name, n, "%s", fault_case(json_string_value(v)));
	}
	return p;
}

/* A parameter the problem does not depend on: how it is solved and
 * sampled (solver.*, simulation.*), which case (model.fault: the cases
 * are compared by name), and the spall of two normal cases. */
static int params_ignored(const char *key, int both_normal)
{
	return !strncmp(key, "solver.", 7) || !strncmp(key, "simulation.", 11) ||
	       !strcmp(key, "model.fault") || (both_normal && !strncmp(key, "spall.", 6));
}

int ema_cmp_params_same(json_t *a, const char *fa, const char *case_a, json_t *b,
			const char *fb, const char *case_b)
{
	int both_normal = !strcmp(case_a, "normal") && !strcmp(case_b, "normal");
	const char *key;
	json_t *va;

	if (*case_a && *case_b && strcmp(case_a, case_b))
		return EMA_ERROR(EMA_EINPUT, "the candidate %s is the %s case, the reference %s the %s "
				 "case%s%s%s", fb, case_b, fa, case_a,
				 ema_cmp_ends_with(fa, "results.json") ? " (give --case " : "",
				 ema_cmp_ends_with(fa, "results.json") ? case_b : "",
				 ema_cmp_ends_with(fa, "results.json") ? ")" : "");
	json_object_foreach(a, key, va) {
		json_t *x = json_object_get(va, "value");
		json_t *y = json_object_get(json_object_get(b, key), "value");
		int same;
		if (params_ignored(key, both_normal))
			continue;
		if (!y)
			continue;	/* an older writer's table: not a difference */
		if (json_is_number(x) && json_is_number(y))
			same = json_number_value(x) == json_number_value(y);
		else
			same = json_equal(x, y);
		if (!same) {
			char sx[256], sy[256];
			value_text(x, sx, sizeof sx);
			value_text(y, sy, sizeof sy);
			return EMA_ERROR(EMA_EINPUT, "the candidate %s and the reference %s are different "
					 "problems: %s = %s in the candidate, %s in the reference", fb, fa,
					 key, sy, sx);
		}
	}
	return 0;
}

int ema_cmp_ref_load(const char *ref, const ema_cmp_opts *o, cmp_ref *r)
{
	json_t *j = NULL;
	const char *schema;
	int rc = 0;

	memset(r, 0, sizeof *r);
	r->tcol = -1;
	r->eta = r->omega_s = NAN;
	snprintf(r->why_no_harm, sizeof r->why_no_harm, "it holds no exact harmonics");
	snprintf(r->why_no_fc, sizeof r->why_no_fc,
		 "it holds no FC (give a results.json, or a shipped reference solution beside the other case)");
	if (ema_cmp_is_dir(ref)) {
		char p[PATHN];
		snprintf(p, sizeof p, "%s/run.json", ref);
		if (access(p, R_OK) != 0)
			snprintf(p, sizeof p, "%s/results.json", ref);
		if (access(p, R_OK) != 0)
			return EMA_ERROR(EMA_EINPUT, "%s: a directory without run.json or results.json", ref);
		snprintf(r->json, sizeof r->json, "%s", p);
	} else if (ema_cmp_ends_with(ref, ".csv")) {
		snprintf(r->kind, sizeof r->kind, "samples");
		snprintf(r->samples, sizeof r->samples, "%s", ref);
		return 0;
	} else
		snprintf(r->json, sizeof r->json, "%s", ref);

	if (!(j = ema_cmp_load_json(r->json)))
		return ema_error_status();
	schema = json_string_value(json_object_get(j, "schema"));
	if (!schema)
		schema = "";
	if ((r->params = ema_cmp_doc_params(j, o->ref_case, r->case_name, sizeof r->case_name)))
		json_incref(r->params);
	{
		json_t *der = jpath(j, "params", "derived", NULL);
		if (!der)
			der = json_object_get(j, "derived");
		r->eta = jnum(der, "eta");
		r->omega_s = jnum(der, "omega_s");
	}
	if (!strncmp(schema, "emaref-reference/", 17)) {
		const char *file = json_string_value(jpath(j, "samples", "file", NULL));
		const char *cs = json_string_value(json_object_get(j, "case"));
		snprintf(r->kind, sizeof r->kind, "reference-solution");
		r->comoving = 1;
		if (!isfinite(r->eta) || !isfinite(r->omega_s)) {
			rc = EMA_ERROR(EMA_EINPUT, "%s: params.derived.eta or omega_s missing: cannot convert the co-moving frame",
				       r->json);
			goto out;
		}
		if (file && (rc = sibling(r->samples, sizeof r->samples, r->json, file)))
			goto out;
		if ((rc = refsol_harm(r->json, j, r->harm_have, r->P, &r->harm_any)))
			goto out;
		snprintf(r->harm_file, sizeof r->harm_file, "%s", r->json);
		if (!r->harm_any)
			snprintf(r->why_no_harm, sizeof r->why_no_harm,
				 "its harmonics.exact is empty (the run covers no whole period after t_settle)");
		/* FC from this case and the other one beside it */
		if (cs && (!strcmp(cs, "normal") || !strcmp(cs, "faulty"))) {
			char other[PATHN], name[64];
			int hn[EMA_NDOF] = { 0 }, hf[EMA_NDOF] = { 0 }, any = 0;
			double Pn[EMA_NDOF][EMA_NHARM], Pf[EMA_NDOF][EMA_NHARM];
			int normal = !strcmp(cs, "normal");
			json_t *jo;

			if ((rc = companion(r->json, j, normal, name, sizeof name)) ||
			    (rc = sibling(other, sizeof other, r->json, name)))
				goto out;
			if (!r->harm_any)
				snprintf(r->why_no_fc, sizeof r->why_no_fc, "FC needs the exact harmonics "
					 "of both cases and this file holds none (the shipped "
					 "harmonics-%s.json and its companion do: give that file)", cs);
			else
				snprintf(r->why_no_fc, sizeof r->why_no_fc,
					 "FC needs both cases: %s (the %s case) is not beside it", name,
					 normal ? "faulty" : "normal");
			if (access(other, R_OK) == 0 && r->harm_any && (jo = ema_cmp_load_json(other))) {
				char oc[16];
				json_t *op = ema_cmp_doc_params(jo, NULL, oc, sizeof oc);
				/* the companion must be the other case of the same problem */
				if (strcmp(oc, normal ? "faulty" : "normal")) {
					json_decref(jo);
					rc = EMA_ERROR(EMA_EINPUT, "%s: its FC companion %s is the '%s' case, expected %s",
						       r->json, other, oc, normal ? "faulty" : "normal");
					goto out;
				}
				if (r->params && op && (rc = ema_cmp_params_same(r->params, r->json, "",
										 op, other, ""))) {
					json_decref(jo);
					goto out;
				}
				rc = refsol_harm(other, jo, normal ? hf : hn,
						 normal ? Pf : Pn, &any);
				json_decref(jo);
				if (rc)
					goto out;
				for (int c = 0; any && c < EMA_NDOF; c++) {
					const double *pn = normal ? r->P[c] : Pn[c];
					const double *pf = normal ? Pf[c] : r->P[c];
					int ok = r->harm_have[c] && (normal ? hf[c] : hn[c]);
					if (ok && ema_spec_fc(pn, pf, &r->fc[c]) == 0) {
						r->fc_have[c] = 1;
						r->fc_any = 1;
					}
				}
				ema_error_clear();
				snprintf(r->fc_file, sizeof r->fc_file, "%s + %s", r->json, other);
			}
		}
	} else if (!strncmp(schema, "emaref-suite-reference/", 23)) {
		/* a conformance suite's reference: absolute frame, both forms */
		const char *file = json_string_value(jpath(j, "samples", "file", NULL));
		const char *form = o->fft ? "fft" : "exact";
		json_t *ex = jpath(j, "harmonics", form, NULL), *fc = jpath(j, "fc", form, NULL);
		snprintf(r->kind, sizeof r->kind, "suite-reference");
		if (file && (rc = sibling(r->samples, sizeof r->samples, r->json, file)))
			goto out;
		if (ex && (rc = read_table(r->json, o->fft ? "harmonics.fft" : "harmonics.exact", ex,
					   0, r->harm_have, r->P, NULL, &r->harm_any)))
			goto out;
		if (fc && (rc = read_table(r->json, o->fft ? "fc.fft" : "fc.exact", fc, 1,
					   r->fc_have, NULL, r->fc, &r->fc_any)))
			goto out;
		snprintf(r->harm_file, sizeof r->harm_file, "%s", r->json);
		snprintf(r->fc_file, sizeof r->fc_file, "%s", r->json);
		snprintf(r->why_no_harm, sizeof r->why_no_harm, "its harmonics.%s is missing", form);
		snprintf(r->why_no_fc, sizeof r->why_no_fc, "its fc.%s is missing (a normal case)",
			 form);
	} else if (!strncmp(schema, "emaref-run/", 11)) {
		const char *file = json_string_value(jpath(j, "samples", "file", NULL));
		json_t *ex = jpath(j, "harmonics", "exact", NULL);
		snprintf(r->kind, sizeof r->kind, "run");
		if ((rc = sibling(r->samples, sizeof r->samples, r->json, file ? file : "samples.csv")))
			goto out;
		if (ex && (rc = read_table(r->json, "harmonics.exact", ex, 0, r->harm_have,
					   r->P, NULL, &r->harm_any)))
			goto out;
		snprintf(r->harm_file, sizeof r->harm_file, "%s", r->json);
		if (!ex)
			snprintf(r->why_no_harm, sizeof r->why_no_harm,
				 "the run does not cover simulation.t_settle plus a whole period");
		snprintf(r->why_no_fc, sizeof r->why_no_fc,
			 "a run is one case; FC needs a results.json (emaref report) or shipped references of both cases");
	} else if (!strncmp(schema, "emaref-report/", 14)) {
		json_t *ex = jpath(j, "cases", o->ref_case, "harmonics");
		snprintf(r->kind, sizeof r->kind, "results");
		snprintf(r->why_no_harm, sizeof r->why_no_harm, "cases.%s.harmonics.exact is missing", o->ref_case);
		if (ex && (ex = json_object_get(ex, "exact")) &&
		    (rc = read_table(r->json, "harmonics.exact", ex, 0, r->harm_have, r->P,
				     NULL, &r->harm_any)))
			goto out;
		snprintf(r->harm_file, sizeof r->harm_file, "%s", r->json);
		ex = jpath(j, "fc", "exact", NULL);
		if (ex && (rc = read_table(r->json, "fc.exact", ex, 1, r->fc_have, NULL, r->fc,
					   &r->fc_any)))
			goto out;
		snprintf(r->fc_file, sizeof r->fc_file, "%s", r->json);
	} else {
		rc = EMA_ERROR(EMA_EINPUT, "%s: not an emaref reference (schema '%s'; expected emaref-reference/1, emaref-run/1 or emaref-report/1)",
			       r->json, schema);
		goto out;
	}
out:
	json_decref(j);
	return rc;
}

static int ref_row(void *ctx, size_t line, int nf, char **f)
{
	cmp_ref *r = ctx;

	if (!r->hdr) {	/* header */
		for (int q = 0; q < NQ; q++)
			r->qcol[q] = -1;
		for (int k = 0; k < nf; k++) {
			char nm[64];
			int q;
			size_t L = strlen(f[k]);
			if (!strcmp(f[k], "t"))
				r->tcol = k;
			if (L > 4 && L < sizeof nm && !strcmp(f[k] + L - 4, "_f64")) {
				memcpy(nm, f[k], L - 4);
				nm[L - 4] = '\0';
				if ((q = ema_column_index(nm)) >= 0)
					r->qcol[q] = k;	/* nearest doubles win */
			} else if ((q = ema_column_index(f[k])) >= 0 && r->qcol[q] < 0)
				r->qcol[q] = k;
		}
		if (r->tcol < 0)
			return EMA_ERROR(EMA_EINPUT, "%s:%zu: no column 't' in the reference's header",
					 r->samples, line);
		r->hdr = 1;
		return 0;
	}
	if (r->n + 1 >= r->ncap) {
		size_t nc = r->ncap < 1024 ? 1024 : 2 * r->ncap;
		double *t = realloc(r->t, nc * sizeof *t);
		if (!t)
			return EMA_ERROR(EMA_ENOMEM, "out of memory");
		r->t = t;
		for (int q = 0; q < NQ; q++) {
			if (r->qcol[q] < 0)
				continue;
			double *c = realloc(r->col[q], nc * sizeof *c);
			if (!c)
				return EMA_ERROR(EMA_ENOMEM, "out of memory");
			r->col[q] = c;
		}
		r->ncap = nc;
	}
	if (r->tcol >= nf)
		return EMA_ERROR(EMA_EINPUT, "%s:%zu: %d fields, fewer than the header's", r->samples, line, nf);
	int rc = parse_num(r->samples, line, r->tcol + 1, "t", f[r->tcol], &r->t[r->n]);
	if (rc)
		return rc;
	for (int q = 0; q < NQ; q++) {
		if (r->qcol[q] < 0)
			continue;
		if (r->qcol[q] >= nf)
			return EMA_ERROR(EMA_EINPUT, "%s:%zu: %d fields, fewer than the header's",
					 r->samples, line, nf);
		if ((rc = parse_num(r->samples, line, r->qcol[q] + 1, ema_column_name(q), f[r->qcol[q]],
				    &r->col[q][r->n])))
			return rc;
	}
	r->n++;
	return 0;
}

int ema_cmp_ref_samples(cmp_ref *r)
{
	int rc;

	if (r->n)	/* read once per reference */
		return 0;
	if (!r->samples[0])
		return EMA_ERROR(EMA_EINPUT, "%s: the reference has no samples", r->json);
	if ((rc = ema_csv_each(r->samples, ref_row, r))) {
		ema_cmp_ref_free(r);	/* a later call reads afresh */
		return rc;
	}
	if (r->n == 0)
		return EMA_ERROR(EMA_EINPUT, "%s: the reference has no samples", r->samples);
	if (r->comoving) {	/* MODEL_SPEC §1: absolute = co-moving + nominal motion */
		for (size_t i = 0; i < r->n; i++) {
			double t = r->t[i];
			if (r->col[5]) r->col[5][i] += r->eta * r->omega_s * t;
			if (r->col[6]) r->col[6][i] += r->omega_s * t;
			if (r->col[7]) r->col[7][i] += r->omega_s * t;
			if (r->col[13]) r->col[13][i] += r->eta * r->omega_s;
			if (r->col[14]) r->col[14][i] += r->omega_s;
			if (r->col[15]) r->col[15][i] += r->omega_s;
		}
	}
	return 0;
}

/* ---- the candidate -------------------------------------------------- */

/* 1 when s reads whole as a number (a data field, not a column name) */
static int is_number(const char *s)
{
	char *e;
	if (!*s)
		return 0;
	(void)strtod(s, &e);
	return *e == '\0';
}

static int cand_header(cand_samples *c, size_t line, int nf, char **f)
{
	cmp_ref *r = c->r;

	{
		c->tcol = -1;
		for (int q = 0; q < NQ; q++)
			c->qcol[q] = -1;
		for (int k = 0; k < nf; k++) {
			int q = ema_column_index(f[k]);
			if (!strcmp(f[k], "t") || !strcasecmp(f[k], "time")) {
				if (c->tcol >= 0)
					return EMA_ERROR(EMA_EINPUT, "%s:%zu: column %d: a second time column '%s'",
							 c->path, line, k + 1, f[k]);
				c->tcol = k;
			} else if (!strcmp(f[k], "n"))
				continue;
			else if (q < 0)
				return EMA_ERROR(EMA_EINPUT, "%s:%zu: column %d: unknown column '%s' (expected t and columns of emaref simulate: x_s..theta_m, v_<name>, a_<name>)",
						 c->path, line, k + 1, f[k]);
			else if (c->qcol[q] >= 0)
				return EMA_ERROR(EMA_EINPUT, "%s:%zu: column %d: column '%s' appears twice",
						 c->path, line, k + 1, f[k]);
			else if (!r->col[q])
				return EMA_ERROR(EMA_EINPUT, "%s:%zu: column %d: '%s' is not in the reference %s",
						 c->path, line, k + 1, f[k], r->samples);
			else {
				c->qcol[q] = k;
				c->col[q] = malloc(r->n * sizeof(double));
				if (!c->col[q])
					return EMA_ERROR(EMA_ENOMEM, "out of memory");
			}
		}
		if (c->tcol < 0)
			return EMA_ERROR(EMA_EINPUT, "%s:%zu: no time column 't' in the header", c->path, line);
		int any = 0;
		for (int q = 0; q < NQ; q++)
			any |= c->qcol[q] >= 0;
		if (!any)
			return EMA_ERROR(EMA_EINPUT, "%s:%zu: no sample column besides t", c->path, line);
		c->nf = nf;
		c->dt = r->n > 1 ? r->t[1] - r->t[0] : 1.0;
		return 0;
	}
}

int ema_cmp_cand_row(void *ctx, size_t line, int nf, char **f)
{
	cand_samples *c = ctx;
	cmp_ref *r = c->r;
	double t;
	int rc;

	if (c->nf == 0 && nf > 0 && is_number(f[0])) {
		/* no header row: numpy's savetxt(header=...) writes it as a
		 * comment "# t,a_y_n"; take that one when it names the columns */
		char *hf[2 * NQ + 8], *s = c->chdr;
		int hn = 0;
		if (!c->chdr[0])
			return EMA_ERROR(EMA_EINPUT, "%s:%zu: column 1: '%s' is a number, not a column name: "
					 "the header row (t and the column names) is missing", c->path,
					 line, f[0]);
		while (s && hn < (int)(sizeof hf / sizeof hf[0])) {
			char *comma = strchr(s, ',');
			char *e;
			if (comma)
				*comma = '\0';
			while (*s == ' ' || *s == '\t')
				s++;
			e = s + strlen(s);
			while (e > s && (e[-1] == ' ' || e[-1] == '\t' || e[-1] == '\r' || e[-1] == '\n'))
				*--e = '\0';
			hf[hn++] = s;
			s = comma ? comma + 1 : NULL;
		}
		if ((rc = cand_header(c, line, hn, hf))) {
			char m[1024];
			snprintf(m, sizeof m, "%s", ema_error_message());
			return EMA_ERROR(rc, "%s (the header taken from the '#' comment line "
					 "before line %zu, as numpy's savetxt(header=...) writes it; "
					 "savetxt(..., comments='') writes a plain header)",
					 m, line);
		}
		c->chdr_used = 1;
	} else if (c->nf == 0)
		return cand_header(c, line, nf, f);
	if (nf != c->nf)
		return EMA_ERROR(EMA_EINPUT, "%s:%zu: %d fields, but the header has %d",
				 c->path, line, nf, c->nf);
	if ((rc = parse_num(c->path, line, c->tcol + 1, "t", f[c->tcol], &t)))
		return rc;
	if (c->n >= c->nmax) {
		c->ignored++;
		return 0;
	}
	/* sample times t = n / f_s are written with 17 digits: allow a
	 * millionth of an interval for other writers' rounding */
	if (fabs(t - r->t[c->n]) > 1e-6 * fabs(c->dt))
		return EMA_ERROR(EMA_EINPUT, "%s:%zu: column %d (t): t = %.17g, but the reference's sample %zu is at t = %.17g (rows must be the reference's sample times from its first one)",
				 c->path, line, c->tcol + 1, t, c->n, r->t[c->n]);
	for (int q = 0; q < NQ; q++)
		if (c->qcol[q] >= 0 &&
		    (rc = parse_num(c->path, line, c->qcol[q] + 1, ema_column_name(q), f[c->qcol[q]],
				    &c->col[q][c->n])))
			return rc;
	c->n++;
	return 0;
}

int ema_cmp_table_row(void *ctx, size_t line, int nf, char **f)
{
	cand_table *c = ctx;
	int want = c->fc ? 2 : 1 + EMA_NHARM, ch, rc;

	if (!c->header) {
		static const char *const hh[] = { "channel", "P1", "P2", "P3" };
		int bad = nf != want || strcasecmp(f[0], "channel");
		for (int k = 1; !bad && k < nf; k++)
			bad = strcasecmp(f[k], c->fc ? "fc" : hh[k]);
		if (bad)
			return EMA_ERROR(EMA_EINPUT, "%s:%zu: header must be '%s'",
					 c->path, line, c->fc ? "channel,fc" : "channel,P1,P2,P3");
		c->header = 1;
		return 0;
	}
	if (nf != want)
		return EMA_ERROR(EMA_EINPUT, "%s:%zu: %d fields, but the header has %d",
				 c->path, line, nf, want);
	if ((ch = ema_channel_index(f[0])) < 0)
		return EMA_ERROR(EMA_EINPUT, "%s:%zu: column 1 (channel): unknown channel '%s' (channels: x_s x_n y_s y_n z_s z_n theta_s theta_m)",
				 c->path, line, f[0]);
	if (c->have[ch])
		return EMA_ERROR(EMA_EINPUT, "%s:%zu: column 1 (channel): channel '%s' appears twice",
				 c->path, line, f[0]);
	for (int k = 1; k < nf; k++) {
		char nm[8];
		snprintf(nm, sizeof nm, c->fc ? "fc" : "P%d", k);
		if ((rc = parse_num(c->path, line, k + 1, nm, f[k],
				    c->fc ? &c->F[ch] : &c->P[ch][k - 1])))
			return rc;
	}
	c->have[ch] = 1;
	return 0;
}

int ema_cmp_comment_header(const char *path, char *buf, size_t n)
{
	char line[4096];
	FILE *f = fopen(path, "r");

	buf[0] = '\0';
	if (!f)
		return EMA_ERROR(EMA_EIO, "%s: cannot open for reading", path);
	while (fgets(line, (int)sizeof line, f)) {
		char *s = line;
		while (*s == ' ' || *s == '\t')
			s++;
		if (*s == '\n' || *s == '\r' || !*s)
			continue;
		if (*s != '#')
			break;
		s++;
		while (*s == ' ' || *s == '\t' || *s == '#')
			s++;
		snprintf(buf, n, "%s", s);
	}
	fclose(f);
	return 0;
}

/* First non-comment line of a CSV file into buf. */
int ema_cmp_csv_header(const char *path, char *buf, size_t n)
{
	FILE *f = fopen(path, "r");
	if (!f)
		return EMA_ERROR(EMA_EIO, "%s: cannot open for reading", path);
	buf[0] = '\0';
	while (fgets(buf, (int)n, f)) {
		char *s = buf;
		while (*s == ' ' || *s == '\t')
			s++;
		if (*s && *s != '#' && *s != '\n' && *s != '\r')
			break;
		buf[0] = '\0';
	}
	fclose(f);
	return 0;
}

/* The harmonics or FC table of a candidate JSON document. */
int ema_cmp_cand_json(const char *path, int fc, const ema_cmp_opts *o, cand_table *c)
{
	json_t *j = ema_cmp_load_json(path), *t;
	const char *what;
	int rc, any;

	if (!j)
		return ema_error_status();
	if (fc) {
		t = jpath(j, "fc", "exact", NULL);
		what = "fc.exact";
		if (!t && json_object_get(j, "fc")) {
			t = json_object_get(j, "fc");
			what = "fc";
		}
	} else {
		what = "harmonics.exact";
		t = jpath(j, "harmonics", "exact", NULL);
		if (!t && (t = jpath(j, "cases", o->ref_case, "harmonics")))
			t = json_object_get(t, "exact");
		if (!t && (t = json_object_get(j, "exact")))
			what = "exact";
	}
	if (!t) {
		if (json_object_get(j, "schema") || json_object_get(j, "harmonics") ||
		    json_object_get(j, "fc") || json_object_get(j, "cases")) {
			json_decref(j);
			return EMA_ERROR(EMA_EINPUT, "%s: no %s in this document", path, fc ? "fc.exact" : "harmonics.exact");
		}
		t = j;
		what = "(top level)";
	}
	rc = read_table(path, what, t, fc, c->have, c->P, c->F, &any);
	if (!rc && !any)
		rc = EMA_ERROR(EMA_EINPUT, "%s: %s holds no channel", path, what);
	json_decref(j);
	return rc;
}
