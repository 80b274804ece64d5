/* ema_json.c - JSON helpers (ema_json.h). */
#include "ema_json.h"

#include "ema_error.h"
#include "ema_file.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

json_t *ema_json_finite(double x)
{
	return isfinite(x) ? json_real(x) : json_null();
}

json_t *ema_json_load_buffer(const char *buf, size_t len, const char *name, size_t flags)
{
	json_error_t je;
	const char *z = len ? memchr(buf, '\0', len) : NULL;
	json_t *j;

	if (z) {
		ema_file_nul_error(name, buf, (size_t)(z - buf), "JSON");
		return NULL;
	}
	if (!(j = json_loadb(buf, len, flags, &je)))
		EMA_ERROR(EMA_EINPUT, "%s:%d:%d: not valid JSON: %s", name, je.line, je.column,
			  je.text);
	return j;
}

json_t *ema_json_load(const char *path, size_t flags, size_t max)
{
	char *buf;
	size_t len;
	json_t *j;

	if (ema_file_read(path, max ? max : EMA_FILE_MAX_BYTES, "JSON", NULL, &buf, &len))
		return NULL;
	j = ema_json_load_buffer(buf, len, path, flags);
	free(buf);
	return j;
}
