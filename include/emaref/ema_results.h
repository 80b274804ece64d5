/* ema_results.h - the run.json document and samples.csv of a finished
 * case: formatting only; the FFT-peak harmonics and RMS values they report
 * are computed before, into an ema_case_results (run/ema_case_results.h).
 *
 * Ownership: JSON values returned are new references (json_decref them).
 */
#ifndef EMA_RESULTS_H
#define EMA_RESULTS_H

#include "ema_export.h"
#include "ema_case_results.h"
#include "ema_run.h"

#include <jansson.h>

#ifdef __cplusplus
extern "C" {
#endif

#define EMA_RUN_SCHEMA "emaref-run/1"

/* Array of three numbers. */
EMAREF_API json_t *ema_json_triple(const double v[EMA_NHARM]);

/* The run.json document of case c with its results r (parameters with
 * provenance, profile and errata, solver and tolerances, statistics, wall
 * time, the event phases of §7, the initial state, the acceleration RMS,
 * and the exact and FFT harmonics when the run covers t_settle plus a
 * whole period). */
EMAREF_API json_t *ema_case_json(const ema_case *c, const ema_case_results *r);

/* Write DIR/samples.csv (t, positions, velocities, accelerations, %.17g)
 * and DIR/run.json atomically. */
EMAREF_API int ema_case_write_results(const ema_case *c, const ema_case_results *r,
				      const char *dir);
/* ema_case_results_compute() with the settings o, then
 * ema_case_write_results(). */
EMAREF_API int ema_case_write(const ema_case *c, const ema_fft_opts *o, const char *dir);

/* json_dump_file with 17 significant digits, atomically. */
EMAREF_API int ema_json_write(json_t *j, const char *path);

#ifdef __cplusplus
}
#endif

#endif
