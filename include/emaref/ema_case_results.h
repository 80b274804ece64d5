/* ema_case_results.h - what a finished case means to a reader, computed
 * before anything is written: the FFT-peak harmonics of the stored
 * samples (spec §10, the paper's method) and the acceleration RMS values.
 * The writers of output/ema_results.h only format an ema_case and its
 * ema_case_results.
 *
 * Ownership: plain values; nothing to free.
 */
#ifndef EMA_CASE_RESULTS_H
#define EMA_CASE_RESULTS_H

#include "ema_export.h"
#include "ema_run.h"
#include "ema_spec.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Spectral analysis settings, recorded in every output. */
typedef struct ema_fft_opts {
	ema_spec_window window;	/* default rect (the paper) */
	double delta;		/* half-width of the peak search, Hz (2) */
	double t_start;		/* first sample used (t_settle) */
} ema_fft_opts;

/* The peak-search half-width used: o->delta, widened to half the
 * frequency resolution when the record is too short for it (recorded in
 * every output as delta_hz_used). */
EMAREF_API double ema_fft_delta(const ema_case *c, const ema_fft_opts *o);

/* FFT-peak harmonics P[ch][h] and their bin frequencies (f may be NULL)
 * of the samples in [o->t_start, t_end), around h f_b.  EMA_ECONFIG when
 * fewer than two samples lie there. */
EMAREF_API int ema_case_fft(const ema_case *c, const ema_fft_opts *o,
			    double P[EMA_NDOF][EMA_NHARM], double f[EMA_NDOF][EMA_NHARM]);

/* RMS of each acceleration channel over the samples in [t_start, t_end)
 * (all samples when none lies there). */
EMAREF_API void ema_case_rms(const ema_case *c, double t_start, double rms[EMA_NDOF]);

/* The results of a case that run.json reports beside the case itself. */
typedef struct ema_case_results {
	ema_fft_opts fft;		/* the settings used */
	double rms[EMA_NDOF];		/* acceleration RMS over [rms_t_start, t_end) */
	double rms_t_start;		/* fft.t_start, or the first sample's time
					   when no sample lies after it (a run that
					   ends before t_settle: all samples) */
	/* FFT-peak harmonics: computed when the case has its exact harmonics
	 * (harm_ok) and samples, and the samples after fft.t_start allow */
	int fft_ok;
	double fft_P[EMA_NDOF][EMA_NHARM];
	double delta_used;		/* ema_fft_delta() */
} ema_case_results;

/* Fill r for case c with the settings o (r->fft = *o). */
EMAREF_API void ema_case_results_compute(const ema_case *c, const ema_fft_opts *o,
					 ema_case_results *r);

#ifdef __cplusplus
}
#endif

#endif
