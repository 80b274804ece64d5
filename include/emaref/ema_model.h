/* ema_model.h - the eight-DOF ball-screw model of MODEL_SPEC.md §1, §4-§9
 * in double precision, exposed as an ema_system of dimension 16.
 *
 * State (co-moving frame, §1): y[0..7] = (x_s, x_n, y_s, y_n, z_s, z~_n,
 * theta~_s, theta~_m), y[8..15] their time derivatives.  Absolute positions
 * add the nominal motion back (ema_model_absolute()).
 *
 * Ownership: ema_model_create() copies the parameter set; the model owns
 * its workspace and ema_model_free() (NULL accepted) releases it.  The
 * ema_system returned by ema_model_system() points into the model.
 */
#ifndef EMA_MODEL_H
#define EMA_MODEL_H

#include "ema_export.h"
#include "ema_params.h"
#include "ema_system.h"

#ifdef __cplusplus
extern "C" {
#endif

#define EMA_NDOF 8
#define EMA_NSTATE 16

enum { EMA_XS, EMA_XN, EMA_YS, EMA_YN, EMA_ZS, EMA_ZN, EMA_THS, EMA_THM };

/* Channel names in the order of q: "x_s", ..., "theta_m". */
EMAREF_API extern const char *const ema_channel_names[EMA_NDOF];

/* Event kinds of §7. */
enum ema_event_kind {
	EMA_EV_ENTER, EMA_EV_LEAVE, EMA_EV_SPALL_IN, EMA_EV_IMPACT,
	EMA_EV_IMPACT_END, EMA_EV_SPALL_OUT, EMA_EV_CAP_IN, EMA_EV_CAP_OUT,
	EMA_EV_NKIND	/* the cap's two only where it acts (ph_cap_in) */
};
EMAREF_API const char *ema_event_name(enum ema_event_kind k);

/* Smallest event time strictly greater than t (§7; spall events only when
 * fault is spall), with its kind in *kind (may be NULL).  A pure function
 * of (d, fault, t); shared by every implementation of the model. */
EMAREF_API double ema_event_next(const ema_derived *d, enum ema_fault fault, double t,
				 enum ema_event_kind *kind);

/* Ball set of a segment: loaded balls s = psi + i theta, i = 0..M-1, with
 * psi = omega_bs (t - t_ref) + psi_ref; the spall ball (index, -1 none) and
 * whether an impact is active.  Decided at the segment's mid point. */
typedef struct ema_ballset {
	double t_ref;		/* entry time of ball i = 0 */
	int M;			/* loaded balls */
	int spall_ball;		/* index i of the ball over the spall, or -1 */
	int impact;		/* 1 while an impact force acts */
} ema_ballset;
EMAREF_API void ema_ballset_at(const ema_derived *d, enum ema_fault fault, double t,
			       ema_ballset *bs);

/* Ball force totals (§5-§6) for a configuration. */
typedef struct ema_forces {
	double F_nx, F_ny, F_nz;
} ema_forces;

typedef struct ema_model ema_model;

EMAREF_API int ema_model_create(ema_model **m, const ema_params *p);
/* The same for a parameter set already derived: p and d must come from
 * ema_params_derive(p, d) (not repeated here). */
EMAREF_API int ema_model_create_derived(ema_model **m, const ema_params *p,
					const ema_derived *d);
EMAREF_API void ema_model_free(ema_model *m);
EMAREF_API const ema_params *ema_model_params(const ema_model *m);
EMAREF_API const ema_derived *ema_model_derived(const ema_model *m);

/* The model as an ODE system (events, segments, physical-range check). */
EMAREF_API const ema_system *ema_model_system(ema_model *m);

/* Fix the ball set for [t0, t1] (mid point rule); NAN, NAN: decide from t
 * at every evaluation (the paper's fixed-step setup). */
EMAREF_API int ema_model_segment(ema_model *m, double t0, double t1);

/* dy/dt for the current segment. */
EMAREF_API int ema_model_rhs(ema_model *m, double t, const double *y, double *dydt);

/* Ball force totals at (t, q) for the current segment, fault included. */
EMAREF_API int ema_model_forces(ema_model *m, double t, const double *q, ema_forces *f);

/* df/dy (16 x 16, row-major) analytically, for the current segment. */
EMAREF_API int ema_model_jacobian(ema_model *m, double t, const double *y, double *J);

/* Initial state of §9 (equilibrium by Newton or rest, per params). */
EMAREF_API int ema_model_initial(ema_model *m, double *y0);
/* Equilibrium residual of the last ema_model_initial(): force rows (N) and
 * torque row (N m), max norms. */
EMAREF_API void ema_model_residual(const ema_model *m, double *force, double *torque);

/* Switching functions of the current segment (§7: where a ball loses or
 * regains contact its force is only C^1), ema_model_nswitch(m) values, the
 * signed contact deformations delta(d) of §5 before the clip at 0:
 * g[0], g[1] the ball over the spall's, axial and radial (delta_p when no
 * ball is over it); g[2 + 2i], g[3 + 2i] loaded ball i's (s = psi +
 * i theta), each ball on its own, computed where a bound on every ball's
 * projections (|u| <= hypot(dx, dy)) cannot exclude a loss, delta_p (its
 * sign) where it can and for i >= M: in the paper case the bound holds at
 * every step end, and the ball loop is not repeated there. */
EMAREF_API size_t ema_model_nswitch(const ema_model *m);
EMAREF_API int ema_model_switches(ema_model *m, double t, const double *y, double *g);

/* Physical range of §12: EMA_EDIVERGE naming the quantity, else 0. */
EMAREF_API int ema_model_check(ema_model *m, double t, const double *y);

/* Absolute positions and velocities at t from the co-moving state. */
EMAREF_API void ema_model_absolute(const ema_model *m, double t, const double *y,
				   double *q_abs, double *v_abs);

/* Tolerance scales per state component: atol_i = atol_scale * rtol *
 * scale_i.  Each coordinate is scaled by its own physical magnitude (its
 * static deflection in the equilibrium of §9, floored at the displacement
 * jump of one ball entering or leaving; angles by the coupling torsion);
 * velocities by those times sqrt(k_lin/m_n).  See set_scales() in
 * ema_model.c for the numbers and why. */
EMAREF_API void ema_model_scales(const ema_model *m, double *scale);

/* The contact deformation delta(d) of §5 for a deformation projection d,
 * in the cancellation-free form (may be negative: no contact). */
EMAREF_API double ema_model_delta(const ema_model *m, double d);

/* Counter of ball-force evaluations (balls x calls), for benchmarks. */
EMAREF_API unsigned long ema_model_ball_evals(const ema_model *m);

#ifdef __cplusplus
}
#endif

#endif
