/* cli_spectrum.c - `emaref spectrum`: the front end of the spectral
 * pipeline (validation/spectral/ema_spectrum.h): one getopt_long option
 * table, the parsing of each value, then ema_spectrum_run, the summary on
 * stdout and, with --out DIR, ema_spectrum_write.
 * Exit: 0 success, 2 usage or input error, 1 computation failure.
 */
#include "cli.h"
#include "ema_error.h"
#include "ema_io.h"
#include "ema_spectrum.h"

#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>

#define CMD "spectrum"

static void usage(FILE *f)
{
	fprintf(f,
"usage: emaref spectrum --input FILE.csv [--faulty FILE2.csv]\n"
"         [--input-type time|spectrum] [--rate HZ] [--channels a,b]\n"
"         (--fb HZ | --fb-search LO:HI) [--fb-channel NAME]\n"
"         [--fb-refine parabolic|none] [--window rect|hann|flattop]\n"
"         [--delta HZ] [--harmonics N] [--zero-pad K] [--denoise wavelet]\n"
"         [--wavelet-member K] [--wavelet-levels L] [--envelope LO:HI]\n"
"         [--t-start S] [--t-end S] [--bg-halfwidth HZ]\n"
"         [--amplitude peak|rms] [--unit TEXT] [--max-abs V]\n"
"         [--max-input-mb MB] [--figures yes|no] [--out DIR]\n"
"\n"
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
"\n"
"  --input FILE      the record (with --faulty: the normal record)\n"
"  --faulty FILE     the faulty record (may have another sample rate)\n"
"  --input-type T    time (default) or spectrum, for both files\n"
"  --rate HZ         sample rate when the file has no time column\n"
"  --channels a,b    channels to analyse (default: every non-time column)\n"
"  --fb HZ           ball-passage frequency f_b\n"
"  --fb-search LO:HI find f_b as the strongest peak in LO..HI Hz (of the\n"
"                    faulty record when --faulty is given)\n"
"  --fb-channel NAME channel searched for f_b (default: the first)\n"
"  --window W        rect (default, as the paper), hann or flattop\n"
"  --delta HZ        harmonic peak half-width (default 2 Hz)\n"
"  --harmonics N     harmonics reported (default 3; FC needs >= 3)\n"
"  --zero-pad K      zero-pad the record to K times its length (1..%d,\n"
"                    default 1): bins K times finer, so a line between\n"
"                    bins is not under-read\n"
"  --denoise wavelet Daubechies soft-threshold denoising before the FFT\n"
"  --wavelet-member K  Daubechies member 4..20 (default 8 = db4)\n"
"  --wavelet-levels L  finest levels thresholded (default 0 = all)\n"
"  --envelope LO:HI  envelope spectrum: band-pass LO..HI Hz, Hilbert\n"
"                    envelope, its mean removed (HI above Nyquist is capped\n"
"                    with a warning; refused when the two records differ)\n"
"  --t-start S       analyse samples with t >= S (default 0)\n"
"  --t-end S         and t < S (default: the end of the record)\n"
"  --bg-halfwidth HZ background window half-width (default 25 Hz)\n"
"  --amplitude KIND  spectrum input: peak or rms (one-sided)\n"
"  --unit TEXT       amplitude unit (spectrum input: required unless the\n"
"                    file states it)\n"
"  --max-abs V       largest plausible |value| of a channel (default %g;\n"
"                    a larger value is an error naming its line)\n"
"  --max-input-mb MB largest input file read (default %zu MiB)\n"
"  --figures yes|no  with --out, write the figures (default yes)\n"
"  --out DIR         write DIR/spectrum.json, spectrum.csv (the analysed\n"
"                    spectrum, its kind, window, band and resolution stated\n"
"                    in '#' header lines), spectrum_faulty.csv, and the\n"
"                    figures amplitude (and envelope) .gp .dat .svg\n"
"\n"
"Exit status: 0 success, 2 usage or input error, 1 computation failure.\n",
		EMA_SPECTRUM_MAX_PAD, EMA_RECORD_MAX_ABS,
		EMA_RECORD_MAX_BYTES >> 20);
}

static int parse_num(const char *s, double *v)
{
	char *end;

	if (!s || !*s)
		return -1;
	errno = 0;
	*v = strtod(s, &end);
	if (*end || errno || !isfinite(*v))
		return -1;
	return 0;
}

static int parse_int(const char *s, double lo, double hi, int *v)
{
	double d;

	if (parse_num(s, &d) || d < lo || d > hi || d != floor(d))
		return -1;
	*v = (int)d;
	return 0;
}

static int parse_band(const char *s, double *lo, double *hi)
{
	const char *c = s ? strchr(s, ':') : NULL;
	char buf[128];
	size_t n;

	if (!c)
		return -1;
	n = (size_t)(c - s);
	if (n == 0 || n >= sizeof buf)
		return -1;
	memcpy(buf, s, n);
	buf[n] = '\0';
	if (parse_num(buf, lo) || parse_num(c + 1, hi))
		return -1;
	return (*lo >= 0 && *hi > *lo) ? 0 : -1;
}

enum {
	O_INPUT = 256, O_FAULTY, O_TYPE, O_RATE, O_CHANNELS, O_FB, O_SEARCH,
	O_FBCHAN, O_REFINE, O_WINDOW, O_DELTA, O_HARM, O_PAD, O_DENOISE,
	O_WMEMBER, O_WLEVELS, O_ENV, O_TSTART, O_TEND, O_BG, O_AMP, O_UNIT,
	O_MAXABS, O_MAXMB, O_FIGS, O_OUT, O_HELP
};

static const struct option options[] = {
	{ "input", required_argument, NULL, O_INPUT },
	{ "faulty", required_argument, NULL, O_FAULTY },
	{ "input-type", required_argument, NULL, O_TYPE },
	{ "rate", required_argument, NULL, O_RATE },
	{ "channels", required_argument, NULL, O_CHANNELS },
	{ "fb", required_argument, NULL, O_FB },
	{ "fb-search", required_argument, NULL, O_SEARCH },
	{ "fb-channel", required_argument, NULL, O_FBCHAN },
	{ "fb-refine", required_argument, NULL, O_REFINE },
	{ "window", required_argument, NULL, O_WINDOW },
	{ "delta", required_argument, NULL, O_DELTA },
	{ "harmonics", required_argument, NULL, O_HARM },
	{ "zero-pad", required_argument, NULL, O_PAD },
	{ "denoise", required_argument, NULL, O_DENOISE },
	{ "wavelet-member", required_argument, NULL, O_WMEMBER },
	{ "wavelet-levels", required_argument, NULL, O_WLEVELS },
	{ "envelope", required_argument, NULL, O_ENV },
	{ "t-start", required_argument, NULL, O_TSTART },
	{ "t-end", required_argument, NULL, O_TEND },
	{ "bg-halfwidth", required_argument, NULL, O_BG },
	{ "amplitude", required_argument, NULL, O_AMP },
	{ "unit", required_argument, NULL, O_UNIT },
	{ "max-abs", required_argument, NULL, O_MAXABS },
	{ "max-input-mb", required_argument, NULL, O_MAXMB },
	{ "figures", required_argument, NULL, O_FIGS },
	{ "out", required_argument, NULL, O_OUT },
	{ "help", no_argument, NULL, O_HELP },
	{ NULL, 0, NULL, 0 }
};

typedef struct cli_sp {
	ema_spectrum_opts o;
	const char *out;
	int figures, search, time_only;
} cli_sp;

/* One option's value into c; 0 or the exit code 2 after a message. */
static int take(cli_sp *c, int id, const char *v)
{
	ema_spectrum_opts *o = &c->o;
	double d;

	switch (id) {
	case O_INPUT: o->input = v; break;
	case O_FAULTY: o->faulty = v; break;
	case O_OUT: c->out = v; break;
	case O_CHANNELS: o->channels = v; break;
	case O_FBCHAN: o->fb_channel = v; break;
	case O_UNIT:
		if (!*v)
			return cli_usage_error(CMD, "--unit needs a non-empty text");
		o->unit = v;
		break;
	case O_TYPE:
		if (!strcmp(v, "time"))
			o->input_kind = EMA_RECORD_TIME;
		else if (!strcmp(v, "spectrum"))
			o->input_kind = EMA_RECORD_SPECTRUM;
		else
			return cli_usage_error(CMD, "--input-type '%s' is not "
					       "time or spectrum", v);
		break;
	case O_RATE:
		if (parse_num(v, &o->rate) || !(o->rate > 0) ||
		    o->rate > EMA_RECORD_MAX_RATE)
			return cli_usage_error(CMD, "--rate '%s' must be a "
					       "positive number (Hz) up to %g", v,
					       EMA_RECORD_MAX_RATE);
		c->time_only |= 1;
		break;
	case O_FB:
		if (parse_num(v, &o->fb) || !(o->fb > 0))
			return cli_usage_error(CMD, "--fb '%s' must be a "
					       "positive number (Hz)", v);
		o->fb_given = 1;
		break;
	case O_SEARCH:
		if (parse_band(v, &o->lo, &o->hi))
			return cli_usage_error(CMD, "--fb-search '%s' must be "
					       "LO:HI with 0 <= LO < HI (Hz)", v);
		c->search = 1;
		break;
	case O_REFINE:
		if (!strcmp(v, "parabolic"))
			o->refine = 1;
		else if (!strcmp(v, "none"))
			o->refine = 0;
		else
			return cli_usage_error(CMD, "--fb-refine '%s' is not "
					       "parabolic or none", v);
		break;
	case O_WINDOW:
		if (ema_spec_window_parse(v, &o->win))
			return cli_usage_error(CMD, "--window '%s' is not "
					       "rect, hann or flattop", v);
		c->time_only |= 2;
		break;
	case O_DELTA:
		if (parse_num(v, &o->delta) || !(o->delta > 0))
			return cli_usage_error(CMD, "--delta '%s' must be a "
					       "positive number (Hz)", v);
		break;
	case O_BG:
		if (parse_num(v, &o->bg) || !(o->bg > 0))
			return cli_usage_error(CMD, "--bg-halfwidth '%s' must "
					       "be a positive number (Hz)", v);
		break;
	case O_HARM:
		if (parse_int(v, 1, 1000, &o->nharm))
			return cli_usage_error(CMD, "--harmonics '%s' must be "
					       "an integer in 1..1000", v);
		break;
	case O_PAD:
		if (parse_int(v, 1, EMA_SPECTRUM_MAX_PAD, &o->zero_pad))
			return cli_usage_error(CMD, "--zero-pad '%s' must be an "
					       "integer in 1..%d", v,
					       EMA_SPECTRUM_MAX_PAD);
		c->time_only |= 4;
		break;
	case O_DENOISE:
		if (strcmp(v, "wavelet"))
			return cli_usage_error(CMD, "--denoise '%s': only "
					       "'wavelet' is available", v);
		o->denoise = 1;
		c->time_only |= 8;
		break;
	case O_WMEMBER:
		if (parse_int(v, 4, 20, &o->wav_member) || o->wav_member % 2)
			return cli_usage_error(CMD, "--wavelet-member '%s' must "
					       "be even in 4..20", v);
		break;
	case O_WLEVELS:
		if (parse_int(v, 0, 62, &o->wav_levels))
			return cli_usage_error(CMD, "--wavelet-levels '%s' must "
					       "be an integer >= 0", v);
		break;
	case O_ENV:
		if (parse_band(v, &o->env_lo, &o->env_hi))
			return cli_usage_error(CMD, "--envelope '%s' must be "
					       "LO:HI with 0 <= LO < HI (Hz)", v);
		o->envelope = 1;
		c->time_only |= 16;
		break;
	case O_TSTART:
		if (parse_num(v, &o->t_start))
			return cli_usage_error(CMD, "--t-start '%s' is not a "
					       "number (s)", v);
		c->time_only |= 32;
		break;
	case O_TEND:
		if (parse_num(v, &o->t_end))
			return cli_usage_error(CMD, "--t-end '%s' is not a "
					       "number (s)", v);
		c->time_only |= 32;
		break;
	case O_AMP:
		if (!strcmp(v, "peak"))
			o->amp_kind = EMA_SPECTRUM_AMP_PEAK;
		else if (!strcmp(v, "rms"))
			o->amp_kind = EMA_SPECTRUM_AMP_RMS;
		else
			return cli_usage_error(CMD, "--amplitude '%s' is not "
					       "peak or rms", v);
		break;
	case O_MAXABS:
		if (parse_num(v, &o->max_abs) || !(o->max_abs > 0) ||
		    o->max_abs > EMA_RECORD_MAX_ABS_LIMIT)
			return cli_usage_error(CMD, "--max-abs '%s' must be in "
					       "(0, %g]", v,
					       EMA_RECORD_MAX_ABS_LIMIT);
		break;
	case O_MAXMB:
		if (parse_num(v, &d) || !(d > 0) || d > 1048576)
			return cli_usage_error(CMD, "--max-input-mb '%s' must be "
					       "in (0, 1048576] (MiB)", v);
		o->max_bytes = (size_t)(d * 1048576.0);
		if (o->max_bytes == 0)
			o->max_bytes = 1;
		break;
	case O_FIGS:
		if (!strcmp(v, "yes"))
			c->figures = 1;
		else if (!strcmp(v, "no"))
			c->figures = 0;
		else
			return cli_usage_error(CMD, "--figures '%s' is not yes "
					       "or no", v);
		break;
	default:
		return cli_usage_error(CMD, "internal: option %d", id);
	}
	return 0;
}

static int parse_args(int argc, char **argv, cli_sp *c, int *help)
{
	int id, rc;

	memset(c, 0, sizeof *c);
	ema_spectrum_opts_init(&c->o);
	c->figures = 1;
	*help = 0;
	optind = 0;	/* GNU: full reinitialisation */
	opterr = 0;
	while ((id = getopt_long(argc, argv, ":h", options, NULL)) != -1) {
		if (id == 'h' || id == O_HELP) {
			*help = 1;
			return 0;
		}
		if (id == '?')
			return cli_usage_error(CMD, "unknown option '%s'",
					       argv[optind - 1]);
		if (id == ':')
			return cli_usage_error(CMD, "%s needs a value",
					       argv[optind - 1]);
		if ((rc = take(c, id, optarg)))
			return rc;
	}
	if (optind < argc)
		return cli_usage_error(CMD, "unexpected argument '%s'",
				       argv[optind]);
	if (!c->o.input)
		return cli_usage_error(CMD, "--input FILE.csv is required");
	if (c->o.fb_given == c->search)
		return cli_usage_error(CMD, "give exactly one of --fb HZ and "
				       "--fb-search LO:HI");
	if (c->o.faulty && c->o.nharm < 3)
		return cli_usage_error(CMD, "FC (--faulty) needs --harmonics >= 3");
	if (!(c->o.t_end > c->o.t_start))
		return cli_usage_error(CMD, "--t-end %g s must exceed --t-start "
				       "%g s", c->o.t_end, c->o.t_start);
	if ((c->o.wav_member || c->o.wav_levels) && !c->o.denoise)
		return cli_usage_error(CMD, "--wavelet-member/--wavelet-levels "
				       "need --denoise wavelet");
	if (c->o.input_kind == EMA_RECORD_SPECTRUM && c->time_only)
		return cli_usage_error(CMD, "--rate, --window, --zero-pad, "
				       "--denoise, --envelope, --t-start and "
				       "--t-end apply to time records, not to "
				       "--input-type spectrum");
	if (c->o.input_kind == EMA_RECORD_TIME && c->o.amp_kind)
		return cli_usage_error(CMD, "--amplitude applies to "
				       "--input-type spectrum");
	return 0;
}

int cli_spectrum(int argc, char **argv)
{
	cli_sp c;
	ema_spectrum_result *res = NULL;
	int help, rc;

	rc = parse_args(argc, argv, &c, &help);
	if (rc)
		return rc;
	if (help) {
		usage(stdout);
		return 0;
	}
	/* arguments are validated before every GSL call; never abort */
	gsl_set_error_handler_off();
	if (c.out && (rc = ema_out_dir_check(c.out)))	/* before the analysis */
		return cli_fail(CMD, rc);
	if (c.out && (rc = cli_out_begin(CMD, c.out)))	/* one writer per directory */
		return rc;
	rc = ema_spectrum_run(&c.o, &res);
	if (!rc) {
		size_t w0 = res->nwarn, i;
		ema_spectrum_print(stdout, &c.o, res);
		if (c.out)
			rc = ema_spectrum_write(&c.o, res, c.out, c.figures);
		if (!rc && c.out)
			rc = cli_out_commit();
		for (i = w0; !rc && i < res->nwarn; i++)
			printf("warning: %s\n", res->warnings[i]);
	}
	if (rc) {
		ema_spectrum_free(res);
		fflush(stdout);
		return cli_fail(CMD, rc);
	}
	if (c.out)
		printf("wrote %s/spectrum.json, spectrum.csv%s%s\n", c.out,
		       res->nrec == 2 ? ", spectrum_faulty.csv" : "",
		       c.figures ? (c.o.envelope && c.o.input_kind == EMA_RECORD_TIME ?
				    " and the figures envelope and amplitude "
				    "(.gp .dat .svg)" :
				    " and the figure amplitude (.gp .dat .svg)") : "");
	ema_spectrum_free(res);
	return 0;
}
