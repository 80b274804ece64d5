/* fuzz_record.c - libFuzzer harness: the record CSV reader
 * (validation/spectral/ema_record.h, ema_record_read()).
 *
 * Input: a CSV file; the first byte chooses the options (bit 0: a stated
 * rate of 12 kHz instead of the time column, bit 1: select channel
 * "a_y_n").  Invariants: a failure leaves a message and exit code 2 (or 1
 * for out of memory); a record read has n > 0 samples, a finite positive
 * rate and finite samples.
 * Seeds: tests/fuzz/corpus/record (heads of the CWRU records and of
 * simulate's samples.csv).
 */
#include "fuzz_common.h"
#include "ema_record.h"

#include <math.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	char path[512];
	ema_record_opts o;
	ema_record *r = NULL;
	int rc;

	if (size < 1)
		return 0;
	memset(&o, 0, sizeof o);
	if (data[0] & 1)
		o.rate = 12000;
	if (data[0] & 2)
		o.channels = "a_y_n";
	fuzz_path(path, sizeof path, "record.csv");
	if (fuzz_write(path, data + 1, size - 1))
		return 0;
	ema_error_clear();
	rc = ema_record_read(path, &o, &r);
	unlink(path);
	if (rc) {
		FUZZ_CHECK_ERROR(rc);
		FUZZ_CHECK(r == NULL);
		return 0;
	}
	FUZZ_CHECK(r && r->n > 0 && r->nchan > 0);
	FUZZ_CHECK(isfinite(r->rate) && r->rate > 0);
	for (size_t c = 0; c < r->nchan; c++) {
		const double *x = ema_record_channel(r, c);
		for (size_t k = 0; k < r->n; k++)
			FUZZ_CHECK(isfinite(x[k]));
	}
	ema_record_free(r);
	return 0;
}
