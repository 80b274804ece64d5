/* ema_sweep_exec.c - the engine switch and the serial engine
 * (ema_sweep_exec.h).  The serial engine is the one-rank case of the
 * dynamic distribution: the points in the order of the list, each result
 * recorded as soon as it is computed. */
#include "ema_sweep_exec.h"

static int serial_rank(void)
{
	return 0;
}

static int serial_size(void)
{
	return 1;
}

static int serial_exec(const long *todo, long ntodo, ema_exec_run_fn run,
		       void *run_ctx, ema_exec_record_fn record, void *rec_ctx)
{
	for (long k = 0; k < ntodo; k++) {
		ema_sweep_result r;
		run(run_ctx, todo[k], &r);
		r.rank = 0;
		record(rec_ctx, &r);
	}
	return 0;
}

static void serial_poll(void)
{
}

static int serial_bcast(void *buf, size_t bytes)
{
	(void)buf;
	(void)bytes;
	return 0;
}

static const ema_exec_engine serial_engine = {
	"serial", serial_rank, serial_size, serial_exec, serial_poll, serial_bcast
};

static const ema_exec_engine *g_engine = &serial_engine;

void ema_exec_set_engine(const ema_exec_engine *e)
{
	g_engine = e ? e : &serial_engine;
}

const ema_exec_engine *ema_exec_get_engine(void)
{
	return g_engine;
}

int ema_sweep_exec(const long *todo, long ntodo, ema_exec_run_fn run,
		   void *run_ctx, ema_exec_record_fn record, void *rec_ctx)
{
	return g_engine->exec(todo, ntodo, run, run_ctx, record, rec_ctx);
}

void ema_sweep_exec_poll(void)
{
	g_engine->poll();
}

int ema_exec_rank(void)
{
	return g_engine->rank();
}

int ema_exec_size(void)
{
	return g_engine->size();
}

int ema_exec_bcast(void *buf, size_t bytes)
{
	return g_engine->bcast(buf, bytes);
}
