/* ema_limits.c - allocation bounds of ema_limits.h. */
#include "ema_limits.h"
#include "ema_error.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>

double ema_max_samples(void)
{
	const char *s = getenv("EMAREF_MAX_SAMPLES");
	char *end;
	double v;

	if (!s || !*s)
		return EMA_MAX_SAMPLES_DEFAULT;
	v = strtod(s, &end);
	if (*end || !(v >= 1) || !(v <= 1e15))
		return EMA_MAX_SAMPLES_DEFAULT;
	return floor(v);
}

int ema_sample_count(double t_end, double rate, const char *what, size_t *n)
{
	double max = ema_max_samples(), c;

	const char *sep = what ? ": " : "";

	*n = 0;
	if (!what)
		what = "";
	if (!(t_end >= 0) || !isfinite(t_end) || !(rate > 0) || !isfinite(rate))
		return EMA_ERROR(EMA_ECONFIG,
				 "%s%ssimulation.t_end = %.17g s and "
				 "simulation.sample_rate = %.17g Hz must be finite, "
				 "t_end >= 0 and sample_rate > 0", what, sep, t_end, rate);
	c = ceil(t_end * rate) + 2;
	if (!(c <= max))
		return EMA_ERROR(EMA_ECONFIG,
				 "%s%ssimulation.t_end * simulation.sample_rate = "
				 "%.17g s * %.17g Hz = %.6g samples, over the limit of "
				 "%.6g samples a run may store (about %.3g GB; set "
				 "EMAREF_MAX_SAMPLES to change it)", what, sep, t_end, rate,
				 c - 2, max, max * 25 * sizeof(double) / 1e9);
	*n = (size_t)c;
	return EMA_OK;
}

int ema_mul_size(size_t a, size_t b, const char *what, size_t *out)
{
	if (b != 0 && a > SIZE_MAX / b) {
		*out = 0;
		return EMA_ERROR(EMA_ENOMEM, "%s: %zu * %zu bytes overflow size_t",
				 what, a, b);
	}
	*out = a * b;
	return EMA_OK;
}
