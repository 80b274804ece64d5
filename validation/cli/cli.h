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
	const char *sets[CLI_MAX_SETS];
	int nsets;
} cli_config;

/* If argv[*i] is --config/--set (value as the next argument or after
 * '='), consume it (advancing *i past the value) and return 1; return 0
 * if it is another argument; return -1 after printing a usage error. */
int cli_config_option(cli_config *c, int argc, char **argv, int *i);

struct ema_params;
struct ema_derived;
/* Defaults, then the file, then the --set overrides in order, then
 * ema_params_derive().  Returns 0 or an ema_status (error recorded). */
int cli_config_load(const cli_config *c, struct ema_params *p,
		    struct ema_derived *d);

#endif
