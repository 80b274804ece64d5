/* ema_json.h - JSON helpers shared by every writer (jansson). */
#ifndef EMA_JSON_H
#define EMA_JSON_H

#include <jansson.h>

/* x as a JSON real when finite, else null (JSON has no NaN or inf).
 * Returns a new reference. */
json_t *ema_json_finite(double x);

#endif
