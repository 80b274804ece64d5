/* ema_verify.h - the verification report: how accurate is every number
 * emaref publishes (issue 6).
 *
 * Sections (each written to verification.{json,md,html} with gnuplot
 * figures in DIR/figures):
 *   1. code verification: fixed-step order of accuracy (>= 5 halvings,
 *      least-squares slope of log error against log h) of rk45, radau5 and
 *      the MPFR extrapolation integrator (fixed column k = 3, order 6) on a
 *      toy problem with an exact solution and on an event-free window of
 *      the paper case (error: the difference of successive solutions in
 *      the tolerance scales, so no reference is needed); the paper's
 *      rk45-fixed across events, reported, not asserted;
 *   2. tolerance proportionality: error against the shipped MPFR
 *      reference solution (largest |d|/RMS over the 8 accelerations) as a
 *      function of rtol, rk45 and radau5;
 *   3. work-precision: the same error against right-hand-side evaluations
 *      and wall time (median of repeated runs);
 *   4. solution verification: exact and FFT-peak harmonics and FC of every
 *      channel over a tolerance-refinement sequence (rk45), observed
 *      convergence, Richardson estimate; u_num = Roache's GCI plus the
 *      measured rounding floor (jittered reruns, ema_jitter.h);
 *   5. the paper's numerical setup (rk45-fixed, h = 1/f_s) against the
 *      finest solution;
 *   6. on the MPFR harmonics' window: coverage of u_num (>= 95 % of the
 *      quantities of every run within u_num, none beyond 3 u_num) and the
 *      cross-solver agreement matrix (rk45, radau5 at two tolerances; every
 *      pair must pass), both asserted;
 *   7. summary: each published quantity as value +- u_num.
 *
 * Ownership: nothing is returned that the caller must free.
 */
#ifndef EMA_VERIFY_H
#define EMA_VERIFY_H

#define EMA_VERIFY_SCHEMA "emaref-verification/1"

enum { EMA_VERIFY_ORDER = 1, EMA_VERIFY_TOLERANCE = 2, EMA_VERIFY_PUBLISHED = 4 };

typedef struct ema_verify_opts {
	int quick;		/* reduced set for CI */
	const char *out;	/* output directory */
	const char *reference;	/* shipped reference-normal.json */
	int repeats;		/* timing repeats (0: 5, quick 1) */
	/* the sections to run (0: all): EMA_VERIFY_ORDER, _TOLERANCE,
	 * _PUBLISHED; a subset is for memory checks of the library under
	 * Valgrind, and its report says which sections it holds */
	unsigned sections;
	void (*progress)(void *ctx, const char *what);
	void *ctx;
} ema_verify_opts;

typedef struct ema_verify_summary {
	int checks, failed;	/* asserted checks and how many failed */
	char first_failure[1024];
	double wall_s;
} ema_verify_summary;

/* Run every section and write the outputs.  Returns 0 (see s->failed for
 * the checks) or an error status (a run failed, a file could not be
 * written, the reference could not be read). */
int ema_verify_run(const ema_verify_opts *o, ema_verify_summary *s);

#endif
