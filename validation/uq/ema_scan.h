/* ema_scan.h - the spall's position as one coordinate, and the global scan
 * of the uncertainty study over it (private to validation/uq/).
 *
 * Position: φ_f and k_f together are one point of the loaded arc, the arc
 * coordinate of the spall centre s_f = ((φ_f − φ_en) mod 2π) + 2π k_f
 * (MODEL_SPEC §6, φ_en = −θ_pr), valid over [Δ_f/2, Φ − Δ_f/2].  A scan or a
 * sample over that interval produces only valid (φ_f, k_f) pairs: the
 * inverse map is k_f = floor(s_f / 2π) and φ_f = (s_f − 2π k_f) − θ_pr,
 * taken into (−π, π].
 *
 * The scan: s_f over its whole range at a base step, × θ_pr over its range
 * (one slice per value, the other parameters at the study's base), every
 * point the faulty case to its steady state through the sweep engine; the
 * normal case does not depend on the spall and is computed once per slice
 * (its distinct normal configuration).  The features of a point are the
 * sign of every channel's FC and whether the paper's sign pattern holds in
 * the channel (P1 and P2 fall, P3 rises, faulty against normal); every
 * change between base neighbours is located by bisection (ema_refine.h) to
 * the refinement step in φ_f (= s_f at fixed θ_pr).  Results: every point,
 * the regions where the pattern holds (per channel, slice and crossing, in
 * φ_f), and per channel the smallest and the largest FC found with where.
 */
#ifndef EMA_SCAN_H
#define EMA_SCAN_H

#include "ema_params.h"
#include "ema_refine.h"

#include <stddef.h>

/* The valid range of s_f for p's geometry and spall width: lo = Δ_f/2,
 * hi = Φ − Δ_f/2.  0 or the derivation's error. */
int ema_spall_arc_range(const ema_params *p, double *lo, double *hi);

/* φ_f in (−π, π] and k_f of arc coordinate s_f at p->theta_pr. */
void ema_spall_from_arc(double s_f, double theta_pr, double *phi_f, int *k_f);

/* Set spall.angle and spall.crossing of p to put the spall centre at s_f
 * (checked like --set, then derived: the derived s_f equals s_f to
 * rounding).  origin names the point in messages. */
int ema_spall_set_arc(ema_params *p, double s_f, const char *origin);

#define UQ_SCAN_NCH 8			/* channels */
#define UQ_SCAN_NFEAT (2 * UQ_SCAN_NCH)	/* FC sign, pattern; per channel */
#define UQ_SCAN_MAXSLICE 16

typedef struct uq_scan_point {
	size_t slice;
	double s_f, phi_f;
	int k_f;
	double fc[UQ_SCAN_NCH];
	int pattern[UQ_SCAN_NCH];	/* 1, 0, or -1 when not evaluated */
	int status;
} uq_scan_point;

typedef struct uq_scan_region {
	int ch;
	size_t slice;
	int k_f;
	double phi_lo, phi_hi;		/* φ_f, rad */
	double s_lo, s_hi;
} uq_scan_region;

typedef struct uq_scan_extreme {
	double min, max;
	size_t at_min, at_max;		/* point indices */
} uq_scan_extreme;

typedef struct uq_scan {
	int done;
	double base_step, refine_step;	/* rad of s_f (= of φ_f) */
	double s_lo, s_hi;
	size_t nslice;
	double theta[UQ_SCAN_MAXSLICE];	/* θ_pr of each slice */
	double normal[UQ_SCAN_MAXSLICE][UQ_SCAN_NCH][3];	/* P1..P3 */
	uq_scan_point *pt;
	size_t npt, cap;
	size_t base_points, added, rounds, failed;
	double finest;
	int complete;
	uq_scan_region *reg;
	size_t nreg;
	uq_scan_extreme ext[UQ_SCAN_NCH];
	double wall_s;
} uq_scan;

void uq_scan_free(uq_scan *sc);

#endif
