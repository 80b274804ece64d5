/* ema_json.h - JSON helpers shared by every writer (jansson). */
#ifndef EMA_JSON_H
#define EMA_JSON_H

#include <jansson.h>
#include <stddef.h>

/* x as a JSON real when finite, else null (JSON has no NaN or inf).
 * Returns a new reference. */
json_t *ema_json_finite(double x);

/* The JSON file path (jansson's json_loadb with flags, e.g.
 * JSON_REJECT_DUPLICATES), read whole through ema_file_read with at most
 * max bytes (0: EMA_FILE_MAX_BYTES).  NULL with the error recorded: EMA_EIO
 * (cannot open or read, a directory), EMA_EINPUT ("path:LINE:COLUMN: not
 * valid JSON: ...", a NUL byte, too large), EMA_ENOMEM. */
json_t *ema_json_load(const char *path, size_t flags, size_t max);

/* The same for a text in memory (len bytes; name in the messages). */
json_t *ema_json_load_buffer(const char *buf, size_t len, const char *name, size_t flags);

#endif
