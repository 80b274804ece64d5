/* ema_hyp.h - the model-form hypotheses of the uncertainty study (private
 * to validation/uq/).
 *
 * Where the paper's text admits distinct readings, each reading is a named
 * discrete choice, and the spall scan, the propagation and the global
 * calibration are run within each one (not in a narrow box around one of
 * them):
 *   errata profile   `paper` (the equations as printed, MODEL_SPEC §12) or
 *                    `consistent`;
 *   spall depth      Eq. (30) as printed (no cap) or capped at δ_p (the
 *                    shallow cut, where a ball no longer unloads fully);
 *   spall location   (with the ranges' spall.position, ema_pos.h) at +y:
 *                    φ_f within ±15° of 0 on every valid crossing; at −y:
 *                    the same about π; or anywhere on the loaded arc.  The
 *                    rig's cut "in the y direction" is +y and −y alike, and
 *                    the simulated spall's place is not stated.
 * Primary: the paper profile, no depth cap, the spall at +y.  The profile
 * and the depth as printed add nothing to the text; +y is MODEL_SPEC §6's
 * default position (φ_f = 0) and the reading of the rig's cut that matches
 * it, the one the paper's figures of the y channel are drawn for.  The
 * alternatives change one choice each: anywhere, −y, the consistent
 * profile, the capped depth.
 * Each hypothesis has: its scan (the location alternatives share the
 * primary's, a map of the whole arc; the profile and depth alternatives
 * scan at twice the base step, refined to 1 deg, on three theta_pr
 * slices); the global calibration of its position set (an alternative
 * from 2 starts of at most 60 iterations); and a QMC propagation over
 * every assumed range, the position sampled in its set (the primary's is
 * the study's `propagation`; an alternative's has half its points, at
 * least 16, on one common design), with the V&V 20 verdict (ema_vv20.h)
 * of every published FC under it: S the propagated mean of the exact FC
 * (for the rig's rows shifted by the nominal point's change from 180 rpm
 * to the rig's speed), u_input its standard deviation (with the speed
 * calibration's for the rig), u_num and u_D those of the study's row.
 */
#ifndef EMA_HYP_H
#define EMA_HYP_H

#include "ema_gsa.h"
#include "ema_pos.h"
#include "ema_scan.h"
#include "ema_uq_gcal.h"

#define UQ_HYP_MAX 6
#define UQ_HYP_ROWS 32		/* published FC rows */

/* one published FC under a hypothesis */
typedef struct uq_hyp_vv {
	int row;		/* the study's V&V 20 row */
	double S, u_input, u_val, E, h95;
	int far_from_normal;
	const char *verdict;
} uq_hyp_vv;

typedef struct uq_window {
	double min, max;	/* FC over the window's scan points */
	size_t n;
} uq_window;

typedef struct uq_hyp {
	char name[64];
	char choice[200];	/* the settings it applies */
	int primary;
	char reason[300];
	int done;
	double q0_fc[UQ_SCAN_NCH];	/* FC at the base point within it */
	uq_scan scan;		/* owned unless primary (then the study's) */
	uq_gcal gcal;
	uq_window win[2][UQ_SCAN_NCH];	/* +y, -y windows */
	double pattern_fraction[UQ_SCAN_NCH];	/* of the scan's points */
	int has_pos;
	enum ema_pos_set pos;	/* its location (with spall.position) */
	int own_scan;		/* scan owned (else the study's) */
	/* the propagation within it */
	size_t nprop;		/* points (0: not run) */
	const char *prop_design;
	double *prop_fc;	/* nprop x UQ_SCAN_NCH FC, owned */
	ema_moments mom[UQ_SCAN_NCH];
	double prop_pattern[UQ_SCAN_NCH];	/* fraction where the pattern holds */
	uq_hyp_vv vv[UQ_HYP_ROWS];
	size_t nvv, count[3];	/* inconsistent, not discriminating, consistent */
} uq_hyp;

#endif
