/* fuzz_ini.c - libFuzzer harness: the INI loader, --set and the derivation
 * (reference/ema_params.h).
 *
 * Input: an INI file, optionally followed by a line "#--set" and then one
 * section.key=value override per line.  The file goes through
 * ema_params_load(), each override through ema_params_set(), then
 * ema_params_derive() and, on success, ema_params_json() and the
 * formatting of every entry.  Invariants: every failure leaves a message
 * and maps to exit code 2 (configuration); a successful load and derive
 * give finite derived quantities.
 * Seeds: tests/fuzz/corpus/ini (reference/paper.ini, tests/data/config).
 */
#include "fuzz_common.h"
#include "ema_params.h"

#include <jansson.h>
#include <math.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	static const char marker[] = "\n#--set\n";
	char path[512];
	const uint8_t *sets = NULL;
	size_t ini_size = size;
	ema_params p;
	ema_derived d;
	int rc;

	for (size_t i = 0; i + sizeof marker - 1 <= size; i++)
		if (memcmp(data + i, marker, sizeof marker - 1) == 0) {
			ini_size = i + 1;
			sets = data + i + sizeof marker - 1;
			break;
		}
	fuzz_path(path, sizeof path, "config.ini");
	if (fuzz_write(path, data, ini_size))
		return 0;
	ema_params_default(&p);
	ema_error_clear();
	rc = ema_params_load(&p, path);
	unlink(path);
	if (rc) {
		FUZZ_CHECK_ERROR(rc);
		FUZZ_CHECK(ema_exit_code(rc) == 2);
		return 0;
	}
	if (sets) {
		const uint8_t *end = data + size;
		while (sets < end) {
			const uint8_t *nl = memchr(sets, '\n', (size_t)(end - sets));
			size_t n = nl ? (size_t)(nl - sets) : (size_t)(end - sets);
			char *a = malloc(n + 1);
			if (!a)
				return 0;
			memcpy(a, sets, n);
			a[n] = '\0';
			ema_error_clear();
			rc = ema_params_set(&p, a, "--set");
			free(a);
			if (rc) {
				FUZZ_CHECK_ERROR(rc);
				FUZZ_CHECK(ema_exit_code(rc) == 2);
			}
			sets += n + (nl != NULL);
		}
	}
	ema_error_clear();
	rc = ema_params_derive(&p, &d);
	if (rc) {
		FUZZ_CHECK_ERROR(rc);
		return 0;
	}
	for (size_t i = 0; i < ema_derived_count(); i++)
		FUZZ_CHECK(isfinite(ema_derived_value(&d, i)));
	for (size_t i = 0; i < ema_param_count(); i++) {
		char buf[128];
		FUZZ_CHECK(ema_param_format(&p, i, buf, sizeof buf) == 0);
		ema_param_where(&p, i, buf, sizeof buf);
	}
	json_decref(ema_params_json(&p, &d));
	return 0;
}
