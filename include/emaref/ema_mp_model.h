/* ema_mp_model.h - the eight-DOF ball-screw model of MODEL_SPEC.md §4-§9
 * in MPFR at a run-time precision: a second, independent implementation
 * of the equations (it shares only the parameter set with the double code
 * of ema_model.h, and is checked against it and against its own event
 * times), exposed as an ema_mp_system (common/ema_mp_system.h) of dimension 16
 * for the MPFR integrators; it includes no solver header.
 *
 * State (co-moving frame, §1): y[0..7] = (x_s, x_n, y_s, y_n, z_s, z~_n,
 * theta~_s, theta~_m), y[8..15] their time derivatives, as in ema_model.h.
 *
 * Parameter sets (the choice is recorded in every output, issue 5).
 *  - EMA_MP_PARAMS_BINARY64 (the default and the reference problem of
 *    issue 5): every parameter of ema_params and every derived quantity of
 *    ema_derived (k_n, delta_p, l_p, omega_bs, theta, s_f, c_n, c_b, c_c,
 *    F_f, the preloads, ...) exactly as the double code holds it,
 *    converted exactly with mpfr_set_d; but T_b and f_b, which no equation
 *    uses: they are the problem's period theta/omega_bs and its inverse
 *    formed in MPFR (the double T_b, rounded to 53 bits, is not the period
 *    of this problem: 6.6e-17 of it off in the paper case).
 *  - EMA_MP_PARAMS_DECIMAL (the decimal problem): every primary parameter
 *    from its decimal text, mpfr_set_str at working precision.  The text
 *    is ema_param_format()'s: the shortest decimal that reads back to the
 *    double (ema_fmt_number), which is the text the user wrote whenever it
 *    had at most 15 significant digits (two such decimals never round to
 *    the same double), and for the defaults the decimal text of MODEL_SPEC
 *    §2.  Symbolic defaults: geometry.contact_angle (0.25 pi) and
 *    geometry.return_tube_angle (0.8 pi) are num/den multiples of pi in a
 *    table of ema_mp_model.c; while such an entry keeps its default
 *    provenance (its double equals the table's default) it becomes
 *    num pi/den at working precision (mpfr_const_pi), so alpha is exactly
 *    pi/4 rounded once.  Every derived quantity of §3 (omega_s, lead, eta,
 *    theta, Phi, N, k_n, delta_p, l_p, omega_bs, omega_bn, T_b, f_b, m_b,
 *    J_s, k_lin, c_n, c_b, c_c, delta_fmax, F_f, s_f), the preloads of
 *    §8, T_m0 (auto), phi_en, Delta_f, the clearance and the §7 phases are
 *    recomputed in MPFR by the formulas of ema_params_derive(); k_n of
 *    §3.1 by ema_mp_hertz_constant().  An overridden theta, k_n, J_s or
 *    T_m0 ("user" provenance) is taken from its decimal text.  The checks
 *    of ema_params_derive() (run on the doubles) are not repeated.
 * In both sets sin/cos of alpha and beta, the event times, ball angles and
 * matrices are computed in MPFR from the set's values (theta, omega_bs,
 * s_f, Phi, ... of the chosen set); the ema_derived copy is used only for
 * tolerance scales and messages.
 *
 * Ownership: ema_mp_model_create() copies p and d and allocates every
 * MPFR temporary once at the precision given; ema_mp_model_free() (NULL
 * accepted) releases them.  Vectors passed in and out are arrays of
 * __mpfr_struct owned by the caller (ema_mp_vec_new of ema_mp_system.h).
 * The ema_mp_system returned by ema_mp_model_system() points into the
 * model.
 */
#ifndef EMA_MP_MODEL_H
#define EMA_MP_MODEL_H

#include "ema_export.h"
#include <mpfr.h>

#include "ema_params.h"
#include "ema_mp_system.h"

#ifdef __cplusplus
extern "C" {
#endif

#define EMA_MP_NDOF 8
#define EMA_MP_NSTATE 16

enum ema_mp_paramset {
	EMA_MP_PARAMS_BINARY64,	/* the double code's values, mpfr_set_d */
	EMA_MP_PARAMS_DECIMAL	/* decimal texts, derived quantities in MPFR */
};
EMAREF_API const char *ema_mp_paramset_name(enum ema_mp_paramset s);	/* "binary64", "decimal" */
/* "binary64" or "decimal" into *s: 0, or EMA_ECONFIG. */
EMAREF_API int ema_mp_paramset_parse(const char *name, enum ema_mp_paramset *s);

/* The ball set of a segment, decided in MPFR at the segment's mid point:
 * loaded balls j = j_lo .. j_lo + M - 1 (s_j = omega_bs t + j theta), the
 * ball over the spall (spall_i = its index i = j - j_lo, or -1) and
 * whether an impact force acts. */
typedef struct ema_mp_ballset {
	long j_lo;
	int M;
	int spall_i;
	int impact;
} ema_mp_ballset;

typedef struct ema_mp_model ema_mp_model;

/* A model at prec bits for the parameter set p, d (from
 * ema_params_derive) in the representation set.  Returns 0, EMA_ECONFIG
 * (precision out of range, a degenerate Hertz contact of the decimal set)
 * or EMA_ENOMEM. */
EMAREF_API int ema_mp_model_create(ema_mp_model **m, const ema_params *p,
				   const ema_derived *d, mpfr_prec_t prec,
				   enum ema_mp_paramset set);
EMAREF_API void ema_mp_model_free(ema_mp_model *m);
EMAREF_API mpfr_prec_t ema_mp_model_prec(const ema_mp_model *m);
EMAREF_API enum ema_mp_paramset ema_mp_model_paramset(const ema_mp_model *m);
EMAREF_API const ema_params *ema_mp_model_params(const ema_mp_model *m);
EMAREF_API const ema_derived *ema_mp_model_derived(const ema_mp_model *m);

/* The model's MPFR value (at its precision) of a derived quantity (a key
 * of ema_derived_key: "k_n", "T_b", "ph_leave", ...) or of a primary
 * parameter ("geometry.contact_angle"; auto entries resolved) into v.
 * Returns 0, or EMA_ECONFIG for an unknown name. */
EMAREF_API int ema_mp_model_value(const ema_mp_model *m, const char *name, mpfr_ptr v);

/* Complete elliptic integrals of parameter mm in [0, 1) at the precision
 * of K (E the same): K = pi / (2 AGM(1, sqrt(1 - m))) (mpfr_agm), and
 * E = K (1 - sum_{n>=0} 2^(n-1) c_n^2) with the AGM sequence a_0 = 1,
 * b_0 = sqrt(1 - m), c_0 = sqrt(m), c_(n+1) = (a_n - b_n)/2 = c_n^2 /
 * (4 a_(n+1)) (Abramowitz & Stegun 17.6.3-17.6.4; DLMF 19.8.6).  Returns
 * 0, or EMA_ECONFIG for m outside [0, 1). */
EMAREF_API int ema_mp_ellint_KE(mpfr_ptr K, mpfr_ptr E, mpfr_srcptr mm);

/* Hertz constant of §3.1 (both contacts in series) in MPFR at the
 * precision of k_n, from d_b, d_s, alpha, f_s, f_n, E, nu: the elliptic
 * parameter of each contact by bisection on [2^(-p/2), 1 - 2^(-p/2)] to
 * adjacent numbers at p + 32 bits (the residual rises from -F to 1 - F),
 * m = 8F/3 when the root lies below (series).  Returns 0 or EMA_ECONFIG
 * (degenerate contact). */
EMAREF_API int ema_mp_hertz_constant(mpfr_ptr k_n, mpfr_srcptr d_b, mpfr_srcptr d_s,
				     mpfr_srcptr alpha, mpfr_srcptr f_s, mpfr_srcptr f_n,
				     mpfr_srcptr E, mpfr_srcptr nu);

/* The model as an MPFR ODE system (rhs, segment, next_event, switches). */
EMAREF_API const ema_mp_system *ema_mp_model_system(ema_mp_model *m);

/* Fix the ball set for [t0, t1] from its mid point (t0 if t1 is +Inf). */
EMAREF_API int ema_mp_model_segment(ema_mp_model *m, mpfr_srcptr t0, mpfr_srcptr t1);
/* The current segment's ball set. */
EMAREF_API void ema_mp_model_ballset(const ema_mp_model *m, ema_mp_ballset *bs);

/* Smallest event time strictly greater than t (§7, computed in MPFR from
 * the phases' definitions: s_j = 0, Phi, s_f -+ Delta_f/2, s_f and the
 * crossing time + t_f), its kind (enum ema_event_kind, may be NULL). */
EMAREF_API int ema_mp_model_next_event(ema_mp_model *m, mpfr_srcptr t, mpfr_ptr t_next,
				       int *kind);

/* dy/dt (16 values) at (t, y) for the current segment. */
EMAREF_API int ema_mp_model_rhs(ema_mp_model *m, mpfr_srcptr t, mpfr_srcptr y,
				mpfr_ptr dydt);

/* Switching functions of the current segment (§7: where a ball loses or
 * regains contact the force is only C^1), ema_mp_model_nswitch(m) values
 * (the signed contact deformation delta(d) of §5 before the clip at 0):
 *   g[0], g[1]          the ball over the spall, axial (d = delta_a -
 *                       delta_f) and radial (delta_r - delta_f);
 *   g[2 + 2i], g[3 + 2i] loaded ball i of the segment (i = 0 .. M-1, s =
 *                       psi + i theta), axial and radial, each ball on its
 *                       own: a minimum over the balls changes sign only
 *                       when the first ball loses contact or the last
 *                       regains it, and misses every crossing in between;
 * delta_p where no ball is (no ball over the spall, the spall ball's own
 * pair, i >= M).  Also the system's switches() callback. */
EMAREF_API size_t ema_mp_model_nswitch(const ema_mp_model *m);
EMAREF_API int ema_mp_model_switches(ema_mp_model *m, mpfr_srcptr t, mpfr_srcptr y,
				     mpfr_ptr g);

/* Ball force totals (F_nx, F_ny, F_nz) at (t, q) for the current
 * segment, spall release and impact included (§5, §6). */
EMAREF_API int ema_mp_model_forces(ema_mp_model *m, mpfr_srcptr t, mpfr_srcptr q,
				   mpfr_ptr F3);

/* Initial state of §9 (y0, 16 values): the static equilibrium by Newton
 * in MPFR with the ball set of the first segment after t = 0 (set here),
 * or rest, per p->initial.  Returns 0 or EMA_ENOCONV. */
EMAREF_API int ema_mp_model_initial(ema_mp_model *m, mpfr_ptr y0);
/* Equilibrium residual of the last ema_mp_model_initial(): max norms of
 * the force rows (N) and the torque row (N m), and Newton iterations. */
EMAREF_API void ema_mp_model_residual(const ema_mp_model *m, double *force,
				      double *torque, int *iters);

/* Physical range of §12: EMA_EDIVERGE naming the quantity, else 0. */
EMAREF_API int ema_mp_model_check(ema_mp_model *m, mpfr_srcptr t, mpfr_srcptr y);

/* Tolerance scales per state component, the rule of the double model
 * (ema_tol_scales of ema_scales.h): after a successful
 * ema_mp_model_initial() from this model's equilibrium, before it (or
 * with an initial state at rest) the uniform delta_p scales. */
EMAREF_API void ema_mp_model_scales(const ema_mp_model *m, double *scale);

#ifdef __cplusplus
}
#endif

#endif
