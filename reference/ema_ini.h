/* ema_ini.h - the configuration file's INI rules for any other INI input
 * (reference/ema_ini_text.c; private: the uq ranges reader uses it).
 */
#ifndef EMA_INI_H
#define EMA_INI_H

/* Any other INI input (the uq ranges file) read with the configuration
 * file's rules: the checks of ema_params_load (a regular file of at most
 * EMA_CONFIG_MAX_BYTES, lines within EMA_INI_MAX_LINE, no NUL byte, CR or
 * BOM, no indented continuation line, no repeated section), a key given
 * twice in one section refused, and fn called for every key with the line
 * it is on and the line of its section's header (0 before any).  fn returns 0 to go on or an ema_status (its error recorded),
 * which ends the read and is returned; else EMA_ECONFIG naming file:line,
 * EMA_EIO, EMA_ENOMEM. */
typedef int (*ema_ini_fn)(void *ctx, const char *section, const char *key,
			  const char *value, int line, int section_line);
int ema_ini_read(const char *path, ema_ini_fn fn, void *ctx);
/* A finite decimal number as a configuration value is written ("-1.5e-3";
 * not "0x1p24", "inf", "1e999", "" or trailing text): 0 and *v, else -1. */
int ema_ini_number(const char *s, double *v);

#endif
