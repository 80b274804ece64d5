/* ema_results.h - what a finished case means to a reader: FFT-peak
 * harmonics of the stored samples (spec §10, paper method), RMS values,
 * the run.json document, and samples.csv.
 *
 * Ownership: JSON values returned are new references (json_decref them).
 */
#ifndef EMA_RESULTS_H
#define EMA_RESULTS_H

#include "ema_run.h"
#include "ema_spec.h"

#include <jansson.h>

#define EMA_RUN_SCHEMA "emaref-run/1"

/* Spectral analysis settings, recorded in every output. */
typedef struct ema_fft_opts {
	ema_spec_window window;	/* default rect (the paper) */
	double delta;		/* half-width of the peak search, Hz (2) */
	double t_start;		/* first sample used (t_settle) */
} ema_fft_opts;

/* The peak-search half-width used: o->delta, widened to half the
 * frequency resolution when the record is too short for it (recorded in
 * every output as delta_hz_used). */
double ema_fft_delta(const ema_case *c, const ema_fft_opts *o);

/* FFT-peak harmonics P[ch][h] and their bin frequencies (f may be NULL)
 * of the samples in [o->t_start, t_end), around h f_b.  EMA_ECONFIG when
 * fewer than two samples lie there. */
int ema_case_fft(const ema_case *c, const ema_fft_opts *o,
		 double P[EMA_NDOF][EMA_NHARM], double f[EMA_NDOF][EMA_NHARM]);

/* RMS of each acceleration channel over the samples in [t_start, t_end)
 * (all samples when none lies there). */
void ema_case_rms(const ema_case *c, double t_start, double rms[EMA_NDOF]);

/* Array of three numbers. */
json_t *ema_json_triple(const double v[EMA_NHARM]);

/* The run.json document of a case (parameters with provenance, profile
 * and errata, solver and tolerances, statistics, wall time, the event
 * phases of §7, the initial state, and the exact and FFT harmonics when
 * the run covers t_settle plus a whole period). */
json_t *ema_case_json(const ema_case *c, const ema_fft_opts *o);

/* Write DIR/samples.csv (t, positions, velocities, accelerations, %.17g)
 * and DIR/run.json atomically. */
int ema_case_write(const ema_case *c, const ema_fft_opts *o, const char *dir);

/* json_dump_file with 17 significant digits, atomically. */
int ema_json_write(json_t *j, const char *path);

#endif
