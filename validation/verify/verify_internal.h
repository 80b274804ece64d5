/* verify_internal.h - what the sections of the verification report
 * (ema_verify.h) share: the run context, the checks, the JSON and figure
 * helpers, the case runner and the published-quantity set.  Private to
 * validation/verify/.
 *
 * Files, one per section:
 *   ema_verify.c         ema_verify_run: the sections in order, the checks
 *                        list, the three outputs (JSON, Markdown, HTML)
 *   verify_util.c        checks, JSON numbers, fits, medians, figures, runs
 *   verify_order.c       1. order of accuracy (toy problem, MPFR fixed
 *                        stepper, event-free window, rk45-fixed)
 *   verify_rk8pd.c       GSL rk8pd on the model (the third-party line)
 *   verify_tolerance.c   2, 3. tolerance proportionality, work-precision
 *   verify_quantities.c  the published quantities of a run, GCI, the MPFR
 *                        harmonics
 *   verify_published.c   4, 5, 7. solution verification, the paper's
 *                        setup, the summary
 *   verify_agreement.c   6. coverage of u_num and the agreement matrix
 *
 * Ownership: nothing is returned that the caller must free, except the
 * ema_case filled by ema_vf_run_case (ema_case_free).
 */
#ifndef EMA_VERIFY_INTERNAL_H
#define EMA_VERIFY_INTERNAL_H

#include "ema_verify.h"

#include "ema_doc.h"
#include "ema_json.h"
#include "ema_model.h"
#include "ema_run.h"

#include <jansson.h>
#include <stddef.h>

#define MAXLEV 8
#define ORDER_TOL 0.3		/* |observed - formal| asserted (STYLE.md) */
#define PROP_SLACK 1.5		/* proportionality: e(rtol/10^k) <= 1.5 e(rtol) */
#define MP_COLUMN 3		/* GBS column: order 2k = 6 */
#define MP_BITS 113
/* errors below this (scaled units, about 450 DBL_EPSILON) are at the
 * rounding floor of the double results and are left out of the slope */
#define EFLOOR 1e-13
/* agreement matrix: the double rounding floor of a harmonic, in units of
 * DBL_EPSILON times the channel's RMS3 */
#define AGREE_FLOOR 64.0

typedef struct vctx {
	const ema_verify_opts *o;
	ema_verify_summary *s;
	json_t *j, *checks;
	ema_doc *doc;
	char figdir[4096];
	ema_params p;
	ema_derived d;
} vctx;

/* ---- verify_util.c ---- */
double ema_vf_now(void);
void ema_vf_say(vctx *v, const char *what);
/* One asserted check: counted in v->s, listed in v->checks. */
void ema_vf_check(vctx *v, const char *name, int pass, const char *fmt, ...)
	__attribute__((format(printf, 4, 5)));
/* NaN/inf -> null: the one NaN-safe JSON number (common/ema_json.c) under
 * the short name the long json_pack calls of verify use */
#define ema_vf_jnum(x) ema_json_finite(x)
json_t *ema_vf_jarr(const double *x, int n);
/* least-squares slope of log10 y against log10 x over the points with
 * x > 0 and y > EFLOOR; NaN with fewer than two */
double ema_vf_slope(const double *x, const double *y, int n);
/* the median of x[0..n-1] (x is reordered) */
double ema_vf_median(double *x, int n);
void ema_vf_plot_loglog(vctx *v, const char *name, const char *title, const char *xl,
			const char *yl, int nser, const char *const *labels,
			const double *x, const double *y, const int *n, int stride);
/* ema_case_run of p0 with method, rtol, fault (0 none, 1 spall), t_end,
 * max_periods, whether the samples are kept and the rhs jitter (ulps and
 * seed, ema_jitter.h; 0: plain run); the exact harmonics on */
int ema_vf_run_case(const ema_params *p0, const char *method, double rtol, int fault,
		    double t_end, int max_periods, int samples, double jitter, unsigned long seed,
		    ema_case *c);

/* ---- sections ---- */
int ema_vf_section_order(vctx *v, json_t *out);
int ema_vf_section_tolerance(vctx *v, json_t *out, json_t *jwp);
int ema_vf_section_published(vctx *v, json_t *jsv, json_t *jpaper, json_t *jagree, json_t *jcov,
			     json_t *jsum);

/* ---- verify_rk8pd.c ---- */
int ema_vf_run_rk8pd(const ema_params *p, double t_end, const char *csv, unsigned long *nrhs,
		     double *wall);

/* ---- verify_quantities.c: the published quantities ---- */
#define NQ_H (2 * EMA_NDOF * EMA_NHARM)	/* normal and faulty harmonics */
#define NQ_ALL (NQ_H + EMA_NDOF)	/* + FC */

typedef struct qset {
	double exact[NQ_ALL], fft[NQ_ALL];
	double rms3[NQ_ALL];		/* scale for the agreement rule */
} qset;

void ema_vf_qname(int q, char *buf, size_t n);
int ema_vf_quantities(vctx *v, const char *method, double rtol, double t_end, int K, qset *Q,
		      double *work);
/* the same with the rhs jitter of ema_jitter.h (ulps, seed) */
int ema_vf_quantities_jit(vctx *v, const char *method, double rtol, double t_end, int K,
			  double ulps, unsigned long seed, qset *Q, double *work);
/* The measured rounding floor of the quantities Q0 of (method, rtol,
 * t_end, K): EMA_JITTER_RUNS reruns with the right-hand side's state
 * jittered by EMA_JITTER_ULPS ulps (seeds 1, 2, ...), per quantity
 * ema_jitter_floor() of the reruns against Q0: R for the exact harmonics
 * and FC, Rf for the FFT peaks. */
int ema_vf_floor(vctx *v, const char *method, double rtol, double t_end, int K, const qset *Q0,
		 double *R, double *Rf);
/* How u_num was formed (ema_vf_gci()). */
enum { GCI_OBSERVED, GCI_FAST, GCI_SLOW, GCI_OSC };
extern const char *const ema_vf_gci_how[];
void ema_vf_gci(const double *f, int n, double r, double *p, double *fext, double *u, int *how);
int ema_vf_mp_harmonics(vctx *v, qset *Q, double *u, double *ts, int *K);

/* ---- verify_agreement.c ---- */
int ema_vf_section_agreement(vctx *v, const qset *MP, const double *ump, int have_mp, double mp_ts,
			     int mp_K, json_t *jagree, json_t *jcov);

#endif
