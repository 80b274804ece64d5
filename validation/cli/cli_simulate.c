/* cli_simulate.c - `emaref simulate`: solve the model and write
 * DIR/samples.csv and DIR/run.json.
 *
 * --solver mpfr runs the MPFR case runner (validation/run/ema_mp_run.h) at
 * --bits B instead of ema_case_run(), and writes the same files from the
 * nearest doubles of its samples (the driver steps onto every sample time).  Exact harmonics
 * are not computed on this path (run.json has the FFT peaks only); the
 * certified ones come from `emaref reference`. */
#include "cli.h"
#include "ema_conformance.h"
#include "ema_error.h"
#include "ema_mp_run.h"
#include "ema_io.h"
#include "ema_results.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

static void progress(void *ctx, double t, double t_end)
{
	(void)ctx;
	fprintf(stderr, "\r  t = %8.4f s of %.4g s (%3.0f %%)", t, t_end, 100 * t / t_end);
	if (t >= t_end)
		fputc('\n', stderr);
}

typedef struct sim_args {
	cli_args a;
	long bits;
	const char *case_file;
} sim_args;

/* The shorthands name the parameter they set (cli_config_add); --bits is
 * the MPFR path's own. */
static int option(void *ctx, int id, const cli_value *v)
{
	static const char *const key[][2] = {
		{ "model.fault", "--fault" }, { "solver.method", "--solver" },
		{ "simulation.t_end", "--t-end" }, { "solver.rtol", "--rtol" },
	};
	sim_args *s = ctx;

	if (id == SIM_CASE) {
		s->case_file = v->text;
		return 0;
	}
	if (id != SIM_BITS)
		return cli_config_add(&s->a.cfg, "simulate", key[id - SIM_FAULT][0], v->text,
				      key[id - SIM_FAULT][1]);
	if (v->i < 64 || v->i > 4096)
		return cli_bad_value(v, "an integer in [64, 4096]");
	s->bits = (long)v->i;
	return 0;
}

/* The parameters of a conformance case, then the overrides of cfg; 0, 2
 * (a usage error printed) or an ema_status. */
static int case_params(const cli_config *cfg, const char *file, ema_params *p, ema_derived *d)
{
	ema_conf_case cc;
	int rc;

	if (cfg->config)
		return cli_usage_error("simulate", "--case and --config: give one of them");
	rc = ema_conf_case_load(file, &cc);
	if (!rc) {
		ema_conf_case_run_params(&cc, p);
		for (int k = 0; !rc && k < cfg->nsets; k++)
			rc = cfg->keys[k] ? ema_params_set_key(p, cfg->keys[k], cfg->sets[k],
							       cfg->origins[k])
					  : ema_params_set(p, cfg->sets[k], "--set");
		if (!rc)
			rc = ema_params_derive(p, d);
	}
	ema_conf_case_free(&cc);
	return rc;
}

int cli_simulate(int argc, char **argv)
{
	sim_args s = { .bits = 128 };
	const char *out;
	int quiet, rc;
	ema_params p;
	ema_derived d;
	ema_case c;
	ema_case_opts o = { 0 };
	ema_fft_opts fo;
	ema_case_results res;

	/* the table fills s.a; the own options' callback sees s */
	if ((rc = cli_parse("simulate", option, &s, argc, argv, &s.a)))
		return rc == CLI_HELP ? 0 : rc;
	out = s.a.out;
	quiet = s.a.quiet;
	if (s.case_file)
		rc = case_params(&s.a.cfg, s.case_file, &p, &d);
	else
		rc = cli_config_load(&s.a.cfg, &p, &d);
	if (rc == 2)
		return 2;
	if (rc)
		return cli_fail("simulate", rc);
	if ((rc = ema_out_dir_check(out)))	/* before the computation */
		return cli_fail("simulate", rc);
	if ((rc = cli_out_begin("simulate", out)))	/* one writer per directory */
		return rc;
	o.keep_samples = 1;
	o.harmonics = 1;
	if (!quiet && isatty(STDERR_FILENO))
		o.progress = progress;
	if (!strcmp(p.method, "mpfr"))
		rc = ema_mp_case_run(&p, &d, s.bits, &c);
	else
		rc = ema_case_run_derived(&p, &d, &o, &c);
	if (rc) {
		if (!quiet && isatty(STDERR_FILENO))
			fputc('\n', stderr);
		ema_case_free(&c);
		return cli_fail("simulate", rc);
	}
	fo.window = EMA_SPEC_RECT;
	fo.delta = 2.0;
	fo.t_start = c.p.t_settle;
	ema_case_results_compute(&c, &fo, &res);
	rc = ema_case_write_results(&c, &res, out);
	if (!rc)
		rc = cli_out_commit();
	if (rc) {
		ema_case_free(&c);
		return cli_fail("simulate", rc);
	}
	if (!quiet) {
		const double *rms = res.rms;
		printf("%s case, %s, t_end = %g s: f_b = %.10g Hz, %lu steps "
		       "(%lu rejected), %lu rhs evaluations, %.3f s\n",
		       c.p.fault == EMA_FAULT_NONE ? "normal" : "faulty", c.method, c.t_end, c.d.f_b,
		       c.st.steps, c.st.rejected, c.st.rhs_evals, c.wall_s);
		printf("  acceleration RMS over [%g, %g) s:", res.rms_t_start, c.t_end);
		for (int ch = 0; ch < EMA_NDOF; ch++)
			printf(" %s %.6g", ema_channel_names[ch], rms[ch]);
		printf("\n  outputs: %s/samples.csv, %s/run.json\n", out, out);
	}
	ema_case_free(&c);
	return 0;
}
