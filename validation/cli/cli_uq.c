/* cli_uq.c - `emaref uq`: input uncertainty, sensitivity, identifiability,
 * calibration and the V&V 20 table (validation/uq/ema_uq.h). */
#include "cli.h"
#include "ema_error.h"
#include "ema_io.h"
#include "ema_expdata.h"
#include "ema_params.h"
#include "ema_run.h"
#include "ema_uq.h"

#include <errno.h>
#include <mpi.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char usage_text[] =
	"usage: emaref uq [--config F] [--set section.key=value]... [--ranges FILE]\n"
	"                 [--method local|morris|sobol|mc|calibrate|all[,...]]\n"
	"                 [--samples N] [--trajectories R] [--seed S] [--quick]\n"
	"                 [--verification FILE] [--expdata DIR] [--out DIR] [--quiet]\n\n"
	"The uncertainty study of the assumed parameters (experimental_data/\n"
	"assumed-ranges.ini by default): local sensitivities of every published\n"
	"quantity (f_b, P1..P3 of the eight channels normal and faulty, FC),\n"
	"Morris screening, Sobol indices with bootstrap intervals, quasi-Monte-\n"
	"Carlo propagation, identifiability, calibration to the paper's and the\n"
	"rig's FC, and the ASME V&V 20 table E = S - D against u_val.  Writes\n"
	"DIR/uq.html, uq.md, uq.json, sobol-design.csv and figures/ (default DIR\n"
	"reports/uncertainty).  Every point runs dop853 (the fastest integrator at\n"
	"equal accuracy, `make bench`) unless solver.method is given by --config\n"
	"or --set.\n"
	"  --samples N        Sobol base rows (default 256; quick 8), or QMC points\n"
	"                     when only mc runs\n"
	"  --trajectories R   Morris trajectories (default 20; quick 4)\n"
	"  --seed S           Morris and bootstrap seed (default 1)\n"
	"  --verification F   take u_num from a verification report's summary\n"
	"                     (default: reports/verification/verification.json if\n"
	"                     present, else tolerance refinement)\n"
	"  --resume           continue a killed study: the points journalled in\n"
	"                     DIR/uq.journal are taken from it (same uq.json)\n"
	"  --sobol-max N      Sobol N doubles up to N while an FC's indices are\n"
	"                     unresolved (default: no growth; say unresolved)\n"
	"  --scan-step DEG    the spall scan's base step in phi_f (default 2; quick 8)\n"
	"  --scan-slices N    return-tube angles of the scan (default 5; quick 2)\n"
	"  --quick            a reduced study for CI (minutes); it says it is not\n"
	"                     the study of record\n"
	"Parallel: mpirun -np N emaref uq ... (every rank computes the study's\n"
	"points through the sweep engine; rank 0 writes).\n"
	"Exit: 0 success, 1 the nominal point failed, 2 usage or configuration\n"
	"error (the ranges file's errors name file:line).\n";

enum { O_RANGES = CLI_OPT_OWN, O_METHOD, O_SAMPLES, O_TRAJ, O_SEED, O_QUICK, O_VERIF, O_EXPDATA,
       O_SCAN_STEP, O_SCAN_SLICES, O_SOBOL_MAX, O_RESUME };

static const cli_option own[] = {
	{ "ranges", O_RANGES, "a file" }, { "method", O_METHOD, "a method list" },
	{ "samples", O_SAMPLES, "a count" }, { "trajectories", O_TRAJ, "a count" },
	{ "seed", O_SEED, "an integer" }, { "quick", O_QUICK, NULL },
	{ "verification", O_VERIF, "a file" }, { "expdata", O_EXPDATA, "a directory" },
	{ "scan-step", O_SCAN_STEP, "degrees" }, { "scan-slices", O_SCAN_SLICES, "a count" },
	{ "sobol-max", O_SOBOL_MAX, "a count" }, { "resume", O_RESUME, NULL },
	{ NULL, 0, NULL },
};

typedef struct uq_args {
	ema_uq_opts o;
	size_t samples, traj, seed;
	const char *ranges, *verification;
} uq_args;

static int count(const char *opt, const char *v, size_t lo, size_t hi, size_t *out)
{
	char *end;
	errno = 0;
	unsigned long long n = strtoull(v, &end, 10);
	if (end == v || *end || errno || v[0] == '-' || n < lo || n > hi)
		return cli_usage_error("uq", "--%s %s: expected an integer in [%zu, %zu]", opt, v, lo, hi);
	*out = (size_t)n;
	return 0;
}

static int on_option(void *ctx, int id, const char *val)
{
	uq_args *a = ctx;
	int rc;
	switch (id) {
	case O_RANGES: a->ranges = val; return 0;
	case O_METHOD:
		if ((rc = ema_uq_methods(val, &a->o.methods)))
			return cli_fail("uq", rc);
		return 0;
	case O_SAMPLES: return count("samples", val, 2, 1u << 20, &a->samples);
	case O_TRAJ: return count("trajectories", val, 2, 10000, &a->traj);
	case O_SEED: return count("seed", val, 0, ULONG_MAX, &a->seed);
	case O_QUICK: a->o.quick = 1; return 0;
	case O_RESUME: a->o.resume = 1; return 0;
	case O_VERIF: a->verification = val; return 0;
	case O_EXPDATA: a->o.expdata_dir = val; return 0;
	case O_SCAN_STEP: {
		char *end;
		double d = strtod(val, &end);
		if (end == val || *end || !(d >= 0.01 && d <= 45))
			return cli_usage_error("uq", "--scan-step %s: expected degrees in [0.01, 45]", val);
		a->o.scan_step = d * 3.14159265358979323846 / 180;
		return 0;
	}
	case O_SCAN_SLICES: return count("scan-slices", val, 1, 16, &a->o.scan_slices);
	case O_SOBOL_MAX: return count("sobol-max", val, 2, 1u << 20, &a->o.sobol_max);
	}
	return cli_usage_error("uq", "unhandled option");
}

int cli_uq(int argc, char **argv)
{
	uq_args a = { .o = { .methods = EMA_UQ_ALL }, .seed = 1 };
	cli_args ca = { 0 };
	char command[4096] = "emaref", rpath[4200];
	static const char vdef[] = "reports/verification/verification.json";
	int rc;
	for (int i = 0; i < argc; i++) {
		size_t len = strlen(command);
		snprintf(command + len, sizeof command - len, " %s", argv[i]);
	}
	rc = cli_parse("uq", usage_text, CLI_USE_CONFIG | CLI_USE_OUT | CLI_USE_QUIET, own,
		       on_option, &a, argc, argv, &ca);
	if (rc)
		return rc == 1 ? 0 : rc;
	ema_uq_opts *o = &a.o;
	o->command = command;
	o->out_dir = ca.out ? ca.out : "reports/uncertainty";
	o->quiet = ca.quiet;
	o->samples = a.samples ? a.samples : o->quick ? 8 : 256;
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
	rc = ema_uq_run(&p, o);
	MPI_Finalize();
	if (rank != 0)
		return ema_exit_code(rc);
	if (rc)
		return cli_fail("uq", rc);
	printf("uncertainty report written: %s/uq.html, %s/uq.md, %s/uq.json, %s/figures/\n",
	       o->out_dir, o->out_dir, o->out_dir, o->out_dir);
	return 0;
}
