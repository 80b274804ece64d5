/* ema_reference_out.c - the files of a certified reference solution
 * (ema_reference_write of validation/run/ema_reference.h): the samples
 * CSV (decimal columns with only certified digits, then the nearest
 * doubles) and the JSON of schema emaref-reference/1 (README.md).  It
 * computes nothing: every number comes from the ema_reference record.
 */
#include "ema_reference.h"

#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ema_error.h"
#include "ema_io.h"
#include "ema_model.h"	/* ema_channel_names */

#define NQ EMA_REF_NQ
#define NH EMA_REF_NH
#define SCHEMA EMA_REF_SCHEMA

/* |a - b| as a double */
static double absdiff(mpfr_srcptr a, mpfr_srcptr b, mpfr_ptr tmp)
{
	mpfr_sub(tmp, a, b, MPFR_RNDN);
	return fabs(mpfr_get_d(tmp, MPFR_RNDN));
}

static json_t *stats_json(const ema_ref_run *r, const char *role)
{
	json_t *o = json_object();

	json_object_set_new(o, "role", json_string(role));
	json_object_set_new(o, "bits", json_integer((json_int_t)r->prec));
	json_object_set_new(o, "rtol", json_real(r->rtol));
	json_object_set_new(o, "steps", json_integer((json_int_t)r->st.steps));
	json_object_set_new(o, "rejected", json_integer((json_int_t)r->st.rejected));
	json_object_set_new(o, "rhs_evals", json_integer((json_int_t)r->st.rhs_evals));
	json_object_set_new(o, "sample_evals", json_integer((json_int_t)r->st.sample_evals));
	json_object_set_new(o, "events", json_integer((json_int_t)r->st.events));
	json_object_set_new(o, "contact_crossings", json_integer((json_int_t)r->st.crossings));
	json_object_set_new(o, "root_steps", json_integer((json_int_t)r->st.root_steps));
	json_object_set_new(o, "root_rhs_evals", json_integer((json_int_t)r->st.root_rhs_evals));
	json_object_set_new(o, "root_iter_max", json_integer(r->st.root_iter_max));
	json_object_set_new(o, "column_min", json_integer(r->st.column_min));
	json_object_set_new(o, "column_max", json_integer(r->st.column_max));
	json_object_set_new(o, "column_mean", json_real(r->st.column_mean));
	json_object_set_new(o, "h_min", json_real(r->st.h_min_used));
	json_object_set_new(o, "h_max", json_real(r->st.h_max_used));
	json_object_set_new(o, "equilibrium_residual_force_N", json_real(r->res_force));
	json_object_set_new(o, "equilibrium_residual_torque_Nm", json_real(r->res_torque));
	json_object_set_new(o, "equilibrium_newton_iterations", json_integer(r->newton));
	json_object_set_new(o, "wall_time_s", json_real(r->wall));
	return o;
}

int ema_reference_write(const ema_reference *r, const ema_params *p,
			const ema_derived *d, const char *out_dir,
			const char *base, const char *case_name,
			const char *command, double t_start, char *json_path,
			size_t json_n)
{
	const ema_ref_run *best = r->best;
	const int check = r->spec.check, cap = r->cap;
	mpfr_t tmp;
	json_t *root = json_object(), *js, *jd, *jm, *jh, *je, *jx, *jc, *runs;
	char path[4200], name[96], buf[256];
	char *text;
	ema_out_group g;	/* the samples and the JSON: one unit */
	FILE *of = NULL;
	int rc = 0;

	path[0] = '\0';
	ema_out_group_init(&g);
	mpfr_init2(tmp, best->prec + 64);
	/* samples CSV */
	if (best->ns > 0) {
		rc = ema_mkdir_p(out_dir);
		if (!rc) {
			snprintf(name, sizeof name, "%s-samples.csv", base);
			rc = ema_path_join(path, sizeof path, out_dir, name);
		}
		if (!rc)
			rc = ema_out_group_open(&g, path, &of);
		if (rc) {
			mpfr_clear(tmp);
			json_decref(root);
			ema_out_group_abort(&g);
			return rc;
		}
		fprintf(of, "# %s samples; co-moving frame (MODEL_SPEC §1); SI units; "
			"decimal columns carry only certified digits, *_f64 the nearest double\n",
			SCHEMA);
		fprintf(of, "n,t");
		for (int q = 0; q < NQ; q++) {
			ema_reference_quantity(q, name, sizeof name);
			fprintf(of, ",%s", name);
		}
		for (int q = 0; q < NQ; q++) {
			ema_reference_quantity(q, name, sizeof name);
			fprintf(of, ",%s_f64", name);
		}
		fputc('\n', of);
		for (size_t n = 0; n < best->ns; n++) {
			fprintf(of, "%zu,%.17g", n, (double)n / p->sample_rate);
			for (int q = 0; q < NQ; q++) {
				ema_reference_format(buf, sizeof buf, best->samp + NQ * n + q,
					 check ? r->err[q] : 0, check ? cap : cap / 2);
				fprintf(of, ",%s", buf);
			}
			for (int q = 0; q < NQ; q++)
				fprintf(of, ",%.17g", mpfr_get_d(best->samp + NQ * n + q, MPFR_RNDN));
			fputc('\n', of);
		}
	}

	json_object_set_new(root, "schema", json_string(SCHEMA));
	json_object_set_new(root, "command", json_string(command ? command : ""));
	json_object_set_new(root, "case", json_string(case_name));
	json_object_set_new(root, "parameter_set",
			    json_string(ema_mp_paramset_name(r->spec.set)));
	json_object_set_new(root, "parameter_set_note", json_string(
		r->spec.set == EMA_MP_PARAMS_DECIMAL ?
		"decimal: every primary parameter from its decimal text (the shortest "
		"decimal that reads back to the double, as in params; the user's text "
		"when it had at most 15 significant digits) by mpfr_set_str at working "
		"precision; the defaults contact_angle = pi/4 and return_tube_angle = "
		"4 pi/5 exactly (mpfr_const_pi); every derived quantity, the preloads, "
		"T_m0 and the event phases recomputed in MPFR, k_n of MODEL_SPEC 3.1 by "
		"AGM elliptic integrals and bisection; event times, ball angles and all "
		"arithmetic in MPFR. The params object holds the double values." :
		"binary64: every parameter and derived quantity exactly as the double code "
		"holds it (ema_params_derive), converted with mpfr_set_d, but T_b and f_b "
		"(no equation uses them): the period theta/omega_bs and its inverse in MPFR; "
		"event times, ball angles and all arithmetic in MPFR"));
	json_object_set_new(root, "frame", json_string(
		"co-moving (MODEL_SPEC 1): z_n, theta_s, theta_m are the tilde variables; add "
		"eta*omega_s*t, omega_s*t, omega_s*t for absolute positions"));
	json_object_set_new(root, "integrator", json_pack("{s:s, s:s, s:s}",
		"name", "mpfr-gbs", "method",
		"Gragg-Bulirsch-Stoer extrapolation, ODEX order and step control (HNW I II.9)",
		"sequence", "2,4,6,8,..."));
	{
		json_t *pj = ema_params_json(p, d);
		if (pj)
			json_object_set_new(root, "params", pj);
	}
	runs = json_array();
	json_array_append_new(runs, stats_json(&r->ra, "reference"));
	if (check)
		json_array_append_new(runs, stats_json(&r->rb, "check"));
	json_object_set_new(root, "runs", runs);
	json_object_set_new(root, "certification", json_string(check ?
		"values are printed from the check run with only the digits on which it agrees "
		"with the reference run: per sampled quantity the largest difference over the "
		"window fixes the last decimal place; per harmonic its own difference" :
		"not certified (--no-check)"));
	json_object_set_new(root, "agreeing_digits_rule", json_string(check ?
		"agreeing digits: the digits on which the reference run and the check run "
		"(more bits, tighter rtol) agree; an estimate of the accuracy, not a bound" :
		"none (--no-check)"));

	js = json_object();
	json_object_set_new(js, "file", best->ns ? json_string(
		strrchr(path, '/') ? strrchr(path, '/') + 1 : path) : json_null());
	json_object_set_new(js, "window_s", json_real(r->spec.window));
	json_object_set_new(js, "sample_rate_Hz", json_real(p->sample_rate));
	json_object_set_new(js, "count", json_integer((json_int_t)best->ns));
	jd = json_object();
	jm = json_object();
	for (int q = 0; q < NQ; q++) {
		ema_reference_quantity(q, name, sizeof name);
		json_object_set_new(jd, name, r->digits[q] >= 0 ? json_integer(r->digits[q]) : json_null());
		json_object_set_new(jm, name, check ? json_real(r->err[q]) : json_null());
	}
	json_object_set_new(js, "agreeing_digits", json_incref(jd));
	json_object_set_new(js, "certified_digits", jd);	/* old key */
	json_object_set_new(js, "max_abs_difference", jm);
	json_object_set_new(root, "samples", js);

	jh = json_object();
	json_object_set_new(jh, "method", json_string(
		"Fourier integrals of each acceleration as extra ODE components over "
		"[t_settle, t_settle + K T_b], T_b = theta/omega_bs; P_h = 2|C + iS|/(K T_b)"));
	json_object_set_new(jh, "t_settle_s", json_real(r->spec.t_settle));
	json_object_set_new(jh, "periods", json_integer(r->spec.periods));
	json_object_set_new(jh, "T_b_s", json_real(d->theta / d->omega_bs));
	je = json_object();
	jx = json_object();
	jc = json_object();
	if (r->spec.periods > 0) {
		for (int ch = 0; ch < EMA_MP_NDOF; ch++) {
			json_t *a1 = json_array(), *a2 = json_array(), *a3 = json_array();
			for (int h = 0; h < NH; h++) {
				mpfr_srcptr P = best->P + NH * ch + h;
				double pv = mpfr_get_d(P, MPFR_RNDN);
				int dg = r->hdigits[NH * ch + h];
				ema_reference_format(buf, sizeof buf, P, check ? r->perr[NH * ch + h] : 0,
					 check ? cap : cap / 2);
				json_array_append_new(a1, json_real(pv));
				json_array_append_new(a2, json_string(buf));
				json_array_append_new(a3, dg >= 0 ? json_integer(dg) : json_null());
			}
			json_object_set_new(je, ema_channel_names[ch], a1);
			json_object_set_new(jx, ema_channel_names[ch], a2);
			json_object_set_new(jc, ema_channel_names[ch], a3);
		}
	}
	if (r->spec.periods > 0 && best->nper > 0) {
		/* each period's harmonics and the state change over it */
		json_t *pp = json_object(), *ds = json_array(), *pe = json_object(),
		       *pd = json_object();
		int K = best->nper;
		for (int k = 0; k < K; k++)
			json_array_append_new(ds, json_real(best->dstate[k]));
		for (int ch = 0; ch < EMA_MP_NDOF; ch++) {
			json_t *rows = json_array(), *dg = json_array();
			for (int k = 0; k < K; k++) {
				json_t *row = json_array();
				for (int h = 0; h < NH; h++)
					json_array_append_new(row, json_real(mpfr_get_d(
						best->Pk + (size_t)k * EMA_MP_NDOF * NH + NH * ch + h,
						MPFR_RNDN)));
				json_array_append_new(rows, row);
			}
			for (int h = 0; K >= 2 && h < NH; h++) {
				mpfr_srcptr A = best->Pk + (size_t)(K - 1) * EMA_MP_NDOF * NH + NH * ch + h;
				mpfr_srcptr B = best->Pk + (size_t)(K - 2) * EMA_MP_NDOF * NH + NH * ch + h;
				double e = absdiff(A, B, tmp), v = fabs(mpfr_get_d(A, MPFR_RNDN));
				int dd = e > 0 && v > 0 ? (int)floor(-log10(e / v)) : cap;
				json_array_append_new(dg, json_integer(dd > cap ? cap : dd));
			}
			json_object_set_new(pe, ema_channel_names[ch], rows);
			json_object_set_new(pd, ema_channel_names[ch], dg);
		}
		json_object_set_new(pp, "note", json_string(
			"period k covers [t_settle + (k-1) T_b, t_settle + k T_b]; state_change = "
			"max of |u(end) - u(start)| / scale (ema_mp_model_scales) over u = x_s, "
			"x_n, y_s, y_n, z_s, delta_z = z~_n - z_s - eta theta~_s, theta~_s - "
			"theta~_m and their velocities (the undamped free rotation is left out); "
			"periodicity_digits = "
			"-log10 of the relative change of P_h between the last two periods"));
		json_object_set_new(pp, "state_change", ds);
		json_object_set_new(pp, "exact", pe);
		json_object_set_new(pp, "periodicity_digits", pd);
		json_object_set_new(jh, "per_period", pp);
	}
	json_object_set_new(jh, "exact", je);
	json_object_set_new(jh, "exact_decimal", jx);
	json_object_set_new(jh, "agreeing_digits", json_incref(jc));
	json_object_set_new(jh, "certified_digits", jc);	/* old key */
	json_object_set_new(root, "harmonics", jh);
	json_object_set_new(root, "wall_time_s", json_real(ema_reference_clock() - t_start));

	text = json_dumps(root, JSON_INDENT(2) | JSON_REAL_PRECISION(17));
	json_decref(root);
	mpfr_clear(tmp);
	rc = text ? 0 : EMA_ERROR(EMA_ENOMEM, "reference: out of memory");
	if (!rc)
		rc = ema_mkdir_p(out_dir);
	if (!rc) {
		snprintf(name, sizeof name, "%s.json", base);
		rc = ema_path_join(path, sizeof path, out_dir, name);
	}
	if (!rc && !(rc = ema_out_group_open(&g, path, &of))) {
		fputs(text, of);
		fputc('\n', of);
		rc = ema_out_group_commit(&g);	/* both files renamed, or neither */
	}
	if (rc)
		ema_out_group_abort(&g);
	free(text);
	if (!rc && json_path)
		snprintf(json_path, json_n, "%s", path);
	return rc;
}
