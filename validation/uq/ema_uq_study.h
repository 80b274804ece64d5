/* ema_uq_study.h - the uncertainty study's state, shared by its
 * computation (ema_uq.c) and its writers (ema_uq_out.c); private to
 * validation/uq/. */
#ifndef EMA_UQ_STUDY_H
#define EMA_UQ_STUDY_H

#include "ema_expdata.h"
#include "ema_gsa.h"
#include "ema_ident.h"
#include "ema_ranges.h"
#include "ema_scan.h"
#include "ema_uq_gcal.h"
#include "ema_hyp.h"
#include "ema_uq_journal.h"
#include "ema_uq.h"
#include "ema_uq_model.h"

#include <jansson.h>

#define UQ_NQ EMA_UQ_NQ
#define UQ_MAX_ROWS 128	/* rows of every hypothesis */
#define UQ_CALIB_MAX 8

/* the calibration's agreement rule (same sign, within 10 % of the
 * target): only the calibration's own "reproduced" flags use it; every
 * verdict is the V&V 20 rule of ema_vv20.h */
#define UQ_AGREE 0.10

enum vv_kind { VV_FB, VV_FC, VV_RATE };

/* the processed records (processing.json): the paper's simulation and the
 * rig's, each with the two windows */
enum { UQ_REC_PAPER, UQ_REC_RIG, UQ_NREC };
enum { UQ_WIN_PRIMARY, UQ_WIN_ALT, UQ_NWIN };

typedef struct uq_record {
	int done;
	char why[300];			/* when not done */
	double t_start, t_end;		/* the record, s */
	double speed_rpm;
	int window[UQ_NWIN];		/* ema_spec_window */
	const char *wname[UQ_NWIN];	/* "rect", "hann" */
	double delta;
	/* the FFT quantity vector (f_b: the bin of the f_b channel's normal
	 * P1 peak) per window, and |Q(rtol) - Q(rtol/100)| of the records */
	double q[UQ_NWIN][UQ_NQ], u[UQ_NWIN][UQ_NQ];
	double rtol, rtol_fine;
} uq_record;

typedef struct vv_row {
	char quantity[48];	/* "FC y_n", "rate y_s 2f_b", "f_b" */
	const char *source;	/* "paper (simulated)", "rig (Table 2, ...)" */
	const char *datum;	/* key of data-uncertainty.json */
	/* the model-form hypothesis the row was computed under, and whether
	 * it is the primary one (the first screens show only those); the
	 * study computes the configuration given as primary, further
	 * hypotheses add rows of their own */
	const char *hypothesis;
	int primary;
	enum vv_kind kind;
	int ch, h;		/* channel, harmonic (0-based) */
	int rig;		/* S at the rig's speed */
	int reading;		/* Table 2 reading of a rig FC row, else -1 */
	double S, D, E, u_num, u_input, u_D, u_val, ratio;
	double S_exact, u_num_exact;
	double S_alt, u_num_alt;	/* the alternative window */
	double lo, hi;		/* the row's exact value over every evaluated point */
	double skew, exkurt, h95;
	int far_from_normal;
	int calib;		/* calibration set that targeted it, or -1 */
	int processed;		/* S from the record's processing (else S = S_exact) */
	char processing[160];
	char u_D_model[600];	/* the terms, in words */
	const char *verdict, *why;
	const char *verdict_exact, *verdict_alt;
	char cause[900];
} vv_row;

/* the study's own numerical uncertainty (issue 24 item 4) */
typedef struct uq_numerics {
	int done;
	size_t npoints;			/* rerun: nominal, rig nominal, spread */
	double rtol, steady_tol;	/* the settings the study used */
	double rtol_fine, steady_tol_fine;
	int tightened;			/* times the settings were divided by 10 */
	double u[UQ_NQ];		/* max |Q - Q_fine| over the points */
	size_t nfailed;
	/* the nominal against the verification report */
	int verif;
	size_t nverif;
	double verif_worst;		/* max |S_exact - V| / combined u_num */
	char verif_worst_q[48];
	double verif_diff, verif_u;	/* at the worst quantity */
	int verif_ok;
} uq_numerics;

typedef struct uq_local {
	int done;
	char why[160];		/* when not done */
	double p0, s, h;	/* nominal, scale, step */
	double d1[UQ_NQ], d2[UQ_NQ];	/* dQ/dp at h and 2h */
	double e[UQ_NQ], e2[UQ_NQ];	/* normalised first, second order */
	double agree[UQ_NQ];	/* |d1 - d2| / max |d| */
	double derr[UQ_NQ];	/* the error estimate of d1 (noise and truncation) */
	int curvature;		/* flagged */
	/* one-sided slopes (Q(p0 + h) - Q(p0))/h and (Q(p0) - Q(p0 - h))/h,
	 * and whether p0 is a symmetry point of an FC: the one-sided slopes
	 * above noise, of opposite signs, the central one under a tenth of
	 * them (the first derivative zero by symmetry, not for want of an
	 * effect) */
	double slope_right[UQ_NQ], slope_left[UQ_NQ];
	int symmetric[UQ_NQ], symmetry_point;
} uq_local;

typedef struct uq_calib {
	const char *name;	/* "paper", "rig", "rig-alt" */
	const char *what;
	size_t nt;
	int tq[4];		/* target quantities */
	double D[4];
	size_t np;
	int par[UQ_CALIB_MAX];	/* range indices */
	double u[UQ_CALIB_MAX], val[UQ_CALIB_MAX];
	double q[UQ_NQ];	/* quantities at the best point */
	double f;		/* residual: sum ((FC - D)/max(|D|, 0.1))^2 */
	size_t evals;
	int converged;
	int reproduced[4];	/* by the agreement rule */
	int done;
} uq_calib;

/* identifiability over the region (ema_uq_ident.c): the primary
 * hypothesis' published rows (scale sqrt(u_D^2 + u_num^2)) against the
 * continuous ranges, by forward differences at M points */
#define UQ_IDENT_DELTA_MIN 1.0	/* delta against the data's uncertainty */
typedef struct uq_ident {
	size_t M;			/* points of the region */
	double du;			/* the step, a fraction of each range */
	size_t ncols, nrows;
	int cols[EMA_RANGES_MAX];	/* range indices */
	int rowi[UQ_MAX_ROWS];		/* indices into the study's rows */
	/* per column: 1 where Sobol (S_T >= UQ_IDENT_ST_MIN on a published
	 * FC) or the Morris screening say it acts on a published FC, 0 where
	 * they say it does not, -1 where neither ran */
	int influential[EMA_RANGES_MAX];
	int identifiable[EMA_RANGES_MAX];	/* the verdict per column */
	double rig_speed_ratio;		/* the rig's rows at the paper's speed */
	ema_ident_global g;
} uq_ident;
#define UQ_IDENT_ST_MIN 0.01

typedef struct uq_study {
	const ema_uq_opts *o;
	ema_params base;
	ema_ranges R;
	int idx[EMA_RANGES_MAX];	/* paper-scope ranges, the global inputs */
	size_t k;
	ema_expdata *ed;
	double q0[UQ_NQ], q0_rig[UQ_NQ];
	double rig_speed, rig_fb, speed0;
	double drig[UQ_NQ];		/* dQ/d(speed) at the rig's speed */
	int rig_range;			/* the rig speed's range, or -1 */
	double u_num[UQ_NQ];
	char u_num_source[300];
	double u_num_verif[UQ_NQ];	/* the verification summary's (NaN: none) */
	double v_value[UQ_NQ];		/* its converged values (NaN: none) */
	double v_fft_u[UQ_NQ];		/* its FFT u_num (NaN: none) */
	uq_numerics num;
	uq_record rec[UQ_NREC];
	json_t *proc, *dunc;		/* processing.json, data-uncertainty.json */
	double rig_speed_u;		/* the speed calibration's standard uncertainty */
	double rig_fb_u;
	int rig_fb_on_bin;
	char hypothesis[160], hypothesis_reason[400];
	char revision[128];		/* of the source (ema_runinfo.h) */
	uq_local loc[EMA_RANGES_MAX];	/* by range index */
	int has_local;
	ema_morris_index *mor;		/* [q * k + i] */
	size_t morris_r;
	int morris_levels;		/* every discrete value reached */
	ema_sobol_index *sob;		/* [q * k + i] */
	double *sob_var;
	size_t N;
	ema_sobol_sum sob_sum[UQ_NQ];	/* first-order sums */
	int sob_resolved[EMA_NDOF];	/* FC of each channel meets the rule */
	char sob_why[EMA_NDOF][160];
	double *sob_U, *sob_Q;		/* the Sobol rows: units and quantities */
	/* the Sobol inputs: the ranges Morris retains (all of them without
	 * Morris), the others held at nominal (ema_uq_sobol.c) */
	size_t sob_k;
	int sob_in[EMA_RANGES_MAX];	/* range indices */
	size_t sob_N0, sob_cap;		/* start and cap of N */
	int sob_capped;			/* stopped at the cap, unresolved */
	int screened;			/* the Morris screening was applied */
	double scr_frac;		/* its fraction */
	int scr_keep[EMA_RANGES_MAX];	/* by position in idx */
	double scr_ratio[EMA_RANGES_MAX];
	double *mc_Q;			/* propagation rows */
	size_t nmc;
	ema_moments mc[UQ_NQ];
	double pattern[EMA_NDOF];	/* fraction where P1, P2 fall, P3 rises */
	int has_ident;
	uq_ident gid;			/* global identifiability (ema_uq_ident.c) */
	uq_calib cal[3];
	double qmin[UQ_NQ], qmax[UQ_NQ];
	vv_row rows[UQ_MAX_ROWS];
	size_t nrows;
	size_t evals, failed;
	char fail_msg[3][512];
	double wall_s, eval_s;
	unsigned long rhs;
	ema_sweep_settings set;	/* every point: both cases to their steady state */
	/* the structural identities over every evaluated point (ema_scan.c):
	 * the largest |FC y_s - FC y_n| and spread of FC z_s, z_n, theta_s,
	 * theta_m, absolute and relative to the value */
	double ident_y, ident_y_rel, ident_z, ident_z_rel;
	size_t ident_n;
	uq_scan scan;
	uq_gcal gcal;		/* the global calibration (ema_uq_gcal.c) */
	uq_hyp hyp[UQ_HYP_MAX];	/* the model-form hypotheses (ema_hyp.c) */
	size_t nhyp;
	uq_journal journal;	/* every evaluated point (--resume) */
	int alt_hyp;		/* running an alternative hypothesis: the coarser
				 * scan and calibration settings (ema_hyp.h) */
} uq_study;

/* ema_uq.c: messages (rank 0, unless quiet); one point and a batch of
 * points (parameter sets P or unit rows U of the global inputs) through
 * the sweep engine, the results shared by every rank */
void ema_uq_say(const uq_study *s, const char *fmt, ...)
	__attribute__((format(printf, 2, 3)));
int ema_uq_eval_point(uq_study *s, const ema_params *p, double *q);
/* The fraction of the n quantity rows Q (UQ_NQ each) where channel ch
 * shows the paper's pattern (P1 and P2 fall, P3 rises from normal to
 * faulty), over the rows where all six are finite; NaN when none is. */
double ema_uq_pattern_fraction(const double *Q, size_t n, int ch);
int ema_uq_eval_batch(uq_study *s, const char *what, const ema_params *P,
		      const double *U, size_t n, double *Q, int *status);
/* n unit rows U of nidx columns, the ranges idx[0..nidx) (the others at
 * the base point) */
int ema_uq_eval_units(uq_study *s, const char *what, const int *idx, size_t nidx,
		      const double *U, size_t n, double *Q);

/* ema_uq_sobol.c: the channels whose FC is published (the paper's
 * simulated FC, Table 2's channels), the Morris screening and the Sobol
 * indices on the retained ranges at the growing N; the screening's JSON
 * and report section are in ema_uq_out_gsa.h */
void ema_uq_published_fc(const uq_study *s, int pub[EMA_NDOF]);
int ema_uq_sobol(uq_study *s);
/* ema_uq_ident.c: identifiability over the region (uq_ident) */
int ema_uq_ident(uq_study *s);
void ema_uq_ident_free(uq_ident *g);

/* ema_uq_calib.c: the calibration targets, one calibration */
void ema_uq_calib_targets(uq_study *s);
int ema_uq_calibrate(uq_study *s, uq_calib *c);
/* ema_uq_vv20.c: the V&V 20 rows (build and decide) */
void ema_uq_vv20(uq_study *s);

/* the row's value from a quantity vector */
double ema_uq_row_value(const vv_row *r, const double *q);

/* ema_uq_vv20.c: the data files (processing.json, data-uncertainty.json),
 * the processed records, the V&V 20 rows */
int ema_uq_data_load(uq_study *s);
int ema_uq_records(uq_study *s);

/* ema_uq_numerics.c: the verification summary's u_num and values; the
 * study's own u_num at its settings (tightening them when it is too
 * large), and the nominal against the verification report (EMA_ETOL when
 * they disagree beyond the combined u_num) */
int ema_uq_read_verification(uq_study *s, const char *path);
int ema_uq_numerics(uq_study *s);
int ema_uq_numerics_check(uq_study *s);

int ema_uq_write(uq_study *s);

/* ema_scan.c: the global scan of the spall's position (ema_scan.h); the
 * identities of one quantity vector added to the study's maxima */
int ema_uq_scan(uq_study *s, uq_scan *sc);
void ema_uq_identity_add(uq_study *s, const double *q);

/* ema_uq_json.c: a range's key; uq.json; the Sobol rows as CSV (the date,
 * machine and revision are ema_runinfo.h's) */
const char *ema_uq_pkey(const uq_study *s, int ri);
/* ema_uq_calib.c: w[0..n) sorted descending with cand carried along */
void ema_uq_sort_desc(double *w, int *cand, size_t n);
/* ema_uq_vv20.c: one unit of the last printed digit of a value ("0.9949":
 * 1e-4; NULL: 0) */
double ema_uq_last_unit(const char *printed);
int ema_uq_write_json(const uq_study *s, const char *path, const char *date,
		      const char *mach);
int ema_uq_write_design(const uq_study *s, const char *path);

#endif
