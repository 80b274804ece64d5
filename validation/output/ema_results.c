/* ema_results.c - run.json and samples.csv of a case and its results
 * (ema_results.h): formatting only. */
#include "ema_results.h"
#include "ema_columns.h"
#include "ema_error.h"
#include "ema_io.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

json_t *ema_json_triple(const double v[EMA_NHARM])
{
	json_t *a = json_array();

	for (int h = 0; h < EMA_NHARM; h++)
		json_array_append_new(a, json_real(v[h]));
	return a;
}

static json_t *channel_table(const double P[EMA_NDOF][EMA_NHARM])
{
	json_t *o = json_object();

	for (int ch = 0; ch < EMA_NDOF; ch++)
		json_object_set_new(o, ema_channel_names[ch], ema_json_triple(P[ch]));
	return o;
}

static json_t *stats_json(const ema_case *c)
{
	const ema_stats *s = &c->st;
	json_t *o = json_pack("{s:I,s:I,s:I,s:I,s:I,s:I,s:I,s:I,s:I,s:I}",
		"steps", (json_int_t)s->steps, "rejected", (json_int_t)s->rejected,
		"rhs_evals", (json_int_t)s->rhs_evals,
		"output_evals", (json_int_t)s->sample_evals,
		"jac_evals", (json_int_t)s->jac_evals,
		"lu_decomps", (json_int_t)s->lu_decomps,
		"newton_iters", (json_int_t)s->newton_iters,
		"events", (json_int_t)s->events,
		"contact_crossings", (json_int_t)s->crossings,
		"ball_force_evals", (json_int_t)c->ball_evals);
	if (s->steps && !c->fixed) {
		json_object_set_new(o, "h_min", json_real(s->h_min_used));
		json_object_set_new(o, "h_max", json_real(s->h_max_used));
	}
	return o;
}

static json_t *solver_json(const ema_case *c)
{
	static const char *const kind[EMA_NSTATE] = {
		"m", "m", "m", "m", "m", "m", "rad", "rad",
		"m/s", "m/s", "m/s", "m/s", "m/s", "m/s", "rad/s", "rad/s"
	};
	json_t *o = json_object(), *atol = json_object();

	json_object_set_new(o, "method", json_string(c->method));
	if (c->fixed) {
		json_object_set_new(o, "label", json_string(
			"the paper's numerical setup: DOPRI5 fifth-order formula at a "
			"fixed step, no error control, no event alignment (each stage "
			"takes the ball set of its own time)"));
		json_object_set_new(o, "fixed_step", json_real(c->h_fixed));
	} else {
		json_object_set_new(o, "rtol", json_real(c->rtol));
		json_object_set_new(o, "atol_scale", json_real(c->p.atol_scale));
		for (int i = 0; i < EMA_NSTATE; i++) {
			const char *key = ema_column_name(i);	/* x_s .., v_x_s .. */
			json_object_set_new(atol, key, json_pack("{s:f,s:s}",
				"value", c->atol[i], "unit", kind[i]));
		}
		json_object_set_new(o, "atol", atol);
		atol = NULL;
		json_object_set_new(o, "atol_rule", json_string(
			"atol_i = atol_scale * rtol * scale_i; scale_i = the coordinate's "
			"static deflection in equilibrium, floored at one ball's displacement "
			"jump F_p/(N k_lin) (angles: the coupling torsion, floored at the jump "
			"over eta); velocities those times sqrt(k_lin/m_n)"));
	}
	json_decref(atol);
	return o;
}

static json_t *events_json(const ema_case *c)
{
	const ema_derived *d = &c->d;
	const double ph[EMA_EV_NKIND] = { d->ph_enter, d->ph_leave, d->ph_spall_in,
		d->ph_impact, d->ph_impact_end, d->ph_spall_out, d->ph_cap_in,
		d->ph_cap_out };
	static const char *const key[EMA_EV_NKIND] = {
		"enter", "leave", "spall_in", "impact", "impact_end", "spall_out",
		"cap_in", "cap_out"
	};
	json_t *o = json_object(), *p = json_object();
	int nk = c->p.fault == EMA_FAULT_SPALL ? EMA_EV_NKIND : 2;

	json_object_set_new(o, "period_s", json_real(d->T_b));
	for (int k = 0; k < nk; k++)
		if (!isnan(ph[k]))	/* the cap's only where it acts */
			json_object_set_new(p, key[k], json_pack("{s:f,s:f,s:s}",
				"phase_rad", ph[k], "fraction_of_T_b", ph[k] / d->theta,
				"what", ema_event_name((enum ema_event_kind)k)));
	json_object_set_new(o, "phases", p);
	json_object_set_new(o, "rule", json_string(
		"t = (phase + k theta) / omega_bs, k integer (MODEL_SPEC §7)"));
	return o;
}

json_t *ema_case_json(const ema_case *c, const ema_case_results *r)
{
	const ema_fft_opts *o = &r->fft;
	json_t *j = json_object(), *pj = ema_params_json(&c->p, &c->d);
	json_t *init, *samples, *rms;

	json_object_set_new(j, "schema", json_string(EMA_RUN_SCHEMA));
	json_object_set_new(j, "case", json_string(ema_fault_name(c->p.fault)));
	json_object_update(j, pj);
	json_decref(pj);
	json_object_set_new(j, "solver", solver_json(c));
	json_object_set_new(j, "statistics", stats_json(c));
	json_object_set_new(j, "wall_time_s", json_real(c->wall_s));
	json_object_set_new(j, "events", events_json(c));
	init = json_pack("{s:s}", "mode", ema_initial_name(c->p.initial));
	if (c->p.initial == EMA_INITIAL_EQUILIBRIUM) {
		json_object_set_new(init, "residual_force_N", json_real(c->eq_force));
		json_object_set_new(init, "residual_torque_Nm", json_real(c->eq_torque));
	}
	json_object_set_new(j, "initial", init);
	samples = json_pack("{s:s,s:I,s:f,s:f}", "file", "samples.csv",
			    "count", (json_int_t)c->ns, "rate_hz", c->p.sample_rate,
			    "t_end_s", c->t_end);
	json_object_set_new(j, "samples", samples);
	rms = json_object();
	for (int ch = 0; ch < EMA_NDOF; ch++)
		json_object_set_new(rms, ema_channel_names[ch], json_real(r->rms[ch]));
	json_object_set_new(j, "acceleration_rms", rms);
	json_object_set_new(j, "acceleration_rms_window",
			    json_pack("{s:f,s:f}", "t_start", r->rms_t_start, "t_end", c->t_end));
	if (c->status) {
		json_object_set_new(j, "failure", json_pack("{s:s,s:s}",
			"status", ema_strerror(c->status), "message", c->message));
	}
	if (c->harm_ok) {
		json_t *h = json_object();
		json_object_set_new(h, "window", json_pack("{s:f,s:f,s:i,s:s,s:s}",
			"t_a", c->harm_ta, "t_b", c->harm_tb, "periods", c->harm_K,
			"method", ema_harm_method_name(c->harm_method),
			"method_description", ema_harm_method_text(c->harm_method)));
		json_object_set_new(h, "exact", channel_table(c->P));
		if (r->fft_ok) {
			char key[32];
			snprintf(key, sizeof key, "fft_%s", ema_spec_window_name(o->window));
			json_object_set_new(h, key, channel_table(r->fft_P));
			json_object_set_new(h, "fft", json_pack("{s:s,s:f,s:f,s:f}",
				"window", ema_spec_window_name(o->window),
				"delta_hz", o->delta, "delta_hz_used", r->delta_used,
				"t_start", o->t_start));
		}
		json_object_set_new(h, "unit", json_string("m/s^2 (theta: rad/s^2)"));
		json_object_set_new(j, "harmonics", h);
	}
	return j;
}

int ema_json_write(json_t *j, const char *path)
{
	ema_out out;
	int rc;

	if (!j)
		return EMA_ERROR(EMA_ENOMEM, "no JSON document for %s", path);
	if ((rc = ema_out_open(&out, path)))
		return rc;
	if (json_dumpf(j, out.f, JSON_INDENT(2) | JSON_REAL_PRECISION(17)) != 0) {
		int e = errno;
		ema_out_abort(&out);
		return EMA_ERROR(EMA_EWRITE, "cannot write JSON to %s: %s", path,
				 strerror(e ? e : EIO));
	}
	fputc('\n', out.f);
	return ema_out_commit(&out);
}

static void write_samples(const ema_case *c, FILE *f)
{
	fputs("t", f);
	for (int i = 0; i < EMA_NCOLUMNS; i++)
		fprintf(f, ",%s", ema_column_name(i));
	fputc('\n', f);
	for (size_t k = 0; k < c->ns; k++) {
		fprintf(f, "%.17g", c->t[k]);
		for (int ch = 0; ch < EMA_NDOF; ch++)
			fprintf(f, ",%.17g", c->q[8 * k + ch]);
		for (int ch = 0; ch < EMA_NDOF; ch++)
			fprintf(f, ",%.17g", c->v[8 * k + ch]);
		for (int ch = 0; ch < EMA_NDOF; ch++)
			fprintf(f, ",%.17g", c->a[8 * k + ch]);
		fputc('\n', f);
	}
}

int ema_case_write_results(const ema_case *c, const ema_case_results *r,
			   const char *dir)
{
	char path[4096];
	json_t *j;
	int rc;

	ema_out_group g;
	FILE *f;

	/* samples.csv and run.json are one unit: both new or both old */
	if ((rc = ema_mkdir_p(dir)))
		return rc;
	ema_out_group_init(&g);
	if ((rc = ema_path_join(path, sizeof path, dir, "samples.csv")) ||
	    (rc = ema_out_group_open(&g, path, &f)))
		goto fail;
	write_samples(c, f);
	if ((rc = ema_path_join(path, sizeof path, dir, "run.json")) ||
	    (rc = ema_out_group_open(&g, path, &f)))
		goto fail;
	j = ema_case_json(c, r);
	errno = 0;
	if (!j || json_dumpf(j, f, JSON_INDENT(2) | JSON_REAL_PRECISION(17)) != 0) {
		rc = j ? EMA_ERROR(EMA_EWRITE, "cannot write JSON to %s: %s", path,
				   strerror(errno ? errno : EIO)) :
		     EMA_ERROR(EMA_ENOMEM, "cannot write JSON to %s", path);
		json_decref(j);
		goto fail;
	}
	json_decref(j);
	fputc('\n', f);
	return ema_out_group_commit(&g);
fail:
	ema_out_group_abort(&g);
	return rc;
}

int ema_case_write(const ema_case *c, const ema_fft_opts *o, const char *dir)
{
	ema_case_results r;

	ema_case_results_compute(c, o, &r);
	return ema_case_write_results(c, &r, dir);
}
