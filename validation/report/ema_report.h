/* ema_report.h - the paper-case validation report (the main job).
 *
 * Runs the paper case normal and faulty, the errata variants (profiles
 * paper, consistent and literal) and, when the implicit integrator is
 * built in, a solver-agreement check; reads the paper's published numbers
 * through ema_expdata (nothing is typed into code) and writes
 *   DIR/report.html  DIR/report.md  DIR/results.json  DIR/figures/
 * each file atomically.  The schema of results.json is EMA_REPORT_SCHEMA,
 * documented in README.md.
 */
#ifndef EMA_REPORT_H
#define EMA_REPORT_H

#include "ema_params.h"

#define EMA_REPORT_SCHEMA "emaref-report/1"

typedef struct ema_report_opts {
	const char *out;	/* output directory */
	int quick;		/* 2 s runs instead of simulation.t_end */
	const char *expdata;	/* experimental_data directory (NULL: default) */
	const char *command;	/* the command line, recorded in the outputs */
	/* the verification report whose u_num the summary uses (NULL:
	 * OUT/../verification/verification.json, when readable) */
	const char *verification;
	/* the uncertainty report whose V&V 20 table the validation section
	 * shows (NULL: OUT/../uncertainty/uq.json, when readable) */
	const char *uq;
	/* progress lines (may be NULL) */
	void (*say)(void *ctx, const char *msg);
	void *say_ctx;
} ema_report_opts;

/* Build the report from the base parameter set p (its fault and profile
 * are overridden per run).  Returns 0, or the status of the first run or
 * output that failed (message recorded).  The literal profile's divergence
 * is an expected outcome and part of the report, not a failure. */
int ema_report_run(const ema_params *p, const ema_report_opts *o);

#endif
