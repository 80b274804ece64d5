/* fuzz_common.h - shared by the libFuzzer harnesses of tests/fuzz/.
 *
 * The readers under test take file names, so each input is written to a
 * per-process file under $TMPDIR (default /tmp) and read back through the
 * public entry point.  FUZZ_CHECK() aborts (a crash libFuzzer reports)
 * when an invariant fails: every error must leave a message, and every
 * status must map to exit code 1 or 2.
 */
#ifndef FUZZ_COMMON_H
#define FUZZ_COMMON_H

#include "ema_error.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define FUZZ_CHECK(cond) do { \
	if (!(cond)) { \
		fprintf(stderr, "fuzz invariant failed: %s (%s:%d); last error: %s\n", \
			#cond, __FILE__, __LINE__, ema_error_message()); \
		abort(); \
	} \
} while (0)

/* A failed call: a message and an exit code of 1 or 2. */
#define FUZZ_CHECK_ERROR(rc) do { \
	FUZZ_CHECK(ema_error_message()[0] != '\0'); \
	FUZZ_CHECK(ema_exit_code(rc) == 1 || ema_exit_code(rc) == 2); \
} while (0)

/* "$TMPDIR/emaref-fuzz-<pid>-<name>" into buf. */
static inline const char *fuzz_path(char *buf, size_t n, const char *name)
{
	const char *tmp = getenv("TMPDIR");
	snprintf(buf, n, "%s/emaref-fuzz-%ld-%s", tmp && *tmp ? tmp : "/tmp",
		 (long)getpid(), name);
	return buf;
}

/* Write data to path; 0 or -1. */
static inline int fuzz_write(const char *path, const uint8_t *data, size_t size)
{
	FILE *f = fopen(path, "wb");
	int bad;

	if (!f)
		return -1;
	bad = size && fwrite(data, 1, size, f) != size;
	bad |= fclose(f) != 0;
	return bad ? -1 : 0;
}

#endif
