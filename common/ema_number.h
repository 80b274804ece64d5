/* ema_number.h - the one reader of a number written as text, shared by the
 * configuration reader (reference/ema_params_ini.c) and the command line
 * (validation/cli/): the whole token must be a decimal number as strtod()
 * reads it ("-1.5e-3", "inf", "nan"), never a hexadecimal float ("0x1p3")
 * nor a number followed by anything ("4mm", "1e-9x").  The caller decides
 * which of the classes below it accepts. */
#ifndef EMA_NUMBER_H
#define EMA_NUMBER_H

#ifdef __cplusplus
extern "C" {
#endif

enum ema_number_class {
	EMA_NUMBER_OK = 0,	/* a finite double, normal or zero */
	EMA_NUMBER_SYNTAX,	/* not a whole decimal token (empty, junk, hex) */
	EMA_NUMBER_UNDERFLOW,	/* nonzero, below the smallest normal double */
	EMA_NUMBER_OVERFLOW,	/* beyond the largest double */
	EMA_NUMBER_NAN,		/* "nan" */
	EMA_NUMBER_INF		/* "inf", "-infinity" */
};

/* Read s.  *v is strtod()'s value for every class but EMA_NUMBER_SYNTAX
 * (where it is 0); returns the class. */
enum ema_number_class ema_number_parse(const char *s, double *v);

#ifdef __cplusplus
}
#endif

#endif
