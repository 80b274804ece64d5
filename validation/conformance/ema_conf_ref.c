/* ema_conf_ref.c - the references of a conformance case
 * (ema_conformance.h): two runs of emaref, the primary one written as the
 * reference (reference.json, schema emaref-suite-reference/1, and
 * samples.csv over the case's sample window), the check one with another
 * integrator; each quantity's u_ref is the largest difference between the
 * two, measured by emaref compare itself (the check run's outputs written
 * in the candidate protocol and compared with the reference just written),
 * and its agreeing digits are compare's significant digits of that
 * comparison.  u_ref is an estimate (two methods agreeing), not a bound.
 * A faulty case's FC is formed from its exact (and FFT-peak) harmonics and
 * its companion's, for both runs, so that FC has a u_ref too. */
#include "ema_conformance.h"

#include "ema_case_results.h"
#include "ema_columns.h"
#include "ema_compare.h"
#include "ema_error.h"
#include "ema_io.h"
#include "ema_json.h"
#include "ema_results.h"
#include "ema_spec.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

void ema_conf_ref_opts_default(ema_conf_ref_opts *o)
{
	o->primary = "dop853";
	o->check = "rk45";
	o->rtol = 1e-13;
	o->rtol_check = 1e-13;
}

static double now_s(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* the samples with t < t_samples as the candidate protocol's samples.csv */
int ema_conf_write_samples(const ema_case *c, double t_samples, const char *path)
{
	ema_out o;
	int rc;

	if ((rc = ema_out_open(&o, path)))
		return rc;
	fprintf(o.f, "t");
	for (int q = 0; q < EMA_NCOLUMNS; q++)
		fprintf(o.f, ",%s", ema_column_name(q));
	fputc('\n', o.f);
	for (size_t n = 0; n < c->ns && c->t[n] < t_samples; n++) {
		fprintf(o.f, "%.17g", c->t[n]);
		for (int q = 0; q < EMA_NCOLUMNS; q++) {
			const double *src = q < EMA_NDOF ? c->q : q < 2 * EMA_NDOF ? c->v : c->a;
			fprintf(o.f, ",%.17g", src[n * EMA_NDOF + q % EMA_NDOF]);
		}
		fputc('\n', o.f);
	}
	if (ferror(o.f)) {
		ema_out_abort(&o);
		return EMA_ERROR(EMA_EIO, "%s: write failed", path);
	}
	return ema_out_commit(&o);
}

static json_t *table(const double P[EMA_NDOF][EMA_NHARM])
{
	json_t *t = json_object();
	for (int ch = 0; ch < EMA_NDOF; ch++)
		json_object_set_new(t, ema_channel_names[ch], ema_json_triple(P[ch]));
	return t;
}

/* One run of case c with method at rtol: harmonics exact (c->P) and FFT
 * (r->fft_P).  The failure of a case expected to diverge is its result. */
static int run(const ema_conf_case *cc, const char *method, double rtol, ema_case *c,
	       ema_case_results *r)
{
	ema_params p;
	ema_derived d;
	ema_case_opts o = { 0 };
	ema_fft_opts fo = { EMA_SPEC_RECT, 2.0, 0 };
	int rc;

	ema_conf_case_run_params(cc, &p);
	if (!cc->method_required) {
		snprintf(p.method, sizeof p.method, "%s", method);
		p.rtol = rtol;
	}
	if ((rc = ema_params_derive(&p, &d)))
		return rc;
	o.keep_samples = 1;
	o.harmonics = 1;
	rc = ema_case_run_derived(&p, &d, &o, c);
	if (rc)
		return rc;
	if (!c->harm_ok)
		return EMA_ERROR(EMA_ECONFIG, "case %s: the run to t = %.17g s gives no exact harmonics",
				 cc->id, c->t_end);
	fo.t_start = p.t_settle;
	ema_case_results_compute(c, &fo, r);
	if (!r->fft_ok)
		return EMA_ERROR(EMA_ECONFIG, "case %s: no FFT-peak harmonics", cc->id);
	return 0;
}

/* FC of every channel from normal pn and faulty pf */
static int fc_of(const double pn[EMA_NDOF][EMA_NHARM], const double pf[EMA_NDOF][EMA_NHARM],
		 double fc[EMA_NDOF])
{
	int rc;
	for (int ch = 0; ch < EMA_NDOF; ch++)
		if ((rc = ema_spec_fc(pn[ch], pf[ch], &fc[ch])))
			return rc;
	return 0;
}

static json_t *fc_table(const double fc[EMA_NDOF])
{
	json_t *t = json_object();
	for (int ch = 0; ch < EMA_NDOF; ch++)
		json_object_set_new(t, ema_channel_names[ch], json_real(fc[ch]));
	return t;
}

static int read_triples(const char *path, json_t *t, double P[EMA_NDOF][EMA_NHARM])
{
	for (int ch = 0; ch < EMA_NDOF; ch++) {
		json_t *a = json_object_get(t, ema_channel_names[ch]);
		for (int h = 0; h < EMA_NHARM; h++) {
			json_t *x = json_array_get(a, (size_t)h);
			if (!json_is_number(x))
				return EMA_ERROR(EMA_EINPUT, "%s: harmonics of %s missing", path,
						 ema_channel_names[ch]);
			P[ch][h] = json_number_value(x);
		}
	}
	return 0;
}

/* The companion's harmonics (primary and check, exact and FFT). */
static int companion(const char *path, double P[2][2][EMA_NDOF][EMA_NHARM])
{
	json_t *j = ema_json_load(path, JSON_REJECT_DUPLICATES, 0);
	const char *cs;
	int rc = 0;

	if (!j)
		return ema_error_status();
	cs = json_string_value(json_object_get(j, "case"));
	if (!cs || strcmp(cs, "normal"))
		rc = EMA_ERROR(EMA_EINPUT, "%s: the companion's reference is not a normal case", path);
	for (int k = 0; !rc && k < 2; k++) {
		json_t *h = json_object_get(j, k ? "check" : "harmonics");
		if (k)
			h = json_object_get(h, "harmonics");
		if ((rc = read_triples(path, json_object_get(h, "exact"), P[k][0])) ||
		    (rc = read_triples(path, json_object_get(h, "fft"), P[k][1])))
			break;
	}
	json_decref(j);
	return rc;
}

static json_t *run_json(const ema_case *c, double wall)
{
	return json_pack("{s:s,s:f,s:I,s:I,s:I,s:f}", "method", c->method, "rtol", c->rtol,
			 "steps", (json_int_t)c->st.steps, "rejected", (json_int_t)c->st.rejected,
			 "rhs_evals", (json_int_t)c->st.rhs_evals, "wall_time_s", wall);
}

/* Compare the check run's file cand (quantity q) with the reference ref:
 * its u_ref and digits into u (an object per quantity); the tolerance
 * of the case checked against EMA_CONF_TOL_UREF u_ref. */
int ema_conf_measure_u(ema_conf_case *cc, ema_cmp_ref *ref, int q, const char *cand,
		       json_t *u)
{
	ema_cmp_opts o;
	ema_cmp_result *r = NULL;
	json_t *items = json_object();
	int rc;

	ema_cmp_opts_default(&o);
	o.quantity = q == EMA_CONF_SAMPLES ? EMA_CMP_SAMPLES
		     : q == EMA_CONF_FC || q == EMA_CONF_FC_FFT ? EMA_CMP_FC : EMA_CMP_HARMONICS;
	o.fft = q == EMA_CONF_HARMONICS_FFT || q == EMA_CONF_FC_FFT;
	o.tol_rel = cc->tol[q].rel / EMA_CONF_TOL_UREF;
	o.tol_abs = cc->tol[q].abs / EMA_CONF_TOL_UREF;
	o.tol_rms = cc->tol[q].rms / EMA_CONF_TOL_UREF;
	if ((rc = ema_cmp_run_ref(ref, cand, &o, &r))) {
		json_decref(items);
		return rc;
	}
	for (size_t i = 0; i < r->n; i++)
		json_object_set_new(items, r->items[i].name, json_real(r->items[i].abs_err));
	json_object_set_new(u, ema_conf_q_name(q), json_pack("{s:f,s:o,s:s}", "agreeing_digits",
		r->min_digits, "u_ref", items, "estimate",
		"max |primary - check| per item (two integrators agreeing), not a bound"));
	if (!r->all_pass && cc->relax) {
		/* the default is finer than the reference resolves: the next
		 * decade that it does, stated in the case */
		const ema_cmp_item *w = NULL;
		double f = 1;
		json_t *t = json_object_get(json_object_get(cc->doc, "tolerances"),
					    ema_conf_q_name(q)), *notes;
		char note[512];
		for (size_t i = 0; i < r->n; i++)
			if (!w || r->items[i].margin > w->margin)
				w = &r->items[i];
		while (f < w->margin)
			f *= 10;
		cc->tol[q].rel *= f;
		cc->tol[q].abs *= f;
		cc->tol[q].rms *= f;
		json_object_set_new(t, "rel", json_real(cc->tol[q].rel));
		json_object_set_new(t, "abs", json_real(cc->tol[q].abs));
		json_object_set_new(t, "rms", json_real(cc->tol[q].rms));
		if (!(notes = json_object_get(cc->doc, "tolerance_notes"))) {
			notes = json_object();
			json_object_set_new(cc->doc, "tolerance_notes", notes);
		}
		snprintf(note, sizeof note, "the default raised %g times: at %s the reference's "
			 "u_ref = %.3g is %.3g of half the default's limit", f, w->name,
			 w->abs_err, w->margin);
		json_object_set_new(notes, ema_conf_q_name(q), json_string(note));
		cc->relaxed = 1;
	} else if (!r->all_pass) {
		const ema_cmp_item *w = NULL;
		for (size_t i = 0; i < r->n; i++)
			if (!r->items[i].pass && (!w || r->items[i].margin > w->margin))
				w = &r->items[i];
		rc = EMA_ERROR(EMA_ECONFIG, "case %s: tolerances.%s (rel %g, abs %g, rms %g) is "
			       "tighter than %g u_ref at %s (u_ref = %.3g, %.3g of the limit): "
			       "the reference cannot resolve it", cc->id, ema_conf_q_name(q),
			       cc->tol[q].rel, cc->tol[q].abs, cc->tol[q].rms, EMA_CONF_TOL_UREF,
			       w->name, w->abs_err, w->margin);
	}
	ema_cmp_free(r);
	return rc;
}

static int write_fc(const char *path, const double fc[EMA_NDOF])
{
	json_t *t = fc_table(fc);
	int rc = ema_json_write(t, path);
	json_decref(t);
	return rc;
}

static int write_harm(const char *path, const double P[EMA_NDOF][EMA_NHARM])
{
	json_t *t = table(P);
	int rc = ema_json_write(t, path);
	json_decref(t);
	return rc;
}

int ema_conf_reference(ema_conf_case *cc, const char *companion_ref,
		       const ema_conf_ref_opts *o, const char *dir, double *wall_s)
{
	ema_conf_ref_opts dflt;
	ema_case c1, c2;
	ema_case_results r1, r2;
	double t0 = now_s(), w1, w2, comp[2][2][EMA_NDOF][EMA_NHARM];
	double fc[2][2][EMA_NDOF];
	char path[4200], tmp[4200], f[4300];
	json_t *j = NULL, *u;
	ema_cmp_ref *ref = NULL;
	int rc;

	if (!o) {
		ema_conf_ref_opts_default(&dflt);
		o = &dflt;
	}
	memset(&c1, 0, sizeof c1);
	memset(&c2, 0, sizeof c2);
	tmp[0] = '\0';
	if ((rc = ema_mkdir_p(dir)))
		return rc;
	if (cc->asks[EMA_CONF_FC] && !companion_ref)
		return EMA_ERROR(EMA_ECONFIG, "case %s: FC needs the reference of its companion %s",
				 cc->id, cc->companion);
	if (cc->asks[EMA_CONF_FC] && (rc = companion(companion_ref, comp)))
		return rc;
	rc = run(cc, o->primary, o->rtol, &c1, &r1);
	w1 = c1.wall_s;
	if (cc->diverges) {
		/* the expected outcome: the run fails, and not for its input */
		if (rc == 0 || rc == EMA_ECONFIG || rc == EMA_EINPUT) {
			if (rc == 0)
				rc = EMA_ERROR(EMA_ECONFIG, "case %s: expected to diverge, but the run "
					       "reached t = %.17g s", cc->id, c1.t_end);
			ema_case_free(&c1);
			return rc;
		}
		ema_error_clear();
		j = json_pack("{s:s,s:s,s:s,s:s,s:{s:s,s:f},s:o,s:f}", "schema", EMA_CONF_REF_SCHEMA,
			      "id", cc->id, "case", cc->faulty ? "faulty" : "normal", "outcome",
			      "diverged", "failure", "message", c1.message, "t", c1.t_fail, "primary",
			      run_json(&c1, w1), "wall_time_s", now_s() - t0);
		ema_case_free(&c1);
		snprintf(path, sizeof path, "%s/reference.json", dir);
		rc = ema_json_write(j, path);
		json_decref(j);
		*wall_s = now_s() - t0;
		return rc;
	}
	if (rc)
		goto out;
	if ((rc = run(cc, o->check, o->rtol_check, &c2, &r2)))
		goto out;
	w2 = c2.wall_s;
	snprintf(path, sizeof path, "%s/samples.csv", dir);
	if ((rc = ema_conf_write_samples(&c1, cc->t_samples, path)))
		goto out;
	j = json_object();
	json_object_set_new(j, "schema", json_string(EMA_CONF_REF_SCHEMA));
	json_object_set_new(j, "id", json_string(cc->id));
	json_object_set_new(j, "case", json_string(cc->faulty ? "faulty" : "normal"));
	json_object_set_new(j, "outcome", json_string("solution"));
	json_object_set_new(j, "frame", json_string("absolute (as emaref simulate's columns)"));
	json_object_set_new(j, "params", json_incref(json_object_get(cc->doc, "params")));
	json_object_set_new(j, "samples", json_pack("{s:s,s:f,s:f}", "file", "samples.csv",
		"t_end", cc->t_samples, "sample_rate", cc->p.sample_rate));
	json_object_set_new(j, "harmonics", json_pack("{s:o,s:o,s:f,s:f}", "exact", table(c1.P),
		"fft", table((const double (*)[EMA_NHARM])r1.fft_P), "t_start", c1.harm_ta,
		"t_end", c1.harm_tb));
	json_object_set_new(j, "check", json_pack("{s:{s:o,s:o}}", "harmonics", "exact",
		table(c2.P), "fft", table((const double (*)[EMA_NHARM])r2.fft_P)));
	if (cc->asks[EMA_CONF_FC]) {
		/* [run][form]: this case's harmonics against the companion's */
		const double (*mine[2][2])[EMA_NHARM] = {
			{ (const double (*)[EMA_NHARM])c1.P, (const double (*)[EMA_NHARM])r1.fft_P },
			{ (const double (*)[EMA_NHARM])c2.P, (const double (*)[EMA_NHARM])r2.fft_P } };
		for (int k = 0; k < 2; k++)
			for (int m = 0; m < 2; m++)
				if ((rc = fc_of((const double (*)[EMA_NHARM])comp[k][m], mine[k][m],
						fc[k][m])))
					goto out;
		json_object_set_new(j, "fc", json_pack("{s:o,s:o,s:s}", "exact", fc_table(fc[0][0]),
			"fft", fc_table(fc[0][1]), "companion", cc->companion));
	}
	json_object_set_new(j, "runs", json_pack("{s:o,s:o}", "primary", run_json(&c1, w1),
						  "check", run_json(&c2, w2)));
	snprintf(path, sizeof path, "%s/reference.json", dir);
	if ((rc = ema_json_write(j, path)))
		goto out;
	/* the check run as a candidate: u_ref and agreeing digits */
	snprintf(tmp, sizeof tmp, "%s/.check", dir);
	if ((rc = ema_mkdir_p(tmp)) || (rc = ema_cmp_ref_open(path, NULL, &ref)))
		goto out;
	u = json_object();
	json_object_set_new(j, "uncertainty", u);
	snprintf(f, sizeof f, "%s/samples.csv", tmp);
	if ((rc = ema_conf_write_samples(&c2, cc->t_samples, f)) ||
	    (rc = ema_conf_measure_u(cc, ref, EMA_CONF_SAMPLES, f, u)))
		goto out;
	snprintf(f, sizeof f, "%s/harmonics.json", tmp);
	if ((rc = write_harm(f, (const double (*)[EMA_NHARM])c2.P)) ||
	    (rc = ema_conf_measure_u(cc, ref, EMA_CONF_HARMONICS, f, u)))
		goto out;
	snprintf(f, sizeof f, "%s/harmonics_fft.json", tmp);
	if ((rc = write_harm(f, (const double (*)[EMA_NHARM])r2.fft_P)))
		goto out;
	ema_cmp_ref_close(ref);	/* the FFT form is read by a reference of its own */
	ref = NULL;
	{
		ema_cmp_opts fo;
		ema_cmp_opts_default(&fo);
		fo.fft = 1;
		if ((rc = ema_cmp_ref_open(path, &fo, &ref)) ||
		    (rc = ema_conf_measure_u(cc, ref, EMA_CONF_HARMONICS_FFT, f, u)))
			goto out;
		if (cc->asks[EMA_CONF_FC]) {
			snprintf(f, sizeof f, "%s/fc_fft.json", tmp);
			if ((rc = write_fc(f, fc[1][1])) ||
			    (rc = ema_conf_measure_u(cc, ref, EMA_CONF_FC_FFT, f, u)))
				goto out;
			ema_cmp_ref_close(ref);
			ref = NULL;
			snprintf(f, sizeof f, "%s/fc.json", tmp);
			if ((rc = ema_cmp_ref_open(path, NULL, &ref)) || (rc = write_fc(f, fc[1][0])) ||
			    (rc = ema_conf_measure_u(cc, ref, EMA_CONF_FC, f, u)))
				goto out;
		}
	}
	json_object_set_new(j, "wall_time_s", json_real(now_s() - t0));
	if (!(rc = ema_json_write(j, path)) && cc->relaxed)
		rc = ema_json_write(cc->doc, cc->path);	/* its stated tolerances */
out:
	ema_cmp_ref_close(ref);
	if (tmp[0] && access(tmp, F_OK) == 0) {
		static const char *const names[] = { "samples.csv", "harmonics.json",
			"harmonics_fft.json", "fc.json", "fc_fft.json" };
		for (size_t k = 0; k < sizeof names / sizeof names[0]; k++) {
			snprintf(f, sizeof f, "%s/%s", tmp, names[k]);
			unlink(f);
		}
		rmdir(tmp);
	}
	json_decref(j);
	ema_case_free(&c1);
	ema_case_free(&c2);
	*wall_s = now_s() - t0;
	return rc;
}
