/* ema_conformance.h - the conformance suite for other implementations
 * (issue 23): the case format emaref-case/1, the references of a case, and
 * the runner that scores a candidate implementation on every case of a
 * suite (reference/suite/README.md is the protocol for candidate authors).
 *
 * A case (one JSON file, schema emaref-case/1, reference/suite/schemas/)
 * holds every parameter and derived value with its unit (as `emaref params
 * --json`), the profile, errata and fault, and what is asked: the samples
 * t = n / f_s in [0, ask.samples.t_end), the exact harmonics over
 * [t_settle, t_settle + T_b], their FFT-peak form (MODEL_SPEC §10) and, for
 * a faulty case, FC against its normal companion; or, for an
 * expected_outcome "diverged" case, only that the run diverges.  It states
 * a default tolerance per quantity.
 *
 * The references of a case (DIR/<id>/reference.json with samples.csv beside
 * it, schema emaref-suite-reference/1) come from two emaref integrators
 * (primary and check); each quantity's u_ref is max |primary - check|, an
 * estimate of the reference's own error, and a case tolerance tighter than
 * EMA_CONF_TOL_UREF u_ref is refused.  The samples are then replaced by
 * those of the MPFR integrator, with their u_ref from a coarser MPFR run
 * (ema_conf_mp_samples, `make suite`).
 *
 * The candidate writes into its output folder any of samples.csv,
 * harmonics.json, harmonics_fft.json, fc.json, fc_fft.json and status.json
 * ({"outcome": "diverged"}); a missing file is "not attempted".
 *
 * Library code: nothing printed; errors through ema_error.h.
 * Ownership: ema_conf_case_load() fills a caller's ema_conf_case, released
 * by ema_conf_case_free(); ema_conf_run() allocates *res, freed by
 * ema_conf_result_free() (NULL accepted).
 */
#ifndef EMA_CONFORMANCE_H
#define EMA_CONFORMANCE_H

#include "ema_compare.h"
#include "ema_params.h"
#include "ema_run.h"

#include <jansson.h>
#include <stddef.h>

#define EMA_CASE_SCHEMA "emaref-case/1"
#define EMA_CONF_REF_SCHEMA "emaref-suite-reference/1"
#define EMA_CONF_SCHEMA "emaref-conformance/1"
/* a case's run ends this fraction of T_b after t_settle + T_b, so that
 * the one period of its harmonics lies inside the run whatever rounding */
#define EMA_CONF_PERIOD_MARGIN 1e-6
/* a tolerance must be at least this many times the reference's u_ref */
#define EMA_CONF_TOL_UREF 2.0

/* The quantities a case asks for, in the order of every table. */
enum ema_conf_q {
	EMA_CONF_SAMPLES,
	EMA_CONF_HARMONICS,
	EMA_CONF_HARMONICS_FFT,
	EMA_CONF_FC,
	EMA_CONF_FC_FFT,
	EMA_CONF_OUTCOME,	/* a case expected to diverge: status.json */
	EMA_CONF_NQ
};
/* "samples", "harmonics", ..., "outcome" and the candidate's file of each */
const char *ema_conf_q_name(int q);
const char *ema_conf_q_file(int q);

/* A tolerance as compare applies it: |d| <= max(abs, rel |ref|, rms RMS). */
typedef struct ema_conf_tol {
	double rel, abs, rms;
} ema_conf_tol;

typedef struct ema_conf_case {
	char path[4096];
	char id[64];
	char description[256];
	char companion[64];	/* the normal companion of a faulty case, "" */
	int faulty;
	int diverges;		/* expected_outcome "diverged" */
	int method_required;	/* the case asks for solver.method itself */
	int relax;		/* ema_conf_reference: raise a default tolerance
				   the reference cannot resolve to the next
				   decade that it does (noted in the case's
				   tolerance_notes, the case file rewritten) */
	int relaxed;		/* it did */
	double t_samples;	/* samples t = n / f_s < t_samples */
	int asks[EMA_CONF_NQ];
	ema_conf_tol tol[EMA_CONF_NQ];
	ema_params p;		/* from the case's parameters, derived */
	ema_derived d;
	json_t *doc;		/* the case file */
} ema_conf_case;

/* Read and check a case file: schema, id, every parameter (through the
 * parameter table's checks, named "FILE: params.parameters.KEY"), the
 * derived values recomputed and compared with the file's (a relative
 * difference above 1e-12 is an error naming the key), the ask and the
 * tolerances (finite, >= 0).  0, EMA_EIO or EMA_EINPUT (the file and key
 * named); c is then to be freed with ema_conf_case_free in every case. */
int ema_conf_case_load(const char *path, ema_conf_case *c);
void ema_conf_case_free(ema_conf_case *c);
/* A case's parameters for a run: p, d from the case, simulation.t_end set
 * to cover the samples and one whole period after t_settle. */
void ema_conf_case_run_params(const ema_conf_case *c, ema_params *p);

/* A new case document for the parameter set p (derived d): id, one-line
 * description, companion id (faulty: required; "" otherwise), expected
 * divergence, whether the method is part of the question, and the default
 * tolerances.  Returns a new reference or NULL (error recorded). */
json_t *ema_conf_case_new(const ema_params *p, const ema_derived *d, const char *id,
			  const char *description, const char *companion, int diverges,
			  int method_required);

/* The references of case c into dir (dir/reference.json, dir/samples.csv):
 * the primary run (method primary at rtol, the case's solver when it
 * requires one) and the check run (check at rtol_check).  A faulty case's
 * FC needs its companion's reference (companion_ref: its reference.json,
 * NULL for a normal case).  The case's tolerances are checked against
 * EMA_CONF_TOL_UREF u_ref (EMA_ECONFIG naming the quantity, or with
 * cc->relax raised to the next decade that passes and stated).  *wall_s: the
 * wall time.  0 or an error. */
typedef struct ema_conf_ref_opts {
	const char *primary, *check;	/* "dop853", "rk45" */
	double rtol, rtol_check;	/* 1e-13, 1e-13 */
} ema_conf_ref_opts;
void ema_conf_ref_opts_default(ema_conf_ref_opts *o);
int ema_conf_reference(ema_conf_case *c, const char *companion_ref,
		       const ema_conf_ref_opts *o, const char *dir, double *wall_s);

/* A suite folder (ema_conf_suite.c): the references of every case of
 * suite/cases/ (only: that id; NULL all) into suite/refs/<id>/, companions
 * first; *made: how many.  Then the manifest suite/manifest.json with the
 * SHA-256 of every file, revision (NULL: "unknown"), the agreeing digits
 * and wall time of each reference; a case without a reference is listed
 * as missing.  0 or an error. */
int ema_conf_make_references(const char *suite, const char *only,
			     const ema_conf_ref_opts *o, int relax, int *made);
int ema_conf_manifest(const char *suite, const char *revision);
/* The case files of the suite in manifest order into *files (n strings;
 * the caller frees each and the array).  0 or an error. */
int ema_conf_suite_files(const char *suite, char ***files, size_t *n);

/* ---- MPFR samples (ema_conf_mpfr.c) ---------------------------------- */

/* The samples of record from the MPFR integrator (solvers/ema_mp_ode.h,
 * "mpfr-gbs", binary64 parameter set): two runs over the samples window,
 * the reference at (bits, rtol) and a coarser check at (bits_check,
 * rtol_check); the reference's samples replace dir/samples.csv (the
 * exact and FFT harmonics and FC stay those of ema_conf_reference, made
 * first), and the samples' u_ref and agreeing digits are compare's of the
 * check against the reference (an estimate, not a bound).  min_digits:
 * fewer agreeing digits is EMA_ETOL. */
typedef struct ema_conf_mp_opts {
	long bits, bits_check;		/* 120, 96 */
	double rtol, rtol_check;	/* 1e-22, 1e-21 */
	double min_digits;		/* 15 */
	const char *revision;		/* recorded with the samples; NULL "unknown" */
} ema_conf_mp_opts;
void ema_conf_mp_opts_default(ema_conf_mp_opts *o);
/* Whether case c has MPFR samples (it has samples, does not diverge and
 * does not require its method). */
int ema_conf_mp_applies(const ema_conf_case *c);
/* The MPFR samples of case c into dir, which holds its reference.json
 * (ema_conf_reference); reference.json gains samples.method, its runs
 * and uncertainty.samples from the MPFR runs.  0 or an error. */
int ema_conf_mp_samples(ema_conf_case *c, const ema_conf_mp_opts *o, const char *dir,
			double *wall_s);
/* Every case of the suite to which ema_conf_mp_applies (only: those ids,
 * comma-separated; NULL all), shared among nranks ranks: the cases by
 * decreasing number of samples, each to the rank with the fewest samples
 * so far (the same assignment on every rank; the result does not depend
 * on nranks).  This rank's cases are made; *made counts them, *failed
 * those that failed (the first error is returned, the others still run). */
int ema_conf_mp_references(const char *suite, const char *only, const ema_conf_mp_opts *o,
			   int rank, int nranks, int *made, int *failed);

/* Shared by ema_conf_ref.c and ema_conf_mpfr.c: the samples of c with
 * t < t_samples as the protocol's samples.csv at path; and the u_ref and
 * agreeing digits of candidate file cand (quantity q) against ref into
 * the object u (the case's tolerance checked, as ema_conf_reference). */
int ema_conf_write_samples(const ema_case *c, double t_samples, const char *path);
int ema_conf_measure_u(ema_conf_case *cc, ema_cmp_ref *ref, int q, const char *cand,
		       json_t *u);

/* ---- the runner ---------------------------------------------------- */

typedef enum ema_conf_status {
	EMA_CONF_PASS,
	EMA_CONF_FAIL,
	EMA_CONF_NOT_ATTEMPTED,
	EMA_CONF_ERROR		/* the candidate's output is unusable */
} ema_conf_status;
const char *ema_conf_status_name(ema_conf_status s);

typedef struct ema_conf_qres {
	int asked, attempted;
	ema_conf_status status;
	double digits;		/* fewest correct digits, capped by the reference's */
	double max_abs;		/* max |d| */
	double margin;		/* the worst item's |d| / its limit (> 1 fails) */
	char where[96];		/* item and time or harmonic of the worst error */
	char message[512];	/* why it failed or is unusable */
} ema_conf_qres;

/* One ingredient a case is sensitive to: a mutant of the mutation study
 * (SUITE/mutants.json, reference/suite/mutants.sh) that the case catches. */
#define EMA_CONF_NSENS 32
#define EMA_MUTANTS_SCHEMA "emaref-mutants/1"
typedef struct ema_conf_sens {
	char mutant[32];	/* the mutant's name ("k_n") */
	char ingredient[160];	/* what it changes */
	int q;			/* the quantity that catches it first (the
				   largest margin), an enum ema_conf_q */
	double margin;		/* that quantity's worst |d| / limit (NaN unknown) */
} ema_conf_sens;

typedef struct ema_conf_case_res {
	char id[64];
	char description[256];
	ema_conf_status status;
	ema_conf_qres q[EMA_CONF_NQ];
	double wall_s;
	/* what the case is sensitive to: the ingredients whose mutants it
	 * catches in the mutation study (SUITE/mutants.json); sens_known 0
	 * when the study is absent or lacks the case (sens_note says which) */
	int sens_known;
	size_t n_sens;
	ema_conf_sens sens[EMA_CONF_NSENS];
	char sens_note[4096 + 640];	/* the study's file, or why it is not known */
	int exit_code;		/* the candidate command's (-1: none run) */
	char stderr_file[4200];	/* its stderr kept ("" none) */
} ema_conf_case_res;

typedef struct ema_conf_result {
	size_t n;
	ema_conf_case_res *cases;
	size_t passed, failed, not_attempted, errors;
	double min_digits;
	int require;
} ema_conf_result;

typedef struct ema_conf_opts {
	const char *suite;	/* the suite folder (reference/suite) */
	const char *cmd;	/* candidate command with {case} and {out}, or NULL */
	const char *cand_dir;	/* outputs computed elsewhere (DIR/<id>/), or NULL */
	const char *work;	/* where the command's outputs go (--out/candidate) */
	double timeout_s;	/* per case (600) */
	int require;		/* a missing quantity fails */
	const char *only;	/* run only the cases of these comma-separated
				   ids (NULL: all) */
} ema_conf_opts;

/* Score a candidate on every case of o->suite (its manifest.json lists
 * them).  Each case's sensitivity is read from o->suite/mutants.json (the
 * mutation study of that suite; absent: said in sens_note, not guessed; a
 * malformed one is EMA_EINPUT naming the file and key).  0 (see res), or
 * an error that makes the candidate or the suite unusable (EMA_ECONFIG,
 * EMA_EINPUT, EMA_EIO). */
int ema_conf_run(const ema_conf_opts *o, ema_conf_result **res);
void ema_conf_result_free(ema_conf_result *r);
/* Exit code of a result: 0 all attempted pass and one was attempted; 1 a
 * case fails or none attempted; 2 an unusable output. */
int ema_conf_exit_code(const ema_conf_result *r);

/* Outputs (ema_conf_out.c): conformance.json (schema
 * emaref-conformance/1), conformance.md and conformance.html into dir,
 * JUnit XML to junit (NULL: none).  0 or EMA_EIO. */
json_t *ema_conf_json(const ema_conf_result *r);
int ema_conf_write(const ema_conf_result *r, const char *dir, const char *junit);

#endif
