/* ema_sweep_exec.h - independent points on every MPI rank: the one way
 * emaref runs many cases (emaref sweep, emaref uq).
 *
 * Every rank calls ema_sweep_exec() with the same to-do list.  Points are
 * handed out dynamically, one at a time: rank 0 exposes a counter in an
 * MPI window and every rank takes the next index of the list with
 * MPI_Fetch_and_op (passive target, shared lock), so no rank idles while
 * points of different cost remain.  Every rank computes, rank 0 included;
 * results travel to rank 0 (MPI_Send of the plain result record), which
 * takes them between its own points and, through ema_sweep_exec_poll(),
 * from inside a long point (the steady-state runner's progress callback),
 * and hands each to record() at once.  A point is computed the same way on
 * any rank, so the results do not depend on the number of ranks.
 * MPI must be initialised by the caller (started alone, MPI_Init makes
 * the process a singleton and this is a serial loop).
 */
#ifndef EMA_SWEEP_EXEC_H
#define EMA_SWEEP_EXEC_H

#include "ema_sweep.h"

/* compute point (any rank; never fails as a call: failures go in r) */
typedef void (*ema_exec_run_fn)(void *ctx, long point, ema_sweep_result *r);
/* rank 0: one finished point, in completion order */
typedef void (*ema_exec_record_fn)(void *ctx, const ema_sweep_result *r);

/* Run todo[0..ntodo) over the ranks of MPI_COMM_WORLD; record (rank 0
 * only) sees each result once.  Returns 0 or EMA_ENOMEM / EMA_EIO (an MPI
 * call failed). */
int ema_sweep_exec(const long *todo, long ntodo, ema_exec_run_fn run,
		   void *run_ctx, ema_exec_record_fn record, void *rec_ctx);

/* Rank 0, inside run: take the results that have arrived (no-op
 * elsewhere, outside ema_sweep_exec and with one rank). */
void ema_sweep_exec_poll(void);

/* This process's rank and the number of ranks (0 and 1 before MPI_Init). */
int ema_exec_rank(void);
int ema_exec_size(void);

#endif
