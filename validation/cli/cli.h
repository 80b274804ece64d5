/* cli.h - the subcommands of the emaref program.  Only this front end
 * prints and chooses exit codes (0 success, 1 computation failed, 2 usage
 * or configuration error). */
#ifndef EMA_CLI_H
#define EMA_CLI_H

int cli_params(int argc, char **argv);
int cli_simulate(int argc, char **argv);
int cli_spectrum(int argc, char **argv);
int cli_report(int argc, char **argv);
int cli_reference(int argc, char **argv);
int cli_verify(int argc, char **argv);
int cli_compare(int argc, char **argv);
int cli_conformance(int argc, char **argv);
int cli_sweep(int argc, char **argv);
int cli_uq(int argc, char **argv);

/* Print the recorded library error as "emaref <cmd>: <message>" on stderr
 * and return the exit code of its status. */
int cli_fail(const char *cmd, int status);
/* Print a usage error and return 2. */
int cli_usage_error(const char *cmd, const char *fmt, ...)
	__attribute__((format(printf, 2, 3)));

/* --config F and --set section.key=value (repeatable), common to the
 * subcommands that take a parameter set. */
#define CLI_MAX_SETS 256
typedef struct cli_config {
	const char *config;		/* NULL: built-in defaults (= reference/paper.ini) */
	/* the overrides in command-line order: with keys[k] NULL, sets[k] is
	 * a --set "section.key=value"; else sets[k] is the value text of the
	 * parameter keys[k] ("solver.rtol"), given by the option origins[k]
	 * ("--rtol", named in its messages) */
	const char *sets[CLI_MAX_SETS];
	const char *keys[CLI_MAX_SETS];
	const char *origins[CLI_MAX_SETS];
	int nsets;
} cli_config;

/* Append the override "parameter key = value text" given by option origin
 * (a shorthand such as --rtol for solver.rtol); 0, or 2 after a usage
 * error when the table is full. */
int cli_config_add(cli_config *c, const char *cmd, const char *key,
		   const char *value, const char *origin);

/* ---- the option table (cli_options.c), parsed with getopt_long ---- */

/* The options every subcommand may take, declared once (cli_options.c):
 * --help/-h always; the others where the subcommand's mask asks for them. */
enum cli_common_id {
	CLI_OPT_HELP = 'h',
	CLI_OPT_CONFIG = 256,	/* --config FILE  (CLI_USE_CONFIG) */
	CLI_OPT_SET,		/* --set S.K=V    (CLI_USE_CONFIG) */
	CLI_OPT_OUT,		/* --out DIR      (CLI_USE_OUT) */
	CLI_OPT_QUIET,		/* --quiet        (CLI_USE_QUIET) */
	CLI_OPT_OWN = 320	/* a subcommand's own ids start here */
};
#define CLI_USE_CONFIG 1u
#define CLI_USE_OUT 2u
#define CLI_USE_QUIET 4u

/* One row of a subcommand's own option table (terminated by a NULL name). */
typedef struct cli_option {
	const char *name;	/* long name without "--" */
	int id;			/* >= CLI_OPT_OWN, unique in the table */
	const char *arg;	/* what the value is, for "--name needs <arg>"
				   ("a directory"); NULL: a flag without value */
} cli_option;

/* What the common options set. */
typedef struct cli_args {
	cli_config cfg;		/* --config, --set */
	const char *out;	/* --out (NULL when not given) */
	int quiet;		/* --quiet */
} cli_args;

/* Called for each of the subcommand's own options in command-line order
 * (val NULL for a flag); returns 0, or 2 after cli_usage_error(). */
typedef int (*cli_option_fn)(void *ctx, int id, const char *val);

/* Parse argv[1..] (argv[0] is the subcommand's name cmd) against the
 * common options of mask and the table own (may be NULL) with
 * getopt_long.  --help prints usage to stdout.  Returns 0 (parsed), 1
 * (help printed: exit 0) or 2 (a usage error naming the option printed). */
int cli_parse(const char *cmd, const char *usage, unsigned mask,
	      const cli_option *own, cli_option_fn fn, void *ctx,
	      int argc, char **argv, cli_args *a);

/* Parse s as a finite number; 0, or 2 after the usage error
 * "--name 'S' is not a finite number". */
int cli_number(const char *cmd, const char *opt, const char *s, double *x);

/* If argv[*i] is --config/--set (value as the next argument or after
 * '='), consume it (advancing *i past the value) and return 1; return 0
 * if it is another argument; return -1 after printing a usage error.
 * The hand-written form, left for the subcommands not yet on cli_parse()
 * (reference); the others take --config/--set through CLI_USE_CONFIG. */
int cli_config_option(cli_config *c, int argc, char **argv, int *i);

struct ema_params;
struct ema_derived;
/* Defaults, then the file, then the --set overrides in order, then
 * ema_params_derive().  Returns 0 or an ema_status (error recorded). */
int cli_config_load(const cli_config *c, struct ema_params *p,
		    struct ema_derived *d);

#endif
