/* cli_mpi.c - the dynamic distribution of points over MPI ranks
 * (cli_mpi.h); moved out of the library so that libemaref links no MPI.
 * Started alone, MPI_Init makes the process a singleton and exec is the
 * serial loop. */
#include "cli_mpi.h"

#include "ema_error.h"

#include <limits.h>
#include <mpi.h>

enum { TAG_RESULT = 1, TAG_DONE = 2 };

typedef struct exec_state {
	int rank, nranks;
	int waiting;		/* workers that have not said done */
	ema_exec_record_fn record;
	void *rec_ctx;
} exec_state;

static exec_state *g_exec;	/* the running exec on rank 0, else NULL */

static int mpi_rank(void)
{
	int up = 0, r = 0;
	MPI_Initialized(&up);
	if (up)
		MPI_Comm_rank(MPI_COMM_WORLD, &r);
	return r;
}

static int mpi_size(void)
{
	int up = 0, n = 1;
	MPI_Initialized(&up);
	if (up)
		MPI_Comm_size(MPI_COMM_WORLD, &n);
	return n;
}

/* rank 0: take every result that has arrived (block: until one arrives) */
static void poll_results(exec_state *st, int block)
{
	for (;;) {
		MPI_Status ms;
		int flag = 1;
		if (!block)
			MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &ms);
		if (!flag)
			return;
		if (block)
			MPI_Probe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &ms);
		if (ms.MPI_TAG == TAG_RESULT) {
			ema_sweep_result r;
			MPI_Recv(&r, (int)sizeof r, MPI_BYTE, ms.MPI_SOURCE, TAG_RESULT,
				 MPI_COMM_WORLD, MPI_STATUS_IGNORE);
			st->record(st->rec_ctx, &r);
		} else {
			MPI_Recv(NULL, 0, MPI_BYTE, ms.MPI_SOURCE, ms.MPI_TAG,
				 MPI_COMM_WORLD, MPI_STATUS_IGNORE);
			st->waiting--;
		}
		if (block)
			return;
	}
}

static void mpi_poll(void)
{
	if (g_exec && g_exec->nranks > 1)
		poll_results(g_exec, 0);
}

static int mpi_exec(const long *todo, long ntodo, ema_exec_run_fn run,
		    void *run_ctx, ema_exec_record_fn record, void *rec_ctx)
{
	exec_state st = { .record = record, .rec_ctx = rec_ctx };
	MPI_Win win;
	long *counter = NULL;

	MPI_Comm_rank(MPI_COMM_WORLD, &st.rank);
	MPI_Comm_size(MPI_COMM_WORLD, &st.nranks);
	st.waiting = st.nranks - 1;
	/* the shared counter: a long on rank 0 */
	if (MPI_Win_allocate(st.rank == 0 ? (MPI_Aint)sizeof(long) : 0, sizeof(long),
			     MPI_INFO_NULL, MPI_COMM_WORLD, &counter, &win) != MPI_SUCCESS)
		return EMA_ERROR(EMA_EIO, "MPI_Win_allocate failed");
	if (st.rank == 0) {
		MPI_Win_lock(MPI_LOCK_EXCLUSIVE, 0, 0, win);
		*counter = 0;
		MPI_Win_unlock(0, win);
	}
	MPI_Barrier(MPI_COMM_WORLD);
	g_exec = st.rank == 0 ? &st : NULL;
	for (;;) {
		const long one = 1;
		long k;
		ema_sweep_result r;
		MPI_Win_lock(MPI_LOCK_SHARED, 0, 0, win);
		MPI_Fetch_and_op(&one, &k, MPI_LONG, 0, 0, MPI_SUM, win);
		MPI_Win_unlock(0, win);
		if (k >= ntodo)
			break;
		run(run_ctx, todo[k], &r);
		r.rank = st.rank;
		if (st.rank == 0) {
			record(rec_ctx, &r);
			if (st.nranks > 1)
				poll_results(&st, 0);
		} else {
			MPI_Send(&r, (int)sizeof r, MPI_BYTE, 0, TAG_RESULT, MPI_COMM_WORLD);
		}
	}
	if (st.rank != 0)
		MPI_Send(NULL, 0, MPI_BYTE, 0, TAG_DONE, MPI_COMM_WORLD);
	else
		while (st.waiting > 0)
			poll_results(&st, 1);
	g_exec = NULL;
	MPI_Win_free(&win);
	return 0;
}

/* in pieces of at most INT_MAX bytes (MPI counts are int) */
static int mpi_bcast(void *buf, size_t bytes)
{
	char *p = buf;
	while (bytes > 0) {
		int n = bytes > (size_t)INT_MAX ? INT_MAX : (int)bytes;
		if (MPI_Bcast(p, n, MPI_BYTE, 0, MPI_COMM_WORLD) != MPI_SUCCESS)
			return EMA_ERROR(EMA_EIO, "MPI_Bcast of %d bytes failed", n);
		p += n;
		bytes -= (size_t)n;
	}
	return 0;
}

const ema_exec_engine cli_mpi_engine = {
	"mpi", mpi_rank, mpi_size, mpi_exec, mpi_poll, mpi_bcast
};
