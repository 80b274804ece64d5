/* cli_reference.c - `emaref reference`: certified extended-precision
 * reference solutions (issue 5), the front end of ema_reference.h
 * (validation/run/): its options of the table (cli_table.h), the
 * parameter set of the case, then the computation and the files by the
 * library.
 */
#include "cli.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "ema_error.h"
#include "ema_io.h"
#include "ema_reference.h"

#define CMD "reference"

/* what the options set (the defaults: the table's help) */
typedef struct ref_args {
	const char *case_name, *base;
	double window, settle, rtol, rtol2;
	long bits, bits2, periods;
	int check;
	enum ema_mp_paramset pset;
} ref_args;

static int option(void *ctx, int id, const cli_value *v)
{
	ref_args *r = ctx;

	switch (id) {
	case REF_CASE:
		if (strcmp(v->text, "normal") && strcmp(v->text, "faulty"))
			return cli_bad_value(v, "normal or faulty");
		r->case_name = v->text;
		return 0;
	case REF_WINDOW:
		if (v->num < 0)
			return cli_bad_value(v, "a time >= 0 s");
		r->window = v->num;
		return 0;
	case REF_SETTLE:
		if (v->num < 0)
			return cli_bad_value(v, "a time >= 0 s");
		r->settle = v->num;
		return 0;
	case REF_PERIODS:
		if (v->neg || v->i > 1000000)
			return cli_bad_value(v, "an integer in [0, 1000000]");
		r->periods = (long)v->i;
		return 0;
	case REF_BITS:
	case REF_BITS2:
		if (v->i < 64 || v->i > (id == REF_BITS ? 4096 : 8192))
			return cli_bad_value(v, id == REF_BITS ? "an integer in [64, 4096]" :
					     "an integer in [64, 8192]");
		*(id == REF_BITS ? &r->bits : &r->bits2) = (long)v->i;
		return 0;
	case REF_RTOL:
	case REF_RTOL2:
		if (!(v->num > 0) || v->num >= 1e-3)
			return cli_bad_value(v, "a number in (0, 1e-3)");
		*(id == REF_RTOL ? &r->rtol : &r->rtol2) = v->num;
		return 0;
	case REF_PARAMS:
		if (ema_mp_paramset_parse(v->text, &r->pset))
			return cli_bad_value(v, "binary64 or decimal");
		return 0;
	case REF_NOCHECK:
		r->check = 0;
		return 0;
	default:	/* REF_NAME */
		if (!*v->text || strchr(v->text, '/') || strlen(v->text) > 64)
			return cli_bad_value(v, "a file base name (no '/', at most 64 characters)");
		r->base = v->text;
		return 0;
	}
}

int cli_reference(int argc, char **argv)
{
	ref_args ra = { .case_name = "normal", .window = -1, .settle = -1, .rtol = 1e-30,
			.bits = 192, .periods = -1, .check = 1, .pset = EMA_MP_PARAMS_BINARY64 };
	cli_args a;
	ema_params p;
	ema_derived d;
	char base_buf[80], cmdline[4096], path[4200];
	int rc;
	ema_ref_spec rs = { 0 };
	ema_reference r;
	double t_all = ema_reference_clock();

	cli_command_line(cmdline, sizeof cmdline, "emaref", argc, argv, 0);
	if ((rc = cli_parse(CMD, option, &ra, argc, argv, &a)))
		return rc == CLI_HELP ? 0 : rc;
	if (!ra.base) {
		snprintf(base_buf, sizeof base_buf, "reference-%s", ra.case_name);
		ra.base = base_buf;
	}
	if (!ra.bits2)
		ra.bits2 = ra.bits + 64;
	if (!(ra.rtol2 > 0))
		ra.rtol2 = ra.rtol * 1e-4;
	if (ra.check && (ra.bits2 <= ra.bits || ra.rtol2 >= ra.rtol))
		return cli_usage_error(CMD, "the check run must tighten both: --bits-check %ld > "
				       "--bits %ld and --rtol-check %g < --rtol %g",
				       ra.bits2, ra.bits, ra.rtol2, ra.rtol);
	/* the case after every --set */
	if (cli_config_add(&a.cfg, CMD, NULL, strcmp(ra.case_name, "faulty") ?
			   "model.fault=none" : "model.fault=spall", "--set"))
		return 2;
	rc = cli_config_load(&a.cfg, &p, &d);
	if (rc)
		return cli_fail(CMD, rc);
	if (ra.window < 0)
		ra.window = 2 * d.T_b;
	if (ra.settle < 0)
		ra.settle = p.t_settle;
	if (ra.periods < 0)
		ra.periods = ra.window > ra.settle ?
			     (long)floor((ra.window - ra.settle) / d.T_b) : 0;
	rs.window = ra.window;
	rs.periods = (int)ra.periods;
	rs.t_settle = ra.settle;
	rs.set = ra.pset;
	rs.bits = ra.bits;
	rs.bits_check = ra.bits2;
	rs.rtol = ra.rtol;
	rs.rtol_check = ra.rtol2;
	rs.check = ra.check;
	if (ra.window == 0 && ra.periods == 0)
		return cli_usage_error(CMD, "nothing to compute: --window 0 and no whole period "
				       "after t_settle (give --periods K)");

	if ((rc = ema_out_dir_check(a.out)))	/* before the computation */
		return cli_fail(CMD, rc);
	if ((rc = cli_out_begin(CMD, a.out)))	/* one writer per directory */
		return rc;
	rc = ema_reference_compute(&p, &d, &rs, &r);
	if (!rc)
		rc = ema_reference_write(&r, &p, &d, a.out, ra.base, ra.case_name, cmdline,
					 t_all, path, sizeof path);
	if (!rc)
		rc = cli_out_commit();
	if (!rc)
		printf("emaref reference: wrote %s (%zu samples, %ld periods of harmonics, "
		       "%.1f s)\n", path, r.best->ns, ra.periods, ema_reference_clock() - t_all);
	ema_reference_free(&r);
	return rc ? cli_fail(CMD, rc) : 0;
}
