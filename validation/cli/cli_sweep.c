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
#include "emaref.h"
#include "cli_mpi.h"

#include <math.h>
#include <mpi.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

static const char usage_text[] =
	"usage: emaref sweep [--config F] [--set section.key=value]...\n"
	"                    (--grid KEY=V1,V2,... | --grid KEY=LO:HI:N[:log])... | --design FILE.csv)\n"
	"                    [--cases normal,faulty] [--solver S] [--rtol X]\n"
	"                    [--steady-tol X] [--max-periods N] [--out DIR] [--resume | --force] [--quiet]\n\n"
	"Runs every point of a design: the normal (model.fault=none) and faulty\n"
	"(model.fault=spall) cases to their periodic steady state, detected (whole\n"
	"periods T_b until the period-to-period state change is below --steady-tol,\n"
	"default atol_scale * rtol, at most --max-periods, default 200), their exact\n"
	"harmonics P1..P3 of every channel and the FC (Eq. 34) of every channel.\n"
	"--grid: full factorial of the keys given (first key slowest); values in\n"
	"the key's unit (emaref params); LO:HI:N evenly spaced, :log geometrically.\n"
	"--design: a CSV file, a header of keys and one row of values per point.\n"
	"--solver: the integrator; default dop853 (the fastest at equal accuracy,\n"
	"`make bench`) unless solver.method is given by --config or --set.\n"
	"Writes in DIR (default reports/sweep): sweep.csv, sweep.json, summary.md,\n"
	"figures/ (one or two varied keys) and sweep.journal, the append-only\n"
	"journal from which --resume skips the finished points; an existing journal\n"
	"with finished points is refused without --resume unless --force discards\n"
	"it.  One sweep at a time per DIR (a second is refused, exit 2).  A failing point\n"
	"is recorded (status failed, message) and the sweep goes on.\n"
	"Parallel: mpirun -np N emaref sweep ... (every rank computes; dynamic).\n"
	"Exit: 0 the sweep completed (failed points included), 1 it could not\n"
	"complete, 2 usage, configuration or design error.\n";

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

static int parse_cases(const char *s, int *cases)
{
	char buf[256], *save = NULL, *tok;

	*cases = 0;
	if (strlen(s) >= sizeof buf)
		return -1;
	strcpy(buf, s);
	for (tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
		if (!strcmp(tok, "normal"))
			*cases |= 1;
		else if (!strcmp(tok, "faulty"))
			*cases |= 2;
		else
			return -1;
	}
	return *cases ? 0 : -1;
}

/* the whole sweep once MPI is up; returns the exit code of this rank */
static int run(int argc, char **argv)
{
	int rank = env_rank(), nranks = 1;
	cli_config cfg = { 0 };
	ema_sweep_design d;
	ema_sweep_settings set = { .cases = 3, .version = EMAREF_VERSION };
	ema_params base;
	ema_derived dd;
	sweep_state st;
	const char *out = "reports/sweep";
	char sig[17], command[8192];
	int resume = 0, force = 0, rc = EMA_OK, cmdlen, err = 0, lockcode = 0;
	long *todo = NULL, ntodo = 0;
	double t_start = 0;

	memset(&d, 0, sizeof d);
	memset(&st, 0, sizeof st);
	/* every rank parses and checks the same arguments; rank 0 speaks */
	for (int i = 1; i < argc && !err; i++) {
		int k = cli_config_option(&cfg, argc, argv, &i);
		const char *a = argv[i];
		if (k < 0)
			return 2;
		if (k > 0)
			continue;
		if (!strcmp(a, "--resume")) {
			resume = 1;
		} else if (!strcmp(a, "--force")) {
			force = 1;
		} else if (!strcmp(a, "--quiet")) {
			st.quiet = 1;
		} else if (!strcmp(a, "--grid") || !strcmp(a, "--design") ||
			   !strcmp(a, "--cases") || !strcmp(a, "--solver") ||
			   !strcmp(a, "--rtol") || !strcmp(a, "--out") ||
			   !strcmp(a, "--steady-tol") || !strcmp(a, "--max-periods")) {
			const char *v;
			char *end;
			if (i + 1 >= argc)
				return rank ? 2 : cli_usage_error("sweep", "%s needs a value", a);
			v = argv[++i];
			if (!strcmp(a, "--grid")) {
				if ((rc = ema_sweep_design_add_grid(&d, v)))
					err = 1;
			} else if (!strcmp(a, "--design")) {
				if ((rc = ema_sweep_design_load(&d, v)))
					err = 1;
			} else if (!strcmp(a, "--cases")) {
				if (parse_cases(v, &set.cases))
					return rank ? 2 : cli_usage_error("sweep", "--cases %s: "
						"give normal, faulty or normal,faulty", v);
			} else if (!strcmp(a, "--solver") || !strcmp(a, "--rtol")) {
				/* its messages name the option, not --set */
				if (cfg.nsets >= CLI_MAX_SETS)
					return rank ? 2 : cli_usage_error("sweep", "too many --set");
				cfg.keys[cfg.nsets] = a[2] == 's' ? "solver.method" : "solver.rtol";
				cfg.origins[cfg.nsets] = a;
				cfg.sets[cfg.nsets++] = v;
			} else if (!strcmp(a, "--out")) {
				out = v;
			} else if (!strcmp(a, "--steady-tol")) {
				set.steady.tol = strtod(v, &end);
				if (*end || !(set.steady.tol > 0) || !isfinite(set.steady.tol))
					return rank ? 2 : cli_usage_error("sweep", "--steady-tol %s: "
						"must be a number in (0, inf)", v);
			} else {
				long n = strtol(v, &end, 10);
				if (*end || n < 2 || n > 1000000)
					return rank ? 2 : cli_usage_error("sweep", "--max-periods %s: "
						"must be an integer in [2, 1000000]", v);
				set.steady.max_periods = (int)n;
			}
		} else if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
			if (!rank)
				fputs(usage_text, stdout);
			return 0;
		} else {
			return rank ? 2 : cli_usage_error("sweep", "unknown option '%s'", a);
		}
	}
	if (!err && (rc = cli_config_load(&cfg, &base, &dd)))
		err = 1;
	if (!err) {
		int fixed;
		ema_sweep_method_default(&base);	/* dop853 unless given */
		if (!ema_case_stepper(base.method, &fixed) || fixed)
			rc = EMA_ERROR(EMA_ECONFIG, "solver.method = %s: the sweep needs an "
				       "adaptive double-precision integrator (dop853, rk45, radau5)",
				       base.method), err = 1;
	}
	if (!err && ((rc = ema_sweep_design_finish(&d, &base)) ||
		     (rc = ema_sweep_design_check_keys(&d, set.cases))))
		err = 1;
	if (err) {
		ema_sweep_design_free(&d);
		return rank ? ema_exit_code(rc) : cli_fail("sweep", rc);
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
	cmdlen = nranks > 1 ?
		 snprintf(command, sizeof command, "mpirun -np %d emaref", nranks) :
		 snprintf(command, sizeof command, "emaref");
	for (int i = 0; i < argc && cmdlen > 0 && (size_t)cmdlen < sizeof command; i++)
		cmdlen += snprintf(command + cmdlen, sizeof command - (size_t)cmdlen,
				   strpbrk(argv[i], " \t'\"") ? " '%s'" : " %s", argv[i]);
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
			for (size_t i = 0; i < d.npoints; i++) {
				if (!st.done[i])
					todo[ntodo++] = (long)i;
				else
					st.nfailed += st.res[i].status != 0;
			}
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
