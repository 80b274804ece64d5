/* ema_steady.h - a case run to its periodic steady state, detected.
 *
 * Instead of a fixed t_settle, the case is integrated one ball-pass period
 * T_b at a time, each period by the case runner (ema_case_run, started
 * from the state the previous period ended in, with the exact harmonics
 * of that period by quadrature components), until the period-to-period
 * change of the state is below the tolerance:
 *   change = max_u |u(t_k + T_b) - u(t_k)| / scale_u  <=  tol,
 * u = x_s, x_n, y_s, y_n, z_s, delta_z = z~_n - z_s - eta theta~_s,
 * theta~_s - theta~_m and their velocities, scale_u the integrator's
 * tolerance scales (ema_model_scales); the free rotation theta_s =
 * theta_m, z_n = eta theta_s (no stiffness, no damping, absent from the
 * forces) is a gauge and left out, as in the MPFR reference generator.
 * tol defaults to atol_scale * rtol, i.e. the change is below the
 * integrator's own absolute tolerance on every component.  The harmonics
 * reported are those of the converged period [t_settle, t_settle + T_b];
 * the periods start at t_phase + k T_b, t_phase in (0, T_b) the middle of
 * the longest gap between events (a boundary on an event would cost a
 * step of a few ulps);
 * t_settle is the settling time used.  At most max_periods periods are
 * integrated; reaching the cap is a failure (EMA_ENOCONV) naming the last
 * change.
 *
 * Ownership: ema_steady is a plain value (the last period's ema_case has
 * no samples).
 */
#ifndef EMA_STEADY_H
#define EMA_STEADY_H

#include "ema_run.h"

typedef struct ema_steady_opts {
	double tol;		/* <= 0: atol_scale * rtol */
	int max_periods;	/* cap (0 = 200) */
	int min_periods;	/* at least this many (0 = 2) */
	/* called after every period (may be NULL) */
	void (*progress)(void *ctx, int period, double change);
	void *progress_ctx;
} ema_steady_opts;

typedef struct ema_steady {
	ema_case c;		/* the converged period's case (harmonics, K = 1) */
	double tol;		/* the tolerance used */
	int periods;		/* periods integrated, the converged one included */
	double t_phase;		/* the periods start at t_phase + k T_b, s */
	double t_settle;	/* start of the converged period, s */
	double change;		/* its state change (scaled, as tol) */
	ema_stats st;		/* work summed over every period */
	unsigned long ball_evals;
	double wall_s;		/* integration wall time, every period */
	/* failure (status != 0) */
	int status;
	char message[2048];
} ema_steady;

/* The state change of MODEL_SPEC §1's co-moving state over a period, as
 * above (scale: ema_model_scales; eta: the derived lead per radian). */
double ema_steady_change(const double *y0, const double *y1,
			 const double *scale, double eta);

/* Run p (fault, method, tolerances from p) to its steady state.  o may be
 * NULL (defaults).  Returns 0 or the failure status (also in s->status
 * with s->message). */
int ema_steady_run(const ema_params *p, const ema_steady_opts *o,
		   ema_steady *s);

#endif
