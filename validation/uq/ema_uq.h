/* ema_uq.h - the certification verdict: input uncertainty, sensitivity,
 * identifiability and calibration of the assumed parameters, and the
 * ASME V&V 20 validation table (issue 13; `emaref uq`).
 *
 * What the study does, in order (each method optional):
 *   nominal  the quantity vector S at the base parameters (paper case),
 *            and at the rig's operating speed for the rig's rows;
 *   numerics the study's own u_num at its settings: the nominal point, the
 *            rig's nominal and >= 20 points over the ranges rerun with
 *            rtol and the steady-state tolerance / 100 (settings tightened
 *            while it exceeds 0.1 of the points' spread); u_num of a
 *            quantity is the larger of that and the verification report's;
 *            the nominal f_b and FC must agree with the verification
 *            report's within the combined u_num, else the study fails
 *            (EMA_ETOL; ema_uq_numerics.c);
 *   records  the nominal point processed like each FFT-derived datum
 *            (experimental_data/processing.json; ema_uq_vv20.c);
 *   local    normalised sensitivities dQ/dp s/Q (s = |p|, or the half
 *            range where p = 0) by central differences at two steps h,
 *            2h (h from the measured u_num: the step where a difference
 *            of u_num is a 1e-3 change, bounded to [1e-4, 5e-2] of the
 *            range), their agreement and error estimate, and the
 *            second-order term 1/2 d2Q/dp2 s^2/Q; a parameter whose
 *            second-order term exceeds its first-order one over the
 *            parameter's half range is flagged "curvature-dominated";
 *   scan     the spall's position s_f over its whole valid range x the
 *            return tube's angle, adaptively refined at every change of
 *            an FC sign or of the paper's pattern (ema_scan.h);
 *   morris   r trajectories, mu* and sigma;
 *   sobol    first and total indices with bootstrap intervals, on the ranges
 *            the Morris screening retains (the others at nominal), N
 *            doubling until every FC's indices resolve or the cap
 *            (ema_uq_sobol.c);
 *   mc       QMC propagation (the Sobol base rows A and B when sobol ran,
 *            else its own Sobol points): mean, sd (= u_input), 2.5/97.5 %
 *            quantiles, range, and the fraction of the space where the
 *            paper's pattern (P1, P2 fall, P3 rises) holds per channel;
 *   ident    Brun et al.'s identifiability over the region on the published
 *            rows scaled by their uncertainty (ema_uq_ident.c);
 *   calibrate  with the scan: the global calibration (ema_uq_gcal.h) over
 *            the spall's position in the primary hypothesis's set
 *            (spall.position, ema_pos.h), theta_pr and the most influential
 *            ranges, per target group (one direction of one source), from
 *            the scan's best points, converged and reachable reported;
 *            without the scan: the continuous parameters most influential
 *            on the target FC (Morris mu*, else |local|) fitted by
 *            multi-start Nelder-Mead to the paper's three simulated FC, to
 *            the rig's four FC (default reading) and to the other reading;
 *   hypotheses (with the scan) the model-form readings of the text (the
 *            spall's location among them), each with its scan, calibration
 *            and propagation, and the V&V 20 verdict of every published FC
 *            under each (ema_hyp.h);
 *   vv20     one row per comparison (Table 2's two readings are two rows;
 *            the rig's f_b is the speed calibration, not a row): S (the
 *            datum's processing), S_exact, D, u_D (data-uncertainty.json),
 *            E, u_num, u_input, u_val, |E|/u_val and the verdict of
 *            ema_vv20.h (inconsistent, not discriminating, consistent) with
 *            its cause.
 * Points are evaluated in batches through the sweep engine (ema_sweep_exec:
 * every rank of the installed engine computes, rank 0 collects and
 * broadcasts; serial unless the caller installed one), each point a
 * sweep point run to its detected steady state (ema_uq_model.h); a failed
 * point is recorded (count and first messages) and left out.  The
 * calibration's simplex steps are single points, so that phase runs on
 * one rank at a time.
 * Outputs in out_dir: uq.json (schema emaref-uq/1), uq.md, uq.html,
 * figures/ (gnuplot .gp .dat .svg), sobol-design.csv (the Sobol rows,
 * their parameter values and quantities, for peer checks).
 */
#ifndef EMA_UQ_H
#define EMA_UQ_H

#include "ema_params.h"

#include <stddef.h>

enum {
	EMA_UQ_LOCAL = 1 << 0,
	EMA_UQ_MORRIS = 1 << 1,
	EMA_UQ_SOBOL = 1 << 2,
	EMA_UQ_MC = 1 << 3,
	EMA_UQ_CALIBRATE = 1 << 4,
	EMA_UQ_SCAN = 1 << 5,
	EMA_UQ_ALL = 0x3f
};

/* What the study tells its caller while it runs: library code prints
 * nothing, it hands each message to the caller's callback (the command
 * line prints it on stderr). */
typedef enum ema_uq_msg_kind {
	EMA_UQ_MSG_NOTE,	/* a step begins, e.g. "Sobol: N = 8, 128 points" */
	EMA_UQ_MSG_PROGRESS,	/* a batch of points under way, e.g. "Sobol 16/128
				 * points, 2.1 s, about 15 s left" (every 8th) */
	EMA_UQ_MSG_PROGRESS_END	/* the same for the batch's last point */
} ema_uq_msg_kind;

/* The callback: text is one line without its newline, valid only during
 * the call; ctx is ema_uq_opts.message_ctx. */
typedef void ema_uq_msg_fn(void *ctx, ema_uq_msg_kind kind, const char *text);

typedef struct ema_uq_opts {
	const char *ranges;		/* the ranges file */
	const char *out_dir;
	const char *expdata_dir;	/* NULL: the default */
	const char *verification;	/* verification.json or NULL (none) */
	unsigned methods;		/* EMA_UQ_* */
	size_t samples;			/* Sobol base N / QMC points */
	size_t sobol_max;		/* Sobol N doubles up to this while an FC's
					 * indices are unresolved (<= samples: no
					 * growth; the command line's default 8192) */
	size_t morris_r;		/* trajectories */
	size_t calib_params;		/* parameters calibrated */
	size_t calib_starts;
	unsigned long seed;
	int quick;
	int resume;			/* take the points of OUT/uq.journal */
	double scan_step;		/* the scan's base step in s_f, rad (0: 2 deg;
					 * quick 8 deg) */
	double scan_refine;		/* its refinement step (0: 0.25 deg; quick 2) */
	size_t scan_slices;		/* theta_pr slices (0: 5; quick 2) */
	const char *command;		/* recorded in the outputs */
	int quiet;			/* no messages */
	ema_uq_msg_fn *message;		/* the messages (rank 0); NULL: none */
	void *message_ctx;
} ema_uq_opts;

/* Run the study on base (the configuration); writes the outputs (rank 0).
 * Every rank of the installed work-distribution engine (ema_sweep_exec.h;
 * by default the serial one) calls this with the same arguments.
 * Returns 0, EMA_ECONFIG (bad ranges, options), EMA_EIO, or the failure
 * of the nominal point (the study cannot proceed without it). */
int ema_uq_run(const ema_params *base, const ema_uq_opts *o);

/* Parse a --method text ("local", "morris,sobol", "all") into flags. */
int ema_uq_methods(const char *text, unsigned *flags);

#endif
