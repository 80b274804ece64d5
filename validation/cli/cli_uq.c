/* cli_uq.c - `emaref uq`: input uncertainty, sensitivity, identifiability,
 * calibration and the V&V 20 table (validation/uq/ema_uq.h). */
#include "cli.h"
#include "ema_error.h"
#include "ema_expdata.h"
#include "ema_params.h"
#include "ema_uq.h"

#include <errno.h>
#include <getopt.h>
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
	"reports/uncertainty).\n"
	"  --samples N        Sobol base rows (default 256; quick 8), or QMC points\n"
	"                     when only mc runs\n"
	"  --trajectories R   Morris trajectories (default 20; quick 4)\n"
	"  --seed S           Morris and bootstrap seed (default 1)\n"
	"  --verification F   take u_num from a verification report's summary\n"
	"                     (default: reports/verification/verification.json if\n"
	"                     present, else tolerance refinement)\n"
	"  --quick            a reduced study for CI (minutes)\n"
	"Exit: 0 success, 1 the nominal point failed, 2 usage or configuration\n"
	"error (the ranges file's errors name file:line).\n";

static int count(const char *opt, const char *v, size_t lo, size_t hi, size_t *out)
{
	char *end;
	errno = 0;
	unsigned long long n = strtoull(v, &end, 10);
	if (end == v || *end || errno || v[0] == '-' || n < lo || n > hi)
		return cli_usage_error("uq", "%s %s: expected an integer in [%zu, %zu]", opt, v, lo, hi);
	*out = (size_t)n;
	return 0;
}

int cli_uq(int argc, char **argv)
{
	static const struct option opts[] = {
		{ "config", required_argument, 0, 'c' }, { "set", required_argument, 0, 's' },
		{ "ranges", required_argument, 0, 'r' }, { "method", required_argument, 0, 'm' },
		{ "samples", required_argument, 0, 'n' }, { "trajectories", required_argument, 0, 't' },
		{ "seed", required_argument, 0, 'S' }, { "quick", no_argument, 0, 'q' },
		{ "verification", required_argument, 0, 'v' }, { "expdata", required_argument, 0, 'e' },
		{ "out", required_argument, 0, 'o' }, { "quiet", no_argument, 0, 'Q' },
		{ "help", no_argument, 0, 'h' }, { 0, 0, 0, 0 },
	};
	cli_config cfg = { 0 };
	ema_uq_opts o = { .out_dir = "reports/uncertainty", .methods = EMA_UQ_ALL, .seed = 1,
			  .calib_params = 4 };
	size_t samples = 0, traj = 0, seed = 1;
	const char *ranges = NULL, *verification = NULL;
	char command[4096] = "emaref", rpath[4200], vdef[] = "reports/verification/verification.json";
	int c, rc;
	for (int i = 0; i < argc; i++) {
		size_t len = strlen(command);
		snprintf(command + len, sizeof command - len, " %s", argv[i]);
	}
	o.command = command;
	optind = 1;
	opterr = 0;
	while ((c = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
		switch (c) {
		case 'c': cfg.config = optarg; break;
		case 's':
			if (cfg.nsets == CLI_MAX_SETS)
				return cli_usage_error("uq", "more than %d --set options", CLI_MAX_SETS);
			cfg.sets[cfg.nsets++] = optarg;
			break;
		case 'r': ranges = optarg; break;
		case 'm':
			if ((rc = ema_uq_methods(optarg, &o.methods)))
				return cli_fail("uq", rc);
			break;
		case 'n': if (count("--samples", optarg, 2, 1u << 20, &samples)) return 2; break;
		case 't': if (count("--trajectories", optarg, 2, 10000, &traj)) return 2; break;
		case 'S': if (count("--seed", optarg, 0, ULONG_MAX, &seed)) return 2; break;
		case 'q': o.quick = 1; break;
		case 'v': verification = optarg; break;
		case 'e': o.expdata_dir = optarg; break;
		case 'o': o.out_dir = optarg; break;
		case 'Q': o.quiet = 1; break;
		case 'h': fputs(usage_text, stdout); return 0;
		default:
			return cli_usage_error("uq", "unknown or incomplete option '%s' (see --help)",
					       argv[optind - 1]);
		}
	}
	if (optind < argc)
		return cli_usage_error("uq", "unexpected argument '%s' (see --help)", argv[optind]);
	o.samples = samples ? samples : o.quick ? 8 : 256;
	o.morris_r = traj ? traj : o.quick ? 4 : 20;
	o.calib_starts = o.quick ? 6 : 64;
	o.calib_params = o.quick ? 2 : 4;
	o.seed = seed;
	if (!ranges) {
		char dir[4096];
		const char *ed = o.expdata_dir ? o.expdata_dir : ema_expdata_default_dir(dir, sizeof dir);
		snprintf(rpath, sizeof rpath, "%s/assumed-ranges.ini", ed);
		ranges = rpath;
	}
	o.ranges = ranges;
	FILE *vf = verification ? NULL : fopen(vdef, "r");
	if (vf) {
		fclose(vf);
		verification = vdef;
	}
	o.verification = verification;
	ema_params p;
	ema_derived d;
	if ((rc = cli_config_load(&cfg, &p, &d)))
		return cli_fail("uq", rc);
	if ((rc = ema_uq_run(&p, &o)))
		return cli_fail("uq", rc);
	printf("uncertainty report written: %s/uq.html, %s/uq.md, %s/uq.json, %s/figures/\n",
	       o.out_dir, o.out_dir, o.out_dir, o.out_dir);
	return 0;
}
