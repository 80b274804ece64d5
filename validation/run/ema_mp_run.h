/* ema_mp_run.h - one simulation case on the MPFR path, beside
 * ema_case_run (ema_run.h): the MPFR model (reference/ema_mp_model.h,
 * binary64 parameter set) integrated by an MPFR stepper
 * (solvers/ema_mp_ode.h) at a given working precision, its samples
 * stored as their nearest doubles in the absolute frame, so that every
 * writer of an ema_case (samples.csv, run.json) serves it unchanged.
 * Exact harmonics are not computed here (harm_ok = 0); the certified ones
 * come from ema_reference.h.
 *
 * Ownership: as ema_case_run: the sample arrays are the ema_case's,
 * released by ema_case_free().
 */
#ifndef EMA_MP_RUN_H
#define EMA_MP_RUN_H

#include "ema_run.h"

/* Run the case p, d (from ema_params_derive) over [0, p->t_end] at bits
 * (64 .. 4096) with p->rtol.  Returns 0, EMA_ECONFIG, EMA_ENOMEM,
 * EMA_ENOCONV (equilibrium) or the driver's status; c->status and
 * c->wall_s are set either way. */
int ema_mp_case_run(const ema_params *p, const ema_derived *d, long bits,
		    ema_case *c);

#endif
