/* cli_common.c - what every subcommand shares: error reporting, usage
 * errors, the --config/--set parameter set and the recorded command line
 * (cli.h). */
#include "cli.h"

#include "ema_error.h"
#include "ema_params.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

/* s on f with its control bytes (those of a design file or a --set value
 * echoed in a message: ESC, CR, BEL, ...) written as \xNN, so that no
 * input can drive the terminal; newline and tab kept. */
static void put_escaped(FILE *f, const char *s)
{
	for (const unsigned char *c = (const unsigned char *)s; *c; c++)
		if ((*c < 0x20 && *c != '\n' && *c != '\t') || *c == 0x7f)
			fprintf(f, "\\x%02x", *c);
		else
			fputc(*c, f);
}

static int silent;

void cli_set_silent(int on)
{
	silent = on;
}

int cli_is_silent(void)
{
	return silent;
}

int cli_fail(const char *cmd, int status)
{
	const char *msg = ema_error_message();

	if (!silent) {
		fprintf(stderr, "emaref %s: ", cmd);
		put_escaped(stderr, *msg ? msg : ema_strerror(status));
		fputc('\n', stderr);
	}
	return ema_exit_code(status);
}

int cli_usage_error(const char *cmd, const char *fmt, ...)
{
	char buf[8192];
	va_list ap;

	if (silent)
		return 2;
	fprintf(stderr, "emaref %s: ", cmd);
	va_start(ap, fmt);
	vsnprintf(buf, sizeof buf, fmt, ap);
	va_end(ap);
	put_escaped(stderr, buf);
	fprintf(stderr, "\nTry 'emaref %s --help'.\n", cmd);
	return 2;
}

void cli_command_line(char *buf, size_t n, const char *prefix, int argc,
		      char **argv, int quote)
{
	snprintf(buf, n, "%s", prefix);
	for (int i = 0; i < argc; i++) {
		size_t len = strlen(buf);
		snprintf(buf + len, n - len, quote && strpbrk(argv[i], " \t'\"") ?
			 " '%s'" : " %s", argv[i]);
	}
}

int cli_config_add(cli_config *c, const char *cmd, const char *key,
		   const char *value, const char *origin)
{
	if (c->nsets >= CLI_MAX_SETS)
		return cli_usage_error(cmd, "more than %d parameter options", CLI_MAX_SETS);
	c->keys[c->nsets] = key;
	c->origins[c->nsets] = origin;
	c->sets[c->nsets++] = value;
	return 0;
}

int cli_config_load(const cli_config *c, struct ema_params *p,
		    struct ema_derived *d)
{
	int rc, k;

	ema_params_default(p);
	if (c->config) {
		rc = ema_params_load(p, c->config);
		if (rc != EMA_OK)
			return rc;
	}
	for (k = 0; k < c->nsets; k++) {
		rc = c->keys[k] ? ema_params_set_key(p, c->keys[k], c->sets[k], c->origins[k]) :
		     ema_params_set(p, c->sets[k], "--set");
		if (rc != EMA_OK)
			return rc;
	}
	return ema_params_derive(p, d);
}
