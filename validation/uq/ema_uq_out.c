/* ema_uq_out.c - the uncertainty report: uq.json (emaref-uq/1), uq.md,
 * uq.html, figures/ and sobol-design.csv (ema_uq.h).  Writers only: every
 * number was computed by ema_uq.c. */
#include "ema_uq_study.h"

#include "ema_doc.h"
#include "ema_error.h"
#include "ema_io.h"
#include "ema_plot.h"
#include "ema_uq_out_scan.h"
#include "ema_uq_out_gcal.h"
#include "ema_uq_out_hyp.h"
#include "ema_uq_out_gsa.h"
#include "ema_results.h"
#include "ema_runinfo.h"
#include "ema_vv20.h"
#include "ema_sweep_exec.h"

#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/utsname.h>
#include <time.h>
#include <unistd.h>

/* the FC channels the paper and the rig discuss, for the tables */
static const int key_ch[] = { 3, 2, 5, 4, 7 };	/* y_n y_s z_n z_s theta_m */
#define NKEY (sizeof key_ch / sizeof key_ch[0])

/* ---- figures -------------------------------------------------------- */

/* src with each '_' escaped for gnuplot's enhanced text: "\\_" in a
 * script string, "\\\\_" in a data-file string (data = 1) */
static const char *gp_escape(char *dst, size_t n, const char *src, int data)
{
	size_t k = 0;
	for (; *src && k + 4 < n; src++) {
		if (*src == '_') {
			dst[k++] = '\\';
			if (data)
				dst[k++] = '\\';
		}
		dst[k++] = *src;
	}
	dst[k] = 0;
	return dst;
}

static int fig_tornado(const uq_study *s, const char *dir)
{
	const char *cats[EMA_RANGES_MAX], *groups[2] = { "FC y\\_n", "FC theta\\_m" };
	double v[EMA_RANGES_MAX * 2];
	char names[EMA_RANGES_MAX][64];
	size_t nc = 0;
	int order[EMA_RANGES_MAX];
	for (size_t i = 0; i < s->R.n; i++)
		if (s->loc[i].done)
			order[nc++] = (int)i;
	/* sorted by the larger |sensitivity|, largest first (a tornado) */
	for (size_t a = 1; a < nc; a++)
		for (size_t b = a; b > 0; b--) {
			const uq_local *x = &s->loc[order[b]], *y = &s->loc[order[b - 1]];
			double mx = fmax(fabs(x->e[EMA_UQ_Q_FC(3)]), fabs(x->e[EMA_UQ_Q_FC(7)]));
			double my = fmax(fabs(y->e[EMA_UQ_Q_FC(3)]), fabs(y->e[EMA_UQ_Q_FC(7)]));
			if (!(mx > my))
				break;
			int t = order[b];
			order[b] = order[b - 1];
			order[b - 1] = t;
		}
	for (size_t j = 0; j < nc; j++) {
		int i = order[j];
		gp_escape(names[j], sizeof names[0], ema_uq_pkey(s, i), 1);	/* the key */
		cats[j] = names[j];
		v[j * 2] = s->loc[i].e[EMA_UQ_Q_FC(3)];
		v[j * 2 + 1] = s->loc[i].e[EMA_UQ_Q_FC(7)];
	}
	if (!nc)
		return 0;
	ema_plot *f;
	int rc = ema_plot_create(&f, "Local sensitivities dFC/dp s/FC, sorted by size", NULL,
				 "normalised sensitivity", 1000, 450);
	if (!rc)
		rc = ema_plot_set_bars(f, 0, cats, nc, groups, 2, v);
	if (!rc)
		rc = ema_plot_add_command(f, 0, "set xtics rotate by -40");
	if (!rc)
		rc = ema_plot_write(f, dir, "tornado");
	ema_plot_free(f);
	return rc;
}

/* Label placement of the Morris figure: each label is a box of its text's
 * estimated size (sans 11 pt in the svg terminal: about 6 x 16 pixels a
 * character) beside its point; the first of a few candidate places (right,
 * left, then one and two lines above or below on either side) that meets
 * no box already placed and no point and stays inside the plot is taken,
 * else the plain right one. */
#define MOR_CW 6.2
#define MOR_CH 16.0
struct mor_box { double x0, y0, x1, y1; };

static int mor_hit(const struct mor_box *b, const struct mor_box *o, size_t no,
		   const double *px, const double *py, size_t np, size_t self)
{
	for (size_t k = 0; k < no; k++)
		if (b->x0 < o[k].x1 && o[k].x0 < b->x1 && b->y0 < o[k].y1 && o[k].y0 < b->y1)
			return 1;
	for (size_t k = 0; k < np; k++)
		if (k != self && px[k] > b->x0 - 3 && px[k] < b->x1 + 3 && py[k] > b->y0 - 3 &&
		    py[k] < b->y1 + 3)
			return 1;
	return 0;
}

/* Morris mu* against sigma of FC y_n on log-log axes (the indices span
 * many decades: on linear axes all but one or two sit at the origin), a
 * point per parameter labelled with its key; a parameter with mu* or
 * sigma zero cannot be drawn on them and is named under the title. */
static int fig_morris(const uq_study *s, const char *dir)
{
	enum { W = 900, H = 600 };
	double mx[EMA_RANGES_MAX], sy[EMA_RANGES_MAX], px[EMA_RANGES_MAX], py[EMA_RANGES_MAX];
	const char *key[EMA_RANGES_MAX];
	struct mor_box box[EMA_RANGES_MAX];
	char title[512] = "Morris screening of FC y_n (log axes)", zero[400] = "";
	size_t n = 0, nb = 0;
	double lx0 = INFINITY, lx1 = -INFINITY, ly0 = INFINITY, ly1 = -INFINITY;

	for (size_t i = 0; i < s->k && i < EMA_RANGES_MAX; i++) {
		const ema_morris_index *m = &s->mor[EMA_UQ_Q_FC(3) * s->k + i];
		const char *k = ema_uq_pkey(s, s->idx[i]);
		if (!(m->mu_star > 0 && m->sigma > 0 && isfinite(m->mu_star) &&
		      isfinite(m->sigma))) {
			size_t l = strlen(zero);
			if (l + 2 * strlen(k) + 3 < sizeof zero) {	/* '_' as "\\_" */
				if (l)
					zero[l++] = ',', zero[l++] = ' ';
				for (const char *c = k; *c; c++) {
					if (*c == '_')
						zero[l++] = '\\';
					zero[l++] = *c;
				}
				zero[l] = 0;
			}
			continue;
		}
		mx[n] = m->mu_star;
		sy[n] = m->sigma;
		key[n++] = k;
		lx0 = fmin(lx0, floor(log10(m->mu_star)));
		lx1 = fmax(lx1, ceil(log10(m->mu_star)));
		ly0 = fmin(ly0, floor(log10(m->sigma)));
		ly1 = fmax(ly1, ceil(log10(m->sigma)));
	}
	if (zero[0])
		snprintf(title + strlen(title), sizeof title - strlen(title),
			 "; not drawn (mu* or sigma 0): %s", zero);
	ema_plot *f;
	int rc = ema_plot_create(&f, title, "mu*", "sigma", W, H);
	if (!rc && n) {
		lx1 += 1;	/* a decade of room for the labels of the largest mu* */
		if (ly1 <= ly0)
			ly1 = ly0 + 1;
		rc = ema_plot_set_log(f, 0, 1, 1);
		if (!rc)
			rc = ema_plot_set_xrange(f, pow(10, lx0), pow(10, lx1));
		if (!rc)
			rc = ema_plot_set_yrange(f, 0, pow(10, ly0), pow(10, ly1));
		if (!rc)
			rc = ema_plot_add_series(f, 0, NULL, mx, sy, n, EMA_PLOT_POINTS);
	} else if (!rc) {
		/* nothing drawable on log axes: an empty panel (the title names
		 * every parameter), so the figure the document shows exists */
		rc = ema_plot_add_command(f, 0, "set xrange [0:1]; set yrange [0:1]");
	}
	/* the plot area in pixels, roughly: margins of the terminal's layout */
	const double aw = W - 130.0, ah = H - 140.0;
	for (size_t i = 0; i < n; i++) {
		px[i] = (log10(mx[i]) - lx0) / (lx1 - lx0) * aw;
		py[i] = (log10(sy[i]) - ly0) / (ly1 - ly0) * ah;
	}
	static const double cand[][2] = { { 1, 0 }, { -1, 0 }, { 1, 1 }, { 1, -1 }, { -1, 1 },
					  { -1, -1 }, { 1, 2 }, { 1, -2 }, { -1, 2 }, { -1, -2 } };
	for (size_t i = 0; i < n && !rc; i++) {
		double w = strlen(key[i]) * MOR_CW;
		size_t c = 0, nc = sizeof cand / sizeof cand[0];
		struct mor_box b;
		for (; c < nc; c++) {
			double x0 = cand[c][0] > 0 ? px[i] + 0.6 * MOR_CW : px[i] - 0.6 * MOR_CW - w;
			double yc = py[i] + cand[c][1] * MOR_CH;
			b = (struct mor_box){ x0, yc - MOR_CH / 2, x0 + w, yc + MOR_CH / 2 };
			if (b.x0 >= 0 && b.x1 <= aw && !mor_hit(&b, box, nb, px, py, n, i))
				break;
		}
		if (c == nc) {
			c = 0;
			b = (struct mor_box){ px[i] + 0.6 * MOR_CW, py[i] - MOR_CH / 2,
					      px[i] + 0.6 * MOR_CW + w, py[i] + MOR_CH / 2 };
		}
		box[nb++] = b;
		char cmd[256];
		snprintf(cmd, sizeof cmd, "set label '%s' at first %.17g, first %.17g %s offset "
			 "character %.1f, %.1f noenhanced front", key[i], mx[i], sy[i],
			 cand[c][0] > 0 ? "left" : "right", 0.6 * cand[c][0], cand[c][1]);
		rc = ema_plot_add_command(f, 0, cmd);
	}
	if (!rc)
		rc = ema_plot_write(f, dir, "morris");
	ema_plot_free(f);
	return rc;
}

static int fig_sobol(const uq_study *s, const char *dir)
{
	const char *cats[EMA_RANGES_MAX], *groups[4] = { "S_1 FC y_n", "S_T FC y_n",
							  "S_1 FC theta_m", "S_T FC theta_m" };
	char names[EMA_RANGES_MAX][64];
	double v[EMA_RANGES_MAX * 4];
	for (size_t i = 0; i < s->sob_k; i++) {
		snprintf(names[i], sizeof names[0], "%s", ema_uq_pkey(s, s->sob_in[i]));
		for (char *c = names[i]; *c; c++)
			if (*c == '_')
				*c = '-';
		cats[i] = names[i];
		v[i * 4] = s->sob[EMA_UQ_Q_FC(3) * s->sob_k + i].S1;
		v[i * 4 + 1] = s->sob[EMA_UQ_Q_FC(3) * s->sob_k + i].ST;
		v[i * 4 + 2] = s->sob[EMA_UQ_Q_FC(7) * s->sob_k + i].S1;
		v[i * 4 + 3] = s->sob[EMA_UQ_Q_FC(7) * s->sob_k + i].ST;
	}
	ema_plot *f;
	int rc = ema_plot_create(&f, "Sobol indices (intervals in the tables)", NULL, "index", 1000, 450);
	if (!rc)
		rc = ema_plot_set_bars(f, 0, cats, s->sob_k, groups, 4, v);
	if (!rc)
		rc = ema_plot_add_command(f, 0, "set xtics rotate by -40");
	if (!rc)
		rc = ema_plot_write(f, dir, "sobol");
	ema_plot_free(f);
	return rc;
}

/* histogram of an FC over the propagation points, paper and rig marked */
static int fig_dist(const uq_study *s, const char *dir)
{
	ema_plot *f;
	int rc = ema_plot_create(&f, "FC over the assumed parameters (propagation)", "FC", "fraction of points", 800, 0);
	const int chs[3] = { 3, 2, 7 };
	for (int c = 0; c < 3 && !rc; c++) {
		int ch = chs[c], q = EMA_UQ_Q_FC(ch);
		int panel = 0;
		char title[64], esc[32];
		snprintf(title, sizeof title, "FC %s", gp_escape(esc, sizeof esc, ema_channel_names[ch], 0));
		if (c > 0) {
			panel = ema_plot_add_panel(f, title, "fraction");
			if (panel < 0) {
				rc = panel;
				break;
			}
		}
		enum { NB = 40 };
		double lo = s->mc[q].min, hi = s->mc[q].max;
		for (size_t r = 0; r < s->nrows; r++)
			if (s->rows[r].kind == VV_FC && s->rows[r].ch == ch && isfinite(s->rows[r].D)) {
				lo = fmin(lo, s->rows[r].D);
				hi = fmax(hi, s->rows[r].D);
			}
		if (!(hi > lo))
			hi = lo + 1;
		double x[NB], y[NB] = { 0 }, w = (hi - lo) / NB;
		for (int b = 0; b < NB; b++)
			x[b] = lo + (b + 0.5) * w;
		for (size_t r = 0; r < s->nmc; r++) {
			double v = s->mc_Q[r * UQ_NQ + q];
			if (!isfinite(v))
				continue;
			int b = (int)((v - lo) / w);
			y[b < 0 ? 0 : b >= NB ? NB - 1 : b] += 1.0 / (double)s->nmc;
		}
		rc = ema_plot_add_series(f, panel, title, x, y, NB, EMA_PLOT_BOXES);
		if (!rc)	/* the key clear of the panel label (left) and the data lines (right) */
			rc = ema_plot_add_command(f, panel, "set key top center");
		for (size_t r = 0; r < s->nrows && !rc; r++)
			if (s->rows[r].kind == VV_FC && s->rows[r].ch == ch)
				rc = ema_plot_add_vline(f, panel, s->rows[r].D,
							!s->rows[r].rig ? "paper" :
							s->rows[r].reading == (int)ema_expdata_table2_default(s->ed) ?
							"rig" : "rig, other reading");
	}
	if (!rc)
		rc = ema_plot_write(f, dir, "fc-distribution");
	ema_plot_free(f);
	return rc;
}

static int fig_calib(const uq_study *s, const char *dir)
{
	const char *cats[12], *groups[3] = { "published", "model, nominal", "model, calibrated" };
	char names[12][48];
	double v[36];
	size_t n = 0;
	for (int c = 0; c < 3; c++) {
		const uq_calib *x = &s->cal[c];
		if (!x->done)
			continue;
		for (size_t t = 0; t < x->nt && n < 12; t++, n++) {
			char q[48];
			snprintf(q, sizeof q, "%s %s", x->name, ema_uq_qname(x->tq[t]) + 3);
			gp_escape(names[n], sizeof names[0], q, 1);
			cats[n] = names[n];
			v[n * 3] = x->D[t];
			v[n * 3 + 1] = s->q0[x->tq[t]];
			v[n * 3 + 2] = x->q[x->tq[t]];
		}
	}
	if (!n)
		return 0;
	ema_plot *f;
	int rc = ema_plot_create(&f, "Calibration: the best FC beside the published ones", NULL, "FC", 1000, 450);
	if (!rc)
		rc = ema_plot_set_bars(f, 0, cats, n, groups, 3, v);
	if (!rc)
		rc = ema_plot_add_command(f, 0, "set xtics rotate by -30");
	if (!rc)
		rc = ema_plot_write(f, dir, "calibration");
	ema_plot_free(f);
	return rc;
}

/* ---- the document ------------------------------------------------------ */

static const char *g(double v, char *buf)
{
	if (!isfinite(v))
		snprintf(buf, 32, "-");
	else
		snprintf(buf, 32, "%.4g", v);
	return buf;
}

/* the first screen: S +- u_val per row of the primary hypothesis, the
 * verdict count and the generated conclusion (ema_vv20_conclude, the same
 * generator the paper-case report uses on these rows) */
static void doc_verdict(const uq_study *s, ema_doc *d)
{
	const char *q[UQ_MAX_ROWS], *src[UQ_MAX_ROWS], *v[UQ_MAX_ROWS];
	int prim[UQ_MAX_ROWS];
	size_t cnt[3];
	char sent[2400];
	for (size_t i = 0; i < s->nrows; i++) {
		q[i] = s->rows[i].quantity;
		src[i] = s->rows[i].source;
		v[i] = s->rows[i].verdict;
		prim[i] = s->rows[i].primary;
	}
	ema_vv20_conclude(s->nrows, q, src, v, prim, cnt, sent, sizeof sent);
	ema_doc_h2(d, "Verdict (ASME V&V 20)");
	ema_doc_p(d, "%s", sent);
	ema_doc_p(d, "Hypothesis (primary): %s; %s.", s->hypothesis, s->hypothesis_reason);
	ema_table *t = ema_doc_table(d, 6, "Every comparison under the primary hypothesis");
	const char *hd[6] = { "quantity", "source", "S ± u_val", "u_num", "D ± u_D", "verdict" };
	for (int i = 0; i < 6; i++)
		ema_table_cell(t, "%s", hd[i]);
	ema_table_end_row(t);
	for (size_t i = 0; i < s->nrows; i++) {
		const vv_row *r = &s->rows[i];
		ema_table_cell(t, "%s", r->quantity);
		ema_table_cell(t, "%s", r->source);
		char pm[2][64];
		ema_table_cell(t, "%s", ema_vv20_pm(r->S, r->u_val, pm[0], sizeof pm[0]));
		ema_table_cell(t, "%.2g", r->u_num);
		ema_table_cell(t, "%s", ema_vv20_pm(r->D, r->u_D, pm[1], sizeof pm[1]));
		ema_table_cell(t, "%s", r->verdict);
		ema_table_end_row(t);
	}
	ema_table_note(t, "%zu inconsistent, %zu not discriminating, %zu consistent. Rule (in this "
		       "order): inconsistent if |E| > 2 u_val; not discriminating if |D| <= 2 u_val or "
		       "|S| <= 2 sqrt(u_num^2 + u_input^2); else consistent. S is the datum's own "
		       "processing (FFT peaks of the record processing.json states); S_exact, the "
		       "causes and the other window's verdict are in the V&V 20 table below.",
		       cnt[0], cnt[1], cnt[2]);
}

static void doc_vv20(const uq_study *s, ema_doc *d)
{
	char b[10][32];
	ema_doc_h2(d, "V&V 20 table: E = S - D against u_val");
	ema_doc_p(d, "S: the model at the nominal parameters, processed as the datum was (the rig's rows "
		  "at the calibrated rig speed %.2f ± %.2g rpm, where the model's f_b equals the observed "
		  "%.1f Hz: the speed calibration, not a validation datum); S_exact: the exact harmonics "
		  "(MODEL_SPEC §10); D: the published value; u_val = sqrt(u_num^2 + u_input^2 + u_D^2); "
		  "ratio |E|/u_val.", s->rig_speed, s->rig_speed_u, s->rig_fb);
	ema_table *t = ema_doc_table(d, 12, "V&V 20 table (primary hypothesis)");
	const char *hd[12] = { "quantity", "source", "S", "S_exact", "D", "u_D", "u_num", "u_input",
			       "u_val", "ratio", "verdict", "cause" };
	for (int i = 0; i < 12; i++)
		ema_table_cell(t, "%s", hd[i]);
	ema_table_end_row(t);
	for (size_t i = 0; i < s->nrows; i++) {
		const vv_row *r = &s->rows[i];
		ema_table_cell(t, "%s", r->quantity);
		ema_table_cell(t, "%s", r->source);
		ema_table_cell(t, "%s", g(r->S, b[0]));
		ema_table_cell(t, "%s", g(r->S_exact, b[1]));
		ema_table_cell(t, "%s", g(r->D, b[2]));
		ema_table_cell(t, "%s", g(r->u_D, b[3]));
		ema_table_cell(t, "%s", g(r->u_num, b[4]));
		ema_table_cell(t, "%s", g(r->u_input, b[5]));
		ema_table_cell(t, "%s", g(r->u_val, b[6]));
		ema_table_cell(t, "%s", g(r->ratio, b[7]));
		ema_table_cell(t, "%s", r->verdict);
		ema_table_cell(t, "%s", r->cause);
		ema_table_end_row(t);
	}
	ema_table_note(t, "u_num: %s; for S the processed records' |S(rtol) - S(rtol/100)| (and for "
		       "the paper's FC at least the verification report's FFT u_num). u_input: the "
		       "standard deviation of the exact value over the propagation's %zu points (rig "
		       "rows: with the speed calibration's share). u_D: the model of "
		       "experimental_data/data-uncertainty.json, per row below.", s->u_num_source, s->nmc);
	ema_doc_h3(d, "Processing and data uncertainty per row");
	for (size_t i = 0; i < s->nrows; i++) {
		const vv_row *r = &s->rows[i];
		ema_doc_li(d, "%s, %s: S by %s; under S_exact %s%s%s. u_D: %s.", r->quantity, r->source,
			   r->processing, r->verdict_exact, r->verdict_alt ? ", under the other window " : "",
			   r->verdict_alt ? r->verdict_alt : "", r->u_D_model);
	}
	{
		const char *n = json_string_value(json_object_get(json_object_get(json_object_get(
			s->dunc, "data"), "rig.table2"), "location_s"));
		if (n)
			ema_doc_p(d, "Sensor location: %s", n);
	}
}

static void doc_numerics(const uq_study *s, ema_doc *d)
{
	const uq_numerics *N = &s->num;
	char b[4][32];
	ema_doc_h2(d, "The study's numerical uncertainty");
	ema_doc_p(d, "Measured at the study's settings (%s, rtol %g, steady-state tolerance %g%s): %zu "
		  "points (the nominal point, the rig's nominal and points spread over the ranges) "
		  "rerun at rtol %g and steady-state tolerance %g; the largest difference per quantity "
		  "is the study's u_num. %s",
		  s->base.method, N->rtol, N->steady_tol,
		  N->tightened ? ", tightened from the default because u_num exceeded 0.1 of the "
				 "points' spread" : "",
		  N->npoints, N->rtol_fine, N->steady_tol_fine,
		  N->verif ? "The nominal point against the verification report:" : "No verification "
		  "report: every row uses the study's own u_num.");
	if (N->verif)
		ema_doc_p(d, "largest |S_exact - verified| / combined u_num %s at %s (difference %s, "
			  "combined u_num %s): %s.", g(N->verif_worst, b[0]), N->verif_worst_q,
			  g(N->verif_diff, b[1]), g(N->verif_u, b[2]),
			  N->verif_ok ? "within" : "NOT within (the study fails)");
	ema_table *t = ema_doc_table(d, 5, "u_num of each compared quantity against its other "
				     "uncertainties (criterion <= 0.1)");
	const char *hd[5] = { "quantity", "source", "u_num (study)", "sqrt(u_input^2 + u_D^2)", "ratio" };
	for (int i = 0; i < 5; i++)
		ema_table_cell(t, "%s", hd[i]);
	ema_table_end_row(t);
	for (size_t i = 0; i < s->nrows; i++) {
		const vv_row *r = &s->rows[i];
		double den = hypot(isfinite(r->u_input) ? r->u_input : 0, r->u_D);
		ema_table_cell(t, "%s", r->quantity);
		ema_table_cell(t, "%s", r->source);
		ema_table_cell(t, "%s", g(r->u_num_exact, b[0]));
		ema_table_cell(t, "%s", g(den, b[1]));
		ema_table_cell(t, "%s", g(den > 0 ? r->u_num_exact / den : NAN, b[2]));
		ema_table_end_row(t);
	}
}

static void doc_ranges(const uq_study *s, ema_doc *d)
{
	char b[2][32];
	ema_doc_h2(d, "The assumed parameters and their ranges");
	ema_table *t = ema_doc_table(d, 6, "Ranges (the ranges file)");
	const char *hd[6] = { "parameter", "nominal", "distribution", "range or values", "scope", "source" };
	for (int i = 0; i < 6; i++)
		ema_table_cell(t, "%s", hd[i]);
	ema_table_end_row(t);
	for (size_t i = 0; i < s->R.n; i++) {
		const ema_range *r = &s->R.r[i];
		ema_table_cell(t, "`%s`", r->key);
		ema_table_cell(t, "%s", g(r->nominal, b[0]));
		ema_table_cell(t, "%s", ema_dist_name(r->dist));
		if (r->dist == EMA_DIST_DISCRETE) {
			char v[256];
			size_t n = 0;
			v[0] = '\0';
			for (size_t j = 0; j < r->nvalues && n < sizeof v - 24; j++)
				n += (size_t)snprintf(v + n, sizeof v - n, "%s%g", j ? ", " : "", r->values[j]);
			ema_table_cell(t, "{%s}", v);
		} else {
			ema_table_cell(t, "[%s, %s]", g(r->lo, b[0]), g(r->hi, b[1]));
		}
		ema_table_cell(t, "%s", r->rig_only ? "rig" : "paper");
		ema_table_cell(t, "%s", r->source);
		ema_table_end_row(t);
	}
	ema_table_note(t, "Read from %s.", s->R.path);
	int pr = ema_ranges_position(&s->R);
	if (pr >= 0)	/* the pseudo-range's one-line definition */
		ema_doc_p(d, "`%s`: %s; window %.4g deg; the primary hypothesis's set is %s.",
			  EMA_POS_KEY, EMA_POS_DEFINITION, s->R.r[pr].pos_window * 57.29577951308232,
			  ema_pos_set_name(s->R.r[pr].pos_set));
}

static void doc_local(const uq_study *s, ema_doc *d)
{
	char b[32];
	ema_doc_h2(d, "Local sensitivities");
	ema_doc_p(d, "Normalised dQ/dp s/Q (s = |p|, or the half range where p = 0) by central differences "
		  "at steps h and 2h; h is chosen from the study's measured u_num (a difference of u_num is "
		  "a 1e-3 part of the change over h, bounded to 1e-4..5e-2 of the range); uq.json gives "
		  "each derivative's error estimate (the noise u_num/(sqrt 2 h) and the truncation "
		  "|d(h) - d(2h)|/3). The second-order term 1/2 d2Q/dp2 s^2/Q is reported beside it; a "
		  "parameter whose second-order change over half its range exceeds the first-order one on "
		  "an FC is flagged curvature-dominated: there the global methods carry the verdict.");
	ema_table *t = ema_doc_table(d, 2 + 2 * (int)NKEY + 1, "Normalised local sensitivities of FC (first order / second order)");
	ema_table_cell(t, "parameter");
	ema_table_cell(t, "step h");
	for (size_t c = 0; c < NKEY; c++) {
		ema_table_cell(t, "FC %s", ema_channel_names[key_ch[c]]);
		ema_table_cell(t, "2nd FC %s", ema_channel_names[key_ch[c]]);
	}
	ema_table_cell(t, "flag");
	ema_table_end_row(t);
	for (size_t i = 0; i < s->R.n; i++) {
		const uq_local *L = &s->loc[i];
		ema_table_cell(t, "`%s`", ema_uq_pkey(s, (int)i));
		if (!L->done) {
			ema_table_cell(t, "-");
			for (size_t c = 0; c < 2 * NKEY; c++)
				ema_table_cell(t, "-");
			ema_table_cell(t, "%s", L->why);
			ema_table_end_row(t);
			continue;
		}
		ema_table_cell(t, "%s", g(L->h, b));
		double worst = 0;
		for (size_t c = 0; c < NKEY; c++) {
			int q = EMA_UQ_Q_FC(key_ch[c]);
			ema_table_cell(t, "%s", g(L->e[q], b));
			ema_table_cell(t, "%s", g(L->e2[q], b));
			worst = fmax(worst, L->agree[q]);
		}
		ema_table_cell(t, "%s%s%s (h vs 2h: %.2g)", L->curvature ? "curvature-dominated" : "",
			       L->symmetry_point ? " symmetry point" : "",
			       L->curvature || L->symmetry_point ? ";" : "", worst);
		ema_table_end_row(t);
	}
	/* the symmetry points: the first derivative is zero there by
	 * symmetry, and the one-sided slopes tell the effect */
	for (size_t i = 0; i < s->R.n; i++) {
		const uq_local *L = &s->loc[i];
		if (!L->done || !L->symmetry_point)
			continue;
		int q = EMA_UQ_Q_FC(3);	/* y_n */
		char bl[32], br[32];
		ema_doc_p(d, "`%s` = %s is a symmetry point of FC: its central derivative is zero by "
			  "symmetry, not for want of an effect; one-sided slopes of FC y_n there: left %s, "
			  "right %s per unit of the parameter.", ema_uq_pkey(s, (int)i), g(L->p0, b),
			  g(L->slope_left[q], bl), g(L->slope_right[q], br));
	}
}

static void doc_global(const uq_study *s, ema_doc *d)
{
	char b[6][32];
	if (s->mor) {
		ema_doc_h2(d, "Morris screening");
		ema_doc_p(d, "%zu trajectories on a %d-level grid (%zu points; every discrete value is a level); mu* and sigma of the elementary "
			  "effects, per unit of the parameter's range.", s->morris_r, s->morris_levels, s->morris_r * (s->k + 1));
		ema_table *t = ema_doc_table(d, 1 + 2 * (int)NKEY, "Morris mu* and sigma of FC");
		ema_table_cell(t, "parameter");
		for (size_t c = 0; c < NKEY; c++) {
			ema_table_cell(t, "mu* FC %s", ema_channel_names[key_ch[c]]);
			ema_table_cell(t, "sigma FC %s", ema_channel_names[key_ch[c]]);
		}
		ema_table_end_row(t);
		for (size_t i = 0; i < s->k; i++) {
			ema_table_cell(t, "`%s`", ema_uq_pkey(s, s->idx[i]));
			for (size_t c = 0; c < NKEY; c++) {
				const ema_morris_index *m = &s->mor[EMA_UQ_Q_FC(key_ch[c]) * s->k + i];
				ema_table_cell(t, "%s", g(m->mu_star, b[0]));
				ema_table_cell(t, "%s", g(m->sigma, b[1]));
			}
			ema_table_end_row(t);
		}
		ema_doc_figure(d, "figures/morris.svg", "Morris mu* against sigma for FC y_n, "
			       "log axes, each point labelled with its parameter's key.");
	}
	if (s->sob) {
		ema_doc_h2(d, "Sobol indices");
		ema_doc_p(d, "Saltelli sampling from one Sobol sequence (GSL), N = %zu base rows, %zu points; "
			  "first order by Saltelli 2010, total by Jansen 1999; 95 %% percentile-bootstrap "
			  "intervals. The rows and their results are in sobol-design.csv.",
			  s->N, s->N * (s->sob_k + 2));
		ema_uq_screening_doc(s, d);
		const int chs[2] = { 3, 7 };
		for (int c = 0; c < 2; c++) {
			int q = EMA_UQ_Q_FC(chs[c]);
			char cap[64];
			snprintf(cap, sizeof cap, "Sobol indices of FC %s", ema_channel_names[chs[c]]);
			ema_table *t = ema_doc_table(d, 3, cap);
			ema_table_cell(t, "parameter (FC %s)", ema_channel_names[chs[c]]);
			ema_table_cell(t, "S_1 [95 %%]");
			ema_table_cell(t, "S_T [95 %%]");
			ema_table_end_row(t);
			for (size_t i = 0; i < s->sob_k; i++) {
				const ema_sobol_index *x = &s->sob[q * s->sob_k + i];
				ema_table_cell(t, "`%s`", ema_uq_pkey(s, s->sob_in[i]));
				ema_table_cell(t, "%s [%s, %s]", g(x->S1, b[0]), g(x->S1_lo, b[1]), g(x->S1_hi, b[2]));
				ema_table_cell(t, "%s [%s, %s]", g(x->ST, b[3]), g(x->ST_lo, b[4]), g(x->ST_hi, b[5]));
				ema_table_end_row(t);
			}
		}
		ema_doc_figure(d, "figures/sobol.svg", "First and total Sobol indices of FC y_n and FC theta_m.");
		for (int ch = 0; ch < EMA_NDOF; ch++) {
			const ema_sobol_sum *m = &s->sob_sum[EMA_UQ_Q_FC(ch)];
			ema_doc_li(d, "FC %s at N = %zu (from %zu, cap %zu): %s (first-order sum %s [%s, %s])",
				   ema_channel_names[ch], s->N, s->sob_N0, s->sob_cap,
				   s->sob_resolved[ch] ? "resolved" : s->sob_why[ch],
				   g(m->S1, b[0]), g(m->lo, b[1]), g(m->hi, b[2]));
		}
	}
	if (s->nmc) {
		ema_doc_h2(d, "Propagation of the input uncertainty");
		ema_doc_p(d, "%zu quasi-Monte-Carlo points over the ranges (%s).", s->nmc,
			  s->mc_Q != s->sob_Q ? "a Sobol sequence over every range, apart from the "
			  "Sobol rows when the screening held some ranges at nominal"
			  : "the Sobol base rows A and B, every range varied");
		ema_table *t = ema_doc_table(d, 6, "Distribution of FC over the assumed parameters");
		const char *hd[6] = { "quantity", "nominal", "mean", "sd (u_input)", "2.5 %", "97.5 %" };
		for (int i = 0; i < 6; i++)
			ema_table_cell(t, "%s", hd[i]);
		ema_table_end_row(t);
		for (int ch = 0; ch < EMA_NDOF; ch++) {
			int q = EMA_UQ_Q_FC(ch);
			ema_table_cell(t, "FC %s", ema_channel_names[ch]);
			ema_table_cell(t, "%s", g(s->q0[q], b[0]));
			ema_table_cell(t, "%s", g(s->mc[q].mean, b[1]));
			ema_table_cell(t, "%s", g(s->mc[q].sd, b[2]));
			ema_table_cell(t, "%s", g(s->mc[q].q025, b[3]));
			ema_table_cell(t, "%s", g(s->mc[q].q975, b[4]));
			ema_table_end_row(t);
		}
		ema_table *p = ema_doc_table(d, 2, "Where the paper's pattern holds (P1 and P2 fall, P3 rises)");
		ema_table_cell(p, "channel");
		ema_table_cell(p, "fraction of the parameter space");
		ema_table_end_row(p);
		for (int ch = 0; ch < EMA_NDOF; ch++) {
			ema_table_cell(p, "%s", ema_channel_names[ch]);
			ema_table_cell(p, "%s", g(s->pattern[ch], b[0]));
			ema_table_end_row(p);
		}
		ema_doc_figure(d, "figures/fc-distribution.svg",
			       "FC over the propagation's points, with the paper's and the rig's values marked.");
	}
}

static void doc_calib(const uq_study *s, ema_doc *d)
{
	char b[4][32];
	ema_doc_h2(d, "Calibration of the assumed parameters");
	ema_doc_p(d, "The continuous parameters most influential on the targets (Morris mu*, else the local "
		  "sensitivities) are fitted inside their ranges by multi-start Nelder-Mead (Sobol starts, "
		  "GSL nmsimplex2 on u = (1 + sin z)/2); residual sum ((FC - D)/max(|D|, 0.1))^2; "
		  "\"reproduced\" is the report's rule (same sign, within %.0f %%).", 100 * UQ_AGREE);
	for (int c = 0; c < 3; c++) {
		const uq_calib *x = &s->cal[c];
		if (!x->done)
			continue;
		ema_doc_h3(d, "Target: %s", x->what);
		char ps[1024];
		size_t m = 0;
		ps[0] = '\0';
		for (size_t i = 0; i < x->np; i++)
			m += (size_t)snprintf(ps + m, sizeof ps - m, "%s`%s` = %s (nominal %s)", i ? ", " : "",
					      ema_uq_pkey(s, x->par[i]), g(x->val[i], b[0]),
					      g(s->R.r[x->par[i]].nominal, b[1]));
		ema_doc_p(d, "Best point: %s; residual %s after %zu evaluations%s.", ps, g(x->f, b[0]),
			  x->evals, x->converged ? "" : " (the simplex had not converged)");
		ema_table *t = ema_doc_table(d, 4, x->what);
		ema_table_cell(t, "quantity");
		ema_table_cell(t, "published");
		ema_table_cell(t, "model at the best point (nominal)");
		ema_table_cell(t, "reproduced");
		ema_table_end_row(t);
		int all = 1;
		for (size_t k = 0; k < x->nt; k++) {
			ema_table_cell(t, "%s", ema_uq_qname(x->tq[k]));
			ema_table_cell(t, "%s", g(x->D[k], b[0]));
			ema_table_cell(t, "%s (%s)", g(x->q[x->tq[k]], b[1]), g(s->q0[x->tq[k]], b[2]));
			ema_table_cell(t, "%s", x->reproduced[k] ? "yes" : "no");
			ema_table_end_row(t);
			all &= x->reproduced[k];
		}
		ema_doc_p(d, "%s", all ? "Every target is reproduced at this point within the ranges."
				       : "No point found within the ranges reproduces every target; the "
					 "targets marked no are not reproduced at the best point.");
	}
	ema_doc_figure(d, "figures/calibration.svg", "The calibrated FC beside the published and the nominal ones.");
}

int ema_uq_write(uq_study *s)
{
	const ema_uq_opts *o = s->o;
	char path[4200], fig[4200], date[64], mach[512];
	int rc;
	ema_runinfo prov;
	{
		ema_runinfo_get(&prov, o->command);
		snprintf(date, sizeof date, "%s", prov.date);
		snprintf(mach, sizeof mach, "%s", prov.machine);
		snprintf(s->revision, sizeof s->revision, "%s", prov.revision);
	}
	if ((rc = ema_mkdir_p(o->out_dir)) ||
	    (rc = ema_path_join(fig, sizeof fig, o->out_dir, "figures")) || (rc = ema_mkdir_p(fig)))
		return rc;
	if ((rc = ema_path_join(path, sizeof path, o->out_dir, "uq.json")) ||
	    (rc = ema_uq_write_json(s, path, date, mach)))
		return rc;
	if (s->sob_Q && ((rc = ema_path_join(path, sizeof path, o->out_dir, "sobol-design.csv")) ||
			 (rc = ema_uq_write_design(s, path))))
		return rc;
	/* figures: a missing gnuplot leaves .dat and .gp, which is reported */
	int frc = 0;
	if (s->has_local && !frc)
		frc = fig_tornado(s, fig);
	if (s->mor && !frc)
		frc = fig_morris(s, fig);
	if (s->sob && !frc)
		frc = fig_sobol(s, fig);
	if (s->nmc && !frc)
		frc = fig_dist(s, fig);
	if (!frc)
		frc = s->gcal.done ? ema_uq_gcal_figure(s, &s->gcal, fig) : fig_calib(s, fig);
	if (s->scan.done && !frc)
		frc = ema_uq_scan_figures(s, fig);
	if (frc)
		return frc;

	ema_doc *d = ema_doc_new("emaref: uncertainty, sensitivity and V&V 20 validation");
	char b[32];
	ema_doc_p(d, "Command: `%s`. Revision %s. Date %s on %s, %d MPI rank%s. %zu model evaluations (each the normal "
		  "and the faulty case to its detected periodic steady state, %s at rtol %g), %s s of "
		  "integration per point, %.1f s in all%s.",
		  o->command ? o->command : "emaref uq", prov.revision, date, mach, ema_exec_size(),
		  ema_exec_size() == 1 ? "" : "s", s->evals, s->base.method, s->base.rtol,
		  g(s->evals ? s->eval_s / s->evals : NAN, b), s->wall_s,
		  s->failed ? "" : ", none failed");
	if (o->quick)
		ema_doc_p(d, "This is `uq --quick`: a small version of every part for CI. It is not the "
			  "study of record.");
	if (s->failed)
		ema_doc_p(d, "%zu points failed and are left out; the first: %s", s->failed, s->fail_msg[0]);
	doc_verdict(s, d);
	doc_vv20(s, d);
	doc_numerics(s, d);
	if (s->has_local)
		ema_doc_figure(d, "figures/tornado.svg", "Normalised local sensitivities of FC y_n and FC theta_m.");
	if (s->scan.done)
		ema_uq_scan_doc(s, d);
	ema_uq_identities_doc(s, d);
	doc_ranges(s, d);
	if (s->has_local)
		doc_local(s, d);
	doc_global(s, d);
	if (s->has_ident)
		ema_uq_ident_doc(s, d);
	if (s->cal[0].done || s->cal[1].done || s->cal[2].done)
		doc_calib(s, d);
	if (s->gcal.done)
		ema_uq_gcal_doc(s, &s->gcal, d);
	if (s->nhyp)
		ema_uq_hypotheses_doc(s, d);
	rc = ema_doc_failed(d) ? EMA_ERROR(EMA_ENOMEM, "uncertainty report") : 0;
	if (!rc && !(rc = ema_path_join(path, sizeof path, o->out_dir, "uq.md")))
		rc = ema_doc_write_md(d, path);
	if (!rc && !(rc = ema_path_join(path, sizeof path, o->out_dir, "uq.html")))
		rc = ema_doc_write_html(d, path);
	ema_doc_free(d);
	return rc;
}
