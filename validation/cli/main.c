/* main.c - the emaref program: one command, the subcommands of the
 * command-line table (cli_table.h).  `emaref help CMD` is `emaref CMD
 * --help`; `emaref help` and `emaref --help` list the subcommands. */
#include "cli.h"
#include "emaref.h"
#include "ema_data.h"
#include "ema_io.h"
#include "ema_suggest.h"

#include <stdio.h>
#include <string.h>

/* An unknown subcommand: the message, the nearest name, the list; 2. */
static int unknown_command(const char *name)
{
	const cli_command *c;
	const char *best;
	ema_suggest sg;

	ema_suggest_init(&sg, name);
	for (size_t i = 0; (c = cli_command_get(i)); i++)
		ema_suggest_add(&sg, c->name);
	if ((best = ema_suggest_best(&sg)))
		fprintf(stderr, "emaref: unknown command '%s'; did you mean '%s'?\n", name, best);
	else
		fprintf(stderr, "emaref: unknown command '%s'\n", name);
	cli_print_usage(stderr);
	return 2;
}

int main(int argc, char **argv)
{
	const cli_command *c;
	int rc;

	if (argc < 2) {
		cli_print_usage(stderr);
		return 2;
	}
	if (!strcmp(argv[1], "--version")) {
		char root[4096];
		printf("emaref %s\ndata %s (%s)\n", EMAREF_VERSION,
		       ema_data_root(root, sizeof root), ema_data_origin());
		return 0;
	}
	if (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h") ||
	    (!strcmp(argv[1], "help") && argc == 2)) {
		cli_print_usage(stdout);
		return 0;
	}
	if (!strcmp(argv[1], "help")) {	/* help CMD: the same as CMD --help */
		if (argc > 3) {
			fprintf(stderr, "emaref help: unexpected argument '%s'\n"
				"Try 'emaref help'.\n", argv[3]);
			return 2;
		}
		if (!(c = cli_command_find(argv[2])))
			return unknown_command(argv[2]);
		cli_print_help(c, stdout);
		return 0;
	}
	/* an interrupted run leaves no output temporaries (ema_io.h) */
	ema_out_cleanup_on_signal();
	if (!(c = cli_command_find(argv[1])))
		return unknown_command(argv[1]);
	rc = c->run(argc - 1, argv + 1);
	cli_out_end();	/* an uncommitted unit removed, the lock released */
	return rc;
}
