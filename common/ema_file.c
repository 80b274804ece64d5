/* ema_file.c - bounded whole-file reads (ema_file.h). */
#include "ema_file.h"
#include "ema_error.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

size_t ema_file_line_of(const char *b, size_t off)
{
	size_t i, l = 1;

	for (i = 0; i < off; i++)
		l += b[i] == '\n';
	return l;
}

int ema_file_nul_error(const char *name, const char *b, size_t off, const char *what)
{
	return EMA_ERROR(EMA_EINPUT, "%s:%zu: a NUL byte (byte %zu of the "
			 "file): not a text %s file", name, ema_file_line_of(b, off),
			 off, what);
}

static int too_large(const char *path, size_t max, const char *hint)
{
	if (hint)
		return EMA_ERROR(EMA_EINPUT, "%s is larger than the input limit of "
				 "%zu bytes (%s)", path, max, hint);
	return EMA_ERROR(EMA_EINPUT, "%s is larger than the input limit of %zu bytes",
			 path, max);
}

int ema_file_read(const char *path, size_t max, const char *what, const char *hint,
		  char **buf, size_t *len)
{
	FILE *f = fopen(path, "rb");
	size_t cap = 1 << 16, n = 0, got;
	char *b;
	int rc = EMA_OK;

	*buf = NULL;
	*len = 0;
	if (!f)
		return EMA_ERROR(EMA_EIO, "%s: cannot open for reading: %s", path, strerror(errno));
	b = malloc(cap);
	if (!b) {
		fclose(f);
		return EMA_ERROR(EMA_ENOMEM, "no memory to read %s", path);
	}
	while ((got = fread(b + n, 1, cap - 1 - n, f)) > 0) {
		const char *z = memchr(b + n, '\0', got);
		if (z) {
			rc = ema_file_nul_error(path, b, (size_t)(z - b), what);
			goto fail;
		}
		n += got;
		if (n > max) {
			rc = too_large(path, max, hint);
			goto fail;
		}
		if (cap - 1 - n == 0) {
			char *nb = realloc(b, 2 * cap);
			if (!nb) {
				rc = EMA_ERROR(EMA_ENOMEM, "no memory to read %s", path);
				goto fail;
			}
			b = nb;
			cap *= 2;
		}
	}
	if (ferror(f)) {
		rc = EMA_ERROR(EMA_EIO, "%s: cannot read: %s", path, strerror(errno));
		goto fail;
	}
	fclose(f);
	b[n] = '\0';
	*buf = b;
	*len = n;
	return EMA_OK;
fail:
	free(b);
	fclose(f);
	return rc;
}
