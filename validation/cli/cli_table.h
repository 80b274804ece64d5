/* cli_table.h - THE command-line table of emaref: every subcommand and every
 * option it takes, with the kind of its argument and its help line.  The
 * parser (cli_options.c, getopt_long), the help of every subcommand, the
 * top-level command list and the handlers' ids are all generated from it.
 *
 * To add an option to a subcommand CMD:
 *   1. one row in CLI_OPTS_CMD below:
 *        X(ID, "long-name", KIND, FLAGS, "METAVAR", "help text")
 *      ID becomes the enum constant the handler sees; KIND is one of
 *        FLAG    no argument
 *        NUMBER  a finite decimal number (ema_number_parse: the whole token,
 *                no hex floats, no inf/nan), in v->num
 *        INT     an integer ("12", "+3", or a decimal such as "1e2" with an
 *                integral value below 2^53), in v->i (and v->u when >= 0)
 *        STRING  any text (the handler checks its choices)
 *        PATH    a non-empty file or directory name
 *        KEYVAL  KEY=VALUE with a non-empty KEY
 *        RANGE   LO:HI, two finite numbers, in v->num and v->hi (the
 *                handler checks their order and range)
 *      FLAGS: 0, or CLI_REPEAT when the option may be given more than once
 *      (otherwise a second occurrence is a usage error); the help text may
 *      hold '\n' for a continuation line (printed indented);
 *   2. one `case ID:` in the subcommand's handler (cli_CMD.c), which checks
 *      the value's range with cli_bad_value() and stores it.
 * The common options --config, --set, --out, --quiet and --help are rows of
 * CLI_OPTS_common; a subcommand takes those its CLI_USE_* mask names.
 *
 * To add a subcommand CMD:
 *   1. one X(CMD, MASK, "default --out directory" or NULL, "summary") row in
 *      CLI_COMMANDS (the order of `emaref help`), and CLI_OPTS_CMD (may be
 *      empty: #define CLI_OPTS_CMD(X));
 *   2. its synopsis and description (cli_table.c: CLI_TEXT(CMD, ...));
 *   3. int cli_CMD(int argc, char **argv) in cli_CMD.c (declared by the
 *      table in cli.h), which calls cli_parse("CMD", handler, ctx, ...).
 */
#ifndef EMA_CLI_TABLE_H
#define EMA_CLI_TABLE_H

#define CLI_COMMANDS(X) \
	X(params, CLI_USE_CONFIG, NULL, \
	  "every parameter and derived value with unit and provenance") \
	X(simulate, CLI_USE_CONFIG | CLI_USE_OUT | CLI_USE_QUIET, "reports/simulate", \
	  "solve the model; write samples.csv and run.json") \
	X(spectrum, CLI_USE_OUT, NULL, \
	  "spectra, harmonics and FC of a measured record") \
	X(report, CLI_USE_CONFIG | CLI_USE_OUT | CLI_USE_QUIET, "reports/paper-case", \
	  "the paper-case validation report (the main job)") \
	X(reference, CLI_USE_CONFIG | CLI_USE_OUT, ".", \
	  "extended-precision (MPFR) reference solutions with agreeing digits") \
	X(verify, CLI_USE_OUT | CLI_USE_QUIET, "reports/verification", \
	  "the verification report: orders, tolerances, u_num of every published number") \
	X(compare, CLI_USE_QUIET, NULL, \
	  "compare another implementation's results with a reference") \
	X(conformance, CLI_USE_CONFIG | CLI_USE_OUT | CLI_USE_QUIET, NULL, \
	  "score another implementation on the conformance suite") \
	X(sweep, CLI_USE_CONFIG | CLI_USE_OUT | CLI_USE_QUIET, "reports/sweep", \
	  "many cases (serial or under mpirun): FC maps over operating conditions") \
	X(uq, CLI_USE_CONFIG | CLI_USE_OUT | CLI_USE_QUIET, "reports/uncertainty", \
	  "uncertainty, sensitivity, calibration and the V&V 20 validation table")

#define CLI_OPTS_common(X) \
	X(CLI_OPT_CONFIG, "config", PATH, 0, "FILE", \
	  "read an INI file over the defaults (reference/paper.ini)") \
	X(CLI_OPT_SET, "set", KEYVAL, CLI_REPEAT, "section.key=value", \
	  "set one parameter, after the file, in command-line order") \
	X(CLI_OPT_OUT, "out", PATH, 0, "DIR", "the output directory") \
	X(CLI_OPT_QUIET, "quiet", FLAG, 0, NULL, "print no progress or summary")

#define CLI_OPTS_params(X) \
	X(PAR_JSON, "json", FLAG, 0, NULL, "print JSON (numbers with 17 significant digits)")

#define CLI_OPTS_simulate(X) \
	X(SIM_FAULT, "fault", STRING, 0, "none|spall", "the case (= --set model.fault=...)") \
	X(SIM_SOLVER, "solver", STRING, 0, "METHOD", \
	  "rk45, rk45-fixed, radau5, dop853 or mpfr (= --set solver.method=...)") \
	X(SIM_T_END, "t-end", NUMBER, 0, "S", "the end time in s (= --set simulation.t_end=...)") \
	X(SIM_RTOL, "rtol", NUMBER, 0, "X", "the relative tolerance (= --set solver.rtol=...)") \
	X(SIM_BITS, "bits", INT, 0, "B", "--solver mpfr: working precision, 64..4096 (128)") \
	X(SIM_CASE, "case", PATH, 0, "FILE", \
	  "the parameters of a conformance case (emaref-case/1)")

#define CLI_OPTS_spectrum(X) \
	X(SP_INPUT, "input", PATH, 0, "FILE", "the record (with --faulty: the normal record)") \
	X(SP_FAULTY, "faulty", PATH, 0, "FILE", "the faulty record (may have another sample rate)") \
	X(SP_TYPE, "input-type", STRING, 0, "T", "time (default) or spectrum, for both files") \
	X(SP_RATE, "rate", NUMBER, 0, "HZ", "sample rate when the file has no time column") \
	X(SP_CHANNELS, "channels", STRING, 0, "a,b", \
	  "channels to analyse (default: every non-time column)") \
	X(SP_FB, "fb", NUMBER, 0, "HZ", "ball-passage frequency f_b") \
	X(SP_SEARCH, "fb-search", RANGE, 0, "LO:HI", \
	  "find f_b as the strongest peak in LO..HI Hz (of the\nfaulty record when --faulty is given)") \
	X(SP_FBCHAN, "fb-channel", STRING, 0, "NAME", "channel searched for f_b (default: the first)") \
	X(SP_REFINE, "fb-refine", STRING, 0, "parabolic|none", \
	  "refine the found f_b by a parabola on the log-amplitude\n(default parabolic)") \
	X(SP_WINDOW, "window", STRING, 0, "W", "rect (default, as the paper), hann or flattop") \
	X(SP_DELTA, "delta", NUMBER, 0, "HZ", "harmonic peak half-width (default 2 Hz)") \
	X(SP_HARM, "harmonics", INT, 0, "N", "harmonics reported, 1..1000 (default 3; FC needs >= 3)") \
	X(SP_PAD, "zero-pad", INT, 0, "K", \
	  "zero-pad the record to K times its length (1..64,\ndefault 1): bins K times finer, " \
	  "so a line between\nbins is not under-read") \
	X(SP_DENOISE, "denoise", STRING, 0, "wavelet", \
	  "Daubechies soft-threshold denoising before the FFT") \
	X(SP_WMEMBER, "wavelet-member", INT, 0, "K", "Daubechies member 4..20, even (default 8 = db4)") \
	X(SP_WLEVELS, "wavelet-levels", INT, 0, "L", "finest levels thresholded (default 0 = all)") \
	X(SP_ENV, "envelope", RANGE, 0, "LO:HI", \
	  "envelope spectrum: band-pass LO..HI Hz, Hilbert\nenvelope, its mean removed (HI above " \
	  "Nyquist is capped\nwith a warning; refused when the two records differ)") \
	X(SP_TSTART, "t-start", NUMBER, 0, "S", "analyse samples with t >= S (default 0)") \
	X(SP_TEND, "t-end", NUMBER, 0, "S", "and t < S (default: the end of the record)") \
	X(SP_BG, "bg-halfwidth", NUMBER, 0, "HZ", "background window half-width (default 25 Hz)") \
	X(SP_AMP, "amplitude", STRING, 0, "peak|rms", "spectrum input: peak or rms (one-sided)") \
	X(SP_UNIT, "unit", STRING, 0, "TEXT", \
	  "amplitude unit (spectrum input: required unless the\nfile states it)") \
	X(SP_MAXABS, "max-abs", NUMBER, 0, "V", \
	  "largest plausible |value| of a channel, up to 1e100\n(default 1e6; a larger value is an " \
	  "error naming its line)") \
	X(SP_MAXMB, "max-input-mb", NUMBER, 0, "MB", "largest input file read (default 1024 MiB)") \
	X(SP_FIGS, "figures", STRING, 0, "yes|no", "with --out, write the figures (default yes)")

#define CLI_OPTS_report(X) \
	X(REP_QUICK, "quick", FLAG, 0, NULL, "2 s instead of simulation.t_end (for CI)") \
	X(REP_EXPDATA, "expdata", PATH, 0, "DIR", \
	  "the paper's numbers (default experimental_data/ or\n$EMAREF_EXPDATA)") \
	X(REP_UQ, "uq", PATH, 0, "FILE", \
	  "the uncertainty report whose V&V 20 rows are the verdicts\n(default DIR/../uncertainty/uq.json)")

#define CLI_OPTS_reference(X) \
	X(REF_CASE, "case", STRING, 0, "normal|faulty", "the case (default normal)") \
	X(REF_WINDOW, "window", NUMBER, 0, "S", "samples t = n/f_s in [0, S) (default 2 T_b; 0 = none)") \
	X(REF_PERIODS, "periods", INT, 0, "K", \
	  "exact harmonics over [t_settle, t_settle + K T_b] (default:\nthe whole periods after " \
	  "t_settle inside the window, if any)") \
	X(REF_SETTLE, "settle", NUMBER, 0, "S", "t_settle (default simulation.t_settle)") \
	X(REF_BITS, "bits", INT, 0, "B", "working precision of the reference run, 64..4096 (192)") \
	X(REF_RTOL, "rtol", NUMBER, 0, "X", "its tolerance, in (0, 1e-3) (1e-30)") \
	X(REF_BITS2, "bits-check", INT, 0, "B2", "precision of the check run, 64..8192 (B + 64)") \
	X(REF_RTOL2, "rtol-check", NUMBER, 0, "X2", "tolerance of the check run (X / 1e4)") \
	X(REF_PARAMS, "params", STRING, 0, "P", \
	  "parameter set: binary64 (default; the double code's values,\nexactly) or decimal " \
	  "(decimal texts, derived quantities in MPFR)") \
	X(REF_NOCHECK, "no-check", FLAG, 0, NULL, "one run, no agreeing digits (digit counts null)") \
	X(REF_NAME, "name", STRING, 0, "BASE", \
	  "file names BASE.json, BASE-samples.csv (reference-<case>)")

#define CLI_OPTS_verify(X) \
	X(VER_QUICK, "quick", FLAG, 0, NULL, "the reduced set for CI (seconds)") \
	X(VER_REFERENCE, "reference", PATH, 0, "REF.json", \
	  "the MPFR reference (default\nreference/solutions/reference-normal.json)") \
	X(VER_REPEATS, "repeats", INT, 0, "N", \
	  "timing repeats for work-precision, 1..15 (default 5,\nquick 1)")

#define CLI_OPTS_compare(X) \
	X(CMP_REFERENCE, "reference", PATH, 0, "REF", "the reference (see above)") \
	X(CMP_CANDIDATE, "candidate", PATH, 0, "FILE", "the candidate (see above)") \
	X(CMP_QUANTITY, "quantity", STRING, 0, "Q", "samples, harmonics, fc or auto (default)") \
	X(CMP_CASE, "case", STRING, 0, "normal|faulty", \
	  "the case of a report's results.json (default normal)") \
	X(CMP_TOL, "tol", NUMBER, 0, "X", "sets tol-rel and tol-rms") \
	X(CMP_TOL_REL, "tol-rel", NUMBER, 0, "X", "relative tolerance (default 1e-6)") \
	X(CMP_TOL_ABS, "tol-abs", NUMBER, 0, "X", "absolute tolerance (default 0)") \
	X(CMP_TOL_RMS, "tol-rms", NUMBER, 0, "X", "tolerance relative to the RMS (default 1e-5)") \
	X(CMP_DIGITS, "digits-ratio", NUMBER, 0, "X", "atol/rtol of the correct digits (default RMS)") \
	X(CMP_SUBSET, "subset", FLAG, 0, NULL, \
	  "the candidate may give only some columns or channels\n(never fewer rows)") \
	X(CMP_WINDOW, "window", NUMBER, 0, "S", \
	  "compare only the reference samples with t < S (every one)") \
	X(CMP_JSON, "json", PATH, 0, "OUT", "also write the comparison as JSON to OUT")

#define CLI_OPTS_conformance(X) \
	X(CONF_CMD, "candidate-cmd", STRING, 0, "'CMD {case} {out}'", \
	  "run the candidate once per case (through sh)") \
	X(CONF_DIR, "candidate-dir", PATH, 0, "DIR", "read outputs computed elsewhere (DIR/<id>/)") \
	X(CONF_SUITE, "suite", PATH, 0, "DIR", "the suite (default reference/suite)") \
	X(CONF_JUNIT, "junit", PATH, 0, "FILE", "also write JUnit XML to FILE") \
	X(CONF_TIMEOUT, "timeout", NUMBER, 0, "S", "kill a candidate run after S s (default 600)") \
	X(CONF_REQUIRE, "require", FLAG, 0, NULL, "a case not attempted fails") \
	X(CONF_ONLY, "only", STRING, 0, "ID[,ID...]", "only these cases") \
	X(CONF_MAKE_CASE, "make-case", FLAG, 0, NULL, \
	  "write a case (and its references) for --config/--set") \
	X(CONF_ID, "id", STRING, 0, "ID", "--make-case: the case's id") \
	X(CONF_DESC, "description", STRING, 0, "TEXT", "--make-case: its one-line description") \
	X(CONF_COMPANION, "companion", STRING, 0, "ID", \
	  "--make-case: the normal companion of a faulty case") \
	X(CONF_DIVERGES, "diverges", FLAG, 0, NULL, "--make-case: its expected outcome is divergence") \
	X(CONF_METHOD_REQUIRED, "method-required", FLAG, 0, NULL, \
	  "--make-case: the candidate must use the case's method") \
	X(CONF_NO_REFERENCE, "no-reference", FLAG, 0, NULL, "--make-case: write no references") \
	X(CONF_MAKE_REFERENCE, "make-reference", FLAG, 0, NULL, \
	  "regenerate the suite's references and manifest") \
	X(CONF_MPFR_SAMPLES, "mpfr-samples", FLAG, 0, NULL, \
	  "replace the references' samples by the MPFR integrator's (under mpirun: shared)") \
	X(CONF_MANIFEST, "manifest", FLAG, 0, NULL, "regenerate only the manifest") \
	X(CONF_REVISION, "revision", STRING, 0, "R", "the revision recorded in the manifest") \
	X(CONF_RELAX, "relax-tolerances", FLAG, 0, NULL, \
	  "raise a tolerance finer than the reference resolves")

#define CLI_OPTS_sweep(X) \
	X(SW_GRID, "grid", KEYVAL, CLI_REPEAT, "KEY=VALUES", \
	  "a factor: KEY=V1,V2,... or KEY=LO:HI:N[:log]") \
	X(SW_DESIGN, "design", PATH, 0, "FILE.csv", "the points: a header of keys, a row per point") \
	X(SW_CASES, "cases", STRING, 0, "normal,faulty", "the cases run (default both)") \
	X(SW_SOLVER, "solver", STRING, 0, "S", "the integrator (= --set solver.method=...)") \
	X(SW_RTOL, "rtol", NUMBER, 0, "X", "the relative tolerance (= --set solver.rtol=...)") \
	X(SW_STEADY_TOL, "steady-tol", NUMBER, 0, "X", \
	  "steady-state tolerance, > 0 (default atol_scale * rtol)") \
	X(SW_MAX_PERIODS, "max-periods", INT, 0, "N", "at most N periods, 2..1000000 (default 200)") \
	X(SW_RESUME, "resume", FLAG, 0, NULL, "skip the points finished in DIR/sweep.journal") \
	X(SW_FORCE, "force", FLAG, 0, NULL, \
	  "discard an existing journal's finished points (refused\nwithout --resume or --force)")

#define CLI_OPTS_uq(X) \
	X(UQ_RANGES, "ranges", PATH, 0, "FILE", \
	  "the ranges of the assumed parameters (default\nexperimental_data/assumed-ranges.ini)") \
	X(UQ_METHOD, "method", STRING, 0, "M[,M...]", \
	  "local, morris, sobol, mc, calibrate or all (default all)") \
	X(UQ_SAMPLES, "samples", INT, 0, "N", \
	  "Sobol base rows, 2..1048576 (default 256; quick 8), or\nQMC points when only mc runs") \
	X(UQ_TRAJ, "trajectories", INT, 0, "R", "Morris trajectories, 2..10000 (default 20; quick 4)") \
	X(UQ_SEED, "seed", INT, 0, "S", "Morris and bootstrap seed, >= 0 (default 1)") \
	X(UQ_QUICK, "quick", FLAG, 0, NULL, \
	  "a reduced study for CI (minutes); it says it is not\nthe study of record") \
	X(UQ_RESUME, "resume", FLAG, 0, NULL, \
	  "continue a killed study: the points journalled in\nDIR/uq.journal are taken from it (same uq.json)") \
	X(UQ_SOBOL_MAX, "sobol-max", INT, 0, "N", \
	  "Sobol N doubles up to N while an FC's indices are\nunresolved, 2..1048576 (default 8192; quick 4 x\nthe start), then says unresolved") \
	X(UQ_SCAN_STEP, "scan-step", NUMBER, 0, "DEG", \
	  "the spall scan's base step in phi_f, 0.01..45 (default 2;\nquick 8)") \
	X(UQ_SCAN_SLICES, "scan-slices", INT, 0, "N", \
	  "return-tube angles of the scan, 1..16 (default 5; quick 2)") \
	X(UQ_VERIF, "verification", PATH, 0, "FILE", \
	  "take u_num from a verification report's summary\n(default: " \
	  "reports/verification/verification.json if\npresent, else the study's own measured u_num)") \
	X(UQ_EXPDATA, "expdata", PATH, 0, "DIR", \
	  "the measured data (default experimental_data/ or\n$EMAREF_EXPDATA)")

#endif
