/* ema_mp_gbs.h - explicit Gragg-Bulirsch-Stoer extrapolation in MPFR.
 *
 * An extrapolation integrator at a run-time working precision with
 * Deuflhard's order and step-size control, as in ODEX (Hairer, Norsett &
 * Wanner, Solving ODEs I, 2nd ed., §II.9), as the stepper type object
 * ema_mp_gbs_type of the MPFR driver (ema_mp_ode.h: the driver steps onto
 * events, tstops and samples and locates state events on the dense
 * output, here a fixed-column re-step), and as a workspace with a fixed
 * step for fixed-step studies.  Like every solver it knows nothing of
 * ball screws.
 *
 * Ownership: ema_mp_gbs_create() allocates every MPFR temporary at the
 * working precision once; ema_mp_gbs_free() (NULL accepted) releases them.
 * Vectors are arrays of __mpfr_struct (ema_mp_system.h), owned by the
 * caller.
 */
#ifndef EMA_MP_GBS_H
#define EMA_MP_GBS_H

#include "ema_export.h"
#include <stddef.h>
#include <mpfr.h>

#include "ema_mp_ode.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Named options with documented defaults (ema_mp_gbs_opts_default). */
typedef struct ema_mp_gbs_opts {
	int kmax;		/* most columns (16); order of column k is 2k */
	double safe1, safe2;	/* 0.65, 0.94: fac = safe2 (safe1/err)^(1/(2k-1)) */
	double fac1;		/* 0.02: fac1^(1/(2k-1)) <= hnew/h */
	double fac2;		/* 4: hnew/h <= 1 / fac1^(..) and >= fac1^(..)/fac2 */
	double fac3, fac4;	/* 0.8, 0.9: order decrease / increase thresholds */
	double safe3;		/* 0.5: step factor after divergence of the table */
} ema_mp_gbs_opts;
EMAREF_API void ema_mp_gbs_opts_default(ema_mp_gbs_opts *o);

typedef struct ema_mp_gbs ema_mp_gbs;

/* Workspace for systems of dimension dim at precision prec bits, opts may
 * be NULL (defaults).  Returns 0, EMA_ECONFIG (bad option) or EMA_ENOMEM. */
EMAREF_API int ema_mp_gbs_create(ema_mp_gbs **w, size_t dim, mpfr_prec_t prec,
				 const ema_mp_gbs_opts *opts);
EMAREF_API void ema_mp_gbs_free(ema_mp_gbs *w);
EMAREF_API mpfr_prec_t ema_mp_gbs_prec(const ema_mp_gbs *w);

/* The step sequence n_j = 2j (j = 1, 2, ...): the "2, 4, 6, 8, ..." choice
 * of ODEX (NSEQU = 2). */
EMAREF_API int ema_mp_gbs_seq(int j);

/* Initial column for a tolerance (ODEX): max(2, min(kmax - 1,
 * floor(-0.6 log10 rtol + 1.5))), so the order rises as rtol falls. */
EMAREF_API int ema_mp_gbs_initial_column(const ema_mp_gbs *w, double rtol);

/* One fixed step without error control: y1 = T_{k,k} of the
 * extrapolation table built from n_1..n_k Gragg midpoint substeps of
 * (t, y, h), order 2k.  y is not modified; y1 must not alias y.
 * Returns 0 or the rhs status. */
EMAREF_API int ema_mp_gbs_fixed_step(ema_mp_gbs *w, const ema_mp_system *sys,
				     mpfr_srcptr t, mpfr_srcptr h, int k, mpfr_srcptr y,
				     mpfr_ptr y1, ema_stats *st);

/* The stepper type object of this method for ema_mp_drive (ema_mp_ode.h),
 * registered as "mpfr-gbs": one attempt is one ODEX basic step with its
 * order control, the dense output a fixed-column re-step (ema_mp_gbs.c). */
EMAREF_API extern const ema_mp_stepper_type ema_mp_gbs_type;

#ifdef __cplusplus
}
#endif

#endif
