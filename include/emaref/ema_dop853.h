/* ema_dop853.h - the explicit Runge-Kutta pair of Dormand & Prince of
 * order 8 with error estimators of orders 5 and 3 ("8(5,3)"), the
 * seventh-order dense output and the step-size control of Hairer's DOP853
 * code.
 *
 * ema_dop853_type is the adaptive integrator ("dop853").  Per accepted
 * step it costs 12 right-hand sides (the first stage is the previous
 * step's last, FSAL) plus 3 for the dense output; a rejected step costs 11.
 */
#ifndef EMA_DOP853_H
#define EMA_DOP853_H

#include "ema_export.h"
#include "ema_ode.h"

#ifdef __cplusplus
extern "C" {
#endif

EMAREF_API extern const ema_stepper_type ema_dop853_type;

#ifdef __cplusplus
}
#endif

#endif
