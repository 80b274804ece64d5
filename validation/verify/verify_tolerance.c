/* verify_tolerance.c - sections 2 and 3 of the verification report:
 * tolerance proportionality against the shipped MPFR reference and
 * work-precision (rhs evaluations, median wall time) of rk45, radau5 and
 * GSL's rk8pd (verify_internal.h). */
#include "verify_internal.h"

#include "ema_compare.h"
#include "ema_error.h"
#include "ema_io.h"
#include "ema_results.h"
#include "ema_spec.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

int ema_vf_section_tolerance(vctx *v, json_t *out, json_t *jwp)
{
	static const double full[] = { 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12, 1e-13 };
	static const double quick[] = { 1e-4, 1e-6, 1e-8, 1e-10 };
	const double *rt = v->o->quick ? quick : full;
	const int nt = v->o->quick ? 4 : 10;
	const int reps = v->o->repeats > 0 ? v->o->repeats : v->o->quick ? 1 : 5;
	/* the third line is GSL's rk8pd on the same right-hand side */
	const char *methods[3] = { "rk45", "radau5", "gsl-rk8pd" };
	double E[3][MAXLEV + 4], R[3][MAXLEV + 4], Wt[3][MAXLEV + 4], X[3][MAXLEV + 4];
	int n[3] = { 0, 0, 0 }, rc = 0;
	char tmpdir[4200];
	ema_table *tb;
	json_error_t je;
	json_t *ref = json_load_file(v->o->reference, 0, &je);
	double window;

	if (!ref)
		return EMA_ERROR(EMA_EIO, "%s: cannot read the shipped reference solution (%s); give --reference",
				 v->o->reference, je.text);
	window = json_number_value(json_object_get(json_object_get(ref, "samples"), "window_s"));
	json_decref(ref);
	if (!(window > 0))
		return EMA_ERROR(EMA_EINPUT, "%s: samples.window_s missing", v->o->reference);
	snprintf(tmpdir, sizeof tmpdir, "%s/.work", v->o->out);
	ema_vf_say(v, "tolerance proportionality and work-precision");
	ema_doc_h2(v->doc, "2. Tolerance proportionality");
	ema_doc_p(v->doc, "Error of rk45 and radau5 against the shipped MPFR reference solution `%s` over its window [0, %.6g s) (the paper case, normal): "
		  "the largest max|d|/RMS over the 8 acceleration channels at the 25.6 kHz samples (`emaref compare`). radau5 holds its error estimate to the given (rtol, atol), without RADAU5's map to 0.1 rtol^(2/3) (ema_radau5.h: with it the error fell like rtol^0.7 and was 7 to 110 times rk45's); "
		  "both are given the same (rtol, atol). Asserted: the error does not grow as rtol falls (each at most %.1f times the previous).",
		  v->o->reference, window, PROP_SLACK);
	tb = ema_doc_table(v->doc, 6, "Error against rtol (work: median of repeated runs)");
	ema_table_cell(tb, "integrator"); ema_table_cell(tb, "rtol"); ema_table_cell(tb, "error (|d|/RMS)");
	ema_table_cell(tb, "digits (min)"); ema_table_cell(tb, "rhs evaluations"); ema_table_cell(tb, "wall time (s)");
	for (int s = 0; s < 3; s++) {
		for (int k = 0; k < nt; k++) {
			ema_case c;
			double wall[16];
			ema_cmp_result *cr = NULL;
			char cand[4300];
			if (s == 2) {
				ema_params pg = v->p;
				unsigned long nrhs = 0;
				pg.fault = EMA_FAULT_NONE;
				pg.rtol = rt[k];
				if ((rc = ema_mkdir_p(tmpdir)))
					return rc;
				snprintf(cand, sizeof cand, "%s/rk8pd.csv", tmpdir);
				for (int r = 0; r < reps && r < 16; r++)
					if ((rc = ema_vf_run_rk8pd(&pg, window, cand, &nrhs, &wall[r])))
						return rc;
				R[s][k] = (double)nrhs;
			}
			for (int r = 0; s < 2 && r < reps && r < 16; r++) {
				rc = ema_vf_run_case(&v->p, methods[s], rt[k], 0, window, 0, r == 0, 0, 0, &c);
				wall[r] = c.wall_s;
				if (rc) {
					ema_case_free(&c);
					return rc;
				}
				if (r == 0) {
					ema_fft_opts fo = { EMA_SPEC_RECT, 2.0, v->p.t_settle };
					R[s][k] = (double)c.st.rhs_evals;
					rc = ema_case_write(&c, &fo, tmpdir);
				}
				ema_case_free(&c);
				if (rc)
					return rc;
			}
			Wt[s][k] = ema_vf_median(wall, reps < 16 ? reps : 16);
			if (s < 2)
				snprintf(cand, sizeof cand, "%s/samples.csv", tmpdir);
			if ((rc = ema_cmp_run(v->o->reference, cand, NULL, &cr)))
				return rc;
			E[s][k] = 0;
			double dig = EMA_CMP_DIGITS_MAX;
			for (size_t i = 0; i < cr->n; i++)
				if (!strncmp(cr->items[i].name, "a_", 2)) {
					E[s][k] = fmax(E[s][k], cr->items[i].rms_err);
					dig = fmin(dig, cr->items[i].digits);
				}
			ema_cmp_free(cr);
			X[s][k] = rt[k];
			n[s]++;
			ema_table_cell(tb, "%s", methods[s]); ema_table_cell(tb, "%.0e", rt[k]);
			ema_table_cell(tb, "%.3e", E[s][k]); ema_table_cell(tb, "%.2f", dig);
			ema_table_cell(tb, "%.0f", R[s][k]); ema_table_cell(tb, "%.4f", Wt[s][k]);
		}
		int mono = 1;
		for (int k = 1; k < nt; k++)
			if (E[s][k] > PROP_SLACK * E[s][k - 1])
				mono = 0;
		double slope = ema_vf_slope(X[s], E[s], nt);
		char nm[64];
		json_array_append_new(jwp, json_pack("{s:s,s:b,s:o,s:o,s:o,s:o,s:i}", "integrator", methods[s],
			"third_party", s == 2, "rtol", ema_vf_jarr(X[s], nt), "error", ema_vf_jarr(E[s], nt),
			"rhs_evals", ema_vf_jarr(R[s], nt), "wall_time_s_median", ema_vf_jarr(Wt[s], nt), "repeats", reps));
		if (s == 2) {
			ema_table_note(tb, "%s (third party, work-precision only, not asserted): slope %.3f", methods[s], slope);
			continue;
		}
		snprintf(nm, sizeof nm, "tolerance proportionality %s", methods[s]);
		ema_vf_check(v, nm, mono, "error %.3g at rtol %.0e .. %.3g at rtol %.0e; slope %.3f", E[s][0], rt[0],
		      E[s][nt - 1], rt[nt - 1], slope);
		json_array_append_new(out, json_pack("{s:s,s:o,s:o,s:o,s:o,s:o,s:b,s:i}", "integrator", methods[s],
			"rtol", ema_vf_jarr(X[s], nt), "error", ema_vf_jarr(E[s], nt), "rhs_evals", ema_vf_jarr(R[s], nt),
			"wall_time_s_median", ema_vf_jarr(Wt[s], nt), "slope", ema_vf_jnum(slope), "monotone", mono,
			"repeats", reps));
		ema_table_note(tb, "%s: slope of log error against log rtol %.3f (%s)", methods[s], slope,
			       "1 = proportional");
	}
	{
		char f[4300];
		snprintf(f, sizeof f, "%s/samples.csv", tmpdir);
		unlink(f);
		snprintf(f, sizeof f, "%s/run.json", tmpdir);
		unlink(f);
		snprintf(f, sizeof f, "%s/rk8pd.csv", tmpdir);
		unlink(f);
		rmdir(tmpdir);
	}
	ema_vf_plot_loglog(v, "tolerance", "Tolerance proportionality", "rtol", "max |d|/RMS (accelerations)",
		    2, methods, &X[0][0], &E[0][0], n, MAXLEV + 4);
	ema_doc_figure(v->doc, "figures/tolerance.svg", "Error against rtol");
	ema_doc_h2(v->doc, "3. Work-precision");
	ema_doc_p(v->doc, "The runs of section 2: error against right-hand-side evaluations and against wall time (median of %d run%s), one line per integrator, "
		  "with GSL's rk8pd (Prince-Dormand 8(7), gsl_odeiv2_evolve_apply) as a third-party line on the same right-hand side (ema_model_rhs), "
		  "restarted at every event as emaref's driver is, with the same atol_i = atol_scale rtol scale_i (GSL's scaled control, max norm) and the same rtol values; "
		  "it has no dense output and is stopped on every sample time, which its rhs count includes. Its error is measured against the same reference in the same way (`emaref compare` on its acceleration samples). "
		  "The rk8pd rows are in the table of section 2; they are not asserted. At loose rtol its steps are limited by the sample stops (h <= 1/f_s), not by the tolerance, so its error and work do not change there.", reps, reps > 1 ? "s" : "");
	ema_vf_plot_loglog(v, "work_rhs", "Work-precision: right-hand sides", "rhs evaluations",
		    "max |d|/RMS", 3, methods, &R[0][0], &E[0][0], n, MAXLEV + 4);
	ema_vf_plot_loglog(v, "work_time", "Work-precision: wall time", "wall time (s)",
		    "max |d|/RMS", 3, methods, &Wt[0][0], &E[0][0], n, MAXLEV + 4);
	ema_doc_figure(v->doc, "figures/work_rhs.svg", "Error against rhs evaluations");
	ema_doc_figure(v->doc, "figures/work_time.svg", "Error against wall time");
	return 0;
}
