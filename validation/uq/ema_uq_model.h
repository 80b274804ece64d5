/* ema_uq_model.h - the published quantities of the uncertainty study as
 * one vector, and their evaluation at a parameter point.
 *
 * The vector (EMA_UQ_NQ entries, names by ema_uq_qname): f_b; the exact
 * harmonics P1..P3 of the eight channels, normal then faulty
 * ("normal_P1_x_s" ... "faulty_P3_theta_m", the sweep's column names);
 * FC of the eight channels ("fc_x_s" ...).  A point is evaluated as a
 * point of a sweep (ema_sweep_run_params): the normal and the faulty case
 * each to its periodic steady state, detected (ema_steady.h: whole periods
 * until the period-to-period change of the state is below the
 * integrator's absolute tolerance), and the exact harmonics of the
 * converged period (MODEL_SPEC §10).  So every parameter point settles as
 * long as it needs (a softer bearing decays more slowly), and the study's
 * points run through the same engine as `emaref sweep`, on MPI ranks.  A
 * failed case (divergence, a rejected parameter, no steady state) gives
 * NaN quantities and its message: the study records it and goes on.
 */
#ifndef EMA_UQ_MODEL_H
#define EMA_UQ_MODEL_H

#include "ema_model.h"
#include "ema_params.h"
#include "ema_ranges.h"
#include "ema_run.h"
#include "ema_sweep.h"

#define EMA_UQ_NQ (1 + 2 * EMA_NDOF * EMA_NHARM + EMA_NDOF)
#define EMA_UQ_Q_FB 0
#define EMA_UQ_Q_P(fault, ch, h) (1 + ((fault) * EMA_NDOF + (ch)) * EMA_NHARM + (h))
#define EMA_UQ_Q_FC(ch) (1 + 2 * EMA_NDOF * EMA_NHARM + (ch))

/* "f_b", "normal_P1_x_s", "fc_y_n", ... */
const char *ema_uq_qname(size_t q);
/* index of a name, or -1 */
int ema_uq_qindex(const char *name);

typedef struct ema_uq_eval_opts {
	double steady_tol;	/* <= 0: atol_scale * rtol (ema_steady.h) */
	int max_periods;	/* 0: 200 */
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

/* The quantity vector of a sweep point's result (NaN where it failed). */
void ema_uq_from_result(const ema_sweep_result *r, double *q);
/* The sweep settings of an evaluation. */
void ema_uq_settings(const ema_uq_eval_opts *o, ema_sweep_settings *set);

/* p = base with the ranges' parameters set from the unit point u (nr
 * values; ranges[i] of R, i in idx[0..nr)), spall.position after every
 * other (it is mapped at the point's θ_pr and spall width).  origin names
 * the point in messages. */
int ema_uq_point(const ema_params *base, const ema_ranges *R, const int *idx,
		 size_t nr, const double *u, ema_params *p, const char *origin);

#endif
