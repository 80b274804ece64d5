/* ema_uq_model.h - the published quantities of the uncertainty study as
 * one vector, and their evaluation at a parameter point.
 *
 * The vector (EMA_UQ_NQ entries, names by ema_uq_qname): f_b; the exact
 * harmonics P1..P3 of the eight channels, normal then faulty
 * ("normal_P1_x_s" ... "faulty_P3_theta_m", the sweep's column names);
 * FC of the eight channels ("fc_x_s" ...).  A point is evaluated by
 * running the normal and the faulty case through ema_case_run with the
 * exact harmonics over K whole ball-passage periods after t_settle (the
 * periodic steady state: MODEL_SPEC §10; the measured settling of the
 * paper case is 0.25 s, reference/solutions/README.md).  A failed case
 * (divergence, a rejected parameter) gives NaN quantities and its message:
 * the study records it and goes on.
 */
#ifndef EMA_UQ_MODEL_H
#define EMA_UQ_MODEL_H

#include "ema_model.h"
#include "ema_params.h"
#include "ema_ranges.h"
#include "ema_run.h"

#define EMA_UQ_NQ (1 + 2 * EMA_NDOF * EMA_NHARM + EMA_NDOF)
#define EMA_UQ_Q_FB 0
#define EMA_UQ_Q_P(fault, ch, h) (1 + ((fault) * EMA_NDOF + (ch)) * EMA_NHARM + (h))
#define EMA_UQ_Q_FC(ch) (1 + 2 * EMA_NDOF * EMA_NHARM + (ch))

/* "f_b", "normal_P1_x_s", "fc_y_n", ... */
const char *ema_uq_qname(size_t q);
/* index of a name, or -1 */
int ema_uq_qindex(const char *name);

typedef struct ema_uq_eval_opts {
	double t_settle;	/* s (0 = 0.25) */
	int periods;		/* K (0 = 1) */
} ema_uq_eval_opts;

typedef struct ema_uq_stats {
	unsigned long rhs_evals, steps;
	double wall_s;
} ema_uq_stats;

/* Evaluate at p: q gets EMA_UQ_NQ values (NaN where a case failed).
 * Returns 0, or the failure status with the message in msg (q then NaN
 * where not computed). */
int ema_uq_eval(const ema_params *p, const ema_uq_eval_opts *o, double *q,
		char *msg, size_t nmsg, ema_uq_stats *st);

/* p = base with the ranges' parameters set from the unit point u (nr
 * values; ranges[i] of R, i in idx[0..nr)).  origin names the point in
 * messages. */
int ema_uq_point(const ema_params *base, const ema_ranges *R, const int *idx,
		 size_t nr, const double *u, ema_params *p, const char *origin);

#endif
