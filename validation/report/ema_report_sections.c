/* ema_report_sections.c - the text helpers of the paper-case report and
 * its sections on the setup, f_b, the harmonic amplitudes and FC; each
 * section writes its table(s) into the document and its numbers into
 * results.json. */
#include "ema_report_priv.h"
#include "ema_error.h"
#include "ema_json.h"
#include "ema_results.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

const char *ema_report_unit(int ch)
{
	return ch >= EMA_THS ? "rad/s^2" : "m/s^2";
}

static void fmt_num(char *buf, size_t n, double v)
{
	if (isnan(v))
		snprintf(buf, n, "–");
	else
		snprintf(buf, n, "%.6g", v);
}

const char *ema_report_num(double v, char *buf)	/* buf: 32 bytes */
{
	fmt_num(buf, 32, v);
	return buf;
}

const char *ema_report_pct(double model, double ref, char *buf)
{
	if (isnan(model) || isnan(ref) || ref == 0)
		snprintf(buf, 32, "–");
	else {
		/* fixed notation: "-1170 %", never "-1.17e+03 %" */
		double p = 100.0 * (model - ref) / fabs(ref);
		snprintf(buf, 32, fabs(p) >= 100 ? "%+.0f %%" : "%+.3g %%", p);
	}
	return buf;
}

void ema_report_finding(report *r, ema_doc *doc, const char *fmt, ...)
	__attribute__((format(printf, 3, 4)));
void ema_report_finding(report *r, ema_doc *doc, const char *fmt, ...)
{
	char buf[1024];
	va_list ap;

	va_start(ap, fmt);
	vsnprintf(buf, sizeof buf, fmt, ap);
	va_end(ap);
	ema_doc_li(doc, "%s", buf);
	json_array_append_new(r->findings, json_string(buf));
}

void ema_report_section_setup(report *r, ema_doc *doc)
{
	const ema_case *c = &r->run[0].c;
	char v[64], rng[128];
	ema_table *t;

	ema_doc_h2(doc, "Model, profile and numerical setup");
	ema_doc_p(doc, "Profile `%s`; errata E2 %s, E3 %s, E4 %s (E1, E5, E6 always fixed; "
		  "MODEL_SPEC §12). Integrator `%s`, rtol %g, atol_i = %g x rtol x scale_i "
		  "(scale_i: each coordinate's static deflection in equilibrium, floored at one "
		  "ball's displacement jump F_p/(N k_lin); angles by the coupling torsion; "
		  "velocities those times sqrt(k_lin/m_n)). Each case runs %g s from the static equilibrium, sampled "
		  "at %g Hz; spectra and harmonics use t >= t_settle = %g s.",
		  ema_profile_name(c->p.profile), ema_erratum_name(c->p.errata.E2),
		  ema_erratum_name(c->p.errata.E3), ema_erratum_name(c->p.errata.E4),
		  c->method, c->rtol, c->p.atol_scale, r->t_end, c->p.sample_rate,
		  c->p.t_settle);
	t = ema_doc_table(doc, 7, "Work");
	ema_table_cell(t, "case"); ema_table_cell(t, "steps"); ema_table_cell(t, "rejected");
	ema_table_cell(t, "rhs evaluations"); ema_table_cell(t, "output evaluations");
	ema_table_cell(t, "events"); ema_table_cell(t, "wall time (s)");
	ema_table_end_row(t);
	for (int fault = 0; fault < 2; fault++) {
		const ema_case *k = &r->run[fault].c;
		ema_table_cell(t, "%s", fault ? "faulty" : "normal");
		ema_table_cell(t, "%lu", k->st.steps);
		ema_table_cell(t, "%lu", k->st.rejected);
		ema_table_cell(t, "%lu", k->st.rhs_evals);
		ema_table_cell(t, "%lu", k->st.sample_evals);
		ema_table_cell(t, "%lu", k->st.events);
		ema_table_cell(t, "%.3f", k->wall_s);
		ema_table_end_row(t);
	}
	t = ema_doc_table(doc, 6, "Parameters (MODEL_SPEC §2) with provenance");
	ema_table_cell(t, "key"); ema_table_cell(t, "symbol"); ema_table_cell(t, "value");
	ema_table_cell(t, "unit"); ema_table_cell(t, "provenance"); ema_table_cell(t, "allowed");
	ema_table_end_row(t);
	for (size_t i = 0; i < ema_param_count(); i++) {
		const ema_param_desc *pd = ema_param_get(i);
		ema_param_format(&c->p, i, v, sizeof v);
		ema_param_range(i, rng, sizeof rng);
		ema_table_cell(t, "%s.%s", pd->section, pd->key);
		ema_table_cell(t, "%s", pd->symbol ? pd->symbol : "");
		ema_table_cell(t, "%s", v);
		ema_table_cell(t, "%s", pd->unit ? pd->unit : "");
		ema_table_cell(t, "%s", ema_provenance_name(ema_param_provenance(&c->p, i)));
		ema_table_cell(t, "%s", rng);
		ema_table_end_row(t);
	}
	t = ema_doc_table(doc, 4, "Derived quantities (MODEL_SPEC §3)");
	ema_table_cell(t, "key"); ema_table_cell(t, "value"); ema_table_cell(t, "unit");
	ema_table_cell(t, "provenance");
	ema_table_end_row(t);
	for (size_t i = 0; i < ema_derived_spec_count(); i++) {
		ema_table_cell(t, "%s", ema_derived_key(i));
		ema_table_cell(t, "%.13g", ema_derived_value(&c->d, i));
		ema_table_cell(t, "%s", ema_derived_unit(i));
		ema_table_cell(t, "%s", ema_provenance_name(ema_derived_provenance(&c->p, i)));
		ema_table_end_row(t);
	}
}

void ema_report_section_fb(report *r, ema_doc *doc, json_t *res)
{
	double fb = r->run[0].c.d.f_b, fp = NAN, fr = NAN;
	ema_expdata_prov pp, pr;
	char a[32], b[32], c[32];
	ema_table *t;

	ema_expdata_sim_fb(r->x, &fp, &pp);
	ema_expdata_rig_fb(r->x, &fr, &pr);
	ema_doc_h2(doc, "Ball-passage frequency f_b");
	t = ema_doc_table(doc, 4, "f_b: model, paper, rig");
	ema_table_cell(t, "source"); ema_table_cell(t, "f_b (Hz)");
	ema_table_cell(t, "model - source (Hz)"); ema_table_cell(t, "relative");
	ema_table_end_row(t);
	ema_table_cell(t, "model (MODEL_SPEC §3: omega_bs/theta)");
	ema_table_cell(t, "%.10g", fb); ema_table_cell(t, "0"); ema_table_cell(t, "0");
	ema_table_end_row(t);
	ema_table_cell(t, "paper, simulated (%s)", pp.location ? pp.location : "");
	ema_table_cell(t, "%s", ema_report_num(fp, a)); ema_table_cell(t, "%s", ema_report_num(fb - fp, b));
	ema_table_cell(t, "%s", ema_report_pct(fb, fp, c));
	ema_table_end_row(t);
	ema_table_cell(t, "rig, measured (%s)", pr.location ? pr.location : "");
	ema_table_cell(t, "%s", ema_report_num(fr, a)); ema_table_cell(t, "%s", ema_report_num(fb - fr, b));
	ema_table_cell(t, "%s", ema_report_pct(fb, fr, c));
	ema_table_end_row(t);
	json_object_set_new(res, "fb", json_pack("{s:{s:f,s:s},s:{s:f,s:s,s:s},s:{s:f,s:s,s:s},s:f,s:f}",
		"model", "value", fb, "unit", "Hz",
		"paper", "value", fp, "unit", "Hz", "source", pp.location ? pp.location : "",
		"rig", "value", fr, "unit", "Hz", "source", pr.location ? pr.location : "",
		"model_minus_paper_hz", fb - fp, "model_minus_rig_hz", fb - fr));
}

static json_t *harm_json(const rcase *rc)
{
	json_t *h = json_object(), *u = json_object(), *f = json_object();

	for (int w = 0; w < NW; w++) {
		json_t *o = json_object();
		for (int ch = 0; ch < EMA_NDOF; ch++)
			json_object_set_new(o, ema_channel_names[ch], ema_json_triple(rc->P[w][ch]));
		json_object_set_new(h, wkey[w], o);
	}
	for (int w = W_RECT; w < NW; w++) {
		json_t *o = json_object();
		for (int ch = 0; ch < EMA_NDOF; ch++)
			json_object_set_new(o, ema_channel_names[ch], ema_json_triple(rc->f[w][ch]));
		json_object_set_new(f, wkey[w], o);
	}
	for (int ch = 0; ch < EMA_NDOF; ch++)
		json_object_set_new(u, ema_channel_names[ch], json_string(ema_report_unit(ch)));
	json_object_set_new(h, "units", u);
	json_object_set_new(h, "peak_frequencies_hz", f);
	return h;
}

void ema_report_section_harmonics(report *r, ema_doc *doc, json_t *res)
{
	const ema_case *c = &r->run[0].c;
	json_t *cases = json_object();
	size_t nfft = 0;
	char a[32];

	for (size_t k = 0; k < c->ns; k++)
		nfft += c->t[k] >= c->p.t_settle;

	ema_doc_h2(doc, "Harmonic amplitudes P_1..P_3");
	ema_doc_p(doc, "Exact: the Fourier integrals of MODEL_SPEC §10 over K = %d whole periods "
		  "[%.6g, %.6g] s, method %s: %s. "
		  "FFT: peak of the one-sided amplitude spectrum 2|X_k|/sum(w) of the samples in "
		  "[%g, %g) s within +-%g Hz of h f_b (%zu samples, resolution %.4g Hz). Units: "
		  "m/s^2, rad/s^2 for theta_s and theta_m.", c->harm_K, c->harm_ta, c->harm_tb,
		  ema_harm_method_name(c->harm_method), ema_harm_method_text(c->harm_method),
		  c->p.t_settle, r->t_end, 2.0, nfft, c->p.sample_rate / (double)nfft);
	for (int fault = 0; fault < 2; fault++) {
		const rcase *rc = &r->run[fault];
		/* channel, P_1..P_3 of each of the NW methods, u_num after exact */
		ema_table *t = ema_doc_table(doc, 1 + 3 * NW + 1,
					     fault ? "Faulty case" : "Normal case");
		ema_table_cell(t, "channel");
		for (int w = 0; w < NW; w++)
			for (int h = 1; h <= 3; h++) {
				ema_table_cell(t, "P_%d %s", h, wname[w]);
				if (w == W_EXACT && h == 3)
					ema_table_cell(t, "u_num/P (exact, max)");
			}
		ema_table_end_row(t);
		for (int ch = 0; ch < EMA_NDOF; ch++) {
			double ur = 0;
			for (int h = 0; h < 3; h++)
				ur = fmax(ur, r->u_P[fault][ch][h] / rc->P[W_EXACT][ch][h]);
			ema_table_cell(t, "%s", ema_channel_names[ch]);
			for (int w = 0; w < NW; w++)
				for (int h = 0; h < 3; h++) {
					ema_table_cell(t, "%s", ema_report_num(rc->P[w][ch][h], a));
					if (w == W_EXACT && h == 2)
						ema_table_cell(t, "%.2g", ur);
				}
			ema_table_end_row(t);
		}
		ema_table_note(t, "u_num: |P(rtol %g) - P(rtol %g)| of the exact harmonics, their "
			       "numerical uncertainty.", rc->c.rtol, r->rtol_fine);
		json_t *cj = json_object(), *hj = harm_json(rc), *uj = json_object();
		for (int ch = 0; ch < EMA_NDOF; ch++)
			json_object_set_new(uj, ema_channel_names[ch],
					    ema_json_triple(r->u_P[fault][ch]));
		json_object_set_new(hj, "u_num_exact", uj);
		json_object_set_new(cj, "harmonics", hj);
		json_object_set_new(cj, "window", json_pack("{s:f,s:f,s:i,s:s}", "t_a", rc->c.harm_ta,
					"t_b", rc->c.harm_tb, "periods", rc->c.harm_K, "method",
					ema_harm_method_name(rc->c.harm_method)));
		json_object_set_new(cj, "statistics", json_pack("{s:I,s:I,s:I,s:I,s:I,s:f}",
			"steps", (json_int_t)rc->c.st.steps, "rejected", (json_int_t)rc->c.st.rejected,
			"rhs_evals", (json_int_t)rc->c.st.rhs_evals,
			"output_evals", (json_int_t)rc->c.st.sample_evals,
			"events", (json_int_t)rc->c.st.events, "wall_time_s", rc->c.wall_s));
		json_object_set_new(cases, fault ? "faulty" : "normal", cj);
	}
	json_object_set_new(res, "cases", cases);
}

void ema_report_section_fc(report *r, ema_doc *doc, json_t *res)
{
	json_t *fc = json_object(), *paper = json_object(), *rig = json_object();
	enum ema_expdata_reading def = ema_expdata_table2_default(r->x);
	ema_table *t;
	char a[32], b[32];

	ema_doc_h2(doc, "Fault characteristic FC (Eq. 34)");
	ema_doc_p(doc, "FC = (P_n1 - P_f1)/P_n1 + (P_n2 - P_f2)/P_n2 + (P_f3 - P_n3)/P_n3 per "
		  "channel. The rig's FC comes from Table 2 of the paper, which can be read in two "
		  "ways (MODEL_SPEC §11): as signed increase rates r_h (reading `increase_rate`, "
		  "FC = (-r_1 - r_2 + r_3)/100, used by default) or as the three signed terms of "
		  "Eq. (34) (reading `fc_terms`). Both are shown; differences are model minus "
		  "reference, relative to the reference, with the %s reading for the rig.",
		  ema_expdata_reading_name(def));
	t = ema_doc_table(doc, 11, "FC: model beside the paper's simulation and the rig");
	ema_table_cell(t, "channel"); ema_table_cell(t, "exact");
	ema_table_cell(t, "u_num (exact)"); ema_table_cell(t, "FFT rect.");
	ema_table_cell(t, "FFT Hann"); ema_table_cell(t, "paper (simulated)");
	ema_table_cell(t, "exact vs paper"); ema_table_cell(t, "rig, increase_rate");
	ema_table_cell(t, "rig, fc_terms"); ema_table_cell(t, "exact vs rig");
	ema_table_cell(t, "FFT rect. vs rig");
	ema_table_end_row(t);
	for (int ch = 0; ch < EMA_NDOF; ch++) {
		const char *name = ema_channel_names[ch];
		double ps = NAN, rr[2] = { NAN, NAN };
		ema_expdata_sim_fc(r->x, name, &ps, NULL);
		for (int k = 0; k < 2; k++)
			ema_expdata_table2_fc(r->x, name, (enum ema_expdata_reading)k, &rr[k]);
		ema_error_clear();
		ema_table_cell(t, "%s", name);
		for (int w = 0; w < NW; w++) {
			ema_table_cell(t, "%s", ema_report_num(r->fc[w][ch], a));
			if (w == W_EXACT)
				ema_table_cell(t, "%.2g", r->u_fc[ch]);
		}
		ema_table_cell(t, "%s", ema_report_num(ps, a));
		ema_table_cell(t, "%s", ema_report_pct(r->fc[W_EXACT][ch], ps, b));
		ema_table_cell(t, "%s", ema_report_num(rr[0], a));
		ema_table_cell(t, "%s", ema_report_num(rr[1], a));
		ema_table_cell(t, "%s", ema_report_pct(r->fc[W_EXACT][ch], rr[def], b));
		ema_table_cell(t, "%s", ema_report_pct(r->fc[W_RECT][ch], rr[def], b));
		ema_table_end_row(t);
		if (isfinite(ps))
			json_object_set_new(paper, name, json_real(ps));
		if (isfinite(rr[0])) {
			json_t *o = json_object_get(rig, "increase_rate");
			if (!o)
				json_object_set_new(rig, "increase_rate", o = json_object());
			json_object_set_new(o, name, json_real(rr[0]));
			o = json_object_get(rig, "fc_terms");
			if (!o)
				json_object_set_new(rig, "fc_terms", o = json_object());
			json_object_set_new(o, name, json_real(rr[1]));
		}
	}
	ema_table_note(t, "– : no published value. The paper prints simulated FC values only "
		       "for y_n, y_s and theta_m, and Table 2 covers y_s, z_s, y_n and z_n. "
		       "u_num: |FC(rtol) - FC(rtol/%g)|, the numerical uncertainty of the exact "
		       "value (rtol %g against %g); the FFT values also carry the spectral "
		       "method's bias, shown by their difference from the exact ones.",
		       EMA_UNUM_REFINE, r->run[0].c.rtol, r->rtol_fine);
	for (int w = 0; w < NW; w++) {
		json_t *o = json_object();
		for (int ch = 0; ch < EMA_NDOF; ch++)
			json_object_set_new(o, ema_channel_names[ch],
					    r->fc_ok[w][ch] ? json_real(r->fc[w][ch]) : json_null());
		json_object_set_new(fc, wkey[w], o);
	}
	{
		json_t *u = json_object();
		for (int ch = 0; ch < EMA_NDOF; ch++)
			json_object_set_new(u, ema_channel_names[ch], ema_json_finite(r->u_fc[ch]));
		json_object_set_new(fc, "u_num_exact", u);
		json_object_set_new(fc, "u_num_rule", json_pack("{s:s,s:f,s:f}", "text",
			"|value(rtol) - value(rtol_fine)|", "rtol", r->run[0].c.rtol,
			"rtol_fine", r->rtol_fine));
	}
	json_object_set_new(fc, "paper_simulated", paper);
	json_object_set_new(rig, "default_reading", json_string(ema_expdata_reading_name(def)));
	json_object_set_new(fc, "rig", rig);
	json_object_set_new(fc, "unit", json_string("1"));
	json_object_set_new(res, "fc", fc);
}
