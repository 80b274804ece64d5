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
 * "Reproduced" is decided by one stated rule (EMA_REPORT_AGREE): the
 * model's value lies within that fraction of the published value and has
 * its sign.
 */
#include "ema_report.h"
#include "ema_doc.h"
#include "ema_error.h"
#include "ema_expdata.h"
#include "ema_io.h"
#include "ema_plot.h"
#include "ema_radau5.h"
#include "ema_results.h"
#include "ema_spec.h"

#include <float.h>
#include <jansson.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* relative agreement that counts as "reproduced" */
#define EMA_REPORT_AGREE 0.10
/* quick mode: simulated seconds */
#define EMA_REPORT_QUICK_T 2.0
/* the literal profile is run this long at most (it diverges in ~20 ms) */
#define EMA_REPORT_LITERAL_T 0.5
/* solver-agreement window and tolerances (issue 4; tests/test_agreement.c
 * uses the same values).  The criterion (1e-7 relative on every harmonic
 * above 1e-6 of the largest) reaches harmonics of 2e-5 .. 5e-5 of the
 * largest (x_s, z_s).  With the per-coordinate tolerance scales of
 * ema_model_scales() both integrators run at the same nominal rtol; the
 * largest differences measured over t_settle = 0.25 s plus one period are
 *   rtol (both)  1e-10    1e-11    1e-12
 *   normal       5.4e-7   8.1e-8   2.6e-8
 *   faulty       7.0e-7   1.5e-7   6.9e-8
 * so issue 4's criterion needs rtol 1e-12.  Against the shipped MPFR
 * harmonics (two periods) rk45 at 1e-12 is within 2.6e-9 (normal) and
 * 7.1e-9 (faulty); radau5 is most accurate near 1e-11 (1.6e-9, 2.6e-8)
 * and not more accurate when tightened (faulty z_s P1 2e-7 off at
 * 1e-12), so the table runs rk45 at 1e-12 and radau5 at 1e-11, each at
 * its most accurate setting (radau5's internal tolerance, RADAU5's
 * 0.1 rtol^(2/3), is stated beside it). */
#define EMA_AGREE_SETTLE 0.25
#define EMA_AGREE_RTOL_RK45 1e-12
#define EMA_AGREE_RTOL_RADAU5 1e-11
/* tolerance refinement factor of the u_num runs */
#define EMA_UNUM_REFINE 100.0
/* spectra figures: frequencies shown, as multiples of f_b */
#define EMA_FIG_FMAX_FB 4.0

enum { W_EXACT, W_RECT, W_HANN, NW };
static const char *const wkey[NW] = { "exact", "fft_rect", "fft_hann" };
static const char *const wname[NW] = { "exact", "FFT rectangular", "FFT Hann" };

typedef struct rcase {
	ema_case c;
	double P[NW][EMA_NDOF][EMA_NHARM];
	double f[NW][EMA_NDOF][EMA_NHARM];	/* FFT peak bins (Hz) */
} rcase;

typedef struct report {
	const ema_report_opts *o;
	ema_params base;
	ema_expdata *x;
	double t_end;
	rcase run[2];			/* normal, faulty */
	double fc[NW][EMA_NDOF];
	int fc_ok[NW][EMA_NDOF];
	/* numerical uncertainty of the exact quantities: the same runs at
	 * rtol / EMA_UNUM_REFINE; u = |coarse - fine| */
	double u_P[2][EMA_NDOF][EMA_NHARM], u_fc[EMA_NDOF];
	double rtol_fine;
	/* errata */
	double fc_prof[2][EMA_NDOF];	/* paper, consistent (exact) */
	int prof_ok[2];
	ema_case literal;
	/* solver agreement */
	int agree_done;
	double agree_P[2][2][EMA_NDOF][EMA_NHARM];	/* [solver][fault] */
	double agree_fc[2][EMA_NDOF];
	ema_stats agree_st[2][2];
	double agree_wall[2][2];
	double agree_maxrel[2];		/* harmonics, FC */
	int agree_method;		/* harmonics method used (ema_run.h) */
	/* figures produced */
	char fig[8][64];
	int nfig;
	char fig_error[512];
	json_t *findings;
} report;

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

static const char *unit_of(int ch)
{
	return ch >= EMA_THS ? "rad/s^2" : "m/s^2";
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

/* ---- figures ----------------------------------------------------------- */

static int note_fig(report *r, int rc, const char *name)
{
	if (rc == EMA_OK) {
		snprintf(r->fig[r->nfig++], sizeof r->fig[0], "%s", name);
		return EMA_OK;
	}
	/* a missing gnuplot leaves .dat and .gp: say so, do not fail */
	snprintf(r->fig_error, sizeof r->fig_error, "%s", ema_error_message());
	return rc == EMA_EIO ? EMA_OK : rc;
}

static int fig_spectra(report *r, const char *dir)
{
	static const int chans[] = { EMA_YN, EMA_YS, EMA_ZN, EMA_ZS, EMA_THM };
	const ema_case *cn = &r->run[0].c, *cf = &r->run[1].c;
	const double fb = cn->d.f_b, fs = cn->p.sample_rate;
	size_t k0 = 0, n;
	ema_spec *s = NULL;
	ema_plot *fig = NULL;
	double *amp = NULL, *fr = NULL, marks[3] = { fb, 2 * fb, 3 * fb };
	const char *labels[3] = { "f_b", "2f_b", "3f_b" };
	int rc;

	while (k0 < cn->ns && cn->t[k0] < cn->p.t_settle)
		k0++;
	n = cn->ns - k0;
	if (n < 16 || cf->ns != cn->ns)
		return EMA_OK;
	if ((rc = ema_spec_alloc(&s, n, EMA_SPEC_RECT, EMA_SPEC_FFT_AUTO)))
		return rc;
	size_t nb = ema_spec_nbins(s), nshow = (size_t)(EMA_FIG_FMAX_FB * fb * n / fs) + 1;
	if (nshow > nb)
		nshow = nb;
	amp = malloc(nb * sizeof(double));
	fr = malloc(nb * sizeof(double));
	if (!amp || !fr) {
		rc = EMA_ERROR(EMA_ENOMEM, "spectra figure: out of memory");
		goto out;
	}
	for (size_t k = 0; k < nb; k++)
		fr[k] = k * fs / n;
	for (size_t i = 0; i < sizeof chans / sizeof chans[0]; i++) {
		char ylab[64];
		int ch = chans[i], pnl = 0;
		snprintf(ylab, sizeof ylab, "%s (%s)", ema_channel_names[ch], unit_of(ch));
		if (i == 0)
			rc = ema_plot_create(&fig, "Acceleration spectra, normal and faulty "
					     "(rectangular window)", "frequency (Hz)", ylab, 900, 1100);
		else
			rc = pnl = ema_plot_add_panel(fig, NULL, ylab);
		if (rc < 0)
			goto out;
		for (int fault = 0; fault < 2; fault++) {
			const ema_case *c = fault ? cf : cn;
			if ((rc = ema_spec_amplitude(s, c->a + 8 * k0 + ch, 8, amp)))
				goto out;
			if ((rc = ema_plot_add_series(fig, pnl, fault ? "faulty" : "normal",
						      fr + 1, amp + 1, nshow - 1, EMA_PLOT_LINES)))
				goto out;
		}
		ema_plot_set_log(fig, pnl, 0, 1);
		ema_plot_add_command(fig, pnl, "set format y '10^{%L}'");
		ema_plot_add_command(fig, pnl, "set lmargin 14");
		ema_plot_add_vlines(fig, pnl, marks, labels, 3);
	}
	ema_plot_set_xrange(fig, 0, EMA_FIG_FMAX_FB * fb);
	rc = note_fig(r, ema_plot_write(fig, dir, "spectra"), "spectra");
out:
	ema_plot_free(fig);
	ema_spec_free(s);
	free(amp);
	free(fr);
	return rc;
}

static int fig_time(report *r, const char *dir)
{
	const ema_case *cn = &r->run[0].c, *cf = &r->run[1].c;
	const double T = cn->d.T_b, ta = cn->p.t_settle;
	double *t = NULL, *a = NULL, ev[64];
	const char *evl[64];
	size_t k0 = 0, n = 0, nev = 0;
	ema_plot *fig = NULL;
	int rc;

	while (k0 < cn->ns && cn->t[k0] < ta)
		k0++;
	while (k0 + n < cn->ns && cn->t[k0 + n] < ta + 3 * T)
		n++;
	if (n < 4 || cf->ns != cn->ns)
		return EMA_OK;
	t = malloc(n * sizeof(double));
	a = malloc(n * sizeof(double));
	if (!t || !a) {
		rc = EMA_ERROR(EMA_ENOMEM, "time figure: out of memory");
		goto out;
	}
	if ((rc = ema_plot_create(&fig, "y_n acceleration over three ball-passage periods",
				  "t (s)", "a_{y_n} (m/s^2)", 900, 500)))
		goto out;
	for (int fault = 0; fault < 2; fault++) {
		const ema_case *c = fault ? cf : cn;
		for (size_t k = 0; k < n; k++) {
			t[k] = c->t[k0 + k];
			a[k] = c->a[8 * (k0 + k) + EMA_YN];
		}
		if ((rc = ema_plot_add_series(fig, 0, fault ? "faulty" : "normal",
					      t, a, n, EMA_PLOT_LINES)))
			goto out;
	}
	/* §7 events: balls entering and leaving (both cases), impacts (faulty) */
	for (double te = ta; nev < 64;) {
		enum ema_event_kind kind;
		te = ema_event_next(&cf->d, EMA_FAULT_SPALL, te, &kind);
		if (te >= ta + 3 * T)
			break;
		if (kind != EMA_EV_IMPACT_END) {	/* t_f after the impact */
			static const char *const lab[EMA_EV_NKIND] = {
				"in", "out", "spall in", "impact", "", "spall out" };
			ev[nev] = te;
			evl[nev++] = lab[kind];
		}
	}
	ema_plot_add_vlines(fig, -1, ev, evl, nev);
	ema_plot_set_xrange(fig, ta, ta + 3 * T);
	rc = note_fig(r, ema_plot_write(fig, dir, "yn_time"), "yn_time");
out:
	ema_plot_free(fig);
	free(t);
	free(a);
	return rc;
}

static int fig_fc(report *r, const char *dir)
{
	const char *cats[EMA_NDOF], *groups[4] = {
		"model (exact)", "model (FFT rect.)", "paper (simulated)",
		"rig (Table 2, increase-rate reading)" };
	double v[EMA_NDOF * 4];
	ema_plot *fig = NULL;
	int rc;

	for (int ch = 0; ch < EMA_NDOF; ch++) {
		const char *name = ema_channel_names[ch];
		double x;
		cats[ch] = name;
		v[ch * 4 + 0] = r->fc[W_EXACT][ch];
		v[ch * 4 + 1] = r->fc[W_RECT][ch];
		v[ch * 4 + 2] = ema_expdata_sim_fc(r->x, name, &x, NULL) == EMA_OK ? x : NAN;
		v[ch * 4 + 3] = ema_expdata_table2_fc(r->x, name, EMA_EXPDATA_INCREASE_RATE,
						      &x) == EMA_OK ? x : NAN;
	}
	ema_error_clear();
	if ((rc = ema_plot_create(&fig, "Fault characteristic FC (Eq. 34)", "channel",
				  "FC", 900, 500)))
		return rc;
	ema_plot_add_command(fig, 0, "set key bottom right opaque box");
	if (!(rc = ema_plot_set_bars(fig, 0, cats, EMA_NDOF, groups, 4, v)))
		rc = note_fig(r, ema_plot_write(fig, dir, "fc"), "fc");
	ema_plot_free(fig);
	return rc;
}

/* ---- text -------------------------------------------------------------- */

static void fmt_num(char *buf, size_t n, double v)
{
	if (isnan(v))
		snprintf(buf, n, "–");
	else
		snprintf(buf, n, "%.6g", v);
}

static const char *num(double v, char *buf)	/* buf: 32 bytes */
{
	fmt_num(buf, 32, v);
	return buf;
}

static const char *pct(double model, double ref, char *buf)
{
	if (isnan(model) || isnan(ref) || ref == 0)
		snprintf(buf, 32, "–");
	else
		snprintf(buf, 32, "%+.3g %%", 100.0 * (model - ref) / fabs(ref));
	return buf;
}

static int agrees(double model, double ref)
{
	return isfinite(model) && isfinite(ref) && ref != 0 &&
	       (model > 0) == (ref > 0) &&
	       fabs(model - ref) <= EMA_REPORT_AGREE * fabs(ref);
}

static void finding(report *r, ema_doc *doc, const char *fmt, ...)
	__attribute__((format(printf, 3, 4)));
static void finding(report *r, ema_doc *doc, const char *fmt, ...)
{
	char buf[1024];
	va_list ap;

	va_start(ap, fmt);
	vsnprintf(buf, sizeof buf, fmt, ap);
	va_end(ap);
	ema_doc_li(doc, "%s", buf);
	json_array_append_new(r->findings, json_string(buf));
}

static void section_setup(report *r, ema_doc *doc)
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
	for (int fault = 0; fault < 2; fault++) {
		const ema_case *k = &r->run[fault].c;
		ema_table_cell(t, "%s", fault ? "faulty" : "normal");
		ema_table_cell(t, "%lu", k->st.steps);
		ema_table_cell(t, "%lu", k->st.rejected);
		ema_table_cell(t, "%lu", k->st.rhs_evals);
		ema_table_cell(t, "%lu", k->st.sample_evals);
		ema_table_cell(t, "%lu", k->st.events);
		ema_table_cell(t, "%.3f", k->wall_s);
	}
	t = ema_doc_table(doc, 6, "Parameters (MODEL_SPEC §2) with provenance");
	ema_table_cell(t, "key"); ema_table_cell(t, "symbol"); ema_table_cell(t, "value");
	ema_table_cell(t, "unit"); ema_table_cell(t, "provenance"); ema_table_cell(t, "allowed");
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
	}
	t = ema_doc_table(doc, 4, "Derived quantities (MODEL_SPEC §3)");
	ema_table_cell(t, "key"); ema_table_cell(t, "value"); ema_table_cell(t, "unit");
	ema_table_cell(t, "provenance");
	for (size_t i = 0; i < ema_derived_spec_count(); i++) {
		ema_table_cell(t, "%s", ema_derived_key(i));
		ema_table_cell(t, "%.13g", ema_derived_value(&c->d, i));
		ema_table_cell(t, "%s", ema_derived_unit(i));
		ema_table_cell(t, "%s", ema_provenance_name(ema_derived_provenance(&c->p, i)));
	}
}

static void section_fb(report *r, ema_doc *doc, json_t *res)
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
	ema_table_cell(t, "model (MODEL_SPEC §3: omega_bs/theta)");
	ema_table_cell(t, "%.10g", fb); ema_table_cell(t, "0"); ema_table_cell(t, "0");
	ema_table_cell(t, "paper, simulated (%s)", pp.location ? pp.location : "");
	ema_table_cell(t, "%s", num(fp, a)); ema_table_cell(t, "%s", num(fb - fp, b));
	ema_table_cell(t, "%s", pct(fb, fp, c));
	ema_table_cell(t, "rig, measured (%s)", pr.location ? pr.location : "");
	ema_table_cell(t, "%s", num(fr, a)); ema_table_cell(t, "%s", num(fb - fr, b));
	ema_table_cell(t, "%s", pct(fb, fr, c));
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
		json_object_set_new(u, ema_channel_names[ch], json_string(unit_of(ch)));
	json_object_set_new(h, "units", u);
	json_object_set_new(h, "peak_frequencies_hz", f);
	return h;
}

static void section_harmonics(report *r, ema_doc *doc, json_t *res)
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
		ema_table *t = ema_doc_table(doc, 13, fault ? "Faulty case" : "Normal case");
		ema_table_cell(t, "channel");
		for (int w = 0; w < NW; w++)
			for (int h = 1; h <= 3; h++) {
				ema_table_cell(t, "P_%d %s", h, wname[w]);
				if (w == W_EXACT && h == 3)
					ema_table_cell(t, "u_num/P (exact, max)");
			}
		for (int ch = 0; ch < EMA_NDOF; ch++) {
			double ur = 0;
			for (int h = 0; h < 3; h++)
				ur = fmax(ur, r->u_P[fault][ch][h] / rc->P[W_EXACT][ch][h]);
			ema_table_cell(t, "%s", ema_channel_names[ch]);
			for (int w = 0; w < NW; w++)
				for (int h = 0; h < 3; h++) {
					ema_table_cell(t, "%s", num(rc->P[w][ch][h], a));
					if (w == W_EXACT && h == 2)
						ema_table_cell(t, "%.2g", ur);
				}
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

static void section_fc(report *r, ema_doc *doc, json_t *res)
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
	for (int ch = 0; ch < EMA_NDOF; ch++) {
		const char *name = ema_channel_names[ch];
		double ps = NAN, rr[2] = { NAN, NAN };
		ema_expdata_sim_fc(r->x, name, &ps, NULL);
		for (int k = 0; k < 2; k++)
			ema_expdata_table2_fc(r->x, name, (enum ema_expdata_reading)k, &rr[k]);
		ema_error_clear();
		ema_table_cell(t, "%s", name);
		for (int w = 0; w < NW; w++) {
			ema_table_cell(t, "%s", num(r->fc[w][ch], a));
			if (w == W_EXACT)
				ema_table_cell(t, "%.2g", r->u_fc[ch]);
		}
		ema_table_cell(t, "%s", num(ps, a));
		ema_table_cell(t, "%s", pct(r->fc[W_EXACT][ch], ps, b));
		ema_table_cell(t, "%s", num(rr[0], a));
		ema_table_cell(t, "%s", num(rr[1], a));
		ema_table_cell(t, "%s", pct(r->fc[W_EXACT][ch], rr[def], b));
		ema_table_cell(t, "%s", pct(r->fc[W_RECT][ch], rr[def], b));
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
			json_object_set_new(u, ema_channel_names[ch], isfinite(r->u_fc[ch]) ?
					    json_real(r->u_fc[ch]) : json_null());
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

static void section_errata(report *r, ema_doc *doc, json_t *res)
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
	for (int ch = 0; ch < EMA_NDOF; ch++) {
		ema_table_cell(t, "%s", ema_channel_names[ch]);
		ema_table_cell(t, "%s", num(r->fc_prof[0][ch], a));
		ema_table_cell(t, "%s", num(r->fc_prof[1][ch], a));
		ema_table_cell(t, "%s", num(r->fc_prof[1][ch] - r->fc_prof[0][ch], a));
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

static void section_agreement(report *r, ema_doc *doc, json_t *res)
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
		  "radau5 at rtol = %g, with the same per-coordinate absolute tolerances; radau5 "
		  "maps rtol to the internal tolerance 0.1 rtol^(2/3) = %.3g of its error "
		  "estimate, as RADAU5 does. At a common rtol of 1e-10 the two differ by 5e-7 to "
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
	for (int ch = 0; ch < EMA_NDOF; ch++) {
		ema_table_cell(t, "%s", ema_channel_names[ch]);
		for (int s = 0; s < 2; s++)
			for (int h = 0; h < 3; h++)
				ema_table_cell(t, "%.10g", r->agree_P[s][1][ch][h]);
		ema_table_cell(t, "%s", num(r->agree_fc[0][ch] - r->agree_fc[1][ch], a));
	}
	t = ema_doc_table(doc, 6, "Work of each integrator");
	ema_table_cell(t, "integrator, case"); ema_table_cell(t, "steps");
	ema_table_cell(t, "rejected"); ema_table_cell(t, "rhs evaluations");
	ema_table_cell(t, "LU decompositions"); ema_table_cell(t, "wall time (s)");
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

static void section_findings(report *r, ema_doc *doc)
{
	const double fb = r->run[0].c.d.f_b;
	double fp = NAN, fr = NAN;
	int sign[3];

	ema_doc_h2(doc, "What this shows");
	ema_doc_p(doc, "Generated from the numbers above. A published number counts as reproduced "
		  "when the model's value has its sign and lies within %.0f %% of it.",
		  100 * EMA_REPORT_AGREE);
	ema_expdata_sim_fb(r->x, &fp, NULL);
	ema_expdata_rig_fb(r->x, &fr, NULL);
	finding(r, doc, "f_b: the model gives %.6g Hz; the paper's simulated %.6g Hz is %s "
		"(%+.3g %%); the rig's %.6g Hz is %s (%+.3g %%).", fb, fp,
		agrees(fb, fp) ? "reproduced" : "not reproduced", 100 * (fb - fp) / fp, fr,
		agrees(fb, fr) ? "reproduced" : "not reproduced", 100 * (fb - fr) / fr);
	for (int ch = 0; ch < EMA_NDOF; ch++) {
		const char *name = ema_channel_names[ch];
		double ps, rr;
		if (ema_expdata_sim_fc(r->x, name, &ps, NULL) == EMA_OK)
			finding(r, doc, "FC of %s: paper (simulated) %.4g, model %.4g (exact), %.4g "
				"(FFT rect.): %s.", name, ps, r->fc[W_EXACT][ch], r->fc[W_RECT][ch],
				agrees(r->fc[W_EXACT][ch], ps) ? "reproduced" :
				"not reproduced");
		if (ema_expdata_table2_fc(r->x, name, ema_expdata_table2_default(r->x), &rr) == EMA_OK)
			finding(r, doc, "FC of %s: rig %.4g (Table 2, %s reading), model %.4g (exact): %s.",
				name, rr, ema_expdata_reading_name(ema_expdata_table2_default(r->x)),
				r->fc[W_EXACT][ch], agrees(r->fc[W_EXACT][ch], rr) ?
				"reproduced" : "not reproduced");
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
		finding(r, doc, "The paper's pattern (harmonics 1, 2 %s, 3 %s with the spall) holds in "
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
		finding(r, doc, "Numerical uncertainty: the exact FC values carry u_num <= %.2g "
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
		finding(r, doc, "Spectral method: FC from FFT peaks (rectangular window) differs from "
			"the exact FC by up to %.3g (%s); the exact numbers are the ones integrators "
			"must agree on.", worst, ema_channel_names[wch]);
	}
	{
		double worst = 0;
		for (int ch = 0; ch < EMA_NDOF; ch++)
			worst = fmax(worst, fabs(r->fc_prof[1][ch] - r->fc_prof[0][ch]));
		finding(r, doc, "Errata E3/E4 (profile consistent against paper) change the exact FC "
			"by up to %.3g.", worst);
	}
	if (r->literal.status)
		finding(r, doc, "Profile literal (erratum E2 as printed) diverges: %s", r->literal.message);
	if (r->agree_done)
		finding(r, doc, "rk45 and radau5 agree on the exact harmonics to %.2g relative "
			"(criterion 1e-7; rk45 at rtol %g, radau5 at rtol %.3g, one period after "
			"%g s).", r->agree_maxrel[0], EMA_AGREE_RTOL_RK45, EMA_AGREE_RTOL_RADAU5,
			EMA_AGREE_SETTLE);
}

/* ---- assembly ------------------------------------------------------------ */

static int write_all(report *r)
{
	char figdir[4096], path[4096];
	ema_doc *doc = ema_doc_new("emaref: paper-case validation report");
	json_t *res = json_object(), *pj;
	int rc;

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
	if ((rc = fig_spectra(r, figdir)) || (rc = fig_time(r, figdir)) || (rc = fig_fc(r, figdir)))
		goto out;

	ema_doc_p(doc, "Model: Yin et al., \"Eight-DOF Dynamic Modeling of EMA Mechanical "
		  "Transmission and Spalling Fault Characteristic Analysis\", Actuators 2022, 11(8), "
		  "226, as defined by MODEL_SPEC.md (which rules over the paper; its errata are listed "
		  "in §12). Published numbers are read from experimental_data/ (%s); every other "
		  "number is computed by this run%s%s.", ema_expdata_dir(r->x),
		  r->o->command ? ": " : "", r->o->command ? r->o->command : "");
	if (r->o->quick)
		ema_doc_p(doc, "QUICK MODE: each case runs %g s instead of the paper's 10 s; spectral "
			  "resolution and the number of periods are reduced accordingly.", r->t_end);
	section_findings(r, doc);
	section_setup(r, doc);
	section_fb(r, doc, res);
	section_harmonics(r, doc, res);
	section_fc(r, doc, res);
	section_errata(r, doc, res);
	section_agreement(r, doc, res);
	ema_doc_h2(doc, "Figures");
	if (r->fig_error[0])
		ema_doc_p(doc, "Some figures were not rendered (their .dat and .gp files are in "
			  "figures/): %s", r->fig_error);
	for (int i = 0; i < r->nfig; i++) {
		static const struct { const char *name, *caption; } cap[] = {
			{ "spectra", "Acceleration spectra of y_n, y_s, z_n, z_s and theta_m, normal "
			  "and faulty (rectangular window), with h f_b marked." },
			{ "yn_time", "y_n acceleration over three ball-passage periods after t_settle, "
			  "normal and faulty, with the event times of MODEL_SPEC §7: a ball enters "
			  "(in) and leaves (out) the loaded arc (both cases: two excitations per "
			  "period), and in the faulty case a ball reaches the spall, strikes its far "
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
	json_object_set_new(res, "command", json_string(r->o->command ? r->o->command : ""));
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
	json_object_set_new(res, "agreement_rule", json_pack("{s:f,s:s}", "relative", EMA_REPORT_AGREE,
		"text", "reproduced: same sign and within this fraction of the published value"));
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
