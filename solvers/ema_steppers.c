/* ema_steppers.c - the registries of integrators, looked up by name:
 * the double steppers (ema_ode.h) and the MPFR steppers (ema_mp_ode.h).
 * A new integrator is added here and then runs through the drivers, the
 * case runner and the contract test (tests/test_steppers.c) unchanged. */
#include "ema_ode.h"
#include "ema_mp_ode.h"
#include "ema_rk45.h"
#include "ema_radau5.h"
#include "ema_dop853.h"
#include "ema_mp_gbs.h"

#include <string.h>

const ema_stepper_type *const ema_steppers[] = {
	&ema_rk45_type,
	&ema_radau5_type,
	&ema_dop853_type,
	NULL
};

const ema_mp_stepper_type *const ema_mp_steppers[] = {
	&ema_mp_gbs_type,
	NULL
};

const ema_stepper_type *ema_stepper_lookup(const char *name)
{
	for (size_t i = 0; ema_steppers[i]; i++)
		if (strcmp(ema_steppers[i]->name, name) == 0)
			return ema_steppers[i];
	return NULL;
}

const ema_mp_stepper_type *ema_mp_stepper_lookup(const char *name)
{
	for (size_t i = 0; ema_mp_steppers[i]; i++)
		if (strcmp(ema_mp_steppers[i]->name, name) == 0)
			return ema_mp_steppers[i];
	return NULL;
}
