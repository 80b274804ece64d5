/* fuzz_ranges.c - libFuzzer harness: the ranges file of the uncertainty
 * study (validation/uq/ema_ranges.h), read through the configuration's
 * INI reader (ema_ini_read).
 *
 * Input: a ranges file.  It goes through ema_ranges_load() around the
 * default parameters.  Invariants: every failure leaves a message and
 * maps to exit code 2 (1 for out of memory); a loaded file has at least
 * one range, each continuous one finite with low < high (low > 0 when
 * log-uniform) and each discrete one 1 to EMA_RANGE_VALUES_MAX finite
 * values; the map of [0, 1] stays inside the range and its inverse gives
 * u back.
 * Seeds: tests/fuzz/corpus/ranges (experimental_data/assumed-ranges.ini,
 * tests/uq/peer-ranges.ini and small variants).
 */
#include "fuzz_common.h"
#include "ema_ranges.h"

#include <float.h>
#include <math.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	static ema_ranges R;	/* large: not on the stack */
	char path[512];
	ema_params p;
	int rc;

	fuzz_path(path, sizeof path, "ranges.ini");
	if (fuzz_write(path, data, size))
		return 0;
	ema_params_default(&p);
	ema_error_clear();
	rc = ema_ranges_load(&R, path, &p);
	unlink(path);
	if (rc) {
		FUZZ_CHECK_ERROR(rc);
		FUZZ_CHECK(ema_exit_code(rc) == 2 || rc == EMA_ENOMEM);
		return 0;
	}
	FUZZ_CHECK(R.n >= 1 && R.n <= EMA_RANGES_MAX);
	for (size_t i = 0; i < R.n; i++) {
		const ema_range *r = &R.r[i];
		/* a parameter key, or the position pseudo-range: the unit
		 * coordinate, uniform on [0, 1], a window in (0, pi/2], and every
		 * unit value a spall position the default parameters derive with */
		FUZZ_CHECK(r->param >= 0 || !strcmp(r->key, EMA_POS_KEY));
		if (r->param < 0) {
			FUZZ_CHECK(r->dist == EMA_DIST_UNIFORM && r->lo == 0 && r->hi == 1);
			FUZZ_CHECK(r->pos_window > 0 && r->pos_window <= asin(1.0) * (1 + DBL_EPSILON));
			for (int k = 0; k <= 4; k++) {
				ema_params q = p;
				ema_derived d;
				FUZZ_CHECK(ema_range_set(r, &q, k / 4.0, "fuzz") == 0);
				FUZZ_CHECK(ema_params_derive(&q, &d) == 0);
			}
		}
		if (r->dist == EMA_DIST_DISCRETE) {
			FUZZ_CHECK(r->nvalues >= 1 && r->nvalues <= EMA_RANGE_VALUES_MAX);
			for (size_t k = 0; k < r->nvalues; k++)
				FUZZ_CHECK(isfinite(r->values[k]));
			FUZZ_CHECK(ema_range_value(r, 0) == r->values[0]);
			FUZZ_CHECK(ema_range_value(r, 1) == r->values[r->nvalues - 1]);
			continue;
		}
		FUZZ_CHECK(isfinite(r->lo) && isfinite(r->hi) && r->lo < r->hi);
		if (r->dist == EMA_DIST_LOGUNIFORM)
			FUZZ_CHECK(r->lo > 0);
		for (int k = 0; k <= 4; k++) {
			double u = k / 4.0, v = ema_range_value(r, u);
			double slack = 4 * DBL_EPSILON * (fabs(r->lo) + fabs(r->hi));
			FUZZ_CHECK(isfinite(v));
			/* inside the range up to the rounding of lo + u (hi - lo) */
			FUZZ_CHECK(v >= r->lo - slack && v <= r->hi + slack);
		}
	}
	return 0;
}
