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
 * + |ref_i|).
 */
#include "ema_compare.h"

#include "ema_columns.h"
#include "ema_csv.h"
#include "ema_error.h"
#include "ema_json.h"
#include "ema_model.h"
#include "ema_run.h"
#include "ema_spec.h"

#include <ctype.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <unistd.h>

#define NQ EMA_NCOLUMNS	/* positions, velocities, accelerations */
#define PATHN 4096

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
}

/* ---- files ---------------------------------------------------------- */

static int is_dir(const char *p)
{
	struct stat sb;
	return stat(p, &sb) == 0 && S_ISDIR(sb.st_mode);
}

static int ends_with(const char *s, const char *suf)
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

static int parse_num(const char *path, size_t line, int col, const char *cname,
		     const char *s, double *v)
{
	char *e;

	if (!*s)
		return EMA_ERROR(EMA_EINPUT, "%s:%zu: column %d (%s): empty field, expected a number",
				 path, line, col, cname);
	*v = strtod(s, &e);
	if (*e || !isfinite(*v))
		return EMA_ERROR(EMA_EINPUT, "%s:%zu: column %d (%s): '%s' is not a finite number",
				 path, line, col, cname, s);
	return 0;
}

static json_t *load_json(const char *path)
{
	json_error_t je;
	/* a key given twice is an error, not "the last one wins" */
	json_t *j = json_load_file(path, JSON_REJECT_DUPLICATES, &je);

	if (!j) {
		FILE *f = fopen(path, "r");
		if (!f)
			EMA_ERROR(EMA_EIO, "%s: cannot open for reading", path);
		else {
			fclose(f);
			EMA_ERROR(EMA_EINPUT, "%s:%d: column %d: not valid JSON: %s",
				  path, je.line, je.column, je.text);
		}
		return NULL;
	}
	if (!json_is_object(j)) {
		json_decref(j);
		EMA_ERROR(EMA_EINPUT, "%s: the top level is not a JSON object", path);
		return NULL;
	}
	return j;
}

/* ---- the reference -------------------------------------------------- */

typedef struct cmp_ref {
	char kind[32];
	char json[PATHN];		/* the JSON file ("" for a bare CSV) */
	char samples[PATHN];		/* its samples CSV ("" if none) */
	int comoving;			/* shipped reference solution frame */
	double eta, omega_s;
	int harm_have[EMA_NDOF];
	double P[EMA_NDOF][EMA_NHARM];
	int harm_any;
	int fc_have[EMA_NDOF];
	double fc[EMA_NDOF];
	int fc_any;
	char harm_file[PATHN], fc_file[2 * PATHN + 8], why_no_fc[256], why_no_harm[256];
	/* samples */
	size_t n;
	double *t;
	double *col[NQ];
	int tcol, qcol[NQ];		/* while reading */
	int hdr;
	size_t ncap;
} cmp_ref;

static void ref_free(cmp_ref *r)
{
	free(r->t);
	for (int q = 0; q < NQ; q++)
		free(r->col[q]);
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

static int ref_load(const char *ref, const ema_cmp_opts *o, cmp_ref *r)
{
	json_t *j = NULL;
	const char *schema;
	int rc = 0;

	memset(r, 0, sizeof *r);
	r->tcol = -1;
	snprintf(r->why_no_harm, sizeof r->why_no_harm, "it holds no exact harmonics");
	snprintf(r->why_no_fc, sizeof r->why_no_fc,
		 "it holds no FC (give a results.json, or a shipped reference solution beside the other case)");
	if (is_dir(ref)) {
		char p[PATHN];
		snprintf(p, sizeof p, "%s/run.json", ref);
		if (access(p, R_OK) != 0)
			snprintf(p, sizeof p, "%s/results.json", ref);
		if (access(p, R_OK) != 0)
			return EMA_ERROR(EMA_EINPUT, "%s: a directory without run.json or results.json", ref);
		snprintf(r->json, sizeof r->json, "%s", p);
	} else if (ends_with(ref, ".csv")) {
		snprintf(r->kind, sizeof r->kind, "samples");
		snprintf(r->samples, sizeof r->samples, "%s", ref);
		return 0;
	} else
		snprintf(r->json, sizeof r->json, "%s", ref);

	if (!(j = load_json(r->json)))
		return ema_error_status();
	schema = json_string_value(json_object_get(j, "schema"));
	if (!schema)
		schema = "";
	if (!strncmp(schema, "emaref-reference/", 17)) {
		json_t *der = jpath(j, "params", "derived", NULL);
		const char *file = json_string_value(jpath(j, "samples", "file", NULL));
		const char *cs = json_string_value(json_object_get(j, "case"));
		snprintf(r->kind, sizeof r->kind, "reference-solution");
		r->comoving = 1;
		r->eta = jnum(der, "eta");
		r->omega_s = jnum(der, "omega_s");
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

			snprintf(name, sizeof name, "reference-%s.json", normal ? "faulty" : "normal");
			if ((rc = sibling(other, sizeof other, r->json, name)))
				goto out;
			if (access(other, R_OK) == 0 && r->harm_any && (jo = load_json(other))) {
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

static int ref_samples(cmp_ref *r)
{
	int rc;

	if (!r->samples[0])
		return EMA_ERROR(EMA_EINPUT, "%s: the reference has no samples", r->json);
	if ((rc = ema_csv_each(r->samples, ref_row, r)))
		return rc;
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

typedef struct cand_samples {
	const char *path;
	cmp_ref *r;
	int nf;			/* header fields */
	int tcol;
	int qcol[NQ];
	double *col[NQ];
	size_t n, ignored;
	double dt;
} cand_samples;

static int cand_row(void *ctx, size_t line, int nf, char **f)
{
	cand_samples *c = ctx;
	cmp_ref *r = c->r;
	double t;
	int rc;

	if (c->nf == 0) {	/* header */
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
	if (nf != c->nf)
		return EMA_ERROR(EMA_EINPUT, "%s:%zu: %d fields, but the header has %d",
				 c->path, line, nf, c->nf);
	if ((rc = parse_num(c->path, line, c->tcol + 1, "t", f[c->tcol], &t)))
		return rc;
	if (c->n >= r->n) {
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

/* Harmonics (fc = 0) or FC (fc = 1) of a candidate CSV file. */
typedef struct cand_table {
	const char *path;
	int fc;
	int header;
	int have[EMA_NDOF];
	double P[EMA_NDOF][EMA_NHARM];
	double F[EMA_NDOF];
} cand_table;

static int table_row(void *ctx, size_t line, int nf, char **f)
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

/* First non-comment line of a CSV file into buf. */
static int csv_header(const char *path, char *buf, size_t n)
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
static int cand_json(const char *path, int fc, const ema_cmp_opts *o, cand_table *c)
{
	json_t *j = load_json(path), *t;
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
	for (size_t i = 0; i < n; i++) {
		double d = fabs(cand[i] - ref[i]);
		double lim = fmax(o->tol_abs, o->tol_rel * fabs(ref[i]));
		double den = ratio + fabs(ref[i]);
		if (!is_fc)
			lim = fmax(lim, o->tol_rms * rms);
		if (d > lim)
			it->pass = 0;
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

static int cmp_samples(cmp_ref *r, const char *cand, const ema_cmp_opts *o,
		       ema_cmp_result **res)
{
	cand_samples c = { 0 };
	int rc;

	c.path = cand;
	c.r = r;
	if ((rc = ref_samples(r)))
		return rc;
	if ((rc = ema_csv_each(cand, cand_row, &c)))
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
	if (ends_with(cand, ".csv")) {
		if ((rc = ema_csv_each(cand, table_row, &c)))
			return rc;
		if (!c.header)
			return EMA_ERROR(EMA_EINPUT, "%s: empty file (expected the header '%s')",
					 cand, fc ? "channel,fc" : "channel,P1,P2,P3");
	} else if ((rc = cand_json(cand, fc, o, &c)))
		return rc;
	if ((rc = result_new(res, EMA_NDOF * EMA_NHARM)))
		return rc;
	snprintf((*res)->ref_file, sizeof (*res)->ref_file, "%s", fc ? r->fc_file : r->harm_file);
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

	if (is_dir(cand)) {
		*q = EMA_CMP_SAMPLES;
		return 0;
	}
	if (ends_with(cand, ".csv")) {
		if ((rc = csv_header(cand, h, sizeof h)))
			return rc;
		for (char *s = h; *s; s++)
			*s = (char)tolower((unsigned char)*s);
		*q = strstr(h, "channel") ? (strstr(h, "fc") ? EMA_CMP_FC : EMA_CMP_HARMONICS)
					  : EMA_CMP_SAMPLES;
		return 0;
	}
	json_t *j = load_json(cand);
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

int ema_cmp_run(const char *ref, const char *cand, const ema_cmp_opts *o,
		ema_cmp_result **res)
{
	ema_cmp_opts dflt;
	enum ema_cmp_quantity q;
	char cpath[PATHN];
	cmp_ref r;
	int rc;

	*res = NULL;
	if (!o) {
		ema_cmp_opts_default(&dflt);
		o = &dflt;
	}
	if (!(o->tol_rel >= 0) || !(o->tol_abs >= 0) || !(o->tol_rms >= 0) ||
	    !isfinite(o->tol_rel + o->tol_abs + o->tol_rms))
		return EMA_ERROR(EMA_ECONFIG, "tolerances must be finite and >= 0");
	if (access(cand, R_OK) != 0)
		return EMA_ERROR(EMA_EIO, "%s: cannot open the candidate for reading", cand);
	if (!is_dir(ref) && access(ref, R_OK) != 0)
		return EMA_ERROR(EMA_EIO, "%s: cannot open the reference for reading", ref);
	q = o->quantity;
	if (q == EMA_CMP_AUTO && (rc = detect(cand, &q)))
		return rc;
	snprintf(cpath, sizeof cpath, "%s", cand);
	if (is_dir(cand)) {
		if (q == EMA_CMP_SAMPLES)
			snprintf(cpath, sizeof cpath, "%s/samples.csv", cand);
		else {
			snprintf(cpath, sizeof cpath, "%s/run.json", cand);
			if (access(cpath, R_OK) != 0)
				snprintf(cpath, sizeof cpath, "%s/results.json", cand);
		}
	}
	if ((rc = ref_load(ref, o, &r)))
		return rc;
	if (q == EMA_CMP_SAMPLES)
		rc = cmp_samples(&r, cpath, o, res);
	else
		rc = cmp_tables(&r, cpath, q == EMA_CMP_FC, o, res);
	if (!rc) {
		ema_cmp_result *x = *res;
		x->quantity = q;
		x->opts = *o;
		snprintf(x->ref_kind, sizeof x->ref_kind, "%s", r.kind);
		snprintf(x->cand_file, sizeof x->cand_file, "%s", cpath);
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
	ref_free(&r);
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
		json_array_append_new(items, o);
	}
	json_object_set_new(j, "items", items);
	json_object_set_new(j, "all_pass", json_boolean(r->all_pass));
	json_object_set_new(j, "n_fail", json_integer((json_int_t)r->n_fail));
	json_object_set_new(j, "min_digits", json_real(r->min_digits));
	return j;
}
