/* cli_report.c - `emaref report`: the paper-case validation report. */
#include "cli.h"
#include "ema_io.h"
#include "ema_error.h"
#include "ema_report.h"

#include <stdio.h>
#include <string.h>

static void say(void *ctx, const char *msg)
{
	(void)ctx;
	fprintf(stderr, "emaref report: %s\n", msg);
}

static int option(void *ctx, int id, const cli_value *v)
{
	ema_report_opts *o = ctx;

	if (id == REP_QUICK)
		o->quick = 1;
	else if (id == REP_UQ)
		o->uq = v->text;
	else	/* REP_EXPDATA */
		o->expdata = v->text;
	return 0;
}

int cli_report(int argc, char **argv)
{
	cli_args a;
	ema_report_opts o = { .say = say };
	char command[2048];
	ema_params p;
	ema_derived d;
	int rc;

	cli_command_line(command, sizeof command, "emaref", argc, argv, 0);
	o.command = command;
	if ((rc = cli_parse("report", option, &o, argc, argv, &a)))
		return rc == CLI_HELP ? 0 : rc;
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
