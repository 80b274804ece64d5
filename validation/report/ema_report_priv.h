/* ema_report_priv.h - what the files of the paper-case report share
 * (validation/report/: ema_report.c the runs and the assembly,
 * ema_report_summary.c the table at the top, ema_report_sections.c and
 * ema_report_findings.c the detailed sections, ema_report_figs.c the
 * figures).  Not installed; not part of the library's interface. */
#ifndef EMA_REPORT_PRIV_H
#define EMA_REPORT_PRIV_H

#include "ema_report.h"
#include "ema_doc.h"
#include "ema_expdata.h"
#include "ema_results.h"
#include "ema_spec.h"

#include <jansson.h>
#include <stddef.h>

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
#define EMA_AGREE_RTOL_RADAU5 4.641588833612779e-09	/* issue 10: 0.1 (1e-11)^(2/3), the tolerance radau5 was validated at (tests/test_agreement.c) */
/* tolerance refinement factor of the u_num runs */
#define EMA_UNUM_REFINE 100.0
/* spectra figures: buckets of the decimated plot (ema_report_figs.c), the
 * same as text for titles and captions */
#define EMA_FIG_BUCKETS 200
#define EMA_FIG_BUCKETS_TEXT "200"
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

/* text helpers (ema_report_sections.c); buf: 32 bytes */
const char *ema_report_unit(int ch);
const char *ema_report_num(double v, char *buf);
const char *ema_report_pct(double model, double ref, char *buf);
/* a bullet in the document and a string in results.json "findings" */
void ema_report_finding(report *r, ema_doc *doc, const char *fmt, ...)
	__attribute__((format(printf, 3, 4)));

/* sections, in the order of the document */
int ema_report_section_summary(report *r, ema_doc *doc, json_t *res);
void ema_report_section_findings(report *r, ema_doc *doc);
void ema_report_section_setup(report *r, ema_doc *doc);
void ema_report_section_fb(report *r, ema_doc *doc, json_t *res);
void ema_report_section_harmonics(report *r, ema_doc *doc, json_t *res);
void ema_report_section_fc(report *r, ema_doc *doc, json_t *res);
void ema_report_section_errata(report *r, ema_doc *doc, json_t *res);
void ema_report_section_agreement(report *r, ema_doc *doc, json_t *res);
void ema_report_section_validation(report *r, ema_doc *doc, json_t *res);

/* figures into dir; a missing gnuplot is noted in r->fig_error, not failed */
int ema_report_fig_spectra(report *r, const char *dir);
int ema_report_fig_time(report *r, const char *dir);
int ema_report_fig_fc(report *r, const char *dir);

#endif
