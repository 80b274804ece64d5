/* cli_options.c - the option table of the subcommands (cli.h): the common
 * options declared once, each subcommand's own rows appended, parsed with
 * getopt_long.  Errors are usage errors (exit 2) naming the option:
 * "--out needs a directory", "unknown argument '--bogus'". */
#include "cli.h"

#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The common options, in the order of the mask bits that enable them. */
static const struct {
	unsigned use;
	cli_option opt;
} common[] = {
	{ CLI_USE_CONFIG, { "config", CLI_OPT_CONFIG, "a file name" } },
	{ CLI_USE_CONFIG, { "set", CLI_OPT_SET, "section.key=value" } },
	{ CLI_USE_OUT, { "out", CLI_OPT_OUT, "a directory" } },
	{ CLI_USE_QUIET, { "quiet", CLI_OPT_QUIET, NULL } },
};
#define NCOMMON (sizeof common / sizeof common[0])
#define MAX_OPTS 64

/* The table row with this id among the rows in use, or NULL. */
static const cli_option *row_of(const cli_option *const *rows, int n, int id)
{
	for (int k = 0; k < n; k++)
		if (rows[k]->id == id)
			return rows[k];
	return NULL;
}

static int common_option(const char *cmd, int id, const char *val, cli_args *a)
{
	switch (id) {
	case CLI_OPT_CONFIG:
		if (!*val)
			return cli_usage_error(cmd, "--config needs a file name");
		a->cfg.config = val;
		return 0;
	case CLI_OPT_SET:
		if (!*val)
			return cli_usage_error(cmd, "--set needs section.key=value");
		return cli_config_add(&a->cfg, cmd, NULL, val, "--set");
	case CLI_OPT_OUT:
		if (!*val)
			return cli_usage_error(cmd, "--out needs a directory");
		a->out = val;
		return 0;
	default:	/* CLI_OPT_QUIET */
		a->quiet = 1;
		return 0;
	}
}

int cli_parse(const char *cmd, const char *usage, unsigned mask,
	      const cli_option *own, cli_option_fn fn, void *ctx,
	      int argc, char **argv, cli_args *a)
{
	static const cli_option help = { "help", CLI_OPT_HELP, NULL };
	const cli_option *rows[MAX_OPTS];
	struct option lo[MAX_OPTS + 1];
	int n = 0, c;

	memset(a, 0, sizeof *a);
	rows[n++] = &help;
	for (size_t k = 0; k < NCOMMON; k++)
		if (common[k].use & mask)
			rows[n++] = &common[k].opt;
	for (; own && own->name && n < MAX_OPTS; own++)
		rows[n++] = own;
	for (int k = 0; k < n; k++)
		lo[k] = (struct option){ rows[k]->name,
			rows[k]->arg ? required_argument : no_argument, NULL, rows[k]->id };
	lo[n] = (struct option){ 0, 0, 0, 0 };

	/* '+': stop at the first operand (none is accepted); ':': report a
	 * missing value as ':'; errors are printed here, not by getopt */
	opterr = 0;
	optind = 0;
	while ((c = getopt_long(argc, argv, "+:h", lo, NULL)) != -1) {
		const cli_option *r;
		int rc;

		if (c == ':') {
			r = row_of(rows, n, optopt);
			return cli_usage_error(cmd, "--%s needs %s", r ? r->name : "?",
					       r ? r->arg : "a value");
		}
		if (c == '?') {
			/* a known flag given a value (--quiet=1), or unknown */
			r = optopt ? row_of(rows, n, optopt) : NULL;
			if (r && !r->arg && strchr(argv[optind - 1], '='))
				return cli_usage_error(cmd, "--%s takes no value", r->name);
			return cli_usage_error(cmd, "unknown argument '%s'", argv[optind - 1]);
		}
		if (c == CLI_OPT_HELP) {
			fputs(usage, stdout);
			return 1;
		}
		if (c < CLI_OPT_OWN)
			rc = common_option(cmd, c, optarg, a);
		else
			rc = fn(ctx, c, optarg);
		if (rc)
			return 2;
	}
	if (optind < argc)
		return cli_usage_error(cmd, "unknown argument '%s'", argv[optind]);
	return 0;
}

int cli_number(const char *cmd, const char *opt, const char *s, double *x)
{
	char *end;

	*x = strtod(s, &end);
	if (end == s || *end || !isfinite(*x))
		return cli_usage_error(cmd, "%s '%s' is not a finite number", opt, s);
	return 0;
}
