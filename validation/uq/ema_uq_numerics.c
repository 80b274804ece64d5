/* ema_uq_numerics.c - the study's own numerical uncertainty, measured at
 * its settings (issue 24 item 4), and the nominal point against the
 * verification report.
 *
 * The nominal point, the nominal point at the rig's speed and
 * UQ_NUM_POINTS (quick: UQ_NUM_POINTS_QUICK) Sobol points spread over the
 * global inputs' ranges are evaluated at the study's settings and again
 * with rtol and the steady-state tolerance each divided by
 * UQ_NUM_REFINE; the largest difference per quantity is the study's
 * u_num.  Where it exceeds UQ_NUM_RATIO times the points' own spread (a
 * lower estimate of u_input: the ratio to sqrt(u_input^2 + u_D^2) is
 * then smaller still) for a quantity the V&V table uses, the settings are
 * divided by 10 and the measurement repeated, at most UQ_NUM_TIGHTEN
 * times; what was used is recorded.  The final ratio per V&V row, with
 * the propagated u_input and u_D, is computed with the rows
 * (ema_uq_out.c prints it).  The study's u_num of a quantity is the
 * larger of this measurement and the verification report's u_num.
 *
 * The check: the nominal exact f_b and FC (the V&V rows' S_exact at the
 * paper's point) must agree with the verification report's converged
 * values within the combined u_num sqrt(u_study^2 + u_verify^2); when
 * one does not, the study fails (EMA_ETOL). */
#include "ema_uq_study.h"

#include "ema_error.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define UQ_NUM_POINTS 32
#define UQ_NUM_POINTS_QUICK 20
#define UQ_NUM_REFINE 100.0
#define UQ_NUM_RATIO 0.1
#define UQ_NUM_TIGHTEN 2

int ema_uq_read_verification(uq_study *s, const char *path)
{
	json_error_t e;
	json_t *j = json_load_file(path, 0, &e);
	if (!j)
		return EMA_ERROR(EMA_EINPUT, "%s:%d: %s", path, e.line, e.text);
	json_t *sum = json_object_get(j, "summary");
	size_t i, found = 0;
	json_t *row;
	json_array_foreach(sum, i, row) {
		const char *name = json_string_value(json_object_get(row, "quantity"));
		json_t *u = json_object_get(row, "u_num"), *v = json_object_get(row, "value");
		json_t *fu = json_object_get(row, "fft_u_num");
		if (!name || !json_is_number(u))
			continue;
		char c[16], ch[16], h[8], qn[48];
		if (sscanf(name, "%15s %15s %7s", c, ch, h) == 3 && h[0] == 'P')
			snprintf(qn, sizeof qn, "%s_%s_%s", c, h, ch);
		else if (sscanf(name, "FC %15s", ch) == 1)
			snprintf(qn, sizeof qn, "fc_%s", ch);
		else
			continue;
		int q = ema_uq_qindex(qn);
		if (q >= 0) {
			s->u_num_verif[q] = json_number_value(u);
			s->v_value[q] = json_is_number(v) ? json_number_value(v) : NAN;
			s->v_fft_u[q] = json_is_number(fu) ? json_number_value(fu) : NAN;
			found++;
		}
	}
	json_decref(j);
	if (!found)
		return EMA_ERROR(EMA_EINPUT, "%s: no u_num of a published quantity in its summary", path);
	s->num.verif = 1;
	s->num.nverif = found;
	return 0;
}

/* the quantities the V&V table uses: f_b, FC and P of the channels with
 * published data */
static int used(const uq_study *s, size_t q)
{
	if (q == EMA_UQ_Q_FB)
		return 1;
	for (int ch = 0; ch < EMA_NDOF; ch++) {
		const char *n = ema_channel_names[ch];
		int pub = ema_expdata_sim_has_fc(s->ed, n);
		for (size_t i = 0; i < ema_expdata_table2_nrows(s->ed); i++)
			pub |= !strcmp(ema_expdata_table2_row_name(s->ed, i), n);
		if (!pub)
			continue;
		if (q == (size_t)EMA_UQ_Q_FC(ch))
			return 1;
		for (int f = 0; f < 2; f++)
			for (int h = 0; h < EMA_NHARM; h++)
				if (q == (size_t)EMA_UQ_Q_P(f, ch, h))
					return 1;
	}
	return 0;
}

static int set_rtol(ema_params *p, double rtol)
{
	return ema_params_set_number(p, "solver.rtol", rtol, "uq numerics");
}

/* the nominal, rig and spread points at the current settings and refined;
 * *worst the largest u / spread over the used quantities */
static int measure(uq_study *s, double *worst)
{
	size_t ns = s->o->quick ? UQ_NUM_POINTS_QUICK : UQ_NUM_POINTS, n = ns + 2, k = s->k;
	ema_params *P = malloc(2 * n * sizeof *P);
	double *U = malloc(ns * k * sizeof *U), *Q = malloc(2 * n * UQ_NQ * sizeof *Q);
	int *st = calloc(2 * n, sizeof *st), rc = 0;
	if (!P || !U || !Q || !st) {
		rc = EMA_ERROR(EMA_ENOMEM, "numerics: %zu points", n);
		goto out;
	}
	if ((rc = ema_gsa_qmc_design(k, ns, U)))
		goto out;
	P[0] = s->base;
	P[1] = s->base;
	if ((rc = ema_params_set_number(&P[1], "operation.speed_rpm", s->rig_speed, "uq numerics")))
		goto out;
	for (size_t i = 0; i < ns; i++)
		if ((rc = ema_uq_point(&s->base, &s->R, s->idx, k, U + i * k, &P[2 + i],
				       "uq numerics")))
			goto out;
	for (size_t i = 0; i < n; i++) {
		P[n + i] = P[i];
		if ((rc = set_rtol(&P[n + i], s->num.rtol_fine)))
			goto out;
	}
	ema_uq_say(s, "numerics: %zu points at rtol %g, steady tolerance %g and at rtol %g, %g", n,
		   s->num.rtol, s->num.steady_tol, s->num.rtol_fine, s->num.steady_tol_fine);
	if ((rc = ema_uq_eval_batch(s, "numerics", P, NULL, n, Q, st)))
		goto out;
	{
		ema_sweep_settings keep = s->set;
		s->set.steady.tol = s->num.steady_tol_fine;
		rc = ema_uq_eval_batch(s, "numerics (refined)", P + n, NULL, n, Q + n * UQ_NQ, st + n);
		s->set = keep;
		if (rc)
			goto out;
	}
	s->num.npoints = n;
	s->num.nfailed = 0;
	*worst = 0;
	for (size_t q = 0; q < UQ_NQ; q++) {
		double u = 0, m = 0, m2 = 0;
		size_t c = 0;
		for (size_t i = 0; i < n; i++) {
			double a = Q[i * UQ_NQ + q], b = Q[(n + i) * UQ_NQ + q];
			if (!isfinite(a) || !isfinite(b))
				continue;
			u = fmax(u, fabs(a - b));
			if (i >= 2) {
				m += a;
				m2 += a * a;
				c++;
			}
		}
		s->num.u[q] = u;
		double sd = c > 1 ? sqrt(fmax((m2 - m * m / c) / (c - 1), 0)) : 0;
		if (used(s, q) && sd > 0)
			*worst = fmax(*worst, u / sd);
	}
	for (size_t i = 0; i < 2 * n; i++)
		s->num.nfailed += st[i] != 0;
out:
	free(P);
	free(U);
	free(Q);
	free(st);
	return rc;
}

/* the nominal points again (after a tightening) */
static int nominal_again(uq_study *s)
{
	ema_params p = s->base;
	double qp[UQ_NQ];
	int rc;
	if ((rc = ema_uq_eval_point(s, &s->base, s->q0)))
		return EMA_ERROR(rc, "the nominal point failed: %s", s->fail_msg[0]);
	if ((rc = ema_params_set_number(&p, "operation.speed_rpm", s->rig_speed, "uq numerics")) ||
	    (rc = ema_uq_eval_point(s, &p, s->q0_rig)) ||
	    (rc = ema_params_set_number(&p, "operation.speed_rpm", s->rig_speed + 1, "uq numerics")) ||
	    (rc = ema_uq_eval_point(s, &p, qp)))
		return rc;
	for (size_t q = 0; q < UQ_NQ; q++)
		s->drig[q] = qp[q] - s->q0_rig[q];
	return 0;
}

int ema_uq_numerics(uq_study *s)
{
	uq_numerics *N = &s->num;
	int rc;
	for (;;) {
		double worst = 0;
		N->rtol = s->base.rtol;
		N->steady_tol = s->set.steady.tol > 0 ? s->set.steady.tol
						      : s->base.atol_scale * s->base.rtol;
		N->rtol_fine = N->rtol / UQ_NUM_REFINE;
		N->steady_tol_fine = N->steady_tol / UQ_NUM_REFINE;
		if ((rc = measure(s, &worst)))
			return rc;
		if (worst <= UQ_NUM_RATIO || N->tightened == UQ_NUM_TIGHTEN)
			break;
		N->tightened++;
		ema_uq_say(s, "numerics: u_num is %.3g of the spread of a quantity (> %g): settings "
			   "divided by 10", worst, UQ_NUM_RATIO);
		if ((rc = set_rtol(&s->base, N->rtol / 10)))
			return rc;
		s->set.steady.tol = N->steady_tol / 10;
		if ((rc = nominal_again(s)))
			return rc;
	}
	N->done = 1;
	for (size_t q = 0; q < UQ_NQ; q++)
		s->u_num[q] = isfinite(s->u_num_verif[q]) ? fmax(N->u[q], s->u_num_verif[q]) : N->u[q];
	if (N->verif)
		snprintf(s->u_num_source, sizeof s->u_num_source,
			 "the larger of the study's own measured u_num (%zu points rerun at rtol and "
			 "steady tolerance / %g) and the verification report's (%s, %zu quantities)",
			 N->npoints, UQ_NUM_REFINE, s->o->verification, N->nverif);
	else
		snprintf(s->u_num_source, sizeof s->u_num_source,
			 "the study's own measured u_num (%zu points rerun at rtol and steady "
			 "tolerance / %g); no verification report", N->npoints, UQ_NUM_REFINE);
	return 0;
}

int ema_uq_numerics_check(uq_study *s)
{
	uq_numerics *N = &s->num;
	N->verif_ok = 1;
	N->verif_worst = 0;
	if (!N->verif)
		return 0;
	for (size_t q = 0; q < UQ_NQ; q++) {
		if (q != EMA_UQ_Q_FB && q < (size_t)EMA_UQ_Q_FC(0))
			continue;
		double v = q == EMA_UQ_Q_FB ? NAN : s->v_value[q];
		if (!isfinite(v) || !isfinite(s->q0[q]))
			continue;
		double d = fabs(s->q0[q] - v), u = hypot(N->u[q], s->u_num_verif[q]);
		double r = u > 0 ? d / u : (d > 0 ? INFINITY : 0);
		if (r >= N->verif_worst) {
			N->verif_worst = r;
			N->verif_diff = d;
			N->verif_u = u;
			snprintf(N->verif_worst_q, sizeof N->verif_worst_q, "%s", ema_uq_qname(q));
		}
	}
	if (N->verif_worst > 1) {
		N->verif_ok = 0;
		return EMA_ERROR(EMA_ETOL, "the nominal %s = %.10g disagrees with the verification "
				 "report (%s) by %.3g, beyond the combined u_num %.3g (the study's "
				 "measured and the report's): the study's settings or its "
				 "configuration do not reproduce the verified paper case",
				 N->verif_worst_q, s->q0[ema_uq_qindex(N->verif_worst_q)],
				 s->o->verification, N->verif_diff, N->verif_u);
	}
	return 0;
}
