/* cli.h - the subcommands of the emaref program, their option table
 * (cli_table.h) and its parser.  Only this front end prints and chooses
 * exit codes (0 success, 1 computation failed, 2 usage or configuration
 * error). */
#ifndef EMA_CLI_H
#define EMA_CLI_H

#include <stddef.h>
#include <stdio.h>

#include "cli_table.h"

/* the subcommands: int cli_<name>(int argc, char **argv), argv[0] = name */
#define CLI_DECLARE(name, mask, out, summary) int cli_##name(int argc, char **argv);
CLI_COMMANDS(CLI_DECLARE)
#undef CLI_DECLARE

/* Print the recorded library error as "emaref <cmd>: <message>" on stderr
 * and return the exit code of its status. */
int cli_fail(const char *cmd, int status);
/* Print a usage error "emaref <cmd>: <message>" and the pointer to --help
 * on stderr; return 2. */
int cli_usage_error(const char *cmd, const char *fmt, ...)
	__attribute__((format(printf, 2, 3)));
/* With on != 0, cli_fail() and the usage errors print nothing (the
 * non-zero MPI ranks, which check the same arguments as rank 0). */
void cli_set_silent(int on);
int cli_is_silent(void);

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
 * (a shorthand such as --rtol for solver.rtol; key NULL: value is a whole
 * "section.key=value"); 0, or 2 after a usage error when the table is
 * full. */
int cli_config_add(cli_config *c, const char *cmd, const char *key,
		   const char *value, const char *origin);

struct ema_params;
struct ema_derived;
/* Defaults, then the file, then the --set overrides in order, then
 * ema_params_derive().  Returns 0 or an ema_status (error recorded). */
int cli_config_load(const cli_config *c, struct ema_params *p,
		    struct ema_derived *d);

/* "PREFIX ARG0 ARG1 ..." into buf (truncated to n), each argument after
 * one space; with quote, an argument holding a blank or a quote is
 * written in single quotes.  The command line recorded in the outputs. */
void cli_command_line(char *buf, size_t n, const char *prefix, int argc,
		      char **argv, int quote);

/* ---- the option table (cli_table.h), parsed with getopt_long ---- */

enum cli_kind { CLI_FLAG, CLI_NUMBER, CLI_INT, CLI_STRING, CLI_PATH, CLI_KEYVAL, CLI_RANGE };
#define CLI_REPEAT 1u	/* the option may be given more than once */

/* which common options (CLI_OPTS_common) a subcommand takes */
#define CLI_USE_CONFIG 1u	/* --config, --set */
#define CLI_USE_OUT 2u		/* --out */
#define CLI_USE_QUIET 4u	/* --quiet */

/* the ids of the options: --help, the common ones, then each subcommand's
 * own from CLI_OPT_OWN (an enum per subcommand, from its table rows) */
#define CLI_ENUM(id, ...) id,
enum cli_common_id {
	CLI_OPT_HELP = 'h',
	CLI_OPT_COMMON_ = 255,
	CLI_OPTS_common(CLI_ENUM)
	CLI_OPT_OWN = 320
};
#define CLI_OWN_ENUM(name, mask, out, summary) \
	enum cli_##name##_id { CLI_##name##_ = CLI_OPT_OWN - 1, CLI_OPTS_##name(CLI_ENUM) };
CLI_COMMANDS(CLI_OWN_ENUM)
#undef CLI_OWN_ENUM

/* One row of the table. */
typedef struct cli_opt {
	const char *name;	/* long name without "--" */
	int id;
	enum cli_kind kind;
	unsigned flags;		/* CLI_REPEAT */
	const char *metavar;	/* the argument in the help ("S", "FILE"); NULL for a flag */
	const char *help;	/* its meaning ('\n': a continuation line) */
} cli_opt;

/* One subcommand. */
typedef struct cli_command {
	const char *name;
	int (*run)(int argc, char **argv);
	unsigned mask;		/* CLI_USE_* */
	const char *out_default;	/* --out's default directory, NULL: none */
	const char *summary;	/* its line in `emaref help` */
	const char *synopsis;	/* "usage: emaref NAME ..." lines */
	const char *about;	/* what it does, before the options */
	const char *exits;	/* its exit codes, after the options */
	const cli_opt *opts;	/* its own rows, terminated by a NULL name */
} cli_command;

/* The i-th subcommand of the table (NULL past the last), the one named
 * name (NULL if none), and the common rows (their count in *n). */
const cli_command *cli_command_get(size_t i);
const cli_command *cli_command_find(const char *name);
const cli_opt *cli_common_opts(size_t *n);
/* Whether c takes the common option of row common (its CLI_USE_* mask). */
int cli_takes(const cli_command *c, const cli_opt *common);
/* The --help of cmd (synopsis, description, every option it takes with
 * its argument and meaning, exit codes), and the top-level usage listing
 * the subcommands. */
void cli_print_help(const cli_command *cmd, FILE *f);
void cli_print_usage(FILE *f);

/* An option's value as the handler sees it, parsed by its kind. */
typedef struct cli_value {
	const char *cmd;	/* the subcommand, for messages */
	const char *opt;	/* the option's long name, for messages */
	const char *text;	/* the argument as given (NULL for a flag) */
	double num;		/* NUMBER, INT, RANGE (LO) */
	double hi;		/* RANGE (HI) */
	long long i;		/* INT */
	unsigned long long u;	/* INT, when not negative (also above LLONG_MAX) */
	int neg;		/* INT: below zero */
} cli_value;

/* Called for each of the subcommand's own options in command-line order;
 * returns 0, or the exit code after a printed error (2 for usage). */
typedef int (*cli_handler)(void *ctx, int id, const cli_value *v);

/* What the common options set. */
typedef struct cli_args {
	cli_config cfg;		/* --config, --set */
	const char *out;	/* --out, else the table's default (may be NULL) */
	int quiet;		/* --quiet */
} cli_args;

#define CLI_HELP (-1)	/* cli_parse: the help was printed; exit 0 */

/* Parse argv[1..] (argv[0] is the subcommand cmd) against its table rows
 * with getopt_long; every error names the option in one wording
 * ("unknown option '--x'; did you mean '--t-end'?", "option '--t-end'
 * needs a number, got '4mm'").  Returns 0 (parsed), CLI_HELP (--help
 * printed on stdout), or the exit code after an error (2, or a handler's
 * code). */
int cli_parse(const char *cmd, cli_handler fn, void *ctx, int argc, char **argv,
	      cli_args *a);
/* "option '--OPT' needs WHAT, got 'TEXT'" as a usage error; returns 2. */
int cli_bad_value(const cli_value *v, const char *what);

/* The output directory of a writing command (cli_out.c): lock dir for cmd
 * (a second writer refused, a stale lock taken over with a note, the
 * temporaries of an interrupted run removed; ema_outdir.h) and start the
 * command's output unit (ema_io.h).  0, or the exit code after printing
 * the error.  Under mpirun only rank 0 calls it. */
int cli_out_begin(const char *cmd, const char *dir);
/* Commit the unit (every output of the command appears at once, the stale
 * files of its previous run removed) and print its warnings (figures not
 * drawn); 0 or an ema_status (error recorded: cli_fail()). */
int cli_out_commit(void);
/* After the command returned (main.c): a unit not committed is aborted
 * (its temporaries removed) and the lock released. */
void cli_out_end(void);

#endif
