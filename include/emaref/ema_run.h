/* ema_run.h - one simulation case end to end: the model, an integrator,
 * the driver, the samples at t = n/f_s and the exact steady-state
 * harmonics of MODEL_SPEC §10, with work statistics and wall time.
 *
 * Every front end (simulate, report, verify, benchmarks) runs a case
 * through ema_case_run(), so that all of them solve exactly the same
 * problem the same way.
 *
 * Ownership: ema_case_run() fills a caller-provided ema_case whose sample
 * arrays it allocates; ema_case_free() releases them (NULL accepted).
 */
#ifndef EMA_RUN_H
#define EMA_RUN_H

#include "ema_export.h"
#include "ema_model.h"
#include "ema_ode.h"
#include "ema_params.h"

#ifdef __cplusplus
extern "C" {
#endif

#define EMA_NHARM 3

/* How the exact harmonics' Fourier integrals are evaluated (ema_run.c
 * explains both and why the default is what it is). */
typedef enum ema_harm_method {
	EMA_HARM_AUTO = 0,	/* the default: quadrature, dense when fixed-step */
	EMA_HARM_DENSE,		/* Gauss-Legendre on every step's dense output */
	EMA_HARM_QUADRATURE	/* quadrature components integrated with the
				   state, at the integrator's order */
} ema_harm_method;

/* "dense" / "quadrature"; "none" for AUTO (a case without harmonics) or
 * an unknown value. */
EMAREF_API const char *ema_harm_method_name(int method);
/* One sentence describing the method, for run.json and reports. */
EMAREF_API const char *ema_harm_method_text(int method);

typedef struct ema_case_opts {
	double t_end;		/* <= 0: params' simulation.t_end */
	int keep_samples;	/* store the samples */
	int harmonics;		/* exact harmonics when the run covers
				   t_settle plus at least one whole period */
	int max_periods;	/* K at most this (0 = every whole period) */
	int gl_nodes;		/* Gauss-Legendre nodes per step (0 = 8) */
	int no_switches;	/* do not locate contact crossings (to measure
				   what locating them buys) */
	int harm_direct;	/* integrate the accelerations (dense: at the
				   nodes; quadrature: the rhs' own values)
				   instead of the velocities by parts */
	int harm_method;	/* ema_harm_method (0 = AUTO) */
	int harm_augment;	/* quadrature with radau5: integrate the
				   augmented system (its steps then differ
				   from the plain run's; for measurements) */
	/* start at t_start from the state y_start (co-moving) instead of
	   t = 0 and the initial state of §9 (y_start NULL: the latter) */
	double t_start;
	const double *y_start;
	int no_samples;		/* do not form the samples at n / f_s */
	int harm_one_period;	/* harmonics over exactly one period from the
				   start, [t0, t0 + 1/f_b], which is then
				   also the end (t_end ignored) */
	/* > 0: the right-hand side sees its state perturbed by up to this
	 * many units in the last place, pseudo-random from jitter_seed
	 * (ema_jitter.h): reruns with different seeds measure the rounding
	 * floor of the results (issue 10).  0: the plain run. */
	double jitter_ulps;
	unsigned long jitter_seed;
	/* called now and then with the current time (may be NULL) */
	void (*progress)(void *ctx, double t, double t_end);
	void *progress_ctx;
} ema_case_opts;

typedef struct ema_case {
	ema_params p;
	ema_derived d;
	const char *method;	/* "rk45", "rk45-fixed", "radau5", "dop853" */
	int fixed;		/* the paper's fixed-step setup */
	double h_fixed;
	double rtol, atol[EMA_NSTATE];
	double t_end;
	/* samples: t[n], q[n][8], v[n][8] absolute, a[n][8] */
	size_t ns;
	double *t, *q, *v, *a;
	ema_stats st;
	unsigned long ball_evals;
	double wall_s;
	double eq_force, eq_torque;	/* §9 residuals (N, N m) */
	double y0[EMA_NSTATE];		/* initial state (co-moving) */
	double y_end[EMA_NSTATE];	/* final state (on success) */
	/* exact harmonics (§10) */
	int harm_ok;
	double harm_ta, harm_tb;
	int harm_K;
	int harm_method;	/* the method used: DENSE or QUADRATURE */
	double P[EMA_NDOF][EMA_NHARM];		/* amplitudes */
	double phase[EMA_NDOF][EMA_NHARM];	/* arg c_h, rad (cosine phase at t_a) */
	/* failure (status != 0): time and message */
	int status;
	double t_fail;
	char message[2048];
} ema_case;

/* Run the case described by p (fault, method, tolerances from p).
 * Returns 0 or the failure status (also in c->status, with c->message);
 * c is usable (and must be freed) in both cases. */
EMAREF_API int ema_case_run(const ema_params *p, const ema_case_opts *o, ema_case *c);
/* The same for a parameter set already derived (p and d from
 * ema_params_derive(p, d)): the derivation is not repeated. */
EMAREF_API int ema_case_run_derived(const ema_params *p, const ema_derived *d,
				    const ema_case_opts *o, ema_case *c);
EMAREF_API void ema_case_free(ema_case *c);

/* The integrator for sweeps and uncertainty studies, chosen by
 * measurement (`make bench`, scripts/bench/bench-accuracy.c): the fastest
 * emaref integrator at equal accuracy of the sampled accelerations from
 * rtol 1e-8 down and per steady-state harmonics point (issue 14).  rk45
 * stays the default of simulate and report (params' solver.method). */
#define EMA_SWEEP_METHOD "dop853"

/* A sweep's or a study's integrator: solver.method when a file or a
 * --set gave it, else EMA_SWEEP_METHOD (written into p->method).
 * Returns 1 when the measured default was applied, else 0. */
EMAREF_API int ema_sweep_method_default(ema_params *p);

/* The stepper type of a method name, with fixed-step flag; NULL if the
 * method has no double-precision stepper. */
EMAREF_API const ema_stepper_type *ema_case_stepper(const char *method, int *fixed);

#ifdef __cplusplus
}
#endif

#endif
