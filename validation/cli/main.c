/* main.c - the emaref program: one command, several subcommands. */
#include "cli.h"
#include "emaref.h"
#include "ema_io.h"

#include <stdio.h>
#include <string.h>

static const struct {
	const char *name;
	int (*fn)(int, char **);
	const char *what;
} commands[] = {
	{ "params", cli_params, "every parameter and derived value with unit and provenance" },
	{ "simulate", cli_simulate, "solve the model; write samples.csv and run.json" },
	{ "spectrum", cli_spectrum, "spectra, harmonics and FC of a measured record" },
	{ "report", cli_report, "the paper-case validation report (the main job)" },
	{ "reference", cli_reference, "extended-precision (MPFR) reference solutions with agreeing digits" },
	{ "verify", cli_verify, "the verification report: orders, tolerances, u_num of every published number" },
	{ "compare", cli_compare, "compare another implementation's results with a reference" },
	{ "conformance", cli_conformance, "score another implementation on the conformance suite" },
	{ "sweep", cli_sweep, "many cases (serial or under mpirun): FC maps over operating conditions" },
	{ "uq", cli_uq, "uncertainty, sensitivity, calibration and the V&V 20 validation table" },
};

static void usage(FILE *f)
{
	fprintf(f, "usage: emaref <command> [options]   (emaref <command> --help)\n\n"
		"EMA ball-screw spall model (Yin et al., Actuators 2022, 11, 226):\n"
		"a verified numerical reference.  emaref --version: the version.\n\n"
		"commands:\n");
	for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
		fprintf(f, "  %-10s %s\n", commands[i].name, commands[i].what);
}

int main(int argc, char **argv)
{
	if (argc < 2) {
		usage(stderr);
		return 2;
	}
	if (!strcmp(argv[1], "--version")) {
		printf("emaref %s\n", EMAREF_VERSION);
		return 0;
	}
	if (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h") ||
	    !strcmp(argv[1], "help")) {
		usage(stdout);
		return 0;
	}
	/* an interrupted run leaves no output temporaries (ema_io.h) */
	ema_out_cleanup_on_signal();
	for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
		if (!strcmp(argv[1], commands[i].name))
			return commands[i].fn(argc - 1, argv + 1);
	fprintf(stderr, "emaref: unknown command '%s'\n", argv[1]);
	usage(stderr);
	return 2;
}
