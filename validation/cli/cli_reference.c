/* cli_reference.c - `emaref reference`: certified extended-precision
 * reference solutions (issue 5), the front end of ema_reference.h
 * (validation/run/): it parses the options, loads the parameter set of
 * the case, and hands the computation and the files to the library.
 */
#include "cli.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ema_error.h"
#include "ema_io.h"
#include "ema_reference.h"

#define CMD "reference"

static void usage(void)
{
	printf("usage: emaref reference [--config F] [--set section.key=value]...\n"
	       "         [--case normal|faulty] [--window S] [--periods K] [--settle S]\n"
	       "         [--bits B] [--rtol X] [--bits-check B2] [--rtol-check X2]\n"
	       "         [--params binary64|decimal] [--no-check] [--out DIR] [--name BASE]\n\n"
	       "Extended-precision reference solution (MPFR, Gragg-Bulirsch-Stoer), printed\n"
	       "with its agreeing digits: those on which the reference and the check run\n"
	       "agree (an estimate of the accuracy, not a bound).\n"
	       "  --case       normal (default) or faulty (model.fault=spall)\n"
	       "  --window S   samples t = n/f_s in [0, S) (default 2 T_b; 0 = none)\n"
	       "  --periods K  exact harmonics over [t_settle, t_settle + K T_b] (default:\n"
	       "               the whole periods after t_settle inside the window, if any)\n"
	       "  --settle S   t_settle (default simulation.t_settle)\n"
	       "  --bits B     working precision of the reference run (192)\n"
	       "  --rtol X     its tolerance (1e-30)\n"
	       "  --bits-check, --rtol-check  the check run (B + 64, X / 1e4)\n"
	       "  --params P   parameter set: binary64 (default; the double code's values,\n"
	       "               exactly) or decimal (decimal texts, derived quantities in MPFR)\n"
	       "  --no-check   one run, no agreeing digits (digit counts null)\n"
	       "  --out DIR    output directory (.)\n"
	       "  --name BASE  file names BASE.json, BASE-samples.csv (reference-<case>)\n"
	       "With --window 0 the run is driven period by period after t_settle and the\n"
	       "JSON also gives each period's harmonics and the state change per period.\n");
}

static int opt_value(int argc, char **argv, int *i, const char *name, const char **v)
{
	size_t n = strlen(name);

	if (strncmp(argv[*i], name, n) != 0)
		return 0;
	if (argv[*i][n] == '=') {
		*v = argv[*i] + n + 1;
		return 1;
	}
	if (argv[*i][n] != '\0')
		return 0;
	*v = *i + 1 < argc ? argv[++*i] : NULL;
	return 1;
}

static int parse_double(const char *s, double *x)
{
	char *end;
	if (!s || !*s)
		return -1;
	*x = strtod(s, &end);
	return *end || !isfinite(*x) ? -1 : 0;
}

int cli_reference(int argc, char **argv)
{
	cli_config cfg = { 0 };
	ema_params p;
	ema_derived d;
	const char *case_name = "normal", *out_dir = ".", *base = NULL;
	char base_buf[80];
	double window = -1, settle = -1, rtol = 1e-30, rtol2 = 0;
	long bits = 192, bits2 = 0, periods = -1;
	int check = 1, rc;
	enum ema_mp_paramset pset = EMA_MP_PARAMS_BINARY64;
	ema_ref_spec rs = { 0 };
	ema_reference r;
	char cmdline[4096] = "emaref", path[4200];
	double t_all = ema_reference_clock();

	for (int i = 0; i < argc; i++) {	/* argv[0] is "reference" */
		size_t len = strlen(cmdline);
		snprintf(cmdline + len, sizeof cmdline - len, " %s", argv[i]);
	}
	for (int i = 1; i < argc; i++) {
		const char *v;
		int c;
		if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
			usage();
			return 0;
		}
		c = cli_config_option(&cfg, argc, argv, &i);
		if (c < 0)
			return 2;
		if (c > 0)
			continue;
		if (opt_value(argc, argv, &i, "--case", &v)) {
			if (!v || (strcmp(v, "normal") && strcmp(v, "faulty")))
				return cli_usage_error(CMD, "--case must be normal or faulty");
			case_name = v;
		} else if (opt_value(argc, argv, &i, "--window", &v)) {
			if (parse_double(v, &window) || window < 0)
				return cli_usage_error(CMD, "--window needs a time >= 0 s");
		} else if (opt_value(argc, argv, &i, "--settle", &v)) {
			if (parse_double(v, &settle) || settle < 0)
				return cli_usage_error(CMD, "--settle needs a time >= 0 s");
		} else if (opt_value(argc, argv, &i, "--periods", &v)) {
			double x;
			if (parse_double(v, &x) || x < 0 || x != floor(x) || x > 1e6)
				return cli_usage_error(CMD, "--periods needs a whole number >= 0");
			periods = (long)x;
		} else if (opt_value(argc, argv, &i, "--bits", &v)) {
			double x;
			if (parse_double(v, &x) || x < 64 || x > 4096 || x != floor(x))
				return cli_usage_error(CMD, "--bits must be a whole number in [64, 4096]");
			bits = (long)x;
		} else if (opt_value(argc, argv, &i, "--bits-check", &v)) {
			double x;
			if (parse_double(v, &x) || x < 64 || x > 8192 || x != floor(x))
				return cli_usage_error(CMD, "--bits-check must be a whole number in [64, 8192]");
			bits2 = (long)x;
		} else if (opt_value(argc, argv, &i, "--rtol", &v)) {
			if (parse_double(v, &rtol) || rtol <= 0 || rtol >= 1e-3)
				return cli_usage_error(CMD, "--rtol must be in (0, 1e-3)");
		} else if (opt_value(argc, argv, &i, "--rtol-check", &v)) {
			if (parse_double(v, &rtol2) || rtol2 <= 0 || rtol2 >= 1e-3)
				return cli_usage_error(CMD, "--rtol-check must be in (0, 1e-3)");
		} else if (opt_value(argc, argv, &i, "--params", &v)) {
			if (!v || ema_mp_paramset_parse(v, &pset))
				return cli_usage_error(CMD, "--params must be binary64 or decimal");
		} else if (!strcmp(argv[i], "--no-check")) {
			check = 0;
		} else if (opt_value(argc, argv, &i, "--out", &v)) {
			if (!v || !*v)
				return cli_usage_error(CMD, "--out needs a directory");
			out_dir = v;
		} else if (opt_value(argc, argv, &i, "--name", &v)) {
			if (!v || !*v || strchr(v, '/') || strlen(v) > 64)
				return cli_usage_error(CMD, "--name needs a file base name (no '/')");
			base = v;
		} else {
			return cli_usage_error(CMD, "unknown argument '%s'", argv[i]);
		}
	}
	if (!base) {
		snprintf(base_buf, sizeof base_buf, "reference-%s", case_name);
		base = base_buf;
	}
	if (!bits2)
		bits2 = bits + 64;
	if (!(rtol2 > 0))
		rtol2 = rtol * 1e-4;
	if (check && (bits2 <= bits || rtol2 >= rtol))
		return cli_usage_error(CMD, "the check run must tighten both: --bits-check %ld > "
				       "--bits %ld and --rtol-check %g < --rtol %g",
				       bits2, bits, rtol2, rtol);
	if (!strcmp(case_name, "faulty")) {
		if (cfg.nsets >= CLI_MAX_SETS)
			return cli_usage_error(CMD, "too many --set options");
		cfg.sets[cfg.nsets++] = "model.fault=spall";
	} else {
		if (cfg.nsets >= CLI_MAX_SETS)
			return cli_usage_error(CMD, "too many --set options");
		cfg.sets[cfg.nsets++] = "model.fault=none";
	}
	rc = cli_config_load(&cfg, &p, &d);
	if (rc)
		return cli_fail(CMD, rc);
	if (window < 0)
		window = 2 * d.T_b;
	if (settle < 0)
		settle = p.t_settle;
	if (periods < 0)
		periods = window > settle ? (long)floor((window - settle) / d.T_b) : 0;
	rs.window = window;
	rs.periods = (int)periods;
	rs.t_settle = settle;
	rs.set = pset;
	rs.bits = bits;
	rs.bits_check = bits2;
	rs.rtol = rtol;
	rs.rtol_check = rtol2;
	rs.check = check;
	if (window == 0 && periods == 0)
		return cli_usage_error(CMD, "nothing to compute: --window 0 and no whole period "
				       "after t_settle (give --periods K)");

	if ((rc = ema_out_dir_check(out_dir)))	/* before the computation */
		return cli_fail(CMD, rc);
	if ((rc = cli_out_begin(CMD, out_dir)))	/* one writer per directory */
		return rc;
	rc = ema_reference_compute(&p, &d, &rs, &r);
	if (!rc)
		rc = ema_reference_write(&r, &p, &d, out_dir, base, case_name, cmdline,
					 t_all, path, sizeof path);
	if (!rc)
		rc = cli_out_commit();
	if (!rc)
		printf("emaref reference: wrote %s (%zu samples, %ld periods of harmonics, "
		       "%.1f s)\n", path, r.best->ns, periods, ema_reference_clock() - t_all);
	ema_reference_free(&r);
	return rc ? cli_fail(CMD, rc) : 0;
}
