/* cli_sweep.c - `emaref sweep`: many independent cases (ema_sweep.h),
 * serially or over MPI.
 *
 * Started alone, MPI_Init makes the process a singleton and the sweep runs
 * serially; under `mpirun -np N` every rank computes, rank 0 included.
 * Points are handed out dynamically, one at a time: rank 0 exposes a
 * counter in an MPI window and every rank takes the next index of the
 * to-do list with MPI_Fetch_and_op (passive target, shared lock), so no
 * rank idles while points of different cost remain.  Results travel to
 * rank 0 (MPI_Send of the plain result record), which polls for them
 * between the periods of its own points, appends each to the journal
 * (flushed, fsync'd) at once, and writes the outputs at the end.  A point
 * is computed the same way on any rank, so the results do not depend on
 * the number of ranks (bit for bit; wall times aside).
 *
 * Only this subcommand calls MPI_Init; the other subcommands never touch
 * MPI.  Test hook: EMAREF_SWEEP_KILL_AFTER=N makes rank 0 SIGKILL itself
 * after journaling N points (tests/test_sweep.c: resume after a kill). */
#include "cli.h"
#include "ema_error.h"
#include "ema_params.h"
#include "ema_sweep.h"
#include "ema_sweep_exec.h"
#include "cli_mpi.h"
#include "emaref.h"

#include <math.h>
#include <mpi.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

/* rank 0's bookkeeping */
typedef struct sweep_state {
	int rank, nranks, quiet, tty;
	ema_sweep_journal journal;
	ema_sweep_result *res;
	unsigned char *done;
	size_t npoints, ndone, nfailed, nrun, ntodo;
	long kill_after;
	double t0;
	int rc;			/* first journal error */
} sweep_state;

static double now_s(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void progress(sweep_state *st)
{
	double el = now_s() - st->t0, rate = el > 0 ? (double)st->nrun / el : 0;
	double left = rate > 0 ? (double)(st->ntodo - st->nrun) / rate : NAN;

	if (!st->tty || st->quiet)
		return;
	fprintf(stderr, "\remaref sweep: %zu/%zu points done, %zu failed, "
		"%.3g points/s, ", st->ndone, st->npoints, st->nfailed, rate);
	if (isfinite(left))
		fprintf(stderr, "%.0f s left   ", left);
	else
		fprintf(stderr, "time left unknown   ");
	fflush(stderr);
}

/* rank 0: a finished point */
static void record(sweep_state *st, const ema_sweep_result *r)
{
	if (r->point < 0 || (size_t)r->point >= st->npoints || st->done[r->point])
		return;
	st->res[r->point] = *r;
	st->done[r->point] = 1;
	st->ndone++;
	st->nrun++;
	st->nfailed += r->status != 0;
	if (!st->rc && (st->rc = ema_sweep_journal_append(&st->journal, r)))
		fprintf(stderr, "emaref sweep: %s\n", ema_error_message());
	progress(st);
	if (st->kill_after > 0 && (long)st->nrun >= st->kill_after)
		raise(SIGKILL);
}

/* The rank before MPI_Init (from the launcher's environment), so that a
 * bad design is reported once, by rank 0, without starting MPI. */
static int env_rank(void)
{
	static const char *const vars[] = { "OMPI_COMM_WORLD_RANK", "PMI_RANK",
					    "PMIX_RANK", "SLURM_PROCID" };

	for (size_t i = 0; i < sizeof vars / sizeof vars[0]; i++) {
		const char *v = getenv(vars[i]);
		if (v && *v)
			return atoi(v);
	}
	return 0;
}

/* after every period of a point: rank 0 takes the results that arrived */
static void on_period(void *ctx, int period, double change)
{
	(void)ctx;
	(void)period;
	(void)change;
	ema_sweep_exec_poll();
}

/* the callbacks of ema_sweep_exec */
typedef struct point_ctx {
	const ema_sweep_design *d;
	const ema_params *base;
	const ema_sweep_settings *set;
} point_ctx;

static void run_cb(void *ctx, long point, ema_sweep_result *r)
{
	point_ctx *pc = ctx;
	ema_sweep_run_point(pc->d, pc->base, pc->set, (size_t)point, r);
}

static void record_cb(void *ctx, const ema_sweep_result *r)
{
	record(ctx, r);
}

/* what the options set besides the common ones */
typedef struct sweep_args {
	cli_args *a;
	ema_sweep_design *d;
	ema_sweep_settings *set;
	int resume, force;
} sweep_args;

static int option(void *ctx, int id, const cli_value *v)
{
	sweep_args *s = ctx;
	int rc;

	switch (id) {
	case SW_GRID:
	case SW_DESIGN:
		rc = id == SW_GRID ? ema_sweep_design_add_grid(s->d, v->text) :
		     ema_sweep_design_load(s->d, v->text);
		return rc ? cli_fail("sweep", rc) : 0;
	case SW_CASES:
		if (ema_sweep_cases_parse(v->text, &s->set->cases))
			return cli_bad_value(v, "normal, faulty or normal,faulty");
		return 0;
	case SW_SOLVER:
		return cli_config_add(&s->a->cfg, "sweep", "solver.method", v->text, "--solver");
	case SW_RTOL:
		return cli_config_add(&s->a->cfg, "sweep", "solver.rtol", v->text, "--rtol");
	case SW_STEADY_TOL:
		if (!(v->num > 0))
			return cli_bad_value(v, "a number in (0, inf)");
		s->set->steady.tol = v->num;
		return 0;
	case SW_MAX_PERIODS:
		if (v->i < 2 || v->i > 1000000)
			return cli_bad_value(v, "an integer in [2, 1000000]");
		s->set->steady.max_periods = (int)v->i;
		return 0;
	case SW_FORCE:
		s->force = 1;
		return 0;
	default:	/* SW_RESUME */
		s->resume = 1;
		return 0;
	}
}

/* the whole sweep once MPI is up; returns the exit code of this rank */
static int run(int argc, char **argv)
{
	int rank = env_rank(), nranks = 1;
	ema_sweep_design d;
	ema_sweep_settings set = { .cases = 3, .version = EMAREF_VERSION };
	ema_params base;
	ema_derived dd;
	sweep_state st;
	cli_args a;
	sweep_args sa = { &a, &d, &set, 0, 0 };
	const char *out;
	char sig[17], command[8192], prefix[64];
	int resume, force, rc = EMA_OK, lockcode = 0;
	long *todo = NULL, ntodo = 0;
	double t_start = 0;

	memset(&d, 0, sizeof d);
	memset(&st, 0, sizeof st);
	/* every rank parses and checks the same arguments; rank 0 speaks */
	cli_set_silent(rank != 0);
	if ((rc = cli_parse("sweep", option, &sa, argc, argv, &a))) {
		ema_sweep_design_free(&d);
		return rc == CLI_HELP ? 0 : rc;
	}
	out = a.out;
	st.quiet = a.quiet;
	resume = sa.resume;
	force = sa.force;
	if ((rc = cli_config_load(&a.cfg, &base, &dd)) || (rc = ema_sweep_base_method(&base)) ||
	    (rc = ema_sweep_design_finish(&d, &base)) ||
	    (rc = ema_sweep_design_check_keys(&d, set.cases))) {
		ema_sweep_design_free(&d);
		return cli_fail("sweep", rc);
	}
	/* the design is good: now MPI (a singleton when started alone) */
	if (MPI_Init(NULL, NULL) != MPI_SUCCESS) {
		fprintf(stderr, "emaref sweep: MPI_Init failed\n");
		ema_sweep_design_free(&d);
		return 1;
	}
	ema_exec_set_engine(&cli_mpi_engine);
	MPI_Comm_rank(MPI_COMM_WORLD, &rank);
	MPI_Comm_size(MPI_COMM_WORLD, &nranks);
	t_start = now_s();	/* the sweep's wall time: MPI is up */
	st.rank = rank;
	st.nranks = nranks;
	if (nranks > 1)
		snprintf(prefix, sizeof prefix, "mpirun -np %d emaref", nranks);
	else
		snprintf(prefix, sizeof prefix, "emaref");
	cli_command_line(command, sizeof command, prefix, argc, argv, 1);
	set.steady.progress = on_period;
	st.npoints = d.npoints;
	/* rank 0: the journal and the to-do list */
	if (rank == 0 && (lockcode = cli_out_begin("sweep", out)))	/* rank 0's lock */
		ntodo = -1;
	if (rank == 0 && !lockcode) {
		const char *ka = getenv("EMAREF_SWEEP_KILL_AFTER");
		st.kill_after = ka ? strtol(ka, NULL, 10) : 0;
		st.tty = isatty(2);
		st.res = calloc(d.npoints, sizeof *st.res);
		st.done = calloc(d.npoints, 1);
		todo = malloc(d.npoints * sizeof *todo);
		if (!st.res || !st.done || !todo)
			rc = EMA_ERROR(EMA_ENOMEM, "sweep: out of memory for %zu points", d.npoints);
		if (!rc) {
			ema_sweep_signature(&d, &base, &set, sig);
			rc = ema_sweep_journal_open(&st.journal, out, sig,
						    resume ? 1 : force ? -1 : 0, d.npoints,
						    st.done, st.res, &st.ndone);
		}
		if (!rc) {
			ntodo = ema_sweep_todo(st.done, st.res, d.npoints, todo, &st.nfailed);
			if (resume && !st.quiet)
				fprintf(stderr, "emaref sweep: resuming: %zu of %zu points are "
					"in the journal, %ld to run\n", st.ndone, d.npoints, ntodo);
		}
		if (rc)
			ntodo = -1;
	}
	MPI_Bcast(&ntodo, 1, MPI_LONG, 0, MPI_COMM_WORLD);
	if (ntodo < 0) {
		int code = rank ? 2 : lockcode ? lockcode : cli_fail("sweep", rc);
		free(todo);
		free(st.res);
		free(st.done);
		ema_sweep_journal_close(&st.journal);
		ema_sweep_design_free(&d);
		return code;
	}
	if (rank != 0)
		todo = malloc((size_t)(ntodo ? ntodo : 1) * sizeof *todo);
	MPI_Bcast(todo, (int)ntodo, MPI_LONG, 0, MPI_COMM_WORLD);
	st.ntodo = (size_t)ntodo;
	st.t0 = now_s();
	if (rank == 0)
		progress(&st);
	{
		point_ctx pc = { &d, &base, &set };
		int erc = ema_sweep_exec(todo, ntodo, run_cb, &pc, record_cb, &st);
		if (erc && !st.rc)
			st.rc = erc;
	}
	free(todo);
	if (rank != 0) {
		ema_sweep_design_free(&d);
		return 0;
	}
	if (st.tty && !st.quiet)
		fputc('\n', stderr);
	ema_sweep_journal_close(&st.journal);
	rc = st.rc;
	if (!rc && st.ndone != d.npoints)
		rc = EMA_ERROR(EMA_EIO, "sweep: %zu of %zu points finished", st.ndone,
			       d.npoints);
	if (!rc) {
		ema_sweep_run_info info = { command, nranks, now_s() - t_start,
					    d.npoints - st.nrun };
		rc = ema_sweep_write(out, &d, &base, &set, st.res, &info);
		if (!rc)
			rc = cli_out_commit();	/* every output at once */
		if (!st.quiet)
			fprintf(stderr, "emaref sweep: %zu points (%zu failed) on %d rank%s in "
				"%.3g s; wrote %s/sweep.csv, sweep.json, summary.md\n",
				d.npoints, st.nfailed, nranks, nranks == 1 ? "" : "s",
				info.wall_s, out);
	}
	free(st.res);
	free(st.done);
	ema_sweep_design_free(&d);
	if (rc)
		return cli_fail("sweep", rc);
	return 0;
}

int cli_sweep(int argc, char **argv)
{
	int code, up = 0;

	code = run(argc, argv);
	ema_exec_set_engine(NULL);
	MPI_Initialized(&up);
	if (up)
		MPI_Finalize();
	return code;
}
