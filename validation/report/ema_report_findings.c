/* ema_report_findings.c - the report's sections on the errata, the
 * solver agreement and "What this shows" (the findings, generated from
 * the numbers). */
#include "ema_report_priv.h"
#include "ema_error.h"
#include "ema_radau5.h"
#include "ema_results.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

void ema_report_section_errata(report *r, ema_doc *doc, json_t *res)
{
	json_t *e = json_object();
	ema_table *t;
	char a[32];

	ema_doc_h2(doc, "Effect of the errata");
	ema_doc_p(doc, "The same cases under profile `paper` (the printed equations with the fixes "
		  "E1, E2, E5, E6 without which the model is undefined or ill-posed) and profile "
		  "`consistent` (also E3, E4: no torque in the force rows, gravity once); exact FC.");
	t = ema_doc_table(doc, 4, "FC (exact) by profile");
	ema_table_cell(t, "channel"); ema_table_cell(t, "paper"); ema_table_cell(t, "consistent");
	ema_table_cell(t, "consistent - paper");
	ema_table_end_row(t);
	for (int ch = 0; ch < EMA_NDOF; ch++) {
		ema_table_cell(t, "%s", ema_channel_names[ch]);
		ema_table_cell(t, "%s", ema_report_num(r->fc_prof[0][ch], a));
		ema_table_cell(t, "%s", ema_report_num(r->fc_prof[1][ch], a));
		ema_table_cell(t, "%s", ema_report_num(r->fc_prof[1][ch] - r->fc_prof[0][ch], a));
		ema_table_end_row(t);
	}
	for (int k = 0; k < 2; k++) {
		json_t *o = json_object();
		for (int ch = 0; ch < EMA_NDOF; ch++)
			json_object_set_new(o, ema_channel_names[ch], json_real(r->fc_prof[k][ch]));
		json_object_set_new(e, k ? "consistent" : "paper", json_pack("{s:o}", "fc_exact", o));
	}
	if (r->literal.status)
		ema_doc_p(doc, "Profile `literal` (E2 as printed: |x_n - x_s| and |y_n - y_s| in "
			  "Eq. 21) was run and stopped with %s after %lu steps: %s",
			  ema_strerror(r->literal.status), r->literal.st.steps, r->literal.message);
	else
		ema_doc_p(doc, "Profile `literal` was run for %g s and did not leave the physical "
			  "range: the expected divergence did not occur.", r->literal.t_end);
	json_object_set_new(e, "literal", json_pack("{s:s,s:f,s:s,s:I}",
		"status", r->literal.status ? ema_strerror(r->literal.status) : "completed",
		"t_end_s", r->literal.t_end, "message", r->literal.message,
		"steps", (json_int_t)r->literal.st.steps));
	json_object_set_new(res, "errata", e);
}

void ema_report_section_agreement(report *r, ema_doc *doc, json_t *res)
{
	static const char *const solver[2] = { "rk45", "radau5" };
	ema_table *t;
	json_t *aj;
	char a[32];

	ema_doc_h2(doc, "Solver agreement: rk45 and radau5");
	if (!r->agree_done) {
		ema_doc_p(doc, "radau5 is not built into this program: no agreement check.");
		return;
	}
	ema_doc_p(doc, "Each integrator at its most accurate setting, rk45 at rtol = %g and "
		  "radau5 at rtol = %g, with the same per-coordinate absolute tolerances; radau5's "
		  "error estimate is held to %.3g (RADAU5's map to 0.1 rtol^(2/3) is dropped, "
		  "ema_radau5.h; the measurements below predate that change). At a common rtol of 1e-10 the two differ by 5e-7 to "
		  "7e-7 on the smallest harmonics above the floor (x_s, z_s, 2e-5 to 5e-5 of the "
		  "largest); radau5 gains nothing below 1e-11 (measurements in "
		  "validation/report/ema_report.c). "
		  "Harmonics method: %s (%s). Window: t_settle = %g s plus one period. Largest "
		  "relative difference of the exact harmonics over channels above 1e-6 of the "
		  "largest amplitude: %.3g (criterion 1e-7); largest FC difference: %.3g.",
		  EMA_AGREE_RTOL_RK45, EMA_AGREE_RTOL_RADAU5,
		  ema_radau_internal_rtol(EMA_AGREE_RTOL_RADAU5),
		  ema_harm_method_name(r->agree_method), ema_harm_method_text(r->agree_method),
		  EMA_AGREE_SETTLE, r->agree_maxrel[0], r->agree_maxrel[1]);
	t = ema_doc_table(doc, 8, "Exact harmonics and FC by integrator");
	ema_table_cell(t, "channel");
	for (int s = 0; s < 2; s++)
		for (int h = 1; h <= 3; h++)
			ema_table_cell(t, "%s P_%d faulty", solver[s], h);
	ema_table_cell(t, "FC rk45 - radau5");
	ema_table_end_row(t);
	for (int ch = 0; ch < EMA_NDOF; ch++) {
		ema_table_cell(t, "%s", ema_channel_names[ch]);
		for (int s = 0; s < 2; s++)
			for (int h = 0; h < 3; h++)
				ema_table_cell(t, "%.10g", r->agree_P[s][1][ch][h]);
		ema_table_cell(t, "%s", ema_report_num(r->agree_fc[0][ch] - r->agree_fc[1][ch], a));
		ema_table_end_row(t);
	}
	t = ema_doc_table(doc, 6, "Work of each integrator");
	ema_table_cell(t, "integrator, case"); ema_table_cell(t, "steps");
	ema_table_cell(t, "rejected"); ema_table_cell(t, "rhs evaluations");
	ema_table_cell(t, "LU decompositions"); ema_table_cell(t, "wall time (s)");
	ema_table_end_row(t);
	aj = json_object();
	for (int s = 0; s < 2; s++) {
		json_t *sj = json_object();
		for (int fault = 0; fault < 2; fault++) {
			const ema_stats *st = &r->agree_st[s][fault];
			json_t *h = json_object();
			ema_table_cell(t, "%s, %s", solver[s], fault ? "faulty" : "normal");
			ema_table_cell(t, "%lu", st->steps);
			ema_table_cell(t, "%lu", st->rejected);
			ema_table_cell(t, "%lu", st->rhs_evals);
			ema_table_cell(t, "%lu", st->lu_decomps);
			ema_table_cell(t, "%.3f", r->agree_wall[s][fault]);
			ema_table_end_row(t);
			for (int ch = 0; ch < EMA_NDOF; ch++)
				json_object_set_new(h, ema_channel_names[ch],
						    ema_json_triple(r->agree_P[s][fault][ch]));
			json_object_set_new(sj, fault ? "faulty" : "normal", json_pack("{s:o,s:I,s:I,s:f}",
				"harmonics_exact", h, "steps", (json_int_t)st->steps,
				"rhs_evals", (json_int_t)st->rhs_evals,
				"wall_time_s", r->agree_wall[s][fault]));
		}
		json_object_set_new(aj, solver[s], sj);
	}
	json_object_set_new(aj, "rtol_rk45", json_real(EMA_AGREE_RTOL_RK45));
	json_object_set_new(aj, "rtol_radau5", json_real(EMA_AGREE_RTOL_RADAU5));
	json_object_set_new(aj, "radau5_internal_rtol",
			    json_real(ema_radau_internal_rtol(EMA_AGREE_RTOL_RADAU5)));
	json_object_set_new(aj, "t_settle", json_real(EMA_AGREE_SETTLE));
	json_object_set_new(aj, "harmonics_method",
			    json_string(ema_harm_method_name(r->agree_method)));
	json_object_set_new(aj, "max_rel_diff_harmonics", json_real(r->agree_maxrel[0]));
	json_object_set_new(aj, "max_abs_diff_fc", json_real(r->agree_maxrel[1]));
	json_object_set_new(res, "solver_agreement", aj);
}

void ema_report_section_findings(report *r, ema_doc *doc)
{
	const double fb = r->run[0].c.d.f_b;
	double fp = NAN, fr = NAN;
	int sign[3];

	ema_doc_h2(doc, "What this shows");
	ema_doc_p(doc, "Generated from the numbers above. The verdicts are the V&V 20 table's "
		  "(the summary at the top); these are the values it compares.");
	ema_expdata_sim_fb(r->x, &fp, NULL);
	ema_expdata_rig_fb(r->x, &fr, NULL);
	ema_report_finding(r, doc, "f_b: the model gives %.6g Hz (closed form, MODEL_SPEC §3); the "
		"paper's simulated %.6g Hz differs by %+.3g Hz; the rig's %.6g Hz is the speed "
		"calibration (the rig speed at which the model's f_b is %.6g Hz: %.5g rpm).", fb, fp,
		fb - fp, fr, fr, r->base.n_s * fr / fb);
	for (int ch = 0; ch < EMA_NDOF; ch++) {
		const char *name = ema_channel_names[ch];
		double ps, rr;
		if (ema_expdata_sim_fc(r->x, name, &ps, NULL) == EMA_OK)
			ema_report_finding(r, doc, "FC of %s: paper (simulated) %.4g, model %.4g (exact), %.4g "
				"(FFT rect.), %.4g (FFT Hann).", name, ps, r->fc[W_EXACT][ch],
				r->fc[W_RECT][ch], r->fc[W_HANN][ch]);
		if (ema_expdata_table2_fc(r->x, name, ema_expdata_table2_default(r->x), &rr) == EMA_OK)
			ema_report_finding(r, doc, "FC of %s: rig %.4g (Table 2, %s reading), model %.4g "
				"(exact, at the paper's speed).", name, rr,
				ema_expdata_reading_name(ema_expdata_table2_default(r->x)),
				r->fc[W_EXACT][ch]);
	}
	ema_error_clear();
	if (ema_expdata_harmonic_change(r->x, EMA_EXPDATA_SIMULATED, sign, NULL) == EMA_OK) {
		char list[256] = "";
		int nmatch = 0;
		for (int ch = 0; ch < EMA_NDOF; ch++) {
			int m = 1;
			for (int h = 0; h < 3; h++) {
				double d = r->run[1].P[W_EXACT][ch][h] - r->run[0].P[W_EXACT][ch][h];
				m &= (d > 0 ? 1 : -1) == sign[h];
			}
			if (m) {
				nmatch++;
				strncat(list, ema_channel_names[ch], sizeof list - strlen(list) - 3);
				strncat(list, " ", sizeof list - strlen(list) - 1);
			}
		}
		ema_report_finding(r, doc, "The paper's pattern (harmonics 1, 2 %s, 3 %s with the spall) holds in "
			"the exact harmonics of %d of 8 channels%s%s.", sign[0] < 0 ? "fall" : "rise",
			sign[2] > 0 ? "rises" : "falls", nmatch, nmatch ? ": " : "", list);
	}
	{
		double worst = 0;
		int wch = 0;
		for (int ch = 0; ch < EMA_NDOF; ch++)
			if (r->u_fc[ch] > worst) {
				worst = r->u_fc[ch];
				wch = ch;
			}
		ema_report_finding(r, doc, "Numerical uncertainty: the exact FC values carry u_num <= %.2g "
			"(%s), from the same runs at rtol %g; none of the comparisons above "
			"depends on digits below it.", worst, ema_channel_names[wch], r->rtol_fine);
	}
	{
		double worst = 0;
		int wch = 0;
		for (int ch = 0; ch < EMA_NDOF; ch++)
			if (fabs(r->fc[W_RECT][ch] - r->fc[W_EXACT][ch]) > worst) {
				worst = fabs(r->fc[W_RECT][ch] - r->fc[W_EXACT][ch]);
				wch = ch;
			}
		ema_report_finding(r, doc, "Spectral method: FC from FFT peaks (rectangular window) differs from "
			"the exact FC by up to %.3g (%s); the exact numbers are the ones integrators "
			"must agree on.", worst, ema_channel_names[wch]);
	}
	{
		double worst = 0;
		for (int ch = 0; ch < EMA_NDOF; ch++)
			worst = fmax(worst, fabs(r->fc_prof[1][ch] - r->fc_prof[0][ch]));
		ema_report_finding(r, doc, "Errata E3/E4 (profile consistent against paper) change the exact FC "
			"by up to %.3g.", worst);
	}
	if (r->literal.status)
		ema_report_finding(r, doc, "Profile literal (erratum E2 as printed) diverges: %s", r->literal.message);
	if (r->agree_done)
		ema_report_finding(r, doc, "rk45 and radau5 agree on the exact harmonics to %.2g relative "
			"(criterion 1e-7; rk45 at rtol %g, radau5 at rtol %.3g, one period after "
			"%g s).", r->agree_maxrel[0], EMA_AGREE_RTOL_RK45, EMA_AGREE_RTOL_RADAU5,
			EMA_AGREE_SETTLE);
}
