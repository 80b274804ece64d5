/* ema_uq_gcal.h - the global calibration of the uncertainty study
 * (private to validation/uq/).
 *
 * Fitted: the spall's position (so the crossing spall.crossing and the
 * angle spall.angle together): with the ranges' spall.position its unit
 * coordinate over the location hypothesis's set of s_f (ema_pos.h; scan
 * points outside the set start nothing), else s_f over its whole valid
 * range; the return
 * tube's angle θ_pr over its range, and the continuous paper-scope ranges
 * most influential on the targets (Morris mu*, else the local slopes).
 * Targets grouped by structural identity under the exact harmonics
 * (ema_uq_out_scan.h's reason): per source (the paper's simulated values,
 * the rig's Table 2 under each reading) the FC of one direction (y: y_s and
 * y_n; z: z_s, z_n, theta_s, theta_m; x: x_s, x_n) is one target, with
 * every published value of that direction as its data.  Objective of a
 * group: sum over its data of ((S - D) / max(|D|, 0.1))^2.
 * Method: the scan's best points (distinct positions) start a bounded
 * Nelder-Mead (ema_calib_minimise_from: u = (1 + sin z)/2); converged when
 * the simplex size in z falls below the tolerance.  Per datum, reachable
 * when |S - D| <= 2 sqrt(u_num^2 + u_D^2) (u_D: half a unit of the printed
 * last digit); a group is reachable when every datum is.
 */
#ifndef EMA_UQ_GCAL_H
#define EMA_UQ_GCAL_H

#include <stddef.h>

#define UQ_GCAL_MAXP 8
#define UQ_GCAL_MAXG 9
#define UQ_GCAL_MAXD 4

typedef struct uq_gcal_group {
	const char *source;		/* "paper", "rig", "rig-alt" */
	char name[64];			/* "paper FC y" */
	int rig;			/* evaluated at the rig's speed */
	int rep;			/* the channel whose FC is S */
	size_t nd;
	int ch[UQ_GCAL_MAXD];
	double D[UQ_GCAL_MAXD], u_D[UQ_GCAL_MAXD], u_num[UQ_GCAL_MAXD];
	/* the result */
	int done;
	double u[UQ_GCAL_MAXP], val[UQ_GCAL_MAXP];
	double S[UQ_GCAL_MAXD];		/* FC of each datum's channel at the best point */
	double f, start_f;		/* best objective; the best scan start's */
	double s_f, phi_f;
	int k_f;
	int converged;
	double size;
	size_t refined, n_converged, n_agree, evals, starts;
	int reachable[UQ_GCAL_MAXD], reachable_all;
	double scan_min, scan_max;	/* the scan's extremes of FC(rep) */
} uq_gcal_group;

typedef struct uq_gcal {
	int done;
	size_t np;
	char names[UQ_GCAL_MAXP][64];
	int par[UQ_GCAL_MAXP];		/* range index; -1 s_f, -2 theta_pr */
	double lo[UQ_GCAL_MAXP], hi[UQ_GCAL_MAXP];
	double size_tol;
	size_t max_iter;
	uq_gcal_group g[UQ_GCAL_MAXG];
	size_t ng;
} uq_gcal;

#endif
