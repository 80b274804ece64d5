/* ema_report.c - the paper-case validation report (ema_report.h).
 *
 * What is run, per report:
 *   - the paper case, normal and faulty, over [0, t_end) with the samples
 *     kept: exact harmonics (MODEL_SPEC §10, quadrature of the Fourier
 *     integrals over every whole period after t_settle) and FFT peaks of
 *     the sampled accelerations (rectangular and Hann windows);
 *   - the errata variants: profile `paper` and `consistent` (normal and
 *     faulty, harmonics only) and profile `literal`, whose divergence is
 *     reported with its time and diagnosis;
 *   - when radau5 is built in, a solver-agreement check of rk45 and radau5
 *     on a short window (t_settle = 0.25 s plus one period, rtol 1e-10).
 * Every published number comes from experimental_data/ through
 * ema_expdata; every other number is computed here.
 *
 * No verdict is decided here: the first screen shows the V&V 20 rows of
 * the uncertainty report (ema_vv20.h, ema_report_summary.c).
 *
 * This file holds the runs and the assembly of the document; the summary
 * table at the top is ema_report_summary.c, the detailed sections
 * ema_report_sections.c and ema_report_findings.c, the figures
 * ema_report_figs.c (shared declarations: ema_report_priv.h).
 */
#include "ema_report_priv.h"
#include "ema_error.h"
#include "ema_io.h"
#include "ema_runinfo.h"
#include "ema_results.h"

#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void say(const report *r, const char *fmt, ...)
	__attribute__((format(printf, 2, 3)));
static void say(const report *r, const char *fmt, ...)
{
	char buf[512];
	va_list ap;

	if (!r->o->say)
		return;
	va_start(ap, fmt);
	vsnprintf(buf, sizeof buf, fmt, ap);
	va_end(ap);
	r->o->say(r->o->say_ctx, buf);
}

static int set(ema_params *p, const char *fmt, ...)
	__attribute__((format(printf, 2, 3)));
static int set(ema_params *p, const char *fmt, ...)
{
	char buf[256];
	va_list ap;

	va_start(ap, fmt);
	vsnprintf(buf, sizeof buf, fmt, ap);
	va_end(ap);
	return ema_params_set(p, buf, "emaref report");
}

/* ---- the runs ---------------------------------------------------------- */

static int run_main(report *r, int fault)
{
	rcase *rc = &r->run[fault];
	ema_params p = r->base;
	ema_case_opts o = { .t_end = r->t_end, .keep_samples = 1, .harmonics = 1 };
	ema_fft_opts fo = { EMA_SPEC_RECT, 2.0, 0.0 };
	int st;

	if ((st = set(&p, "model.fault=%s", fault ? "spall" : "none")))
		return st;
	say(r, "running the %s case (%s, %g s)", fault ? "faulty" : "normal",
	    p.method, r->t_end);
	if ((st = ema_case_run(&p, &o, &rc->c)))
		return st;
	if (!rc->c.harm_ok)
		return EMA_ERROR(EMA_ECONFIG, "simulation.t_end = %g s does not cover "
				 "simulation.t_settle = %g s plus one ball-passage period "
				 "(%g s): no harmonics", r->t_end, p.t_settle, rc->c.d.T_b);
	memcpy(rc->P[W_EXACT], rc->c.P, sizeof rc->c.P);
	fo.t_start = p.t_settle;
	if ((st = ema_case_fft(&rc->c, &fo, rc->P[W_RECT], rc->f[W_RECT])))
		return st;
	fo.window = EMA_SPEC_HANN;
	return ema_case_fft(&rc->c, &fo, rc->P[W_HANN], rc->f[W_HANN]);
}

static void compute_fc(const double pn[EMA_NDOF][EMA_NHARM],
		       const double pf[EMA_NDOF][EMA_NHARM], double *fc, int *ok);

/* The numerical uncertainty of the exact harmonics and FC: the main runs
 * repeated at rtol / EMA_UNUM_REFINE (harmonics only); with convergence in
 * proportion to rtol the coarse error is |coarse - fine| to within 1 %,
 * which is reported as u_num (the finer run is used only to measure). */
static int run_unum(report *r)
{
	double P[2][EMA_NDOF][EMA_NHARM], fc[EMA_NDOF];
	int ok[EMA_NDOF], st;

	r->rtol_fine = r->run[0].c.rtol / EMA_UNUM_REFINE;
	for (int fault = 0; fault < 2; fault++) {
		ema_params p = r->base;
		ema_case c;
		ema_case_opts o = { .t_end = r->t_end, .harmonics = 1 };
		if ((st = set(&p, "model.fault=%s", fault ? "spall" : "none")) ||
		    (st = ema_params_set_number(&p, "solver.rtol", r->rtol_fine, "emaref report")))
			return st;
		say(r, "numerical uncertainty: the %s case at rtol %g",
		    fault ? "faulty" : "normal", r->rtol_fine);
		st = ema_case_run(&p, &o, &c);
		if (!st && !c.harm_ok)
			st = EMA_ERROR(EMA_ECONFIG, "no harmonics window");
		memcpy(P[fault], c.P, sizeof c.P);
		ema_case_free(&c);
		if (st)
			return st;
		for (int ch = 0; ch < EMA_NDOF; ch++)
			for (int h = 0; h < EMA_NHARM; h++)
				r->u_P[fault][ch][h] = fabs(r->run[fault].P[W_EXACT][ch][h] -
							    P[fault][ch][h]);
	}
	compute_fc(P[0], P[1], fc, ok);
	for (int ch = 0; ch < EMA_NDOF; ch++)
		r->u_fc[ch] = ok[ch] ? fabs(r->fc[W_EXACT][ch] - fc[ch]) : NAN;
	return EMA_OK;
}

static void compute_fc(const double pn[EMA_NDOF][EMA_NHARM],
		       const double pf[EMA_NDOF][EMA_NHARM], double *fc, int *ok)
{
	for (int ch = 0; ch < EMA_NDOF; ch++) {
		ok[ch] = ema_spec_fc(pn[ch], pf[ch], &fc[ch]) == EMA_OK;
		if (!ok[ch])
			fc[ch] = NAN;
	}
}

static int run_profiles(report *r)
{
	static const char *const prof[2] = { "paper", "consistent" };

	for (int k = 0; k < 2; k++) {
		double P[2][EMA_NDOF][EMA_NHARM];
		int ok[EMA_NDOF], st;
		if (r->base.profile == (k ? EMA_PROFILE_CONSISTENT : EMA_PROFILE_PAPER) &&
		    r->base.errata.E2 == ema_profile_errata(r->base.profile).E2 &&
		    r->base.errata.E3 == ema_profile_errata(r->base.profile).E3 &&
		    r->base.errata.E4 == ema_profile_errata(r->base.profile).E4) {
			memcpy(r->fc_prof[k], r->fc[W_EXACT], sizeof r->fc_prof[k]);
			r->prof_ok[k] = 1;
			continue;
		}
		for (int fault = 0; fault < 2; fault++) {
			ema_params p = r->base;
			ema_case c;
			ema_case_opts o = { .t_end = r->t_end, .harmonics = 1 };
			if ((st = set(&p, "model.profile=%s", prof[k])) ||
			    (st = set(&p, "errata.E2=auto")) || (st = set(&p, "errata.E3=auto")) ||
			    (st = set(&p, "errata.E4=auto")) ||
			    (st = set(&p, "model.fault=%s", fault ? "spall" : "none")))
				return st;
			say(r, "running profile %s, %s case", prof[k], fault ? "faulty" : "normal");
			st = ema_case_run(&p, &o, &c);
			if (!st && !c.harm_ok)
				st = EMA_ERROR(EMA_ECONFIG, "no harmonics window");
			memcpy(P[fault], c.P, sizeof c.P);
			ema_case_free(&c);
			if (st)
				return st;
		}
		compute_fc(P[0], P[1], r->fc_prof[k], ok);
		r->prof_ok[k] = 1;
	}
	return EMA_OK;
}

static int run_literal(report *r)
{
	ema_params p = r->base;
	ema_case_opts o = { .t_end = fmin(r->t_end, EMA_REPORT_LITERAL_T) };
	int st;

	if ((st = set(&p, "model.profile=literal")) || (st = set(&p, "errata.E2=auto")) ||
	    (st = set(&p, "errata.E3=auto")) || (st = set(&p, "errata.E4=auto")))
		return st;
	say(r, "running profile literal (expected to diverge)");
	ema_case_run(&p, &o, &r->literal);
	ema_error_clear();
	return EMA_OK;
}

static int run_agreement(report *r)
{
	static const char *const solver[2] = { "rk45", "radau5" };
	static const double rtol[2] = { EMA_AGREE_RTOL_RK45, EMA_AGREE_RTOL_RADAU5 };

	if (!ema_stepper_lookup("radau5"))
		return EMA_OK;
	for (int s = 0; s < 2; s++)
		for (int fault = 0; fault < 2; fault++) {
			ema_params p = r->base;
			ema_derived d;
			ema_case c;
			ema_case_opts o = { .harmonics = 1 };
			int st;
			if ((st = set(&p, "solver.method=%s", solver[s])) ||
			    (st = ema_params_set_number(&p, "solver.rtol", rtol[s], "emaref report")) ||
			    (st = ema_params_set_number(&p, "simulation.t_settle", EMA_AGREE_SETTLE,
							"emaref report")) ||
			    (st = set(&p, "model.fault=%s", fault ? "spall" : "none")))
				return st;
			if ((st = ema_params_derive(&p, &d)))
				return st;
			o.t_end = EMA_AGREE_SETTLE + d.T_b;
			say(r, "solver agreement: %s, %s case", solver[s], fault ? "faulty" : "normal");
			st = ema_case_run_derived(&p, &d, &o, &c);
			if (!st && !c.harm_ok)
				st = EMA_ERROR(EMA_ECONFIG, "no harmonics window");
			memcpy(r->agree_P[s][fault], c.P, sizeof c.P);
			r->agree_method = c.harm_method;
			r->agree_st[s][fault] = c.st;
			r->agree_wall[s][fault] = c.wall_s;
			ema_case_free(&c);
			if (st)
				return st;
		}
	for (int s = 0; s < 2; s++) {
		int ok[EMA_NDOF];
		compute_fc(r->agree_P[s][0], r->agree_P[s][1], r->agree_fc[s], ok);
	}
	r->agree_maxrel[0] = r->agree_maxrel[1] = 0;
	for (int fault = 0; fault < 2; fault++) {
		double big = 0;
		for (int ch = 0; ch < EMA_NDOF; ch++)
			for (int h = 0; h < EMA_NHARM; h++)
				big = fmax(big, r->agree_P[0][fault][ch][h]);
		for (int ch = 0; ch < EMA_NDOF; ch++)
			for (int h = 0; h < EMA_NHARM; h++) {
				double a = r->agree_P[0][fault][ch][h], b = r->agree_P[1][fault][ch][h];
				if (a > 1e-6 * big)
					r->agree_maxrel[0] = fmax(r->agree_maxrel[0], fabs(a - b) / a);
			}
	}
	for (int ch = 0; ch < EMA_NDOF; ch++)
		r->agree_maxrel[1] = fmax(r->agree_maxrel[1],
					  fabs(r->agree_fc[0][ch] - r->agree_fc[1][ch]));
	r->agree_done = 1;
	return EMA_OK;
}

/* ---- assembly ------------------------------------------------------------ */

static int write_all(report *r)
{
	char figdir[4096], path[4096];
	ema_doc *doc = ema_doc_new("emaref: paper-case validation report");
	json_t *res = json_object(), *pj;
	ema_runinfo prov;
	int rc;

	ema_runinfo_get(&prov, r->o->command);

	r->findings = json_array();
	if (!doc || !res || !r->findings) {
		rc = EMA_ERROR(EMA_ENOMEM, "report: out of memory");
		goto out;
	}
	if ((rc = ema_mkdir_p(r->o->out)) ||
	    (rc = ema_path_join(figdir, sizeof figdir, r->o->out, "figures")) ||
	    (rc = ema_mkdir_p(figdir)))
		goto out;
	say(r, "writing figures");
	if ((rc = ema_report_fig_spectra(r, figdir)) || (rc = ema_report_fig_time(r, figdir)) || (rc = ema_report_fig_fc(r, figdir)))
		goto out;

	ema_report_section_summary(r, doc, res);
	ema_runinfo_doc(&prov, doc);
	ema_doc_h2(doc, "Model and sources");
	ema_doc_p(doc, "Model: Yin et al., \"Eight-DOF Dynamic Modeling of EMA Mechanical "
		  "Transmission and Spalling Fault Characteristic Analysis\", Actuators 2022, 11(8), "
		  "226, as defined by MODEL_SPEC.md (which rules over the paper; its errata are listed "
		  "in §12). Published numbers are read from experimental_data/ (%s); every other "
		  "number is computed by this run%s%s.", ema_expdata_dir(r->x),
		  r->o->command ? ": " : "", r->o->command ? r->o->command : "");
	if (r->o->quick)
		ema_doc_p(doc, "QUICK MODE: spectral resolution and the number of periods are "
			  "reduced accordingly.");
	ema_report_section_findings(r, doc);
	ema_report_section_validation(r, doc, res);
	ema_report_section_setup(r, doc);
	ema_report_section_fb(r, doc, res);
	ema_report_section_harmonics(r, doc, res);
	ema_report_section_fc(r, doc, res);
	ema_report_section_errata(r, doc, res);
	ema_report_section_agreement(r, doc, res);
	ema_doc_h2(doc, "Figures");
	if (r->fig_error[0])
		ema_doc_p(doc, "Some figures were not rendered (their .dat and .gp files are in "
			  "figures/): %s", r->fig_error);
	for (int i = 0; i < r->nfig; i++) {
		static const struct { const char *name, *caption; } cap[] = {
			{ "spectra", "Acceleration spectra of y_n, y_s, z_n, z_s and theta_m, normal "
			  "and faulty (rectangular window), with h f_b marked. Drawn decimated (each "
			  "of " EMA_FIG_BUCKETS_TEXT " equal frequency buckets by its smallest and "
			  "its largest bin, so every peak is kept); the harmonics are computed from "
			  "the full spectrum." },
			{ "yn_time", "y_n acceleration over three ball-passage periods after t_settle, "
			  "normal (top) and faulty (bottom), each panel on its own y scale (at the "
			  "faulty scale the normal case is nearly flat), with the event times of MODEL_SPEC §7: a ball enters "
			  "(in) and leaves (out) the loaded arc (both panels: two excitations per "
			  "period), and in the faulty panel a ball reaches the spall, strikes its far "
			  "edge (impact) and leaves it." },
			{ "fc", "FC per channel: model (exact and FFT) against the paper's simulation "
			  "and the rig (Table 2, increase-rate reading)." },
		};
		for (size_t k = 0; k < sizeof cap / sizeof cap[0]; k++)
			if (!strcmp(cap[k].name, r->fig[i])) {
				char src[128];
				snprintf(src, sizeof src, "figures/%s.svg", r->fig[i]);
				ema_doc_figure(doc, src, cap[k].caption);
			}
	}

	/* results.json */
	json_object_set_new(res, "schema", json_string(EMA_REPORT_SCHEMA));
	ema_runinfo_json(&prov, res);
	json_object_set_new(res, "quick", json_boolean(r->o->quick));
	pj = ema_params_json(&r->run[0].c.p, &r->run[0].c.d);
	json_object_set_new(res, "configuration", json_pack("{s:s,s:f,s:f,s:f,s:f,s:{s:[s,s],s:f,s:s}}",
		"solver", r->run[0].c.method, "rtol", r->run[0].c.rtol, "t_end_s", r->t_end,
		"t_settle_s", r->run[0].c.p.t_settle, "sample_rate_hz", r->run[0].c.p.sample_rate,
		"fft", "windows", "rect", "hann", "delta_hz", 2.0, "peak_rule",
		"largest amplitude within delta of h f_b (MODEL_SPEC §10)"));
	json_object_set_new(res, "parameters", pj);
	json_object_set_new(res, "findings", r->findings);
	r->findings = NULL;
	if ((rc = ema_path_join(path, sizeof path, r->o->out, "results.json")) ||
	    (rc = ema_json_write(res, path)))
		goto out;
	if ((rc = ema_path_join(path, sizeof path, r->o->out, "report.md")) ||
	    (rc = ema_doc_write_md(doc, path)))
		goto out;
	if ((rc = ema_path_join(path, sizeof path, r->o->out, "report.html")) ||
	    (rc = ema_doc_write_html(doc, path)))
		goto out;
out:
	json_decref(res);
	json_decref(r->findings);
	ema_doc_free(doc);
	return rc;
}

int ema_report_run(const ema_params *p, const ema_report_opts *o)
{
	report *r = calloc(1, sizeof *r);
	int rc;

	if (!r)
		return EMA_ERROR(EMA_ENOMEM, "report: out of memory");
	r->o = o;
	r->base = *p;
	r->t_end = o->quick ? EMA_REPORT_QUICK_T : p->t_end;
	if ((rc = ema_expdata_load(o->expdata, &r->x)))
		goto out;
	if ((rc = run_main(r, 0)) || (rc = run_main(r, 1)))
		goto out;
	for (int w = 0; w < NW; w++)
		compute_fc(r->run[0].P[w], r->run[1].P[w], r->fc[w], r->fc_ok[w]);
	if ((rc = run_unum(r)) || (rc = run_profiles(r)) || (rc = run_literal(r)) ||
	    (rc = run_agreement(r)))
		goto out;
	rc = write_all(r);
out:
	ema_case_free(&r->run[0].c);
	ema_case_free(&r->run[1].c);
	ema_case_free(&r->literal);
	ema_expdata_free(r->x);
	free(r);
	return rc;
}
