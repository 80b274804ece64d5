/* ema_mp_vec.c - vectors of MPFR numbers (ema_mp_system.h). */
#include "ema_mp_system.h"

#include <stdlib.h>

mpfr_ptr ema_mp_vec_new(size_t n, mpfr_prec_t prec)
{
	mpfr_ptr v = malloc((n ? n : 1) * sizeof *v);

	if (!v)
		return NULL;
	for (size_t i = 0; i < n; i++) {
		mpfr_init2(v + i, prec);
		mpfr_set_zero(v + i, 1);
	}
	return v;
}

void ema_mp_vec_free(mpfr_ptr v, size_t n)
{
	if (!v)
		return;
	for (size_t i = 0; i < n; i++)
		mpfr_clear(v + i);
	free(v);
}
