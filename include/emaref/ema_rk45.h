/* ema_rk45.h - Dormand-Prince 5(4) with Hairer's PI control and
 * Shampine's dense output of order 4.
 *
 * ema_rk45_type is the adaptive integrator ("rk45").  The paper's setup
 * ("rk45-fixed") is the same fifth-order formula driven at a fixed step
 * with no error control and no event alignment: ema_drive() with
 * opts.fixed = 1 and this type.
 */
#ifndef EMA_RK45_H
#define EMA_RK45_H

#include "ema_export.h"
#include "ema_ode.h"

#ifdef __cplusplus
extern "C" {
#endif

EMAREF_API extern const ema_stepper_type ema_rk45_type;

#ifdef __cplusplus
}
#endif

#endif
