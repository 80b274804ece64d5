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

static const char usage_text[] =
	"usage: emaref verify [--quick] [--out DIR] [--reference REF.json] [--repeats N]\n\n"
	"Writes DIR/verification.{html,md,json} and DIR/figures/ (default DIR\n"
	"reports/verification): order of accuracy of rk45, radau5 and the MPFR\n"
	"integrator (toy problem and an event-free window of the paper case; the\n"
	"paper's rk45-fixed across events), tolerance proportionality and\n"
	"work-precision against the shipped MPFR reference (default\n"
	"reference/solutions/reference-normal.json), solution verification of the\n"
	"exact and FFT harmonics and FC (Richardson, GCI as u_num), the paper's\n"
	"numerical setup, the cross-solver agreement matrix, and a summary of every\n"
	"published quantity as value +- u_num.  --quick: the reduced set for CI\n"
	"(seconds).  --repeats: timing repeats for work-precision (default 5, quick 1).\n"
	"Exit: 0 every check passed, 1 a check or a run failed, 2 usage or input error.\n";

static void progress(void *ctx, const char *what)
{
	(void)ctx;
	fprintf(stderr, "  verify: %s\n", what);
}

enum { OPT_QUICK = CLI_OPT_OWN, OPT_REFERENCE, OPT_REPEATS };

static const cli_option options[] = {
	{ "quick", OPT_QUICK, NULL },
	{ "reference", OPT_REFERENCE, "a value" },
	{ "repeats", OPT_REPEATS, "a value" },
	{ NULL, 0, NULL }
};

static int option(void *ctx, int id, const char *val)
{
	ema_verify_opts *o = ctx;

	if (id == OPT_QUICK)
		o->quick = 1;
	else if (id == OPT_REFERENCE)
		o->reference = val;
	else if (sscanf(val, "%d", &o->repeats) != 1 || o->repeats < 1 || o->repeats > 15)
		return cli_usage_error("verify", "--repeats %s: must be 1..15", val);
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
	if ((rc = cli_parse("verify", usage_text, CLI_USE_OUT | CLI_USE_QUIET, options, option,
			    &o, argc, argv, &a)))
		return rc == 1 ? 0 : 2;
	o.out = a.out ? a.out : "reports/verification";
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
