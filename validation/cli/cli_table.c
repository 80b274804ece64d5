/* cli_table.c - the subcommands of cli_table.h as data: their synopses and
 * descriptions (below, one CLI_TEXT per subcommand), the rows generated
 * from the table, and the help printed from them (`emaref CMD --help`,
 * `emaref help CMD`, `emaref help`). */
#include "cli.h"

#include <string.h>

/* synopsis ("usage: emaref NAME ..."), description, exit codes */
#define CLI_TEXT(name, synopsis, about, exits) \
	static const char synopsis_##name[] = synopsis, about_##name[] = about, \
		exits_##name[] = exits;

CLI_TEXT(params,
	"usage: emaref params [--config FILE] [--set section.key=value]... [--json]\n",
	"Print every parameter (MODEL_SPEC.md §2) and every derived quantity (§3)\n"
	"with its unit and provenance (paper, assumed, derived, user).\n",
	"Exit status: 0 success, 2 usage or configuration error.\n")

CLI_TEXT(simulate,
	"usage: emaref simulate [--config F] [--set section.key=value]...\n"
	"                       [--fault none|spall] [--solver rk45|rk45-fixed|radau5|dop853|mpfr]\n"
	"                       [--t-end S] [--rtol X] [--bits B] [--case FILE] [--out DIR]\n"
	"                       [--quiet]\n",
	"Solves the EMA ball-screw model of MODEL_SPEC.md from its initial state\n"
	"(static equilibrium by default) and writes\n"
	"  DIR/samples.csv  t, x_s..theta_m (absolute), v_<name>, a_<name> at t = n/f_s\n"
	"  DIR/run.json     parameters with provenance, solver, statistics, events,\n"
	"                   and the exact and FFT harmonics when the run covers\n"
	"                   simulation.t_settle plus a whole ball-passage period.\n"
	"--solver mpfr: the MPFR model and extrapolation integrator at --bits B\n"
	"(give a small --t-end and a tight --rtol, e.g. 1e-25); samples are its\n"
	"nearest doubles; no exact harmonics.\n"
	"--case FILE: the parameters of a conformance case (emaref-case/1,\n"
	"reference/suite/cases/), run to cover its samples and one period after\n"
	"t_settle; --set, --solver, --rtol apply on top (not --config).\n",
	"Exit: 0 success, 1 the computation failed, 2 usage or configuration error.\n")

CLI_TEXT(spectrum,
	"usage: emaref spectrum --input FILE.csv [--faulty FILE2.csv]\n"
	"         [--input-type time|spectrum] [--rate HZ] [--channels a,b]\n"
	"         (--fb HZ | --fb-search LO:HI) [--fb-channel NAME]\n"
	"         [--fb-refine parabolic|none] [--window rect|hann|flattop]\n"
	"         [--delta HZ] [--harmonics N] [--zero-pad K] [--denoise wavelet]\n"
	"         [--wavelet-member K] [--wavelet-levels L] [--envelope LO:HI]\n"
	"         [--t-start S] [--t-end S] [--bg-halfwidth HZ]\n"
	"         [--amplitude peak|rms] [--unit TEXT] [--max-abs V]\n"
	"         [--max-input-mb MB] [--figures yes|no] [--out DIR]\n",
	"Amplitude spectrum of a measured record (CSV: optional '#' comment lines,\n"
	"a header row - or none, detected when the first row is numeric -, a time\n"
	"column 't' or 'time' or a stated --rate, one column per channel) by the\n"
	"pipeline used on simulations: mean removed, window, A_k = 2|X_k|/sum(w).\n"
	"Time stamps rounded to their printed digits (or float32) are accepted: the\n"
	"rate is then fitted by least squares and the residuals checked against\n"
	"the printed precision; a gap is reported at its line.  With\n"
	"--input-type spectrum the files are measured amplitude spectra (a\n"
	"frequency column f/freq/frequency/f_hz, one amplitude column per\n"
	"channel; unit and peak/RMS from --unit/--amplitude or '# unit:' and\n"
	"'# amplitude:' header lines, as spectrum.csv writes them).\n"
	"Prints f_b (given, or the strongest peak in LO:HI refined by a parabola on\n"
	"the log-amplitude, with its raw peak bin), P_1..P_N per channel with their\n"
	"peak bins and background ratios (peak / median within +-25 Hz), and with\n"
	"--faulty the fault characteristic FC of Eq. (34) per channel, the --input\n"
	"record being the normal one and f_b that of the faulty record.\n"
	"--out DIR writes DIR/spectrum.json, spectrum.csv (the analysed spectrum,\n"
	"its kind, window, band and resolution stated in '#' header lines),\n"
	"spectrum_faulty.csv, and the figures amplitude (and envelope) .gp .dat .svg.\n",
	"Exit status: 0 success, 2 usage or input error, 1 computation failure.\n")

CLI_TEXT(report,
	"usage: emaref report [--config F] [--set section.key=value]... [--out DIR]\n"
	"                     [--quick] [--expdata DIR] [--uq FILE] [--quiet]\n",
	"Runs the paper case normal and faulty (simulation.t_end, 10 s by default;\n"
	"--quick: 2 s, for CI), the errata variants (profiles paper, consistent,\n"
	"literal) and the rk45/radau5 agreement check, and writes\n"
	"  DIR/report.html  DIR/report.md  DIR/results.json  DIR/figures/\n"
	"The paper's numbers are read from experimental_data/ (--expdata, or\n"
	"$EMAREF_EXPDATA).  Its verdicts are the V&V 20 rows of the uncertainty\n"
	"report (--uq, default DIR/../uncertainty/uq.json, as `make reports` lays\n"
	"them out); without one the report says so and decides no verdict.\n",
	"Exit: 0 success, 1 a computation failed, 2 usage or configuration error.\n")

CLI_TEXT(reference,
	"usage: emaref reference [--config F] [--set section.key=value]...\n"
	"         [--case normal|faulty] [--window S] [--periods K] [--settle S]\n"
	"         [--bits B] [--rtol X] [--bits-check B2] [--rtol-check X2]\n"
	"         [--params binary64|decimal] [--no-check] [--out DIR] [--name BASE]\n",
	"Extended-precision reference solution (MPFR, Gragg-Bulirsch-Stoer), printed\n"
	"with its agreeing digits: those on which the reference and the check run\n"
	"agree (an estimate of the accuracy, not a bound).  The check run must\n"
	"tighten both: B2 > B and X2 < X.  With --window 0 the run is driven period\n"
	"by period after t_settle and the JSON also gives each period's harmonics\n"
	"and the state change per period.\n",
	"Exit: 0 success, 1 the computation failed, 2 usage or configuration error.\n")

CLI_TEXT(verify,
	"usage: emaref verify [--quick] [--out DIR] [--reference REF.json] [--repeats N]\n"
	"                     [--quiet]\n",
	"Writes DIR/verification.{html,md,json} and DIR/figures/: order of accuracy\n"
	"of rk45, radau5 and the MPFR integrator (toy problem and an event-free\n"
	"window of the paper case; the paper's rk45-fixed across events), tolerance\n"
	"proportionality and work-precision against the shipped MPFR reference,\n"
	"solution verification of the exact and FFT harmonics and FC (Richardson,\n"
	"GCI as u_num), the paper's numerical setup, the cross-solver agreement\n"
	"matrix, and a summary of every published quantity as value +- u_num.\n",
	"Exit: 0 every check passed, 1 a check or a run failed, 2 usage or input error.\n")

CLI_TEXT(compare,
	"usage: emaref compare --reference REF --candidate FILE\n"
	"                      [--quantity samples|harmonics|fc|auto] [--case normal|faulty]\n"
	"                      [--tol X] [--tol-rel X] [--tol-abs X] [--tol-rms X]\n"
	"                      [--digits-ratio X] [--subset] [--window S] [--json OUT] [--quiet]\n",
	"Compares a candidate (another implementation of the model, or another\n"
	"emaref run) with a reference:\n"
	"  REF   a shipped reference solution (reference/solutions/reference-*.json,\n"
	"        its samples CSV beside it), an emaref run (directory with run.json\n"
	"        and samples.csv, or the run.json), or a report's results.json\n"
	"        (--case picks its case for harmonics; default normal).\n"
	"  FILE  samples: CSV with t and any columns of `emaref simulate` (absolute\n"
	"        positions) at the reference's sample times; harmonics: JSON\n"
	"        (harmonics.exact.<channel> = [P1,P2,P3], or a bare {channel: [..]})\n"
	"        or CSV channel,P1,P2,P3; fc: JSON (fc.exact.<channel>, or a bare\n"
	"        {channel: x}) or CSV channel,fc; or a run directory.\n"
	"--quantity auto (default) infers it from FILE.\n"
	"Per quantity: max |d|, relative error (samples: to the column's peak),\n"
	"error / RMS, and significant correct digits -log10 max|d|/(atol/rtol+|ref|)\n"
	"(IVP Test Set) with atol/rtol = the quantity's RMS (1 for fc) unless\n"
	"--digits-ratio is given.  Pass when every |d| <= max(tol-abs, tol-rel |ref|,\n"
	"tol-rms RMS); the tolerances are numbers >= 0 (tol-rms not for fc).\n"
	"Every reference sample (row) and, unless --subset, every reference column\n"
	"or channel is required (--window S: only the reference samples with t < S,\n"
	"every one of them).  A candidate with parameters (run directory, run.json,\n"
	"results.json) must be of the reference's case and parameters (exit 2\n"
	"otherwise).\n",
	"Exit: 0 all within tolerance, 1 one is not, 2 usage or input error.\n")

CLI_TEXT(conformance,
	"usage: emaref conformance --candidate-cmd 'CMD {case} {out}' | --candidate-dir DIR\n"
	"                          [--suite DIR] [--out DIR] [--junit FILE] [--timeout S]\n"
	"                          [--require] [--only ID[,ID...]] [--quiet]\n"
	"       emaref conformance --make-case --id ID --description TEXT [--companion ID]\n"
	"                          [--diverges] [--method-required] [--config F]\n"
	"                          [--set S.K=V]... [--no-reference] --out DIR\n"
	"       emaref conformance --make-reference [--suite DIR] [--only ID] [--revision R]\n"
	"                          [--relax-tolerances]\n"
	"       [mpirun -np N] emaref conformance --mpfr-samples [--suite DIR]\n"
	"                          [--only ID[,ID...]] [--revision R]\n"
	"       emaref conformance --manifest [--suite DIR] [--revision R]\n",
	"Scores a candidate implementation on every case of the suite (default\n"
	"reference/suite of the data root, the installed one once installed; protocol\n"
	"and formats: reference/suite/README.md).  With\n"
	"--candidate-cmd the command runs once per case through sh, {case} replaced\n"
	"by the case file and {out} by the folder it writes its outputs into\n"
	"(OUT/candidate/<id>/, with its stdout and stderr kept in candidate.log),\n"
	"killed after --timeout S (600); with --candidate-dir the outputs computed\n"
	"elsewhere are read from DIR/<id>/.  Outputs: OUT/conformance.json (schema\n"
	"emaref-conformance/1), conformance.md, conformance.html (default OUT:\n"
	"reports/conformance), --junit FILE (JUnit XML).  A file the candidate does\n"
	"not write is 'not attempted' and fails only with --require.  A failing\n"
	"case is listed with the ingredients it is sensitive to, read from the\n"
	"suite's mutation study SUITE/mutants.json (make conformance-mutants); a\n"
	"suite without one says so.\n"
	"--make-case writes DIR/cases/<ID>.json for the parameters given (--config,\n"
	"--set) and, unless --no-reference, its references DIR/refs/<ID>/ and the\n"
	"manifest DIR/manifest.json; a faulty case needs --companion (a normal case\n"
	"of DIR).  --make-reference regenerates the references (companions first)\n"
	"and the manifest; --manifest only the manifest.  A case tolerance finer than\n"
	"twice the reference's u_ref is refused, or with --relax-tolerances raised to\n"
	"the next decade that the reference resolves (stated in the case's\n"
	"tolerance_notes).  --mpfr-samples then replaces each reference's samples\n"
	"by those of the MPFR integrator (120 bits, rtol 1e-22), with u_ref and\n"
	"agreeing digits from a coarser MPFR run (96 bits, rtol 1e-21): fewer than\n"
	"15 digits fails; under mpirun the cases are shared among the ranks (the\n"
	"result does not depend on their number) and rank 0 writes the manifest.\n",
	"Exit: 0 all attempted cases pass (one at least), 1 a case fails or none\n"
	"was attempted, 2 usage, an unusable candidate or input.\n")

CLI_TEXT(sweep,
	"usage: emaref sweep [--config F] [--set section.key=value]...\n"
	"                    (--grid KEY=V1,V2,... | --grid KEY=LO:HI:N[:log])... | --design FILE.csv)\n"
	"                    [--cases normal,faulty] [--solver S] [--rtol X]\n"
	"                    [--steady-tol X] [--max-periods N] [--out DIR] [--resume | --force]\n"
	"                    [--quiet]\n",
	"Runs every point of a design: the normal (model.fault=none) and faulty\n"
	"(model.fault=spall) cases to their periodic steady state, detected (whole\n"
	"periods T_b until the period-to-period state change is below --steady-tol,\n"
	"at most --max-periods), their exact harmonics P1..P3 of every channel and\n"
	"the FC (Eq. 34) of every channel.\n"
	"--grid: full factorial of the keys given (first key slowest); values in\n"
	"the key's unit (emaref params); LO:HI:N evenly spaced, :log geometrically.\n"
	"--design: a CSV file, a header of keys and one row of values per point.\n"
	"--solver: the integrator; default dop853 (the fastest at equal accuracy,\n"
	"`make bench`) unless solver.method is given by --config or --set.\n"
	"Writes in DIR: sweep.csv, sweep.json, summary.md, figures/ (one or two\n"
	"varied keys) and sweep.journal, the append-only journal from which\n"
	"--resume skips the finished points; an existing journal with finished\n"
	"points is refused without --resume unless --force discards it.  One sweep\n"
	"at a time per DIR (a second is refused, exit 2).  A failing point is\n"
	"recorded (status failed, message) and the sweep goes on.\n"
	"Parallel: mpirun -np N emaref sweep ... (every rank computes; dynamic).\n",
	"Exit: 0 the sweep completed (failed points included), 1 it could not\n"
	"complete, 2 usage, configuration or design error.\n")

CLI_TEXT(uq,
	"usage: emaref uq [--config F] [--set section.key=value]... [--ranges FILE]\n"
	"                 [--method local|morris|sobol|mc|calibrate|all[,...]]\n"
	"                 [--samples N] [--trajectories R] [--seed S] [--quick]\n"
	"                 [--verification FILE] [--expdata DIR] [--resume] [--sobol-max N]\n"
	"                 [--scan-step DEG] [--scan-slices N] [--out DIR] [--quiet]\n",
	"The uncertainty study of the assumed parameters (experimental_data/\n"
	"assumed-ranges.ini by default): local sensitivities of every published\n"
	"quantity (f_b, P1..P3 of the eight channels normal and faulty, FC),\n"
	"Morris screening, Sobol indices with bootstrap intervals (on the ranges\n"
	"Morris retains, N doubling until they resolve or --sobol-max), quasi-\n"
	"Monte-Carlo propagation, identifiability over the region, calibration\n"
	"to the paper's and the rig's FC, and the ASME V&V 20 table E = S - D\n"
	"against u_val.  Writes DIR/uq.html, uq.md, uq.json, sobol-design.csv\n"
	"and figures/.  Every point runs dop853 (the fastest integrator at equal\n"
	"accuracy, `make bench`) unless solver.method is given by --config or\n"
	"--set.\n"
	"Parallel: mpirun -np N emaref uq ... (every rank computes the study's\n"
	"points through the sweep engine; rank 0 writes).\n",
	"Exit: 0 success, 1 the nominal point failed, 2 usage or configuration\n"
	"error (the ranges file's errors name file:line).\n")

/* ---- the rows, from cli_table.h ---- */

#define CLI_ROW(id, name, kind, flags, meta, help) { name, id, CLI_##kind, flags, meta, help },
static const cli_opt common_opts[] = { CLI_OPTS_common(CLI_ROW) };

#define CLI_OPT_ARRAY(name, mask, out, summary) \
	static const cli_opt opts_##name[] = { CLI_OPTS_##name(CLI_ROW) \
					       { NULL, 0, CLI_FLAG, 0, NULL, NULL } };
CLI_COMMANDS(CLI_OPT_ARRAY)

#define CLI_CMD_ROW(name, mask, out, summary) \
	{ #name, cli_##name, mask, out, summary, synopsis_##name, about_##name, \
	  exits_##name, opts_##name },
static const cli_command commands[] = { CLI_COMMANDS(CLI_CMD_ROW) };
#define NCOMMANDS (sizeof commands / sizeof commands[0])

const cli_command *cli_command_get(size_t i)
{
	return i < NCOMMANDS ? &commands[i] : NULL;
}

const cli_command *cli_command_find(const char *name)
{
	for (size_t i = 0; name && i < NCOMMANDS; i++)
		if (!strcmp(commands[i].name, name))
			return &commands[i];
	return NULL;
}

const cli_opt *cli_common_opts(size_t *n)
{
	*n = sizeof common_opts / sizeof common_opts[0];
	return common_opts;
}

int cli_takes(const cli_command *c, const cli_opt *common)
{
	unsigned use = common->id == CLI_OPT_OUT ? CLI_USE_OUT :
		       common->id == CLI_OPT_QUIET ? CLI_USE_QUIET : CLI_USE_CONFIG;

	return (use & c->mask) != 0;
}

#define HELP_COL 24	/* the column of the help texts */

/* "  --name META" then the help, its continuation lines indented */
static void print_row(FILE *f, const char *flag, const char *name, const char *meta,
		      const char *help, const char *extra)
{
	int w = fprintf(f, "  %s--%s%s%s", flag, name, meta ? " " : "", meta ? meta : "");

	if (w > HELP_COL - 2) {	/* at least two blanks before the help */
		fputc('\n', f);
		w = 0;
	}
	fprintf(f, "%*s", HELP_COL - w, "");
	for (const char *s = help; *s; s++) {
		fputc(*s, f);
		if (*s == '\n')
			fprintf(f, "%*s", HELP_COL, "");
	}
	fprintf(f, "%s\n", extra);
}

void cli_print_help(const cli_command *cmd, FILE *f)
{
	char out[160];

	fprintf(f, "%s\n%s\noptions:\n", cmd->synopsis, cmd->about);
	for (size_t k = 0; k < sizeof common_opts / sizeof common_opts[0]; k++) {
		const cli_opt *o = &common_opts[k];
		const char *help = o->help;
		if (!cli_takes(cmd, o))
			continue;
		if (o->id == CLI_OPT_OUT) {
			if (cmd->out_default)
				snprintf(out, sizeof out, "the output directory (default %s)",
					 cmd->out_default);
			else
				snprintf(out, sizeof out, "the output directory (default: none,"
					 " nothing written)");
			help = out;
		}
		print_row(f, "", o->name, o->metavar, help,
			  o->flags & CLI_REPEAT ? " (repeatable)" : "");
	}
	for (const cli_opt *o = cmd->opts; o->name; o++)
		print_row(f, "", o->name, o->metavar, o->help,
			  o->flags & CLI_REPEAT ? " (repeatable)" : "");
	print_row(f, "-h, ", "help", NULL, "print this help and exit", "");
	fprintf(f, "\n%s", cmd->exits);
}

void cli_print_usage(FILE *f)
{
	fprintf(f, "usage: emaref <command> [options]   (emaref <command> --help,\n"
		"                                     emaref help <command>)\n\n"
		"EMA ball-screw spall model (Yin et al., Actuators 2022, 11, 226):\n"
		"a verified numerical reference.  emaref --version: the version.\n\n"
		"commands:\n");
	for (size_t i = 0; i < NCOMMANDS; i++)
		fprintf(f, "  %-10s %s\n", commands[i].name, commands[i].summary);
}
