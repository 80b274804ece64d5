/* ema_uq_ident.c - practical identifiability of the assumed parameters
 * over the region, on the published quantities only (issue 22 item 5;
 * Brun, Reichert, Kuensch 2001).
 *
 * Rows: the primary hypothesis' V&V 20 rows (f_b, the paper's simulated
 * FC, Table 2's FC readings and the harmonic changes (P_f - P_n)/P_n, the
 * smooth quantity whose signs are the paper's pattern), each scaled by its
 * comparison's resolution sqrt(u_D^2 + u_num^2), so that the importance
 * delta_j is Brun's delta^msqr against the data's uncertainty: delta_j < 1
 * means that the parameter's whole range moves the published numbers, in
 * the mean square, by less than their uncertainty.  The rig's rows are
 * taken at the paper's speed (the speed calibration moves the speed by a
 * fraction stated in uq.json, far less than the ranges move them).
 * Columns: the continuous paper-scope ranges (a discrete one has no
 * derivative; it takes its value at each point).  Points: the first M
 * points of a Sobol sequence over every paper-scope range, the region the
 * propagation and the scan cover; at each, forward differences in unit
 * coordinates at a step du chosen from the study's u_num (a difference of
 * u_num is a 1e-3 part of FC's change over the step, as the local
 * sensitivities choose theirs, bounded to [1e-4, 5e-2] of the range).
 * Verdict: a parameter is identifiable when it is in the identifiable set
 * (delta_j >= 1, collinearity gamma <= 10 with the more important ones) at
 * at least half the points, and Sobol (S_T >= UQ_IDENT_ST_MIN on some
 * published FC) or the Morris screening do not find it without influence.
 */
#include "ema_uq_out_gsa.h"

#include "ema_error.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static json_t *num(double v)
{
	return isfinite(v) ? json_real(v) : json_null();
}

/* 1, 0, or -1 (not known) from the Sobol indices or the screening */
static int influence(const uq_study *s, int ri)
{
	int pub[EMA_NDOF];
	if (!s->sob)
		return -1;
	ema_uq_published_fc(s, pub);
	for (size_t i = 0; i < s->sob_k; i++) {
		if (s->sob_in[i] != ri)
			continue;
		for (int ch = 0; ch < EMA_NDOF; ch++)
			if (pub[ch] && s->sob[(size_t)EMA_UQ_Q_FC(ch) * s->sob_k + i].ST >= UQ_IDENT_ST_MIN)
				return 1;
		return 0;
	}
	return 0;	/* screened out by Morris */
}

int ema_uq_ident(uq_study *s)
{
	uq_ident *g = &s->gid;
	g->M = s->o->quick ? 4 : 64;
	g->ncols = g->nrows = 0;
	g->rig_speed_ratio = s->rig_speed / s->speed0;
	int pos[EMA_RANGES_MAX];	/* a column's position in the unit rows */
	for (size_t i = 0; i < s->k; i++)
		if (s->R.r[s->idx[i]].dist != EMA_DIST_DISCRETE) {
			pos[g->ncols] = (int)i;
			g->cols[g->ncols++] = s->idx[i];
		}
	double scale[UQ_MAX_ROWS];
	for (size_t r = 0; r < s->nrows && g->nrows < UQ_MAX_ROWS; r++) {
		const vv_row *w = &s->rows[r];
		double sc = hypot(w->u_D, isfinite(w->u_num_exact) ? w->u_num_exact : 0);
		if (!w->primary || !(sc > 0) || !isfinite(sc))
			continue;
		scale[g->nrows] = sc;
		g->rowi[g->nrows++] = (int)r;
	}
	if (g->ncols < 2 || g->nrows < 1)
		return 0;
	double urel = 0;
	for (int ch = 0; ch < EMA_NDOF; ch++) {
		int q = EMA_UQ_Q_FC(ch);
		if (isfinite(s->u_num[q]) && s->q0[q] != 0)
			urel = fmax(urel, s->u_num[q] / fabs(s->q0[q]));
	}
	g->du = fmin(fmax(1e3 * urel, 1e-4), 5e-2);
	size_t k = s->k, kc = g->ncols, M = g->M, n = M * (kc + 1), nq = g->nrows;
	double *U0 = malloc(M * k * sizeof *U0), *C0 = malloc(M * kc * sizeof *C0);
	double *X = malloc(n * kc * sizeof *X), *h = malloc(M * kc * sizeof *h);
	double *U = malloc(n * k * sizeof *U), *Q = malloc(n * UQ_NQ * sizeof *Q);
	double *Y = malloc(n * nq * sizeof *Y), *S = malloc(M * nq * kc * sizeof *S);
	unsigned char elig[EMA_RANGES_MAX];
	int rc = 0;
	if (!U0 || !C0 || !X || !h || !U || !Q || !Y || !S) {
		rc = EMA_ERROR(EMA_ENOMEM, "identifiability at %zu points", M);
		goto out;
	}
	if ((rc = ema_gsa_qmc_design(k, M, U0)))
		goto out;
	for (size_t m = 0; m < M; m++)
		for (size_t c = 0; c < kc; c++)
			C0[m * kc + c] = U0[m * k + (size_t)pos[c]];
	if ((rc = ema_ident_fd_design(kc, M, C0, g->du, X, h)))
		goto out;
	for (size_t m = 0; m < M; m++)
		for (size_t j = 0; j <= kc; j++) {
			double *u = U + (m * (kc + 1) + j) * k;
			memcpy(u, U0 + m * k, k * sizeof *u);
			for (size_t c = 0; c < kc; c++)
				u[pos[c]] = X[(m * (kc + 1) + j) * kc + c];
		}
	ema_uq_say(s, "identifiability: %zu points of the region x %zu forward differences "
		   "(step %g of each range), %zu points", M, kc, g->du, n);
	if ((rc = ema_uq_eval_units(s, "identifiability", s->idx, k, U, n, Q)))
		goto out;
	for (size_t p = 0; p < n; p++)
		for (size_t i = 0; i < nq; i++)
			Y[p * nq + i] = ema_uq_row_value(&s->rows[g->rowi[i]], Q + p * UQ_NQ);
	if ((rc = ema_ident_fd_matrix(kc, M, nq, Y, h, scale, S)))
		goto out;
	for (size_t c = 0; c < kc; c++) {
		g->influential[c] = influence(s, g->cols[c]);
		elig[c] = g->influential[c] != 0;
	}
	if ((rc = ema_ident_global_analyse(S, M, nq, kc, UQ_IDENT_DELTA_MIN, elig, &g->g)))
		goto out;
	for (size_t c = 0; c < kc; c++)
		g->identifiable[c] = elig[c] && 2 * g->g.frac_ident[c] >= 1;
	s->has_ident = 1;
out:
	free(U0);
	free(C0);
	free(X);
	free(h);
	free(U);
	free(Q);
	free(Y);
	free(S);
	return rc;
}

void ema_uq_ident_free(uq_ident *g)
{
	ema_ident_global_free(&g->g);
}

json_t *ema_uq_ident_json(const uq_study *s)
{
	const uq_ident *g = &s->gid;
	const ema_ident_global *x = &g->g;
	json_t *o = json_pack("{s:s,s:I,s:I,s:f,s:f,s:f,s:f,s:s,s:s}",
			      "method", "Brun et al. 2001 at every point of a Sobol sequence over the "
			      "paper-scope ranges, forward differences in unit coordinates; rows scaled "
			      "by sqrt(u_D^2 + u_num^2), so delta is delta^msqr against the data",
			      "points", (json_int_t)g->M, "points_used", (json_int_t)x->nused,
			      "step", g->du, "delta_min", UQ_IDENT_DELTA_MIN,
			      "gamma_threshold", EMA_IDENT_GAMMA_MAX, "S_T_min", UQ_IDENT_ST_MIN,
			      "rule", "identifiable: in the point's identifiable set (by importance, "
			      "delta >= delta_min, gamma <= threshold with the more important ones) at "
			      "at least half the points, and not without influence by Sobol (S_T >= "
			      "S_T_min on some published FC) or the Morris screening",
			      "rig_rows", "at the paper's speed");
	json_object_set_new(o, "rig_speed_ratio", num(g->rig_speed_ratio));
	json_t *rows = json_array();
	for (size_t i = 0; i < g->nrows; i++) {
		const vv_row *r = &s->rows[g->rowi[i]];
		json_array_append_new(rows, json_pack("{s:s,s:s}", "quantity", r->quantity,
						      "source", r->source));
	}
	json_object_set_new(o, "quantities", rows);
	json_t *ps = json_array();
	for (size_t c = 0; c < g->ncols; c++) {
		json_t *p = json_pack("{s:s,s:o,s:o,s:o,s:o,s:b}", "parameter",
				      ema_uq_pkey(s, g->cols[c]), "delta_median", num(x->delta_med[c]),
				      "delta_max", num(x->delta_max[c]),
				      "fraction_important", num(x->frac_important[c]),
				      "fraction_identifiable", num(x->frac_ident[c]),
				      "identifiable", g->identifiable[c]);
		json_object_set_new(p, "influential", g->influential[c] < 0 ? json_null()
						      : json_boolean(g->influential[c]));
		json_array_append_new(ps, p);
	}
	json_object_set_new(o, "parameters", ps);
	json_t *pairs = json_array();
	for (size_t a = 0; a < g->ncols; a++)
		for (size_t b = a + 1; b < g->ncols; b++)
			json_array_append_new(pairs, json_pack("{s:[s,s],s:o,s:o,s:o}", "parameters",
				ema_uq_pkey(s, g->cols[a]), ema_uq_pkey(s, g->cols[b]),
				"fraction_identifiable", num(x->pair_frac[a * g->ncols + b]),
				"gamma_median", num(x->pair_med[a * g->ncols + b]),
				"gamma_max", num(x->pair_max[a * g->ncols + b])));
	json_object_set_new(o, "pairs", pairs);
	json_t *sv = json_array();
	for (size_t c = 0; c < g->ncols; c++)
		json_array_append_new(sv, json_pack("{s:I,s:o,s:o,s:o}", "index", (json_int_t)(c + 1),
						    "median", num(x->sv_med[c]), "min", num(x->sv_min[c]),
						    "max", num(x->sv_max[c])));
	json_object_set_new(o, "singular_values", sv);
	json_t *set = json_array(), *is = json_array();
	for (size_t j = 0; j < x->nset; j++)
		json_array_append_new(set, json_string(ema_uq_pkey(s, g->cols[x->set[j]])));
	for (size_t c = 0; c < g->ncols; c++)
		if (g->identifiable[c])
			json_array_append_new(is, json_string(ema_uq_pkey(s, g->cols[c])));
	json_object_set_new(o, "identifiable", json_pack("{s:o,s:o,s:o,s:o,s:o}", "parameters", is,
		"majority_set", set, "fraction_of_points", num(x->set_frac),
		"gamma_median", num(x->set_med), "gamma_max", num(x->set_max)));
	return o;
}

static const char *gs(double v, char *buf)
{
	if (isinf(v))
		snprintf(buf, 32, "inf");
	else if (!isfinite(v))
		snprintf(buf, 32, "-");
	else
		snprintf(buf, 32, "%.3g", v);
	return buf;
}

void ema_uq_ident_doc(const uq_study *s, ema_doc *d)
{
	const uq_ident *g = &s->gid;
	const ema_ident_global *x = &g->g;
	char b[4][32];
	ema_doc_h2(d, "Identifiability over the region");
	ema_doc_p(d, "Brun et al. (2001) at %zu points of a Sobol sequence over the ranges (%zu used), "
		  "each with forward differences at %s of each continuous range, on the %zu published "
		  "rows of the V&V 20 table (f_b, the FC, the harmonic changes (P_f - P_n)/P_n whose "
		  "signs are the pattern; the rig's rows at the paper's speed), each divided by "
		  "sqrt(u_D^2 + u_num^2): the importance delta is the mean-square change of the "
		  "published numbers over the parameter's whole range in units of their uncertainty. "
		  "A parameter is identifiable where delta >= %g and its collinearity index gamma with "
		  "the more important ones stays <= %g; it is called identifiable when that holds at "
		  "at least half the points and the Sobol indices (S_T >= %g on some published FC) or "
		  "the Morris screening do not find it without influence.", g->M, x->nused,
		  gs(g->du, b[0]), g->nrows, UQ_IDENT_DELTA_MIN, EMA_IDENT_GAMMA_MAX, UQ_IDENT_ST_MIN);
	ema_table *t = ema_doc_table(d, 6, "Importance and identifiability over the region");
	const char *hd[6] = { "parameter", "delta median", "delta max", "fraction identifiable",
			      "influential (Sobol/Morris)", "identifiable" };
	for (int i = 0; i < 6; i++)
		ema_table_cell(t, "%s", hd[i]);
	ema_table_end_row(t);
	for (size_t c = 0; c < g->ncols; c++) {
		ema_table_cell(t, "`%s`", ema_uq_pkey(s, g->cols[c]));
		ema_table_cell(t, "%s", gs(x->delta_med[c], b[0]));
		ema_table_cell(t, "%s", gs(x->delta_max[c], b[1]));
		ema_table_cell(t, "%s", gs(x->frac_ident[c], b[2]));
		ema_table_cell(t, "%s", g->influential[c] < 0 ? "not known" :
				       g->influential[c] ? "yes" : "no");
		ema_table_cell(t, "%s", g->identifiable[c] ? "yes" : "no");
		ema_table_end_row(t);
	}
	/* the singular values belong to directions, not to parameters */
	ema_table *sv = ema_doc_table(d, 4, "Singular values of the column-normalised matrix over "
				      "the points");
	const char *sh[4] = { "index", "median", "min", "max" };
	for (int i = 0; i < 4; i++)
		ema_table_cell(sv, "%s", sh[i]);
	ema_table_end_row(sv);
	for (size_t c = 0; c < g->ncols; c++) {
		ema_table_cell(sv, "%zu", c + 1);
		ema_table_cell(sv, "%s", gs(x->sv_med[c], b[0]));
		ema_table_cell(sv, "%s", gs(x->sv_min[c], b[1]));
		ema_table_cell(sv, "%s", gs(x->sv_max[c], b[2]));
		ema_table_end_row(sv);
	}
	/* the pairs that are collinear somewhere: the fraction where not
	 * (every pair is in uq.json; here those of parameters not found
	 * without influence) */
	ema_table *pt = ema_doc_table(d, 4, "Pairs of influential parameters collinear at some "
				      "points (gamma > threshold; every pair in uq.json)");
	const char *ph[4] = { "pair", "fraction with gamma <= threshold", "gamma median",
			      "gamma max" };
	for (int i = 0; i < 4; i++)
		ema_table_cell(pt, "%s", ph[i]);
	ema_table_end_row(pt);
	for (size_t a = 0; a < g->ncols; a++)
		for (size_t c = a + 1; c < g->ncols; c++) {
			size_t j = a * g->ncols + c;
			if (!(x->pair_frac[j] < 1) || !g->influential[a] || !g->influential[c])
				continue;
			ema_table_cell(pt, "`%s`, `%s`", ema_uq_pkey(s, g->cols[a]),
				       ema_uq_pkey(s, g->cols[c]));
			ema_table_cell(pt, "%s", gs(x->pair_frac[j], b[0]));
			ema_table_cell(pt, "%s", gs(x->pair_med[j], b[1]));
			ema_table_cell(pt, "%s", gs(x->pair_max[j], b[2]));
			ema_table_end_row(pt);
		}
	char set[1024];
	size_t m = 0;
	set[0] = '\0';
	for (size_t c = 0; c < g->ncols; c++)
		if (g->identifiable[c] && m < sizeof set)
			m += (size_t)snprintf(set + m, sizeof set - m, "%s`%s`", m ? ", " : "",
					      ema_uq_pkey(s, g->cols[c]));
	ema_doc_p(d, "Identifiable over the region: %s.", m ? set : "none");
	if (x->nset)
		ema_doc_p(d, "The parameters identifiable at at least half the points (majority_set "
			  "in uq.json, before the influence check) have gamma <= %g together at a fraction %s of the points "
			  "(gamma median %s, max %s).", EMA_IDENT_GAMMA_MAX, gs(x->set_frac, b[0]),
			  gs(x->set_med, b[1]), gs(x->set_max, b[2]));
}
