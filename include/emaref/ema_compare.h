/* ema_compare.h - compare another implementation's results with emaref's:
 * samples, exact harmonics or FC of a candidate file against a reference
 * (a shipped reference solution of reference/solutions/, an emaref run
 * directory or run.json, a report's results.json, or a conformance suite
 * reference, emaref-suite-reference/1, reference/suite/).
 *
 * Exchange formats (README "Outputs and their schemas", `emaref compare`):
 *   samples    CSV, a header row with the column names of `emaref simulate`
 *              (a column t and any subset of x_s .. theta_m, v_<q>, a_<q>;
 *              absolute positions), one row per reference sample time
 *              t = n / f_s; lines starting with '#' and empty lines are
 *              skipped; rows after the reference's last sample are ignored
 *              and counted.
 *   harmonics  JSON: run.json (harmonics.exact.<channel> = [P1, P2, P3]),
 *              results.json (cases.<case>.harmonics.exact.<channel>), or a
 *              bare object {"<channel>": [P1, P2, P3], ...};
 *              CSV: header channel,P1,P2,P3 then one row per channel.
 *   fc         JSON: results.json (fc.exact.<channel>) or a bare object
 *              {"<channel>": FC, ...}; CSV: header channel,fc.
 * A shipped reference solution is in the co-moving frame (MODEL_SPEC §1);
 * its positions and velocities are converted to absolute ones (z_n +=
 * eta omega_s t, theta += omega_s t; v_z_n += eta omega_s, v_theta +=
 * omega_s) with its own eta and omega_s, so it compares with simulate's
 * columns.
 *
 * Measures, for every compared quantity (a sample column, a harmonic
 * P_h of a channel, the FC of a channel), with d_i = cand_i - ref_i:
 *   abs    max |d_i|;
 *   rel    samples: max |d_i| / max |ref_i| (relative to the column's
 *          peak, since samples cross zero); harmonics, FC: |d| / |ref|;
 *   rms    max |d_i| / RMS, RMS = sqrt(mean ref_i^2) of the reference
 *          column over the compared samples; for a harmonic the RMS of the
 *          channel's three-harmonic signal, sqrt((P1^2 + P2^2 + P3^2)/2);
 *          undefined (NaN) for FC;
 *   digits significant correct digits in the sense of the IVP Test Set
 *          (Mazzia & Magherini): -log10 max_i |d_i| / (ratio + |ref_i|),
 *          the mixed error with ratio = atol/rtol.  ratio is the
 *          quantity's RMS (samples, harmonics) and 1 for FC unless
 *          opts.scd_ratio > 0 fixes it.  Capped at 17 when d = 0.
 * A quantity is within tolerance when every |d_i| <= max(tol_abs,
 * tol_rel |ref_i|, tol_rms RMS) (defaults 0, 1e-6, 1e-5; tol_rms does not
 * apply to FC).
 *
 * Every reference sample is required: a candidate with fewer rows than the
 * reference, or (unless opts.subset) without one of the reference's
 * columns or channels, is EMA_EINPUT.  A candidate that carries
 * parameters (a run directory, run.json, results.json, a reference
 * solution) must be of the reference's case and parameters (solver.* and
 * simulation.* aside; spall.* aside when both are normal): otherwise
 * EMA_EINPUT naming the first difference.  A candidate without parameters
 * (a CSV, a bare JSON object) is compared and res->params_checked is 0.
 * Numbers are decimal: hexadecimal floats ("0x1p-3") are refused as in
 * configuration.  A samples CSV whose header is a '#' comment (numpy's
 * savetxt header='t,a_y_n') is read with that header.
 *
 * Errors: EMA_EIO (a file cannot be read), EMA_EINPUT (malformed or
 * mismatched input: wrong or duplicate columns, times that are not the
 * reference's, non-numbers, unknown channels, nothing to compare), each
 * message naming the file, and for CSV the line and column (1-based).
 *
 * Ownership: ema_cmp_run() allocates *res, ema_cmp_free() releases it
 * (NULL accepted); ema_cmp_json() returns a new reference.
 */
#ifndef EMA_COMPARE_H
#define EMA_COMPARE_H

#include "ema_export.h"
#include <stddef.h>

#include <jansson.h>

#ifdef __cplusplus
extern "C" {
#endif

enum ema_cmp_quantity {
	EMA_CMP_AUTO = 0,	/* from the candidate: a CSV with a t column,
				   or a directory: samples; triples:
				   harmonics; scalars: fc */
	EMA_CMP_SAMPLES,
	EMA_CMP_HARMONICS,
	EMA_CMP_FC
};
EMAREF_API const char *ema_cmp_quantity_name(enum ema_cmp_quantity q);
/* 0 or EMA_ECONFIG for an unknown name. */
EMAREF_API int ema_cmp_quantity_parse(const char *s, enum ema_cmp_quantity *q);

typedef struct ema_cmp_opts {
	enum ema_cmp_quantity quantity;
	double tol_rel;		/* 1e-6 */
	double tol_abs;		/* 0 */
	double tol_rms;		/* 1e-5 */
	double scd_ratio;	/* <= 0: RMS (samples, harmonics), 1 (FC) */
	const char *ref_case;	/* case of a results.json ("normal") */
	int subset;		/* 1: the candidate may give a subset of the
				   reference's columns (channels); 0 (default):
				   every one is required.  Rows: always all. */
	double window;		/* > 0: only the reference samples with t < window
				   (every one of them required); 0: all */
	int fft;		/* a suite reference (emaref-suite-reference/1):
				   its FFT-peak harmonics and FC instead of the
				   exact ones */
} ema_cmp_opts;
EMAREF_API void ema_cmp_opts_default(ema_cmp_opts *o);

#define EMA_CMP_DIGITS_MAX 17.0
/* Fewest sample rows a samples candidate may have. */
#define EMA_CMP_MIN_ROWS 2

typedef struct ema_cmp_item {
	char name[48];		/* "a_y_n", "y_n P2", "y_n" */
	size_t count;		/* values compared */
	double ref, cand;	/* at the largest |d| */
	double t_worst;		/* samples: its time (NaN otherwise) */
	double abs_err, rel_err, rms, rms_err;
	double ratio;		/* atol/rtol of the mixed error */
	double digits;
	int pass;
	/* the tolerance that decided: at the value with the largest
	 * |d| / limit, the term of max(tol_abs, tol_rel |ref|, tol_rms RMS)
	 * that was the limit ("abs", "rel", "rms"), the limit and the ratio */
	char decided_by[8];
	double limit, margin;
	int comoving;		/* a position or velocity that matches the
				   reference once the nominal motion is added */
} ema_cmp_item;

typedef struct ema_cmp_result {
	enum ema_cmp_quantity quantity;
	char ref_kind[32];	/* reference-solution, run, results, samples */
	char ref_file[8200];	/* the file the reference values came from */
	char cand_file[4096];
	char ref_case[16];	/* "normal", "faulty" ("" unknown) */
	char cand_case[16];	/* "" when the candidate carries no parameters */
	int params_checked;	/* the candidate's parameters equal the reference's */
	ema_cmp_opts opts;
	size_t n_rows;		/* samples compared */
	size_t n_ignored;	/* candidate rows after the reference window */
	size_t n;
	ema_cmp_item *items;
	int all_pass;
	size_t n_fail;
	double min_digits;
} ema_cmp_result;

/* Compare candidate cand with reference ref (file or directory).
 * Returns 0 (the comparison was made; see res->all_pass) or an error
 * (nothing allocated). */
EMAREF_API int ema_cmp_run(const char *ref, const char *cand, const ema_cmp_opts *o,
			   ema_cmp_result **res);
/* One reference, many candidates (a regression suite, a fuzzer): the
 * reference is read once by ema_cmp_ref_open() (its JSON now, its samples
 * on the first samples comparison) and each ema_cmp_run_ref() compares one
 * candidate with it, exactly as ema_cmp_run() does.  The case of a
 * results.json is chosen at open (o->ref_case); the other options are
 * those of each run.  ema_cmp_ref_close(NULL) is a no-op. */
typedef struct cmp_ref ema_cmp_ref;
EMAREF_API int ema_cmp_ref_open(const char *ref, const ema_cmp_opts *o, ema_cmp_ref **r);
EMAREF_API int ema_cmp_run_ref(ema_cmp_ref *r, const char *cand, const ema_cmp_opts *o,
			       ema_cmp_result **res);
EMAREF_API void ema_cmp_ref_close(ema_cmp_ref *r);
EMAREF_API void ema_cmp_free(ema_cmp_result *r);

/* The result as JSON (schema emaref-compare/1). */
EMAREF_API json_t *ema_cmp_json(const ema_cmp_result *r);

#define EMA_COMPARE_SCHEMA "emaref-compare/1"

#ifdef __cplusplus
}
#endif

#endif
