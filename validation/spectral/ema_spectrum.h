/* ema_spectrum.h - the one spectral pipeline of a measured record:
 * record -> spectrum -> peaks -> FC (spec §10, the paper's method), with
 * the checks a user's files need.  `emaref spectrum` is a front end to it;
 * any producer of a record or a spectrum (a simulation's samples) can run
 * the same steps.
 *
 * Input.  Either time records (CSV, ema_record.h) or amplitude spectra
 * (CSV: a frequency column and one amplitude column per channel, the unit
 * and whether the amplitude is one-sided peak or RMS stated by options or by
 * "# unit:" and "# amplitude:" comments in the file; RMS amplitudes are
 * converted to peak by sqrt 2 so that every number downstream is a one-sided
 * peak amplitude).
 *
 * Time record, per record and channel: keep the samples with
 * t_start <= t < t_end; optionally wavelet-denoise (ema_spec_wavelet_denoise);
 * optionally replace the signal by its band-passed Hilbert envelope
 * (ema_spec_envelope); then the one-sided amplitude spectrum with the chosen
 * window (mean removed, 2|X_k|/sum w), zero-padded to zero_pad times the
 * record length when asked (bins at fs/(zero_pad n): a line between the
 * unpadded bins is read closer to its height; the resolution fs/n is
 * unchanged).  A channel constant over the analysed range is dead: with one
 * channel, or when it is the channel f_b is searched on, that is an error;
 * otherwise a warning, and its lines, background ratios and FC are not
 * computed (null in the JSON).
 *
 * Peaks (the same rule for every input, on the frequency grid f_k of the
 * spectrum, uniform or not):
 *   f_b: given, or the strongest point with lo <= f_k <= hi (f_k > 0) of
 *        the f_b channel (default the first), refined by the vertex of the
 *        parabola through the log-amplitudes of that point and its two
 *        neighbours (clamped to half the spacing on either side; not applied
 *        at the spectrum's ends or next to a zero).  The raw point is kept
 *        as fb_bin.  A maximum on the first or last point of the band is
 *        flagged (warning): the true line may lie outside it.
 *        With a second (faulty) record, f_b is searched on the faulty one
 *        and the same f_b is used for both (Eq. (34) compares amplitudes at
 *        one frequency).
 *   P_h: the largest amplitude with |f_k - h f_b| <= delta (4 DBL_EPSILON
 *        relative slack), at the point peak_bin.
 *   background: the median amplitude with |f_k - h f_b| <= bg; the
 *        background ratio P_h / median is not finite when the median is 0
 *        and is then reported as missing with a warning, never as inf.
 *   FC (Eq. (34)) per channel from P_1..P_3 of the normal (first) and
 *        faulty (second) record.
 * Checks on a spectrum input: frequencies strictly increasing (reader),
 * uniform or not (stated; a warning when not), largest spacing against
 * delta (an error above 2 delta, when a harmonic could fall between two
 * points; a warning above delta).
 * Envelope band: the upper edge is capped at a record's Nyquist frequency
 * with a warning; with two records whose capped bands differ the run is
 * refused (EMA_ECONFIG), since FC would compare different signals.
 *
 * Ownership: ema_spectrum_run() allocates the result, freed by
 * ema_spectrum_free() (NULL accepted); the result keeps pointers to the
 * option strings, which must outlive it.
 * Errors: EMA_ECONFIG (options), EMA_EINPUT / EMA_EIO (records),
 * EMA_ENOMEM; the message names the record and the value.
 */
#ifndef EMA_SPECTRUM_H
#define EMA_SPECTRUM_H

#include "ema_record.h"
#include "ema_spec.h"

#include <stddef.h>
#include <stdio.h>

#define EMA_SPECTRUM_SCHEMA_VERSION 2
#define EMA_SPECTRUM_MAX_PAD 64
#define EMA_SPECTRUM_MIN_SAMPLES 16

typedef enum ema_spectrum_amp {
	EMA_SPECTRUM_AMP_UNSTATED = 0,
	EMA_SPECTRUM_AMP_PEAK = 1,	/* one-sided peak amplitude */
	EMA_SPECTRUM_AMP_RMS = 2	/* one-sided RMS amplitude (peak / sqrt 2) */
} ema_spectrum_amp;

typedef struct ema_spectrum_opts {
	const char *input, *faulty;	/* paths; faulty may be NULL */
	int input_kind;			/* enum ema_record_kind, both files */
	const char *channels;		/* NULL: every channel */
	const char *fb_channel;		/* NULL: the first */
	double rate;			/* time records without time column */
	int fb_given;
	double fb;
	double lo, hi;			/* search band when !fb_given */
	int refine;			/* parabolic refinement of f_b */
	ema_spec_window win;
	double delta;			/* harmonic half-width (Hz) */
	int nharm;			/* >= 1 (>= 3 with faulty) */
	int denoise, wav_member, wav_levels;
	int envelope;
	double env_lo, env_hi;
	double t_start, t_end;		/* t_end = INFINITY: to the end */
	double bg;			/* background half-width (Hz) */
	int zero_pad;			/* 1 = none, else transform length factor */
	double max_abs;			/* 0 = EMA_RECORD_MAX_ABS */
	size_t max_bytes;		/* 0 = EMA_RECORD_MAX_BYTES */
	ema_spectrum_amp amp_kind;	/* spectrum input: stated or from header */
	const char *unit;		/* NULL: from the header / unstated */
} ema_spectrum_opts;

/* Defaults: rect window, delta 2 Hz, 3 harmonics, bg 25 Hz, refinement on,
 * t_end = INFINITY, zero_pad 1. */
void ema_spectrum_opts_init(ema_spectrum_opts *o);

typedef struct ema_spectrum_harm {
	double target;		/* h f_b */
	double peak_bin;	/* frequency of the point holding P_h */
	double amp;		/* P_h (one-sided peak) */
	double bgmed;		/* background median */
	double ratio;		/* amp / bgmed, NAN when not defined */
} ema_spectrum_harm;

typedef struct ema_spectrum_rec {
	const char *label;	/* "input" or "faulty" */
	ema_record *rec;
	size_t i0, n;		/* time: first analysed sample, count */
	size_t nbins;		/* points of the spectrum */
	double *f;		/* nbins frequencies (Hz) */
	double df;		/* point spacing (mean for a spectrum input) */
	double resolution;	/* time: fs / n; spectrum: largest spacing */
	int uniform;
	double *amp;		/* nchan x nbins, the analysed spectrum */
	double *amp_raw;	/* with envelope: the amplitude spectrum */
	double fb, fb_bin, fb_bin_amp;
	int fb_chan, fb_edge;	/* fb_edge: -1 lower, +1 upper edge, 0 */
	double env_lo, env_hi;	/* envelope band used */
	int blue, wav_levels;
	size_t wav_padded;
	double *sigma, *lambda;	/* nchan, denoising */
	int *dead;		/* nchan: constant channel */
	ema_spectrum_harm *harm;	/* nchan x nharm */
	ema_spectrum_amp amp_in;	/* spectrum input: as stated */
	const char *unit;	/* points into the record or the options */
	const char *spec_kind;	/* spectrum input: its "# kind:" or NULL */
} ema_spectrum_rec;

typedef struct ema_spectrum_result {
	int nrec;
	ema_spectrum_rec rec[2];
	double *fc;		/* input nchan values, NAN when not computed */
	const char *fb_source;	/* "given", "search on input", "search on faulty" */
	size_t nwarn;
	char **warnings;
} ema_spectrum_result;

/* Run the pipeline on the files o->input (and o->faulty).  Returns 0 and
 * *res, or an error with *res = NULL. */
int ema_spectrum_run(const ema_spectrum_opts *o, ema_spectrum_result **res);
/* The same on records already in memory (a simulation's samples put into
 * an ema_record of kind o->input_kind; faulty may be NULL, else it holds
 * the input's channels in the same order; o->input, o->faulty,
 * o->channels, o->rate, o->max_abs, o->max_bytes are not used).  Takes
 * ownership of both records: they are freed with *res, or before
 * returning an error. */
int ema_spectrum_run_records(const ema_spectrum_opts *o, ema_record *input,
			     ema_record *faulty, ema_spectrum_result **res);
void ema_spectrum_free(ema_spectrum_result *res);

/* The peak rule on an arbitrary increasing grid f[0..n-1] (ema_spec's
 * functions are the same rule on the uniform grid k df). */
/* Largest a[k] with |f[k] - target| <= delta; EMA_ECONFIG when none. */
int ema_spectrum_peak(const double *f, const double *a, size_t n,
		      double target, double delta, double *amp,
		      double *f_peak);
/* Strongest a[k] with lo <= f[k] <= hi and f[k] > 0, refined when asked
 * (see above); *edge -1/+1 when it is the band's first/last point. */
int ema_spectrum_find(const double *f, const double *a, size_t n, double lo,
		      double hi, int refine, double *fb, double *f_bin,
		      double *a_bin, int *edge);
/* Median of a[k] with |f[k] - target| <= halfwidth. */
int ema_spectrum_background(const double *f, const double *a, size_t n,
			    double target, double halfwidth, double *median);

/* Writers (ema_spectrum_out.c).  The text summary to f; DIR/spectrum.json
 * (schema "emaref-spectrum", version EMA_SPECTRUM_SCHEMA_VERSION),
 * DIR/spectrum.csv (the input record's analysed spectrum: "# key: value"
 * header comments stating the kind - amplitude or envelope spectrum -, the
 * window, the band, the resolution, the amplitude convention and unit; then
 * f_hz and one column per channel) and DIR/spectrum_faulty.csv; with
 * figures != 0 also the figures <name>.gp/.dat/.svg (ema_plot.h): the
 * analysed spectrum ("envelope" or "amplitude") over 0 .. (nharm + 1/2)
 * f_b + bg with h f_b marked and labelled with P_h and its background ratio,
 * normal and faulty overlaid, one panel per channel; with the envelope also
 * "amplitude", the full-band amplitude spectrum (max-hold reduced to at most
 * EMA_SPECTRUM_FIG_POINTS points per series) with the envelope band marked.
 * A figure that cannot be rendered (no gnuplot) is a warning added to the
 * result (its .gp and .dat are still written) and is not an error.
 * Outputs are written atomically (ema_io). */
#define EMA_SPECTRUM_FIG_POINTS 4000
void ema_spectrum_print(FILE *f, const ema_spectrum_opts *o,
			const ema_spectrum_result *r);
int ema_spectrum_write(const ema_spectrum_opts *o, ema_spectrum_result *r,
		       const char *dir, int figures);

#endif
