/* fuzz_design.c - libFuzzer harness: the design CSV of the sweep
 * (validation/sweep/ema_sweep.h, ema_sweep_design_load).
 *
 * Input: a design file (a header of parameter keys, one row of values per
 * point).  It goes through ema_sweep_design_load() and, when it loads,
 * ema_sweep_design_finish() around the default parameters and
 * ema_sweep_point_params() for the first points.  Invariants: every
 * failure leaves a message and maps to exit code 2 (1 for out of
 * memory); a finished design has 1 to EMA_SWEEP_MAXKEYS keys and at
 * least one point, each point's parameters either set or refused with a
 * message.
 * Seeds: tests/fuzz/corpus/design (the designs of tests/test_sweep.c and
 * small variants).
 */
#include "fuzz_common.h"
#include "ema_sweep.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	char path[512];
	ema_sweep_design d;
	ema_params base, p;
	int rc;

	fuzz_path(path, sizeof path, "design.csv");
	if (fuzz_write(path, data, size))
		return 0;
	memset(&d, 0, sizeof d);
	ema_params_default(&base);
	ema_error_clear();
	rc = ema_sweep_design_load(&d, path);
	unlink(path);
	if (!rc) {
		ema_error_clear();
		rc = ema_sweep_design_finish(&d, &base);
	}
	if (rc) {
		FUZZ_CHECK_ERROR(rc);
		FUZZ_CHECK(ema_exit_code(rc) == 2 || rc == EMA_ENOMEM);
		ema_sweep_design_free(&d);
		return 0;
	}
	FUZZ_CHECK(d.nkeys >= 1 && d.nkeys <= EMA_SWEEP_MAXKEYS);
	FUZZ_CHECK(d.npoints >= 1);
	for (size_t i = 0; i < d.npoints && i < 16; i++) {
		ema_error_clear();
		rc = ema_sweep_point_params(&d, &base, i, &p);
		if (rc)
			FUZZ_CHECK_ERROR(rc);
	}
	ema_sweep_design_free(&d);
	return 0;
}
