/* ema_params_table.h - private to reference/ema_params*.c and
 * reference/ema_hertz.c: the layout of a row of the parameter table
 * (ema_params.c) and the raw access to the value a row describes.  Not
 * installed; the public interface is ema_params.h.
 */
#ifndef EMA_PARAMS_TABLE_H
#define EMA_PARAMS_TABLE_H

#include "ema_params.h"

#include <gsl/gsl_math.h>		/* M_PI, M_SQRT2 */
#include <stddef.h>
#include <string.h>

/* A row of the table: the public descriptor, then the private layout. */
enum text_kind { TEXT_NONE, TEXT_ENUM, TEXT_STRING, TEXT_ERRATUM };
typedef struct param_row {
	ema_param_desc pub;
	enum ema_param_kind kind;
	size_t offset;			/* of the value in ema_params */
	double def;			/* default (enum: index into names) */
	double lo, hi;			/* allowed range */
	int lo_open, hi_open;		/* 1: the bound itself is excluded */
	const char *const *names;	/* TEXT values, NULL-terminated */
	enum text_kind text;
} param_row;

#define OFF(field) offsetof(ema_params, field)

#define PI M_PI

/* The table (ema_params.c), in INI order, and its length. */
extern const param_row ema_param_rows[];
extern const size_t ema_param_nrows;
#define NROWS ema_param_nrows

/* ---- raw access ----------------------------------------------------- */

static inline double *dbl_at(ema_params *p, const param_row *r)
{
	return (double *)(void *)((char *)p + r->offset);
}

static inline const double *cdbl_at(const ema_params *p, const param_row *r)
{
	return (const double *)(const void *)((const char *)p + r->offset);
}

static inline int int_get(const ema_params *p, const param_row *r)
{
	int v;
	memcpy(&v, (const char *)p + r->offset, sizeof v);
	return v;
}

static inline void int_put(ema_params *p, const param_row *r, int v)
{
	memcpy((char *)p + r->offset, &v, sizeof v);
}

/* Read the configuration file path whole into *text (malloc'ed,
 * NUL-terminated, *len bytes) after checking every line: at most
 * EMA_INI_MAX_LINE characters, no NUL byte, CR or leading BOM, no
 * indented (continuation) line, section headers "[name]" with at most a
 * comment after them and no section twice.  EMA_ECONFIG naming
 * file:line, or EMA_EIO (ema_ini_text.c). */
int ema_ini_text_read(const char *path, char **text, size_t *len);

/* The checks of a derived set (ema_params_bounds.c): every quantity
 * finite, the preload deflection below the ball diameter, the samples and
 * fixed steps of a run within ema_limits.h.  EMA_ECONFIG naming the keys. */
int ema_params_check_derived(const ema_params *p, const ema_derived *d);

/* Errata follow the profile where the user did not set them. */
void ema_params_resolve_errata(ema_params *p);

#endif
