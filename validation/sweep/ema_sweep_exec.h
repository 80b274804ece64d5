/* ema_sweep_exec.h - independent points on every rank of a parallel
 * engine: the one way emaref runs many cases (emaref sweep, emaref uq).
 *
 * The library is serial and links no MPI.  How points are distributed is
 * an engine (ema_exec_engine below) that the caller installs with
 * ema_exec_set_engine(); the library's own engine, used until one is
 * installed, runs the points one after the other in this process.  The
 * program installs an MPI engine (validation/cli/cli_mpi.c) once MPI is
 * up: every rank calls ema_sweep_exec() with the same to-do list, points
 * are handed out dynamically, one at a time, rank 0 included, and the
 * results travel to rank 0, which hands each to record() at once (also,
 * through ema_sweep_exec_poll(), from inside a long point: the
 * steady-state runner's progress callback).  A point is computed the same
 * way on any rank, so the results do not depend on the engine or the
 * number of ranks.
 */
#ifndef EMA_SWEEP_EXEC_H
#define EMA_SWEEP_EXEC_H

#include "ema_sweep.h"

#include <stddef.h>

/* compute point (any rank; never fails as a call: failures go in r) */
typedef void (*ema_exec_run_fn)(void *ctx, long point, ema_sweep_result *r);
/* rank 0: one finished point, in completion order */
typedef void (*ema_exec_record_fn)(void *ctx, const ema_sweep_result *r);

/* A work-distribution engine.  Every member is required.
 *   rank, size  this process's rank and the number of ranks;
 *   exec        run todo[0..ntodo) over the ranks (each rank calls it with
 *               the same list), set r->rank, give every result once to
 *               record on rank 0; 0, or EMA_ENOMEM / EMA_EIO;
 *   poll        rank 0 inside exec: take the results that have arrived;
 *   bcast       rank 0's bytes buf[0..bytes) to every rank; 0 or EMA_EIO. */
typedef struct ema_exec_engine {
	const char *name;
	int (*rank)(void);
	int (*size)(void);
	int (*exec)(const long *todo, long ntodo, ema_exec_run_fn run,
		    void *run_ctx, ema_exec_record_fn record, void *rec_ctx);
	void (*poll)(void);
	int (*bcast)(void *buf, size_t bytes);
} ema_exec_engine;

/* Install e for the process (NULL: the serial engine); e must outlive its
 * use.  Not thread-safe: install before the runs start. */
void ema_exec_set_engine(const ema_exec_engine *e);
/* The engine in use (never NULL). */
const ema_exec_engine *ema_exec_get_engine(void);

/* The installed engine's exec, poll, rank, size and bcast (serial: a loop
 * in completion order, a no-op, 0, 1 and a no-op). */
int ema_sweep_exec(const long *todo, long ntodo, ema_exec_run_fn run,
		   void *run_ctx, ema_exec_record_fn record, void *rec_ctx);
void ema_sweep_exec_poll(void);
int ema_exec_rank(void);
int ema_exec_size(void);
int ema_exec_bcast(void *buf, size_t bytes);

#endif
