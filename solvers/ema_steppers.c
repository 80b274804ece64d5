/* ema_steppers.c - the registry of integrators, looked up by name. */
#include "ema_ode.h"
#include "ema_rk45.h"
#include "ema_radau5.h"
#include "ema_dop853.h"

#include <string.h>

const ema_stepper_type *const ema_steppers[] = {
	&ema_rk45_type,
	&ema_radau5_type,
	&ema_dop853_type,
	NULL
};

const ema_stepper_type *ema_stepper_lookup(const char *name)
{
	for (size_t i = 0; ema_steppers[i]; i++)
		if (strcmp(ema_steppers[i]->name, name) == 0)
			return ema_steppers[i];
	return NULL;
}
