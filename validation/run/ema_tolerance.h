/* ema_tolerance.h - the one tolerance rule of every run: the absolute
 * tolerance of coordinate i is
 *
 *     atol_i = atol_scale * rtol * scale_i
 *
 * with scale_i its tolerance scale (ema_model_scales(), ema_mp_model_scales())
 * and atol_scale, rtol the [solver] keys (or a study's own rtol).  The
 * double case runner, the MPFR paths and the benchmarks all form their
 * tolerances here, so that one rtol means the same accuracy everywhere. */
#ifndef EMA_TOLERANCE_H
#define EMA_TOLERANCE_H

/* atol[i] = atol_scale * rtol * scale[i] (in that order of operations) for
 * i < n. */
void ema_tolerance_atol(double atol_scale, double rtol, const double *scale,
			int n, double *atol);

#endif
