/* ema_limits.h - bounds on what a run may allocate, checked before it does.
 *
 * A run stores t_end * sample_rate + 2 samples of 1 + 3 * 8 doubles (an
 * ema_case); both numbers come from the user, so the count is computed
 * in double precision, compared with the bound, and only then converted
 * to size_t (a cast of a double above SIZE_MAX is undefined behaviour and
 * a product that wraps allocates too little).  The bound is
 * EMA_MAX_SAMPLES_DEFAULT samples (about 2 GB of samples), or the value
 * of the environment variable EMAREF_MAX_SAMPLES when it is a positive
 * number.  Every failure is EMA_ECONFIG (exit 2) naming the keys.
 */
#ifndef EMA_LIMITS_H
#define EMA_LIMITS_H

#include <stddef.h>

#define EMA_MAX_SAMPLES_DEFAULT 1e7
/* Steps of a fixed-step run (solver.method = rk45-fixed): t_end /
 * fixed_step is bounded so that a tiny step is refused up front. */
#define EMA_MAX_FIXED_STEPS 1e8
/* Balls in the loaded arc (2 pi loaded_turns / ball_spacing_angle): the
 * model allocates and loops over every one (the paper's case has 119). */
#define EMA_MAX_BALLS 1e5

/* The sample bound in force (EMAREF_MAX_SAMPLES or the default). */
double ema_max_samples(void);

/* n = ceil(t_end * rate) + 2 samples, after checking that t_end >= 0 and
 * rate > 0 are finite and the count is within ema_max_samples().
 * what names the caller in the message ("simulate"; NULL: nothing). */
int ema_sample_count(double t_end, double rate, const char *what, size_t *n);

/* a * b without wrapping; EMA_ENOMEM naming what when it would. */
int ema_mul_size(size_t a, size_t b, const char *what, size_t *out);

#endif
