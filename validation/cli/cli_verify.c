/* cli_verify.c - `emaref verify`: the verification report (ema_verify.h).
 * Exit 0: every asserted check passed; 1: a check failed or a run failed;
 * 2: usage error or unreadable reference. */
#include "cli.h"
#include "ema_data.h"
#include "ema_io.h"
#include "ema_error.h"
#include "ema_verify.h"

#include <stdio.h>
#include <string.h>
#include <unistd.h>

static void progress(void *ctx, const char *what)
{
	(void)ctx;
	fprintf(stderr, "  verify: %s\n", what);
}

static int option(void *ctx, int id, const cli_value *v)
{
	ema_verify_opts *o = ctx;

	if (id == VER_QUICK)
		o->quick = 1;
	else if (id == VER_REFERENCE)
		o->reference = v->text;
	else if (v->i < 1 || v->i > 15)	/* VER_REPEATS */
		return cli_bad_value(v, "an integer in [1, 15]");
	else
		o->repeats = (int)v->i;
	return 0;
}

int cli_verify(int argc, char **argv)
{
	ema_verify_opts o = { 0 };
	ema_verify_summary s;
	cli_args a;
	char ref[4096];
	int quiet, rc;

	/* the shipped reference of the data root (ema_data.h) */
	o.reference = ema_data_path("reference/solutions/reference-normal.json", ref, sizeof ref);
	if ((rc = cli_parse("verify", option, &o, argc, argv, &a)))
		return rc == CLI_HELP ? 0 : rc;
	o.out = a.out;
	quiet = a.quiet;
	if (!quiet && isatty(STDERR_FILENO))
		o.progress = progress;
	if ((rc = ema_out_dir_check(o.out)))	/* before the computation */
		return cli_fail("verify", rc);
	if ((rc = cli_out_begin("verify", o.out)))	/* one writer per directory */
		return rc;
	rc = ema_verify_run(&o, &s);
	if (!rc)
		rc = cli_out_commit();
	if (rc)
		return cli_fail("verify", rc);
	if (!quiet)
		printf("emaref verify%s: %d checks, %d failed, %.1f s\n  %s/verification.html, .md, .json\n",
		       o.quick ? " --quick" : "", s.checks, s.failed, s.wall_s, o.out);
	if (s.failed)
		fprintf(stderr, "emaref verify: %d check(s) failed; first: %s\n", s.failed, s.first_failure);
	return s.failed ? 1 : 0;
}
