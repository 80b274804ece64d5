/* cli_uq.c - `emaref uq`: input uncertainty, sensitivity, identifiability,
 * calibration and the V&V 20 table (validation/uq/ema_uq.h). */
#include "cli.h"
#include "ema_error.h"
#include "ema_io.h"
#include "ema_expdata.h"
#include "ema_params.h"
#include "ema_run.h"
#include "ema_uq.h"
#include "cli_mpi.h"

#include <mpi.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

typedef struct uq_args {
	ema_uq_opts o;
	size_t samples, traj, seed;
	const char *ranges, *verification;
} uq_args;

/* The study's messages: "emaref uq: ..." lines on stderr; a batch's
 * progress only on a terminal, rewritten in place. */
static void uq_message(void *ctx, ema_uq_msg_kind kind, const char *text)
{
	(void)ctx;
	if (kind == EMA_UQ_MSG_NOTE) {
		fprintf(stderr, "emaref uq: %s\n", text);
		return;
	}
	if (!isatty(STDERR_FILENO))
		return;
	fprintf(stderr, "\remaref uq: %s   ", text);
	if (kind == EMA_UQ_MSG_PROGRESS_END)
		fputc('\n', stderr);
}

/* An INT option's value in [lo, hi] into *out. */
static int count(const cli_value *v, size_t lo, size_t hi, size_t *out)
{
	char what[96];

	if (v->neg || v->u < lo || v->u > hi) {
		snprintf(what, sizeof what, "an integer in [%zu, %zu]", lo, hi);
		return cli_bad_value(v, what);
	}
	*out = (size_t)v->u;
	return 0;
}

static int on_option(void *ctx, int id, const cli_value *v)
{
	uq_args *a = ctx;
	int rc;
	switch (id) {
	case UQ_RANGES: a->ranges = v->text; return 0;
	case UQ_METHOD:
		if ((rc = ema_uq_methods(v->text, &a->o.methods)))
			return cli_fail("uq", rc);
		return 0;
	case UQ_SAMPLES: return count(v, 2, 1u << 20, &a->samples);
	case UQ_TRAJ: return count(v, 2, 10000, &a->traj);
	case UQ_SEED: return count(v, 0, ULONG_MAX, &a->seed);
	case UQ_QUICK: a->o.quick = 1; return 0;
	case UQ_VERIF: a->verification = v->text; return 0;
	case UQ_EXPDATA: a->o.expdata_dir = v->text; return 0;
	case UQ_RESUME: a->o.resume = 1; return 0;
	case UQ_SCAN_STEP:
		if (!(v->num >= 0.01 && v->num <= 45))
			return cli_bad_value(v, "degrees in [0.01, 45]");
		a->o.scan_step = v->num * 3.14159265358979323846 / 180;
		return 0;
	case UQ_SCAN_SLICES: return count(v, 1, 16, &a->o.scan_slices);
	case UQ_SOBOL_MAX: return count(v, 2, 1u << 20, &a->o.sobol_max);
	}
	return cli_usage_error("uq", "unhandled option");
}

int cli_uq(int argc, char **argv)
{
	uq_args a = { .o = { .methods = EMA_UQ_ALL }, .seed = 1 };
	cli_args ca = { 0 };
	char command[4096], rpath[4200];
	static const char vdef[] = "reports/verification/verification.json";
	int rc;
	cli_command_line(command, sizeof command, "emaref", argc, argv, 0);
	rc = cli_parse("uq", on_option, &a, argc, argv, &ca);
	if (rc)
		return rc == CLI_HELP ? 0 : rc;
	ema_uq_opts *o = &a.o;
	o->command = command;
	o->out_dir = ca.out;
	o->quiet = ca.quiet;
	o->message = uq_message;
	o->samples = a.samples ? a.samples : o->quick ? 8 : 256;
	/* the cap of the Sobol N's growth, from the measured cost (README
	 * beside ema_uq.c): 8192 base rows keep the default study within
	 * about 30 minutes on 2 cores; quick doubles twice at most */
	if (!o->sobol_max)
		o->sobol_max = o->quick ? 4 * o->samples : 8192;
	o->morris_r = a.traj ? a.traj : o->quick ? 4 : 20;
	o->calib_starts = o->quick ? 6 : 64;
	o->calib_params = o->quick ? 2 : 4;
	o->seed = a.seed;
	if (!a.ranges) {
		char dir[4096];
		const char *ed = o->expdata_dir ? o->expdata_dir : ema_expdata_default_dir(dir, sizeof dir);
		snprintf(rpath, sizeof rpath, "%s/assumed-ranges.ini", ed);
		a.ranges = rpath;
	}
	o->ranges = a.ranges;
	FILE *vf = a.verification ? NULL : fopen(vdef, "r");
	if (vf) {
		fclose(vf);
		a.verification = vdef;
	}
	o->verification = a.verification;
	ema_params p;
	ema_derived d;
	if ((rc = cli_config_load(&ca.cfg, &p, &d)) || (rc = ema_out_dir_check(o->out_dir)))
		return cli_fail("uq", rc);	/* the output directory before the study */
	ema_sweep_method_default(&p);	/* dop853 unless solver.method is given */
	/* the study's points run on every MPI rank (ema_sweep_exec): a
	 * singleton when started alone */
	if (MPI_Init(NULL, NULL) != MPI_SUCCESS) {
		fprintf(stderr, "emaref uq: MPI_Init failed\n");
		return 1;
	}
	ema_exec_set_engine(&cli_mpi_engine);
	int rank, nranks;
	MPI_Comm_rank(MPI_COMM_WORLD, &rank);
	MPI_Comm_size(MPI_COMM_WORLD, &nranks);
	if (nranks > 1) {
		int n = snprintf(command, sizeof command, "mpirun -np %d emaref", nranks);
		for (int i = 0; i < argc && n > 0 && (size_t)n < sizeof command; i++)
			n += snprintf(command + n, sizeof command - (size_t)n, " %s", argv[i]);
	}
	if (rank != 0)
		o->quiet = 1;
	{	/* the lock is rank 0's; every rank learns whether it was taken */
		int lc = rank == 0 ? cli_out_begin("uq", o->out_dir) : 0;
		MPI_Bcast(&lc, 1, MPI_INT, 0, MPI_COMM_WORLD);
		if (lc) {
			MPI_Finalize();
			return lc;
		}
	}
	if (!o->verification && !o->quiet)	/* e.g. run outside the source tree */
		fprintf(stderr, "emaref uq: no verification report (%s absent, no --verification): "
			"u_num is the study's own, measured by rerunning its points at rtol / 100\n", vdef);
	rc = ema_uq_run(&p, o);
	if (!rc && rank == 0)
		rc = cli_out_commit();
	ema_exec_set_engine(NULL);
	MPI_Finalize();
	if (rank != 0)
		return ema_exit_code(rc);
	if (rc)
		return cli_fail("uq", rc);
	printf("uncertainty report written: %s/uq.html, %s/uq.md, %s/uq.json, %s/figures/\n",
	       o->out_dir, o->out_dir, o->out_dir, o->out_dir);
	return 0;
}
