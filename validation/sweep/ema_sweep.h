/* ema_sweep.h - many independent cases: the design of a sweep, one point
 * run to its steady state, the journal, and the outputs (sweep.csv,
 * sweep.json, figures, summary).  The distribution over ranks is an engine
 * (ema_sweep_exec.h; the program's MPI engine is validation/cli/cli_mpi.c);
 * everything here is serial and deterministic, so a point gives bit for
 * bit the same result on any rank.
 *
 * Design: varied keys (full names "section.key") and the points, a full
 * factorial of --grid specifications (KEY=V1,V2,... or KEY=LO:HI:N[:log]),
 * the first key varying slowest, or the rows of a design CSV (header: the
 * keys; one row per point).  Every point is applied to the base parameter
 * set with the configuration loader (ema_params_set, then
 * ema_params_derive) before anything runs, so a bad design is an
 * EMA_ECONFIG with the loader's message (key, value, allowed range, and
 * "--grid" or "FILE:LINE" as its origin).
 *
 * A point: the cases asked for (normal: model.fault=none; faulty:
 * model.fault=spall) to their detected steady state (ema_steady.h), the
 * exact harmonics P1..P3 of every channel, FC (Eq. 34) of every channel
 * when both cases ran, f_b, the status and message, work and wall time.
 *
 * Journal: DIR/sweep.journal, a header line with the sweep's signature
 * (a hash of the design, the base parameters and the settings) and then
 * one JSON line per finished point, appended, flushed and fsync'd.  A
 * torn last line (a kill while writing) is cut off when resuming.
 *
 * Ownership: ema_sweep_design_free() releases a design; results are plain
 * values.
 */
#ifndef EMA_SWEEP_H
#define EMA_SWEEP_H

#include <stddef.h>
#include <stdio.h>

#include "ema_params.h"
#include "ema_run.h"
#include "ema_steady.h"

#define EMA_SWEEP_MAXKEYS 8
#define EMA_SWEEP_NCASE 2	/* normal, faulty */
#define EMA_SWEEP_MSG 1024

typedef struct ema_sweep_design {
	int nkeys;
	char keys[EMA_SWEEP_MAXKEYS][128];
	int index[EMA_SWEEP_MAXKEYS];	/* parameter table index */
	int numeric[EMA_SWEEP_MAXKEYS];	/* numeric key (else a name list) */
	char spec[EMA_SWEEP_MAXKEYS][512];	/* as given (grid) */
	int logscale[EMA_SWEEP_MAXKEYS];	/* a :log range */
	/* grid: the values of each key */
	size_t nval[EMA_SWEEP_MAXKEYS];
	char **val[EMA_SWEEP_MAXKEYS];
	char file[4096];		/* design CSV ("" for a grid) */
	/* the points: npoints x nkeys value texts (as applied) and numbers
	 * (NaN for names), and the origin of each ("--grid", "FILE:LINE") */
	size_t npoints;
	char **text;
	double *num;
	int *line;			/* design CSV line (0 for a grid) */
} ema_sweep_design;

/* Add one --grid specification; the point list is built by
 * ema_sweep_design_finish().  EMA_ECONFIG naming the problem. */
int ema_sweep_design_add_grid(ema_sweep_design *d, const char *spec);
/* EMA_ECONFIG when a varied key does not change a point: simulation.t_end
 * and simulation.t_settle (the steady-state runner sets them),
 * model.fault (the cases set it), and every spall.* key when cases (bit 0
 * normal, bit 1 faulty) runs only the normal case. */
int ema_sweep_design_check_keys(const ema_sweep_design *d, int cases);
/* Read the design CSV (replaces any grid). */
int ema_sweep_design_load(ema_sweep_design *d, const char *path);
/* Expand the grid and check every point against base (each applied with
 * the configuration loader and derived).  After this d->npoints > 0. */
int ema_sweep_design_finish(ema_sweep_design *d, const ema_params *base);
void ema_sweep_design_free(ema_sweep_design *d);
/* Parameters of point i: base with the point's values applied. */
int ema_sweep_point_params(const ema_sweep_design *d, const ema_params *base,
			   size_t i, ema_params *p);

typedef struct ema_sweep_settings {
	int cases;		/* bit 0: normal, bit 1: faulty */
	ema_steady_opts steady;	/* tolerance and cap of the settling */
	const char *version;	/* the emaref version, part of the signature
				   (another emaref may compute other numbers);
				   NULL: none */
} ema_sweep_settings;

typedef struct ema_sweep_case_result {
	int status;
	double P[EMA_NDOF][EMA_NHARM];
	double t_settle, change;
	int periods;
	unsigned long steps, rejected, rhs_evals;
	double wall_s;
} ema_sweep_case_result;

typedef struct ema_sweep_result {
	long point;
	int status;			/* 0 ok, else the first failure */
	int rank;			/* the rank that ran it (ema_sweep_exec.h) */
	double f_b;
	ema_sweep_case_result cs[EMA_SWEEP_NCASE];
	double fc[EMA_NDOF];		/* NaN where undefined */
	double wall_s;			/* the whole point */
	char message[EMA_SWEEP_MSG];
} ema_sweep_result;

extern const char *const ema_sweep_case_names[EMA_SWEEP_NCASE];

/* The case list "normal", "faulty" or "normal,faulty" (names of
 * ema_sweep_case_names, comma-separated) into *cases (bit k: case k);
 * 0, or -1 for any other text (the caller names the option). */
int ema_sweep_cases_parse(const char *s, int *cases);

/* The integrator of a sweep's base parameters: dop853 unless
 * solver.method is given (ema_sweep_method_default), and it must be an
 * adaptive double-precision one; 0 or EMA_ECONFIG naming it. */
int ema_sweep_base_method(ema_params *base);

/* The to-do list of a sweep of n points of which done[] are finished
 * (res[] their results): the unfinished indices into todo (ascending),
 * their count returned; *nfailed = the finished points that failed. */
long ema_sweep_todo(const unsigned char *done, const ema_sweep_result *res, size_t n,
		    long *todo, size_t *nfailed);

/* Run point i (never fails as a call: a failing computation is recorded
 * in r->status and r->message).  progress (may be NULL) is handed to the
 * steady-state runner. */
void ema_sweep_run_point(const ema_sweep_design *d, const ema_params *base,
			 const ema_sweep_settings *s, size_t i,
			 ema_sweep_result *r);

/* The same for a parameter set p given directly (the uncertainty study's
 * points); r->point = point. */
void ema_sweep_run_params(const ema_params *p, const ema_sweep_settings *s,
			  long point, ema_sweep_result *r);

/* The sweep's signature (16 hex digits) over the design, base and s. */
void ema_sweep_signature(const ema_sweep_design *d, const ema_params *base,
			 const ema_sweep_settings *s, char out[17]);

/* The journal.  open: with resume 1, read the finished points of an
 * existing journal with the same signature into done[] (flag per point)
 * and res[] (EMA_ECONFIG if it belongs to another sweep); with 0, start a
 * new one, but refuse (EMA_ECONFIG) an existing journal that holds
 * finished points; with -1 (--force), start a new one regardless.  The
 * journal is appended to in place, never through a link, and is not part
 * of the command's output unit.
 * append: one point, flushed and fsync'd. */
typedef struct ema_sweep_journal {
	FILE *f;
	char path[4096];
} ema_sweep_journal;
int ema_sweep_journal_open(ema_sweep_journal *j, const char *dir,
			   const char *signature, int resume, size_t npoints,
			   unsigned char *done, ema_sweep_result *res,
			   size_t *ndone);
int ema_sweep_journal_append(ema_sweep_journal *j, const ema_sweep_result *r);
void ema_sweep_journal_close(ema_sweep_journal *j);

/* What the outputs record about the run. */
typedef struct ema_sweep_run_info {
	const char *command;	/* the command line */
	int ranks;
	double wall_s;		/* the sweep's wall time */
	size_t resumed;		/* points taken from the journal */
} ema_sweep_run_info;

/* sweep.csv, sweep.json, summary.md and figures/ in dir, atomically. */
int ema_sweep_write(const char *dir, const ema_sweep_design *d,
		    const ema_params *base, const ema_sweep_settings *s,
		    const ema_sweep_result *res, const ema_sweep_run_info *info);
/* The figures only (figures/ in dir); EMA_EIO when gnuplot fails. */
int ema_sweep_figures(const char *dir, const ema_sweep_design *d,
		      const ema_sweep_settings *s, const ema_sweep_result *res);

#endif
