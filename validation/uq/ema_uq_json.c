/* ema_uq_json.c - the uncertainty study's uq.json (schema emaref-uq/1,
 * README "Uncertainty and validation") and sobol-design.csv (date,
 * machine, revision: ema_runinfo.h).  Writers only. */
#include "ema_uq_study.h"
#include "ema_uq_out_scan.h"
#include "ema_uq_out_gcal.h"
#include "ema_uq_out_hyp.h"
#include "ema_uq_out_gsa.h"

#include "ema_error.h"
#include "ema_io.h"
#include "ema_json.h"
#include "ema_results.h"
#include "ema_sweep_exec.h"

#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

/* the one NaN-safe JSON number (common/ema_json.c), under the short name
 * the dense tables below use */
#define num(v) ema_json_finite(v)

const char *ema_uq_pkey(const uq_study *s, int ri)
{
	return s->R.r[ri].key;
}

static json_t *ranges_json(const uq_study *s)
{
	json_t *a = json_array();
	for (size_t i = 0; i < s->R.n; i++) {
		const ema_range *r = &s->R.r[i];
		json_t *o = json_pack("{s:s,s:s,s:s,s:s,s:s}", "parameter", r->key,
				      "distribution", ema_dist_name(r->dist),
				      "scope", r->rig_only ? "rig" : "paper", "source", r->source,
				      "where", r->where);
		json_object_set_new(o, "nominal", num(r->nominal));
		json_object_set_new(o, "quote", json_string(r->quote));
		json_object_set_new(o, "reason", json_string(r->reason));
		if (r->dist == EMA_DIST_DISCRETE) {
			json_t *v = json_array();
			for (size_t j = 0; j < r->nvalues; j++)
				json_array_append_new(v, json_real(r->values[j]));
			json_object_set_new(o, "values", v);
		} else {
			json_object_set_new(o, "low", json_real(r->lo));
			json_object_set_new(o, "high", json_real(r->hi));
		}
		if (r->param < 0)	/* spall.position (ema_pos.h) */
			json_object_set_new(o, "definition", json_pack("{s:s,s:s,s:f}", "text",
					    EMA_POS_DEFINITION, "primary_set", ema_pos_set_name(r->pos_set),
					    "window_rad", r->pos_window));
		json_array_append_new(a, o);
	}
	return a;
}

static json_t *qvec(const double *q)
{
	json_t *o = json_object();
	for (size_t i = 0; i < UQ_NQ; i++)
		json_object_set_new(o, ema_uq_qname(i), num(q[i]));
	return o;
}

static json_t *local_json(const uq_study *s)
{
	json_t *a = json_array();
	for (size_t i = 0; i < s->R.n; i++) {
		const uq_local *L = &s->loc[i];
		json_t *o = json_pack("{s:s,s:b}", "parameter", ema_uq_pkey(s, (int)i), "done", L->done);
		if (!L->done) {
			json_object_set_new(o, "why", json_string(L->why));
			json_array_append_new(a, o);
			continue;
		}
		json_object_set_new(o, "nominal", num(L->p0));
		json_object_set_new(o, "scale", num(L->s));
		json_object_set_new(o, "step", num(L->h));
		json_object_set_new(o, "curvature_dominated", json_boolean(L->curvature));
		json_t *q = json_object();
		for (size_t k = 0; k < UQ_NQ; k++)
			json_object_set_new(q, ema_uq_qname(k),
					    json_pack("{s:o,s:o,s:o,s:o,s:o,s:o}",
						      "normalised", num(L->e[k]),
						      "second_order", num(L->e2[k]),
						      "dQdp_h", num(L->d1[k]), "dQdp_2h", num(L->d2[k]),
						      "agreement", num(L->agree[k]),
						      "dQdp_error", num(L->derr[k])));
		json_object_set_new(o, "quantities", q);
		json_object_set_new(o, "symmetry_point", json_boolean(L->symmetry_point));
		for (size_t k = 0; k < UQ_NQ; k++) {
			json_t *x = json_object_get(q, ema_uq_qname(k));
			json_object_set_new(x, "slope_left", num(L->slope_left[k]));
			json_object_set_new(x, "slope_right", num(L->slope_right[k]));
			json_object_set_new(x, "symmetric", json_boolean(L->symmetric[k]));
		}
		json_array_append_new(a, o);
	}
	return a;
}

static json_t *morris_json(const uq_study *s)
{
	json_t *o = json_pack("{s:I,s:i,s:I}", "trajectories", (json_int_t)s->morris_r,
			      "levels", s->morris_levels, "points", (json_int_t)(s->morris_r * (s->k + 1)));
	json_t *a = json_array();
	for (size_t i = 0; i < s->k; i++) {
		json_t *p = json_pack("{s:s}", "parameter", ema_uq_pkey(s, s->idx[i]));
		json_t *q = json_object();
		for (size_t k = 0; k < UQ_NQ; k++) {
			const ema_morris_index *m = &s->mor[k * s->k + i];
			json_object_set_new(q, ema_uq_qname(k),
					    json_pack("{s:o,s:o,s:o}", "mu_star", num(m->mu_star),
						      "mu", num(m->mu), "sigma", num(m->sigma)));
		}
		json_object_set_new(p, "quantities", q);
		json_array_append_new(a, p);
	}
	json_object_set_new(o, "indices", a);
	return o;
}

static json_t *sobol_json(const uq_study *s)
{
	json_t *o = json_pack("{s:I,s:I,s:s,s:s,s:I,s:I,s:b,s:s}", "N", (json_int_t)s->N,
			      "points", (json_int_t)(s->N * (s->sob_k + 2)),
			      "first_order", "Saltelli 2010 on outputs centred by their mean",
			      "total", "Jansen 1999", "N_start", (json_int_t)s->sob_N0,
			      "N_max", (json_int_t)s->sob_cap, "capped", s->sob_capped,
			      "rule", "every ST >= 0.1 with a 95 % bootstrap interval within +-0.05, "
			      "and the first-order sum's interval meets [0, 1] within +-0.1; N doubles "
			      "(the Sobol sequence continued, the earlier rows kept) until every FC "
			      "meets it or the next N would pass N_max (else unresolved at N)");
	json_object_set_new(o, "screening", ema_uq_screening_json(s));
	json_t *a = json_array();
	for (size_t k = 0; k < UQ_NQ; k++) {
		json_t *q = json_pack("{s:s}", "quantity", ema_uq_qname(k));
		json_object_set_new(q, "variance", num(s->sob_var[k]));
		json_t *ps = json_array();
		for (size_t i = 0; i < s->sob_k; i++) {
			const ema_sobol_index *x = &s->sob[k * s->sob_k + i];
			json_array_append_new(ps, json_pack("{s:s,s:o,s:o,s:o,s:o,s:o,s:o}",
							    "parameter", ema_uq_pkey(s, s->sob_in[i]),
							    "S1", num(x->S1), "S1_lo", num(x->S1_lo),
							    "S1_hi", num(x->S1_hi), "ST", num(x->ST),
							    "ST_lo", num(x->ST_lo), "ST_hi", num(x->ST_hi)));
		}
		json_object_set_new(q, "parameters", ps);
		json_object_set_new(q, "first_order_sum",
				    json_pack("{s:o,s:o,s:o}", "S1", num(s->sob_sum[k].S1),
					      "lo", num(s->sob_sum[k].lo), "hi", num(s->sob_sum[k].hi)));
		if (k >= (size_t)EMA_UQ_Q_FC(0)) {
			int ch = (int)k - EMA_UQ_Q_FC(0);
			json_object_set_new(q, "resolved", json_boolean(s->sob_resolved[ch]));
			json_object_set_new(q, "resolution", json_string(s->sob_resolved[ch]
				? "resolved" : s->sob_why[ch]));
		}
		json_array_append_new(a, q);
	}
	json_object_set_new(o, "indices", a);
	return o;
}

static json_t *mc_json(const uq_study *s)
{
	json_t *o = json_pack("{s:I,s:s}", "points", (json_int_t)s->nmc, "design",
			      s->nmc && s->mc_Q == s->sob_Q ? "the Sobol rows A and B (every range "
			      "varied)" : "Sobol QMC points over every range");
	json_t *q = json_object();
	for (size_t k = 0; k < UQ_NQ; k++) {
		const ema_moments *m = &s->mc[k];
		json_object_set_new(q, ema_uq_qname(k),
				    json_pack("{s:o,s:o,s:o,s:o,s:o,s:o,s:I}", "mean", num(m->mean),
					      "sd", num(m->sd), "q025", num(m->q025), "q975", num(m->q975),
					      "min", num(m->min), "max", num(m->max), "n", (json_int_t)m->n));
	}
	json_object_set_new(o, "quantities", q);
	json_t *pf = json_object();
	for (int ch = 0; ch < EMA_NDOF; ch++)
		json_object_set_new(pf, ema_channel_names[ch], num(s->pattern[ch]));
	json_object_set_new(o, "paper_pattern_fraction", pf);
	return o;
}

static json_t *calib_json(const uq_study *s)
{
	json_t *a = json_array();
	for (int c = 0; c < 3; c++) {
		const uq_calib *x = &s->cal[c];
		if (!x->done)
			continue;
		json_t *ps = json_array(), *ts = json_array();
		for (size_t i = 0; i < x->np; i++)
			json_array_append_new(ps, json_pack("{s:s,s:o,s:o}", "parameter", ema_uq_pkey(s, x->par[i]),
							    "value", num(x->val[i]),
							    "nominal", num(s->R.r[x->par[i]].nominal)));
		for (size_t t = 0; t < x->nt; t++)
			json_array_append_new(ts, json_pack("{s:s,s:o,s:o,s:o,s:b}", "quantity",
							    ema_uq_qname(x->tq[t]), "D", num(x->D[t]),
							    "model", num(x->q[x->tq[t]]),
							    "nominal", num(s->q0[x->tq[t]]),
							    "reproduced", x->reproduced[t]));
		json_array_append_new(a, json_pack("{s:s,s:s,s:o,s:o,s:o,s:I,s:b,s:o}", "target", x->name,
						   "what", x->what, "parameters", ps, "targets", ts,
						   "residual", num(x->f), "evaluations", (json_int_t)x->evals,
						   "converged", x->converged, "quantities", qvec(x->q)));
	}
	return a;
}

static json_t *vv20_json(const uq_study *s)
{
	json_t *a = json_array();
	for (size_t i = 0; i < s->nrows; i++) {
		const vv_row *r = &s->rows[i];
		json_t *o = json_pack("{s:s,s:s,s:s,s:b,s:s}", "quantity", r->quantity,
				      "source", r->source, "hypothesis", r->hypothesis, "primary", r->primary,
				      "processing", r->processing);
		json_object_set_new(o, "S", num(r->S));
		json_object_set_new(o, "S_exact", num(r->S_exact));
		json_object_set_new(o, "D", num(r->D));
		json_object_set_new(o, "u_D", num(r->u_D));
		json_object_set_new(o, "u_D_model", json_string(r->u_D_model));
		json_object_set_new(o, "E", num(r->E));
		json_object_set_new(o, "u_num", num(r->u_num));
		json_object_set_new(o, "u_input", num(r->u_input));
		json_object_set_new(o, "u_val", num(r->u_val));
		json_object_set_new(o, "ratio", num(r->ratio));
		json_object_set_new(o, "verdict", json_string(r->verdict));
		json_object_set_new(o, "cause", json_string(r->cause));
		json_object_set_new(o, "u_num_exact", num(r->u_num_exact));
		json_object_set_new(o, "verdict_exact", json_string(r->verdict_exact));
		if (r->verdict_alt) {
			const uq_record *R = &s->rec[r->rig ? UQ_REC_RIG : UQ_REC_PAPER];
			json_object_set_new(o, "alternative", json_pack("{s:s,s:o,s:o,s:s}", "window",
				R->wname[1], "S", num(r->S_alt), "u_num", num(r->u_num_alt),
				"verdict", r->verdict_alt));
		}
		json_object_set_new(o, "input_distribution", json_pack("{s:o,s:o,s:o,s:b,s:s}",
			"skewness", num(r->skew), "excess_kurtosis", num(r->exkurt),
			"h95", num(r->h95), "far_from_normal", r->far_from_normal, "test",
			"far from normal when |skewness| > 1 or |excess kurtosis| > 2 (sample moments "
			"of the propagated exact values); then the central 95 % interval's half-width "
			"h95 replaces 2 u_input"));
		json_object_set_new(o, "range_over_inputs", json_pack("[o,o]", num(r->lo), num(r->hi)));
		json_array_append_new(a, o);
	}
	return a;
}

/* the study's u_num per V&V row against sqrt(u_input^2 + u_D^2) */
static json_t *numerics_json(const uq_study *s)
{
	const uq_numerics *N = &s->num;
	json_t *o = json_pack("{s:s,s:f,s:f,s:f,s:f,s:i,s:I,s:I}", "solver", s->base.method,
			      "rtol", N->rtol, "steady_tol", N->steady_tol, "rtol_fine", N->rtol_fine,
			      "steady_tol_fine", N->steady_tol_fine, "tightened", N->tightened,
			      "points_rerun", (json_int_t)N->npoints, "points_failed",
			      (json_int_t)N->nfailed);
	json_object_set_new(o, "points", json_string("the nominal point, the nominal point at the rig's "
		"speed, and Sobol (QMC) points of the global inputs, each at the study's settings and "
		"with rtol and the steady-state tolerance / 100"));
	json_object_set_new(o, "u_num_study", qvec(N->u));
	json_t *q = json_array();
	int all = 1;
	for (size_t i = 0; i < s->nrows; i++) {
		const vv_row *r = &s->rows[i];
		double den = hypot(isfinite(r->u_input) ? r->u_input : 0, r->u_D);
		double rat = den > 0 ? r->u_num_exact / den : NAN;
		int ok = isfinite(rat) && rat <= 0.1;
		all &= ok;
		json_array_append_new(q, json_pack("{s:s,s:s,s:o,s:o,s:o,s:b}", "quantity", r->quantity,
			"source", r->source, "u_num_study", num(r->u_num_exact),
			"sqrt_u_input2_u_D2", num(den), "ratio", num(rat), "ok", ok));
	}
	json_object_set_new(o, "quantities", q);
	json_object_set_new(o, "all_within_0.1", json_boolean(all));
	json_t *v = json_pack("{s:b}", "available", N->verif);
	if (N->verif) {
		json_object_set_new(v, "file", json_string(s->o->verification));
		json_object_set_new(v, "worst_quantity", json_string(N->verif_worst_q));
		json_object_set_new(v, "difference", num(N->verif_diff));
		json_object_set_new(v, "combined_u_num", num(N->verif_u));
		json_object_set_new(v, "ratio", num(N->verif_worst));
		json_object_set_new(v, "ok", json_boolean(N->verif_ok));
	}
	json_object_set_new(o, "nominal_vs_verification", v);
	return o;
}

static json_t *speed_json(const uq_study *s)
{
	return json_pack("{s:f,s:f,s:b,s:f,s:f,s:f,s:s}", "f_b_observed", s->rig_fb,
			 "u_f_b", s->rig_fb_u, "f_b_on_bin", s->rig_fb_on_bin,
			 "f_b_model_at_nominal_speed", s->q0[EMA_UQ_Q_FB],
			 "speed_rpm", s->rig_speed, "u_speed_rpm", s->rig_speed_u, "how",
			 "speed = nominal speed x observed f_b / model f_b (f_b is proportional to the "
			 "speed, MODEL_SPEC section 3); u from the 5 s record's bin width / sqrt 12. The "
			 "rig's f_b is the speed calibration, not a validation datum.");
}

static json_t *records_json(const uq_study *s)
{
	json_t *a = json_array();
	for (int k = 0; k < UQ_NREC; k++) {
		const uq_record *R = &s->rec[k];
		json_t *o = json_pack("{s:s,s:b}", "record", k == UQ_REC_PAPER ? "paper" : "rig",
				      "done", R->done);
		if (!R->done) {
			json_object_set_new(o, "why", json_string(R->why));
		} else {
			json_object_set_new(o, "t_start_s", json_real(R->t_start));
			json_object_set_new(o, "t_end_s", json_real(R->t_end));
			json_object_set_new(o, "speed_rpm", json_real(R->speed_rpm));
			json_object_set_new(o, "delta_hz", json_real(R->delta));
			json_object_set_new(o, "rtol", json_real(R->rtol));
			json_object_set_new(o, "rtol_fine", json_real(R->rtol_fine));
			for (int w = 0; w < UQ_NWIN; w++) {
				json_t *x = json_pack("{s:s}", "window", R->wname[w]);
				json_object_set_new(x, "quantities", qvec(R->q[w]));
				json_object_set_new(x, "u_num", qvec(R->u[w]));
				json_object_set_new(o, w ? "alternative" : "primary", x);
			}
		}
		json_array_append_new(a, o);
	}
	return a;
}

int ema_uq_write_json(const uq_study *s, const char *path, const char *date,
		      const char *mach)
{
	const ema_uq_opts *o = s->o;
	json_t *j = json_pack("{s:s,s:s,s:s,s:s,s:s}", "schema", "emaref-uq/1",
			      "command", o->command ? o->command : "emaref uq",
			      "revision", s->revision, "date", date, "machine", mach);
	json_object_set_new(j, "study_of_record", json_boolean(!o->quick));
	if (o->quick)
		json_object_set_new(j, "note", json_string("uq --quick: a small version of every part "
							   "for CI; not the study of record"));
	json_object_set_new(j, "wall_time_s", json_real(s->wall_s));
	json_object_set_new(j, "evaluations", json_integer((json_int_t)s->evals));
	json_object_set_new(j, "point_cost_s", num(s->evals ? s->eval_s / s->evals : NAN));
	json_object_set_new(j, "rhs_evaluations", json_integer((json_int_t)s->rhs));
	json_object_set_new(j, "failed", json_integer((json_int_t)s->failed));
	json_t *fm = json_array();
	for (size_t i = 0; i < s->failed && i < 3; i++)
		json_array_append_new(fm, json_string(s->fail_msg[i]));
	json_object_set_new(j, "failures", fm);
	json_object_set_new(j, "settings",
			    json_pack("{s:s,s:I,s:I,s:I,s:b,s:s,s:f,s:f,s:s,s:i}", "ranges", o->ranges,
				      "samples", (json_int_t)o->samples, "morris_trajectories",
				      (json_int_t)o->morris_r, "seed", (json_int_t)o->seed, "quick", o->quick,
				      "solver", s->base.method, "rtol", s->base.rtol,
				      "speed_rpm", s->speed0, "settling",
				      "each case to its detected periodic steady state (ema_steady.h: "
				      "period-to-period change below atol_scale rtol)",
				      "ranks", ema_exec_size()));
	json_object_set_new(j, "ranges", ranges_json(s));
	json_object_set_new(j, "nominal", qvec(s->q0));
	json_t *rig = json_pack("{s:f,s:f}", "speed_rpm", s->rig_speed, "f_b_observed", s->rig_fb);
	json_object_set_new(rig, "quantities", qvec(s->q0_rig));
	json_object_set_new(j, "nominal_rig", rig);
	json_t *un = json_pack("{s:s}", "source", s->u_num_source);
	json_object_set_new(un, "values", qvec(s->u_num));
	json_object_set_new(j, "u_num", un);
	if (s->has_local)
		json_object_set_new(j, "local", local_json(s));
	if (s->mor)
		json_object_set_new(j, "morris", morris_json(s));
	if (s->sob)
		json_object_set_new(j, "sobol", sobol_json(s));
	if (s->nmc)
		json_object_set_new(j, "propagation", mc_json(s));
	if (s->has_ident)
		json_object_set_new(j, "identifiability", ema_uq_ident_json(s));
	if (s->scan.done)
		json_object_set_new(j, "spall_scan", ema_uq_scan_json(s));
	json_object_set_new(j, "identities", ema_uq_identities_json(s));
	if (s->nhyp)
		json_object_set_new(j, "hypotheses", ema_uq_hypotheses_json(s));
	json_object_set_new(j, "calibration", s->gcal.done ? ema_uq_gcal_json(s, &s->gcal)
							   : calib_json(s));
	json_object_set_new(j, "numerics", numerics_json(s));
	json_object_set_new(j, "speed_calibration", speed_json(s));
	json_object_set_new(j, "records", records_json(s));
	json_object_set_new(j, "vv20_hypothesis", json_pack("{s:s,s:s}", "name", s->hypothesis,
							    "reason", s->hypothesis_reason));
	json_object_set_new(j, "vv20", vv20_json(s));
	int rc = ema_json_write(j, path);
	json_decref(j);
	return rc;
}

int ema_uq_write_design(const uq_study *s, const char *path)
{
	ema_out out;
	int rc = ema_out_open(&out, path);
	if (rc)
		return rc;
	fprintf(out.f, "# emaref uq Sobol design: rows A (N), B (N), E_1..E_k (N each; E_i = A "
		"with column i from B), N = %zu; u_* unit coordinates, then parameter values, "
		"then quantities; the ranges not listed at their nominal values\nrow", s->N);
	for (size_t i = 0; i < s->sob_k; i++)
		fprintf(out.f, ",u_%s", ema_uq_pkey(s, s->sob_in[i]));
	for (size_t i = 0; i < s->sob_k; i++)
		fprintf(out.f, ",%s", ema_uq_pkey(s, s->sob_in[i]));
	for (size_t q = 0; q < UQ_NQ; q++)
		fprintf(out.f, ",%s", ema_uq_qname(q));
	fputc('\n', out.f);
	size_t n = s->N * (s->sob_k + 2);
	for (size_t r = 0; r < n; r++) {
		fprintf(out.f, "%zu", r);
		for (size_t i = 0; i < s->sob_k; i++)
			fprintf(out.f, ",%.17g", s->sob_U[r * s->sob_k + i]);
		for (size_t i = 0; i < s->sob_k; i++)
			fprintf(out.f, ",%.17g", ema_range_value(&s->R.r[s->sob_in[i]], s->sob_U[r * s->sob_k + i]));
		for (size_t q = 0; q < UQ_NQ; q++)
			fprintf(out.f, ",%.17g", s->sob_Q[r * UQ_NQ + q]);
		fputc('\n', out.f);
	}
	return ema_out_commit(&out);
}

