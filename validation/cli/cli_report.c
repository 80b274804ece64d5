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

enum { OPT_QUICK = CLI_OPT_OWN, OPT_EXPDATA };

static const cli_option options[] = {
	{ "quick", OPT_QUICK, NULL },
	{ "expdata", OPT_EXPDATA, "a directory" },
	{ NULL, 0, NULL }
};

static int option(void *ctx, int id, const char *val)
{
	ema_report_opts *o = ctx;

	if (id == OPT_QUICK)
		o->quick = 1;
	else
		o->expdata = val;
	return 0;
}

int cli_report(int argc, char **argv)
{
	cli_args a;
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
	if ((rc = cli_parse("report", usage_text, CLI_USE_CONFIG | CLI_USE_OUT | CLI_USE_QUIET,
			    options, option, &o, argc, argv, &a)))
		return rc == 1 ? 0 : 2;
	if (a.out)
		o.out = a.out;
	if (a.quiet)
		o.say = NULL;
	if ((rc = cli_config_load(&a.cfg, &p, &d)))
		return cli_fail("report", rc);
	if ((rc = ema_out_dir_check(o.out)))	/* before the computation */
		return cli_fail("report", rc);
	if ((rc = cli_out_begin("report", o.out)))	/* one writer per directory */
		return rc;
	if ((rc = ema_report_run(&p, &o)) || (rc = cli_out_commit()))
		return cli_fail("report", rc);
	printf("report written: %s/report.html, %s/report.md, %s/results.json, %s/figures/\n",
	       o.out, o.out, o.out, o.out);
	return 0;
}
