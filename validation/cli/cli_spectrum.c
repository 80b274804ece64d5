/* cli_spectrum.c - `emaref spectrum`: the front end of the spectral
 * pipeline (validation/spectral/ema_spectrum.h): its options of the table
 * (cli_table.h), the checks across them, then ema_spectrum_run, the
 * summary on stdout and, with --out DIR, ema_spectrum_write.
 * Exit: 0 success, 2 usage or input error, 1 computation failure.
 */
#include "cli.h"
#include "ema_error.h"
#include "ema_io.h"
#include "ema_spectrum.h"

#include <stdio.h>
#include <string.h>

#include <gsl/gsl_errno.h>

#define CMD "spectrum"

typedef struct cli_sp {
	ema_spectrum_opts o;
	const char *out;
	int figures, search, time_only;
} cli_sp;

/* One option's value into c; 0 or the exit code 2 after a message. */
static int take(void *ctx, int id, const cli_value *v)
{
	cli_sp *c = ctx;
	ema_spectrum_opts *o = &c->o;
	const char *t = v->text;
	char what[96];

	switch (id) {
	case SP_INPUT: o->input = t; break;
	case SP_FAULTY: o->faulty = t; break;
	case SP_CHANNELS: o->channels = t; break;
	case SP_FBCHAN: o->fb_channel = t; break;
	case SP_UNIT:
		if (!*t)
			return cli_bad_value(v, "a non-empty text");
		o->unit = t;
		break;
	case SP_TYPE:
		if (!strcmp(t, "time"))
			o->input_kind = EMA_RECORD_TIME;
		else if (!strcmp(t, "spectrum"))
			o->input_kind = EMA_RECORD_SPECTRUM;
		else
			return cli_bad_value(v, "time or spectrum");
		break;
	case SP_RATE:
		snprintf(what, sizeof what, "a positive number (Hz) up to %g", EMA_RECORD_MAX_RATE);
		if (!(v->num > 0) || v->num > EMA_RECORD_MAX_RATE)
			return cli_bad_value(v, what);
		o->rate = v->num;
		c->time_only |= 1;
		break;
	case SP_FB:
		if (!(v->num > 0))
			return cli_bad_value(v, "a positive number (Hz)");
		o->fb = v->num;
		o->fb_given = 1;
		break;
	case SP_SEARCH:
	case SP_ENV:
		if (!(v->num >= 0 && v->hi > v->num))
			return cli_bad_value(v, "LO:HI with 0 <= LO < HI (Hz)");
		if (id == SP_SEARCH) {
			o->lo = v->num;
			o->hi = v->hi;
			c->search = 1;
		} else {
			o->env_lo = v->num;
			o->env_hi = v->hi;
			o->envelope = 1;
			c->time_only |= 16;
		}
		break;
	case SP_REFINE:
		if (strcmp(t, "parabolic") && strcmp(t, "none"))
			return cli_bad_value(v, "parabolic or none");
		o->refine = !strcmp(t, "parabolic");
		break;
	case SP_WINDOW:
		if (ema_spec_window_parse(t, &o->win))
			return cli_bad_value(v, "rect, hann or flattop");
		c->time_only |= 2;
		break;
	case SP_DELTA:
	case SP_BG:
		if (!(v->num > 0))
			return cli_bad_value(v, "a positive number (Hz)");
		*(id == SP_DELTA ? &o->delta : &o->bg) = v->num;
		break;
	case SP_HARM:
		if (v->i < 1 || v->i > 1000)
			return cli_bad_value(v, "an integer in [1, 1000]");
		o->nharm = (int)v->i;
		break;
	case SP_PAD:
		snprintf(what, sizeof what, "an integer in [1, %d]", EMA_SPECTRUM_MAX_PAD);
		if (v->i < 1 || v->i > EMA_SPECTRUM_MAX_PAD)
			return cli_bad_value(v, what);
		o->zero_pad = (int)v->i;
		c->time_only |= 4;
		break;
	case SP_DENOISE:
		if (strcmp(t, "wavelet"))
			return cli_bad_value(v, "wavelet (the only method)");
		o->denoise = 1;
		c->time_only |= 8;
		break;
	case SP_WMEMBER:
		if (v->i < 4 || v->i > 20 || v->i % 2)
			return cli_bad_value(v, "an even integer in [4, 20]");
		o->wav_member = (int)v->i;
		break;
	case SP_WLEVELS:
		if (v->i < 0 || v->i > 62)
			return cli_bad_value(v, "an integer in [0, 62]");
		o->wav_levels = (int)v->i;
		break;
	case SP_TSTART:
	case SP_TEND:
		*(id == SP_TSTART ? &o->t_start : &o->t_end) = v->num;
		c->time_only |= 32;
		break;
	case SP_AMP:
		if (!strcmp(t, "peak"))
			o->amp_kind = EMA_SPECTRUM_AMP_PEAK;
		else if (!strcmp(t, "rms"))
			o->amp_kind = EMA_SPECTRUM_AMP_RMS;
		else
			return cli_bad_value(v, "peak or rms");
		break;
	case SP_MAXABS:
		snprintf(what, sizeof what, "a number in (0, %g]", EMA_RECORD_MAX_ABS_LIMIT);
		if (!(v->num > 0) || v->num > EMA_RECORD_MAX_ABS_LIMIT)
			return cli_bad_value(v, what);
		o->max_abs = v->num;
		break;
	case SP_MAXMB:
		if (!(v->num > 0) || v->num > 1048576)
			return cli_bad_value(v, "a number in (0, 1048576] (MiB)");
		o->max_bytes = (size_t)(v->num * 1048576.0);
		if (o->max_bytes == 0)
			o->max_bytes = 1;
		break;
	default:	/* SP_FIGS */
		if (strcmp(t, "yes") && strcmp(t, "no"))
			return cli_bad_value(v, "yes or no");
		c->figures = !strcmp(t, "yes");
		break;
	}
	return 0;
}

/* The table's options, then the checks across options; 0, CLI_HELP or 2. */
static int parse_args(int argc, char **argv, cli_sp *c)
{
	cli_args a;
	int rc;

	memset(c, 0, sizeof *c);
	ema_spectrum_opts_init(&c->o);
	c->figures = 1;
	if ((rc = cli_parse(CMD, take, c, argc, argv, &a)))
		return rc;
	c->out = a.out;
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

/* the defaults the help states (cli_table.h) */
_Static_assert(EMA_SPECTRUM_MAX_PAD == 64, "--zero-pad help: 1..64");
_Static_assert(EMA_RECORD_MAX_BYTES >> 20 == 1024, "--max-input-mb help: 1024 MiB");
_Static_assert((long)EMA_RECORD_MAX_ABS == 1000000, "--max-abs help: default 1e6");

int cli_spectrum(int argc, char **argv)
{
	cli_sp c;
	ema_spectrum_result *res = NULL;
	int rc;

	if ((rc = parse_args(argc, argv, &c)))
		return rc == CLI_HELP ? 0 : rc;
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
