/* ema_hyp.h - the model-form hypotheses of the uncertainty study (private
 * to validation/uq/).
 *
 * Where the paper's text admits distinct readings, each reading is a named
 * discrete choice, and the spall scan and the global calibration are run
 * within each one (not in a narrow box around one of them):
 *   errata profile   `paper` (the equations as printed, MODEL_SPEC §12) or
 *                    `consistent`;
 *   spall depth      Eq. (30) as printed (no cap) or capped at δ_p (the
 *                    shallow cut, where a ball no longer unloads fully);
 *   simulated spall  its location is not stated: every hypothesis scans the
 *                    whole valid arc, and the calibration searches it;
 *   rig's cut        "in the y direction" is +y (φ_f = 0) and −y (φ_f = π)
 *                    alike: per hypothesis, FC over a ±15° window about each
 *                    (from the scan's points), beside the whole arc's range.
 * An alternative hypothesis is scanned at twice the base step, refined to
 * 1 deg, on three theta_pr slices, and calibrated from 2 starts of at most
 * 60 iterations (the study of record's cost; --quick alike for all).
 * The primary hypothesis is the study's configuration as given (by default
 * the `paper` profile without a depth cap: the paper's printed equations),
 * its scan and calibration being the study's `spall_scan` and
 * `calibration`.
 */
#ifndef EMA_HYP_H
#define EMA_HYP_H

#include "ema_scan.h"
#include "ema_uq_gcal.h"

#define UQ_HYP_MAX 4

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
} uq_hyp;

#endif
