/* fuzz_case.c - libFuzzer harness: the conformance case reader
 * (validation/conformance/ema_conformance.h, ema_conf_case_load()).
 * Input: the case file (the candidate's files are read by compare's
 * readers, fuzzed by fuzz_compare).
 * Invariants: a failure leaves a message and exit code 1 or 2; a case
 * read has a valid id, a derived parameter set (T_b > 0) and finite,
 * non-negative tolerances for every quantity it asks for.
 * Seeds: tests/fuzz/corpus/case (a normal and a faulty suite case).
 */
#include "fuzz_common.h"
#include "ema_conformance.h"

#include <math.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	static char path[512];
	ema_conf_case c;
	int rc;

	if (!path[0])
		fuzz_path(path, sizeof path, "case.json");
	if (fuzz_write(path, data, size))
		return 0;
	ema_error_clear();
	rc = ema_conf_case_load(path, &c);
	if (rc)
		FUZZ_CHECK_ERROR(rc);
	else {
		FUZZ_CHECK(c.id[0] != '\0' && strlen(c.id) < sizeof c.id);
		FUZZ_CHECK(c.d.T_b > 0 && isfinite(c.d.T_b));
		for (int q = 0; q < EMA_CONF_NQ; q++)
			if (c.asks[q] && q != EMA_CONF_OUTCOME)
				FUZZ_CHECK(c.tol[q].rel >= 0 && c.tol[q].abs >= 0 &&
					   c.tol[q].rms >= 0 && isfinite(c.tol[q].rel + c.tol[q].abs +
									 c.tol[q].rms));
		FUZZ_CHECK(!c.asks[EMA_CONF_FC] || (c.faulty && c.companion[0]));
	}
	ema_conf_case_free(&c);
	unlink(path);
	return 0;
}
