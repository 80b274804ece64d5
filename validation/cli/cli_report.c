/* cli_report.c - `emaref report`: the paper-case validation report. */
#include "cli.h"
#include "ema_io.h"
#include "ema_error.h"
#include "ema_report.h"

#include <stdio.h>
#include <string.h>

static const char usage_text[] =
	"usage: emaref report [--config F] [--set section.key=value]... [--out DIR]\n"
	"                     [--quick] [--expdata DIR] [--quiet]\n\n"
	"Runs the paper case normal and faulty (simulation.t_end, 10 s by default;\n"
	"--quick: 2 s, for CI), the errata variants (profiles paper, consistent,\n"
	"literal) and the rk45/radau5 agreement check, and writes\n"
	"  DIR/report.html  DIR/report.md  DIR/results.json  DIR/figures/\n"
	"(default DIR: reports/paper-case).  The paper's numbers are read from\n"
	"experimental_data/ (--expdata, or $EMAREF_EXPDATA).  Exit: 0 success,\n"
	"1 a computation failed, 2 usage or configuration error.\n";

static void say(void *ctx, const char *msg)
{
	(void)ctx;
	fprintf(stderr, "emaref report: %s\n", msg);
}

int cli_report(int argc, char **argv)
{
	cli_config cfg = { 0 };
	ema_report_opts o = { .out = "reports/paper-case", .say = say };
	char command[2048] = "emaref";
	ema_params p;
	ema_derived d;
	int rc;

	for (int i = 0; i < argc; i++) {
		size_t len = strlen(command);
		snprintf(command + len, sizeof command - len, " %s", argv[i]);
	}
	o.command = command;
	for (int i = 1; i < argc; i++) {
		int k = cli_config_option(&cfg, argc, argv, &i);
		if (k < 0)
			return 2;
		if (k > 0)
			continue;
		if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
			fputs(usage_text, stdout);
			return 0;
		}
		if (!strcmp(argv[i], "--quick")) {
			o.quick = 1;
		} else if (!strcmp(argv[i], "--quiet")) {
			o.say = NULL;
		} else if (!strcmp(argv[i], "--out") || !strcmp(argv[i], "--expdata")) {
			if (i + 1 >= argc)
				return cli_usage_error("report", "%s needs a directory", argv[i]);
			if (argv[i][2] == 'o')
				o.out = argv[++i];
			else
				o.expdata = argv[++i];
		} else {
			return cli_usage_error("report", "unknown argument '%s' (see --help)", argv[i]);
		}
	}
	if ((rc = cli_config_load(&cfg, &p, &d)))
		return cli_fail("report", rc);
	if ((rc = ema_out_dir_check(o.out)))	/* before the computation */
		return cli_fail("report", rc);
	if ((rc = ema_report_run(&p, &o)))
		return cli_fail("report", rc);
	printf("report written: %s/report.html, %s/report.md, %s/results.json, %s/figures/\n",
	       o.out, o.out, o.out, o.out);
	return 0;
}
