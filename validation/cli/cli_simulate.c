/* cli_simulate.c - `emaref simulate`: solve the model and write
 * DIR/samples.csv and DIR/run.json.
 *
 * --solver mpfr runs the MPFR model (reference/ema_mp_model.h) with the
 * Gragg-Bulirsch-Stoer driver (solvers/ema_mp_gbs.h) at --bits B instead
 * of ema_case_run(), and writes the same files from the nearest doubles of
 * its samples (the driver steps onto every sample time).  Exact harmonics
 * are not computed on this path (run.json has the FFT peaks only); the
 * certified ones come from `emaref reference`. */
#include "cli.h"
#include "ema_error.h"
#include "ema_io.h"
#include "ema_limits.h"
#include "ema_mp_gbs.h"
#include "ema_mp_model.h"
#include "ema_results.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

static const char usage_text[] =
	"usage: emaref simulate [--config F] [--set section.key=value]...\n"
	"                       [--fault none|spall] [--solver rk45|rk45-fixed|radau5|mpfr]\n"
	"                       [--t-end S] [--rtol X] [--bits B] [--out DIR] [--quiet]\n\n"
	"Solves the EMA ball-screw model of MODEL_SPEC.md from its initial state\n"
	"(static equilibrium by default) and writes\n"
	"  DIR/samples.csv  t, x_s..theta_m (absolute), v_<name>, a_<name> at t = n/f_s\n"
	"  DIR/run.json     parameters with provenance, solver, statistics, events,\n"
	"                   and the exact and FFT harmonics when the run covers\n"
	"                   simulation.t_settle plus a whole ball-passage period.\n"
	"Default DIR: reports/simulate.  --fault, --solver, --t-end and --rtol are\n"
	"short for --set model.fault=..., solver.method=..., simulation.t_end=...,\n"
	"solver.rtol=....  --solver mpfr: the MPFR model and extrapolation\n"
	"integrator at --bits B (default 128; give a small --t-end and a tight\n"
	"--rtol, e.g. 1e-25); samples are its nearest doubles; no exact harmonics.\n"
	"Exit: 0 success, 1 the computation failed, 2 usage or configuration error.\n";

/* --solver mpfr: samples (nearest doubles, absolute frame) into c. */
typedef struct mp_sim {
	ema_case *c;
	size_t cap;
	mpfr_t x, ws, ews;	/* temporary, omega_s, eta omega_s */
} mp_sim;

static int mp_on_sample(void *ctx, mpfr_srcptr t, mpfr_srcptr y, mpfr_srcptr f)
{
	mp_sim *s = ctx;
	ema_case *c = s->c;
	size_t n = c->ns;

	if (n >= s->cap)
		return EMA_ERROR(EMA_ECONFIG, "simulate: more samples than expected");
	c->t[n] = mpfr_get_d(t, MPFR_RNDN);
	for (int i = 0; i < EMA_NDOF; i++) {
		/* absolute positions and velocities: add the nominal motion (§1) */
		mpfr_srcptr rate = i == 5 ? s->ews : s->ws;
		int moving = i >= 5;
		mpfr_set(s->x, y + i, MPFR_RNDN);
		if (moving)
			mpfr_fma(s->x, rate, t, s->x, MPFR_RNDN);
		c->q[EMA_NDOF * n + i] = mpfr_get_d(s->x, MPFR_RNDN);
		mpfr_set(s->x, y + EMA_NDOF + i, MPFR_RNDN);
		if (moving)
			mpfr_add(s->x, s->x, rate, MPFR_RNDN);
		c->v[EMA_NDOF * n + i] = mpfr_get_d(s->x, MPFR_RNDN);
		c->a[EMA_NDOF * n + i] = mpfr_get_d(f + EMA_NDOF + i, MPFR_RNDN);
	}
	c->ns++;
	return 0;
}

static int simulate_mp(const ema_params *p, const ema_derived *d, long bits, ema_case *c)
{
	ema_mp_model *m = NULL;
	ema_mp_gbs *w = NULL;
	mpfr_ptr y = NULL;
	mpfr_t t0, t1;
	mp_sim s;
	ema_mp_stats st;
	double scale[EMA_NSTATE];
	struct timespec a, b;
	int rc;

	clock_gettime(CLOCK_MONOTONIC, &a);
	memset(c, 0, sizeof *c);
	c->p = *p;
	c->d = *d;
	c->method = "mpfr-gbs";
	c->rtol = p->rtol;
	c->t_end = p->t_end;
	s.c = c;
	if ((rc = ema_sample_count(p->t_end, p->sample_rate, "simulate", &s.cap))) {
		c->status = rc;		/* bounded before the cast (ema_limits.h) */
		return rc;
	}
	c->t = malloc(s.cap * sizeof(double));
	c->q = malloc(s.cap * EMA_NDOF * sizeof(double));
	c->v = malloc(s.cap * EMA_NDOF * sizeof(double));
	c->a = malloc(s.cap * EMA_NDOF * sizeof(double));
	mpfr_inits2((mpfr_prec_t)bits, t0, t1, s.x, s.ws, s.ews, (mpfr_ptr)0);
	mpfr_set_d(s.ws, d->omega_s, MPFR_RNDN);
	mpfr_mul_d(s.ews, s.ws, d->eta, MPFR_RNDN);
	if (!c->t || !c->q || !c->v || !c->a) {
		rc = EMA_ERROR(EMA_ENOMEM, "simulate: out of memory");
		goto out;
	}
	rc = ema_mp_model_create(&m, p, d, (mpfr_prec_t)bits, EMA_MP_PARAMS_BINARY64);
	if (!rc)
		rc = ema_mp_gbs_create(&w, EMA_MP_NSTATE, (mpfr_prec_t)bits, NULL);
	if (!rc && !(y = ema_mp_vec_new(EMA_MP_NSTATE, (mpfr_prec_t)bits)))
		rc = EMA_ERROR(EMA_ENOMEM, "simulate: out of memory");
	if (!rc)
		rc = ema_mp_model_initial(m, y);
	if (rc)
		goto out;
	ema_mp_model_residual(m, &c->eq_force, &c->eq_torque, NULL);
	for (int i = 0; i < EMA_NSTATE; i++)
		c->y0[i] = mpfr_get_d(y + i, MPFR_RNDN);
	ema_mp_model_scales(m, scale);
	for (int i = 0; i < EMA_NSTATE; i++)
		c->atol[i] = p->atol_scale * p->rtol * scale[i];
	mpfr_set_zero(t0, 1);
	mpfr_set_d(t1, p->t_end, MPFR_RNDN);
	{
		ema_mp_tol tol = { p->rtol, c->atol };
		ema_mp_drive_opts o = { .t0 = t0, .t1 = t1, .h0 = 1e-6,
					.sample_rate = p->sample_rate,
					.on_sample = mp_on_sample, .ctx = &s };
		rc = ema_mp_gbs_drive(w, ema_mp_model_system(m), &tol, &o, y, &st);
	}
	c->st.steps = st.steps;
	c->st.rejected = st.rejected;
	c->st.rhs_evals = st.rhs_evals + st.root_rhs_evals;
	c->st.sample_evals = st.sample_evals;
	c->st.events = st.events;
	c->st.crossings = st.crossings;
	c->st.h_min_used = st.h_min_used;
	c->st.h_max_used = st.h_max_used;
out:
	clock_gettime(CLOCK_MONOTONIC, &b);
	c->wall_s = (double)(b.tv_sec - a.tv_sec) + 1e-9 * (double)(b.tv_nsec - a.tv_nsec);
	c->status = rc;
	ema_mp_vec_free(y, EMA_MP_NSTATE);
	ema_mp_gbs_free(w);
	ema_mp_model_free(m);
	mpfr_clears(t0, t1, s.x, s.ws, s.ews, (mpfr_ptr)0);
	return rc;
}

static void progress(void *ctx, double t, double t_end)
{
	(void)ctx;
	fprintf(stderr, "\r  t = %8.4f s of %.4g s (%3.0f %%)", t, t_end, 100 * t / t_end);
	if (t >= t_end)
		fputc('\n', stderr);
}

/* Map a convenience option to the --set key it stands for. */
static const char *shorthand(const char *opt)
{
	static const char *const map[][2] = {
		{ "--fault", "model.fault" }, { "--solver", "solver.method" },
		{ "--t-end", "simulation.t_end" }, { "--rtol", "solver.rtol" },
	};
	for (size_t i = 0; i < sizeof map / sizeof map[0]; i++)
		if (!strcmp(opt, map[i][0]))
			return map[i][1];
	return NULL;
}

int cli_simulate(int argc, char **argv)
{
	static char sets[16][512];
	cli_config cfg = { 0 };
	const char *out = "reports/simulate";
	int quiet = 0, nshort = 0, rc;
	long bits = 128;
	ema_params p;
	ema_derived d;
	ema_case c;
	ema_case_opts o = { 0 };
	ema_fft_opts fo;

	for (int i = 1; i < argc; i++) {
		const char *key;
		int k = cli_config_option(&cfg, argc, argv, &i);
		if (k < 0)
			return 2;
		if (k > 0)
			continue;
		if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
			fputs(usage_text, stdout);
			return 0;
		}
		if (!strcmp(argv[i], "--quiet")) {
			quiet = 1;
			continue;
		}
		if (!strcmp(argv[i], "--out")) {
			if (++i >= argc)
				return cli_usage_error("simulate", "--out needs a directory");
			out = argv[i];
			continue;
		}
		if (!strcmp(argv[i], "--bits")) {
			char *end;
			if (++i >= argc)
				return cli_usage_error("simulate", "--bits needs a value");
			bits = strtol(argv[i], &end, 10);
			if (*end || bits < 64 || bits > 4096)
				return cli_usage_error("simulate", "--bits must be a whole number "
						       "in [64, 4096]");
			continue;
		}
		if ((key = shorthand(argv[i]))) {
			if (i + 1 >= argc)
				return cli_usage_error("simulate", "%s needs a value", argv[i]);
			if (nshort >= 16 || cfg.nsets >= CLI_MAX_SETS)
				return cli_usage_error("simulate", "too many options");
			snprintf(sets[nshort], sizeof sets[nshort], "%s=%s", key, argv[++i]);
			cfg.sets[cfg.nsets++] = sets[nshort++];
			continue;
		}
		return cli_usage_error("simulate", "unknown argument '%s' (see --help)", argv[i]);
	}
	if ((rc = cli_config_load(&cfg, &p, &d)))
		return cli_fail("simulate", rc);
	if ((rc = ema_out_dir_check(out)))	/* before the computation */
		return cli_fail("simulate", rc);
	o.keep_samples = 1;
	o.harmonics = 1;
	if (!quiet && isatty(STDERR_FILENO))
		o.progress = progress;
	if (!strcmp(p.method, "mpfr"))
		rc = simulate_mp(&p, &d, bits, &c);
	else
		rc = ema_case_run(&p, &o, &c);
	if (rc) {
		if (!quiet && isatty(STDERR_FILENO))
			fputc('\n', stderr);
		ema_case_free(&c);
		return cli_fail("simulate", rc);
	}
	fo.window = EMA_SPEC_RECT;
	fo.delta = 2.0;
	fo.t_start = c.p.t_settle;
	rc = ema_case_write(&c, &fo, out);
	if (rc) {
		ema_case_free(&c);
		return cli_fail("simulate", rc);
	}
	if (!quiet) {
		double rms[EMA_NDOF];
		ema_case_rms(&c, fo.t_start, rms);
		printf("%s case, %s, t_end = %g s: f_b = %.10g Hz, %lu steps "
		       "(%lu rejected), %lu rhs evaluations, %.3f s\n",
		       ema_fault_name(c.p.fault), c.method, c.t_end, c.d.f_b,
		       c.st.steps, c.st.rejected, c.st.rhs_evals, c.wall_s);
		printf("  acceleration RMS over [%g, %g) s:", fo.t_start, c.t_end);
		for (int ch = 0; ch < EMA_NDOF; ch++)
			printf(" %s %.6g", ema_channel_names[ch], rms[ch]);
		printf("\n  outputs: %s/samples.csv, %s/run.json\n", out, out);
	}
	ema_case_free(&c);
	return 0;
}
