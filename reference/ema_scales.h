/* ema_scales.h - the tolerance scale of every state coordinate, the one
 * function used by the double model (ema_model.c) and the MPFR model
 * (ema_mp_model.c) alike.
 *
 * Each coordinate is scaled by its own physical magnitude, so that one
 * rtol means the same relative accuracy in every channel: a translation by
 * its static deflection in the equilibrium of MODEL_SPEC §9, never below
 * the displacement jump one ball entering or leaving causes,
 * F_p / (N k_lin); the two angles share one scale, the larger of their
 * equilibrium torsions and jump / eta; each velocity is its coordinate's
 * scale times the contact frequency sqrt(k_lin / m_n).  Without an
 * equilibrium (q_eq NULL: it could not be formed, or the MPFR model has
 * not solved it yet) every translation is scaled by delta_p and the
 * angles by delta_p / eta.  The measurements behind the choice are at
 * set_scales() in ema_model.c.
 */
#ifndef EMA_SCALES_H
#define EMA_SCALES_H

#include "ema_params.h"

/* scale[0..15] for the positions q_eq[0..7] of the static equilibrium
 * (co-moving frame; NULL = none, the delta_p scales). */
void ema_tol_scales(const ema_params *p, const ema_derived *d,
		    const double *q_eq, double *scale);

#endif
