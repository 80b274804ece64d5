/* bench-emaref.c - the speed benchmark of issue 2 ("Speed (a benchmark,
 * not a test)"); run by scripts/bench/bench.sh through `make bench`.
 *
 * What it measures, each repeated N times (-n, default 5), medians printed:
 *
 *  1. The paper case (params' defaults: 10 s, rk45, rtol 1e-8, samples at
 *     25.6 kHz), normal and faulty, through ema_case_run() exactly as the
 *     front ends run it (samples kept, harmonics off).  Wall time is the
 *     integration (ema_case_run's wall_s: the driver, sampling included;
 *     model set-up and the equilibrium are not timed).
 *
 *  2. The same work with two third-party integrators on the project's own
 *     right-hand side (ema_model_rhs through a thin adapter), restarted at
 *     every event of ema_event_next() after ema_model_segment(t_a, t_b),
 *     as solvers/ema_drive.c does, with atol_i = rtol atol_scale scale_i
 *     and the same samples t = n / f_s (t_a <= t_n < t_b belongs to the
 *     segment [t_a, t_b)), each sample's acceleration being the model's
 *     right-hand side at the sampled state:
 *       - GSL gsl_odeiv2_step_rk8pd with gsl_odeiv2_evolve_apply and the
 *         scaled standard control (D_i = atol_i + rtol |y_i|; GSL takes the
 *         max over components, emaref the RMS).  rk8pd has no dense output:
 *         the integration is stopped on every sample time (steps truncated
 *         there, the step proposal from before the truncation kept), which
 *         costs extra steps; they are counted.
 *       - SUNDIALS ARKODE ERKStep, ARKODE_DORMAND_PRINCE_7_4_5, vector
 *         tolerances, ERKStepSetStopTime at each event and ERKStepReInit
 *         there (the next step size carried over through
 *         ERKStepSetInitStep, as emaref's driver carries its own); samples
 *         by ERKStepEvolve(..., ARK_NORMAL), i.e. ARKODE's own (default
 *         Hermite) interpolation.
 *     Each solution is checked against rk45's samples: the largest
 *     |a - a_rk45| over samples, divided by that channel's RMS, maximised
 *     over the 8 channels.
 *
 *  3. Nanoseconds per ball-force evaluation, in isolation: ema_model_forces
 *     (and, separately, ema_model_rhs) called in a tight loop in one fixed
 *     segment of the normal case (the first, [0, first event]) at times
 *     spread over that segment, divided by the calls and by the ball
 *     evaluations the model counted (ema_model_ball_evals).
 *
 * Output: a small table on stdout, with the targets of the issue (both
 * runs together <= 1 s on one core; <= 1.5 ns per ball-force evaluation)
 * and "met"/"not met".  Exit status 0 unless a run fails (1), 2 on usage.
 */
#include "ema_error.h"
#include "ema_model.h"
#include "ema_ode.h"
#include "ema_params.h"
#include "ema_run.h"
#include "ema_tolerance.h"
#include "bench.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>
#include <gsl/gsl_statistics_double.h>

#include <arkode/arkode_erkstep.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

/* Targets of issue 2. */
#define TARGET_BOTH_S 1.0
#define TARGET_NS_BALL 1.5
/* Issue 14: the whole right-hand side per loaded ball (ns, CPU). */
#define TARGET_NS_RHS 3.5

/* Calls of the isolated force loop per repetition. */
#define FORCE_CALLS 200000L

double now_s(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* CPU time of this thread: less sensitive than wall time to other jobs
 * on a shared machine (not to cache or core sharing). */
double cpu_s(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* The median of v[0..n) (reorders v). */
double median(double *v, int n)
{
	return gsl_stats_median(v, 1, (size_t)n);
}

/* ---- the third-party adapters ---------------------------------------- */

int tp_setup(tp_case *tc, const ema_params *p)
{
	double scale[EMA_NSTATE];
	int rc;

	memset(tc, 0, sizeof *tc);
	if ((rc = ema_model_create(&tc->m, p)))
		return rc;
	if ((rc = ema_model_initial(tc->m, tc->y0)))
		return rc;
	ema_model_scales(tc->m, scale);
	tc->rtol = p->rtol;
	ema_tolerance_atol(p->atol_scale, p->rtol, scale, EMA_NSTATE, tc->atol);
	tc->fault = p->fault;
	tc->t_end = p->t_end;
	tc->rate = p->sample_rate;
	return EMA_OK;
}

static double tp_next_stop(const tp_case *tc, double t)
{
	double e = ema_event_next(ema_model_derived(tc->m), tc->fault, t, NULL);

	return e < tc->t_end ? e : tc->t_end;
}

/* the sample at t_n from the state y there (its segment current) */
static int tp_sample(tp_case *tc, work *w, double tn, const double *y)
{
	double f[EMA_NSTATE];
	int rc;

	if ((rc = ema_model_rhs(tc->m, tn, y, f)))
		return rc;
	w->out++;
	memcpy(w->a + EMA_NDOF * w->ns, f + EMA_NDOF, EMA_NDOF * sizeof(double));
	w->ns++;
	return EMA_OK;
}

static int gsl_rhs(double t, const double y[], double dydt[], void *params)
{
	tp_case *tc = params;
	int rc = ema_model_rhs(tc->m, t, y, dydt);

	tc->nrhs++;
	if (rc) {
		tc->rc = rc;
		return GSL_EBADFUNC;
	}
	return GSL_SUCCESS;
}

/* GSL rk8pd, stopped on every sample time and every event. */
int run_gsl(tp_case *tc, work *w)
{
	const size_t n = EMA_NSTATE;
	gsl_odeiv2_system sys = { gsl_rhs, NULL, n, tc };
	gsl_odeiv2_step *s = gsl_odeiv2_step_alloc(gsl_odeiv2_step_rk8pd, n);
	gsl_odeiv2_control *c = NULL;
	gsl_odeiv2_evolve *e = gsl_odeiv2_evolve_alloc(n);
	/* first step: GSL has no starting-step estimate; it adapts from 1 us */
	double y[EMA_NSTATE], sc[EMA_NSTATE], t = 0.0, h = 1e-6, t0, c0;
	long k = 0;
	int rc = EMA_OK;

	/* D_i = eps_abs sc_i + eps_rel |y_i| = atol_i + rtol |y_i| */
	for (size_t i = 0; i < n; i++)
		sc[i] = tc->atol[i] / tc->rtol;
	c = gsl_odeiv2_control_scaled_new(tc->rtol, tc->rtol, 1.0, 0.0, sc, n);
	if (!s || !c || !e) {
		rc = EMA_ERROR(EMA_ENOMEM, "GSL: cannot allocate the rk8pd stepper");
		goto out;
	}
	memcpy(y, tc->y0, sizeof y);
	tc->nrhs = 0;
	w->steps = w->rejected = w->out = 0;
	w->ns = 0;
	c0 = cpu_s();
	t0 = now_s();
	while (t < tc->t_end) {
		double t_b = tp_next_stop(tc, t);

		if ((rc = ema_model_segment(tc->m, t, t_b)))
			goto out;
		w->rejected += e->failed_steps;
		gsl_odeiv2_evolve_reset(e);
		gsl_odeiv2_step_reset(s);
		for (;;) {
			double tn = (double)k / tc->rate;
			int is_sample = tn < t_b;
			double target = is_sample ? tn : t_b;

			while (t < target) {
				double h_in = h, t_prev = t;
				size_t failed = e->failed_steps;
				int st = gsl_odeiv2_evolve_apply(e, c, s, &sys, &t,
								 target, &h, y);
				if (st != GSL_SUCCESS) {
					rc = tc->rc ? tc->rc :
					     EMA_ERROR(EMA_ESTEP, "GSL rk8pd: %s at t = %.12g s",
						       gsl_strerror(st), t);
					goto out;
				}
				w->steps++;
				/* a step truncated onto the target: keep the
				 * proposal from before the truncation */
				if (t == target && h_in > target - t_prev &&
				    e->failed_steps == failed)
					h = h_in;
			}
			if (!is_sample)
				break;
			if ((rc = tp_sample(tc, w, tn, y)))
				goto out;
			k++;
		}
		t = t_b;
	}
	w->wall = now_s() - t0;
	w->cpu = cpu_s() - c0;
	w->rejected += e->failed_steps;
	w->rhs = tc->nrhs;
out:
	gsl_odeiv2_evolve_free(e);
	gsl_odeiv2_control_free(c);
	gsl_odeiv2_step_free(s);
	return rc;
}

static int ark_rhs(sunrealtype t, N_Vector y, N_Vector ydot, void *user)
{
	tp_case *tc = user;
	int rc = ema_model_rhs(tc->m, t, N_VGetArrayPointer(y),
			       N_VGetArrayPointer(ydot));

	tc->nrhs++;
	if (rc) {
		tc->rc = rc;
		return -1;	/* unrecoverable */
	}
	return 0;
}

/* ARKODE ERKStep Dormand-Prince, re-initialised at every event. */
int run_arkode(tp_case *tc, work *w)
{
	const sunindextype n = EMA_NSTATE;
	SUNContext ctx = NULL;
	N_Vector y = NULL, ys = NULL, atol = NULL;
	void *mem = NULL;
	double t = 0.0, t0, c0;
	long k = 0, nst = 0, natt = 0;
	int rc = EMA_OK, first = 1;

	if (SUNContext_Create(NULL, &ctx)) {
		return EMA_ERROR(EMA_ENOMEM, "SUNDIALS: cannot create a context");
	}
	y = N_VNew_Serial(n, ctx);
	ys = N_VNew_Serial(n, ctx);
	atol = N_VNew_Serial(n, ctx);
	if (!y || !ys || !atol) {
		rc = EMA_ERROR(EMA_ENOMEM, "SUNDIALS: cannot allocate vectors");
		goto out;
	}
	memcpy(N_VGetArrayPointer(y), tc->y0, sizeof tc->y0);
	memcpy(N_VGetArrayPointer(atol), tc->atol, sizeof tc->atol);
	tc->nrhs = 0;
	w->steps = w->rejected = w->out = 0;
	w->ns = 0;
	c0 = cpu_s();
	t0 = now_s();
	mem = ERKStepCreate(ark_rhs, 0.0, y, ctx);
	if (!mem || ERKStepSetTableNum(mem, ARKODE_DORMAND_PRINCE_7_4_5) ||
	    ERKStepSVtolerances(mem, tc->rtol, atol) ||
	    ERKStepSetUserData(mem, tc) ||
	    ERKStepSetMaxNumSteps(mem, 100000000L)) {
		rc = EMA_ERROR(EMA_ECONFIG, "ARKODE: cannot set up ERKStep");
		goto out;
	}
	while (t < tc->t_end) {
		double t_b = tp_next_stop(tc, t), tret;
		int flag;

		if ((rc = ema_model_segment(tc->m, t, t_b)))
			goto out;
		if (!first) {
			long a, s;
			sunrealtype hnext;
			ERKStepGetNumSteps(mem, &s);
			ERKStepGetNumStepAttempts(mem, &a);
			ERKStepGetCurrentStep(mem, &hnext);
			nst += s;
			natt += a;
			if (ERKStepReInit(mem, ark_rhs, t, y) ||
			    ERKStepSetInitStep(mem, hnext)) {
				rc = EMA_ERROR(EMA_ECONFIG, "ARKODE: re-init at t = %.12g s failed", t);
				goto out;
			}
		}
		first = 0;
		if (ERKStepSetStopTime(mem, t_b)) {
			rc = EMA_ERROR(EMA_ECONFIG, "ARKODE: stop time %.12g s refused", t_b);
			goto out;
		}
		for (;; k++) {
			double tn = (double)k / tc->rate;

			if (tn >= t_b)
				break;
			if (tn == t) {	/* on the restart point itself */
				rc = tp_sample(tc, w, tn, N_VGetArrayPointer(y));
			} else {
				flag = ERKStepEvolve(mem, tn, ys, &tret, ARK_NORMAL);
				if (flag < 0) {
					rc = tc->rc ? tc->rc : EMA_ERROR(EMA_ESTEP,
						"ARKODE: %s at t = %.12g s",
						ERKStepGetReturnFlagName(flag), tn);
					goto out;
				}
				rc = tp_sample(tc, w, tn, N_VGetArrayPointer(ys));
			}
			if (rc)
				goto out;
		}
		flag = ERKStepEvolve(mem, t_b, y, &tret, ARK_NORMAL);
		if (flag < 0) {
			rc = tc->rc ? tc->rc : EMA_ERROR(EMA_ESTEP,
				"ARKODE: %s at t = %.12g s",
				ERKStepGetReturnFlagName(flag), t_b);
			goto out;
		}
		t = t_b;
	}
	{
		long a, s;
		ERKStepGetNumSteps(mem, &s);
		ERKStepGetNumStepAttempts(mem, &a);
		nst += s;
		natt += a;
	}
	w->wall = now_s() - t0;
	w->cpu = cpu_s() - c0;
	w->steps = (unsigned long)nst;
	w->rejected = (unsigned long)(natt - nst);
	w->rhs = tc->nrhs;
out:
	ERKStepFree(&mem);
	N_VDestroy(atol);
	N_VDestroy(ys);
	N_VDestroy(y);
	SUNContext_Free(&ctx);
	return rc;
}

/* ---- comparison ------------------------------------------------------- */

/* max over channels of max_n |a_n - r_n| / RMS(r); -1 if the sample
 * counts differ. */
double compare(const double *a, size_t na, const double *r, size_t nr)
{
	double worst = 0.0;

	if (na != nr || nr == 0)
		return -1.0;
	for (int ch = 0; ch < EMA_NDOF; ch++) {
		double ss = 0.0, dmax = 0.0, rms;
		for (size_t k = 0; k < nr; k++) {
			double v = r[EMA_NDOF * k + ch];
			double d = fabs(a[EMA_NDOF * k + ch] - v);
			ss += v * v;
			if (d > dmax)
				dmax = d;
		}
		rms = sqrt(ss / (double)nr);
		if (rms > 0 && dmax / rms > worst)
			worst = dmax / rms;
	}
	return worst;
}

/* ---- isolated force loop ---------------------------------------------- */

typedef struct force_bench {
	int M;				/* loaded balls in the segment */
	double ns_call[2], ns_ball[2];	/* [0] ema_model_forces, [1] _rhs */
	double ns_ball_cpu[2];		/* the same from thread CPU time */
	double ns_call_cpu_min[2];	/* the fastest repetition, CPU ns per call */
} force_bench;

static volatile double sink;

/* FORCE_CALLS calls of ema_model_forces (which = 0) or ema_model_rhs (1)
 * at the state y0 and times spread over [0, t_b]; wall and CPU seconds,
 * ball evaluations made. */
static void force_loop(ema_model *m, int which, const double *y0, double t_b,
		       double *wall, double *cpu, unsigned long *balls)
{
	const double dt = t_b / (double)FORCE_CALLS;
	const unsigned long b0 = ema_model_ball_evals(m);
	double dydt[EMA_NSTATE], acc = 0.0, w0, c0;
	ema_forces f;

	c0 = cpu_s();
	w0 = now_s();
	if (which == 0) {
		for (long i = 0; i < FORCE_CALLS; i++) {
			ema_model_forces(m, (double)i * dt, y0, &f);
			acc += f.F_nz;
		}
	} else {
		for (long i = 0; i < FORCE_CALLS; i++) {
			ema_model_rhs(m, (double)i * dt, y0, dydt);
			acc += dydt[EMA_NSTATE - 1];
		}
	}
	*wall = now_s() - w0;
	*cpu = cpu_s() - c0;
	*balls = ema_model_ball_evals(m) - b0;
	sink = acc;
}

static int bench_forces(const ema_params *p, int reps, force_bench *fb)
{
	ema_model *m = NULL;
	double y0[EMA_NSTATE], t_b;
	double *buf = malloc(6 * (size_t)reps * sizeof(double));
	int rc;

	if (!buf) {
		rc = EMA_ERROR(EMA_ENOMEM, "cannot allocate timing arrays");
		goto out;
	}
	if ((rc = ema_model_create(&m, p)) || (rc = ema_model_initial(m, y0)))
		goto out;
	t_b = ema_event_next(ema_model_derived(m), p->fault, 0.0, NULL);
	if ((rc = ema_model_segment(m, 0.0, t_b)))
		goto out;
	for (int r = 0; r < reps; r++)
		for (int k = 0; k < 2; k++) {
			double *wl = buf + (size_t)(3 * k) * reps;
			double *bl = wl + reps, *bc = bl + reps, cpu;
			unsigned long balls;

			force_loop(m, k, y0, t_b, &wl[r], &cpu, &balls);
			bl[r] = wl[r] / (double)balls;
			bc[r] = cpu / (double)balls;
			fb->M = (int)(balls / FORCE_CALLS);
		}
	for (int k = 0; k < 2; k++) {
		double *wl = buf + (size_t)(3 * k) * reps;
		fb->ns_call[k] = 1e9 * median(wl, reps) / FORCE_CALLS;
		fb->ns_ball[k] = 1e9 * median(wl + reps, reps);
		fb->ns_ball_cpu[k] = 1e9 * median(wl + 2 * reps, reps);
		fb->ns_call_cpu_min[k] = INFINITY;
		for (int r = 0; r < reps; r++)
			fb->ns_call_cpu_min[k] = fmin(fb->ns_call_cpu_min[k],
						      1e9 * wl[2 * reps + r] * fb->M);
	}
out:
	ema_model_free(m);
	free(buf);
	return rc;
}

/* ---- main ------------------------------------------------------------- */

static unsigned long median_ul(unsigned long *v, int n)
{
	double *d = malloc((size_t)n * sizeof *d), r;

	if (!d)
		return v[0];
	for (int i = 0; i < n; i++)
		d[i] = (double)v[i];
	r = median(d, n);
	free(d);
	return (unsigned long)r;
}

void summarise(const work *w, int reps, summary *s)
{
	double wall[64], cpu[64];
	unsigned long st[64], rj[64], rh[64], ou[64];

	for (int r = 0; r < reps; r++) {
		wall[r] = w[r].wall;
		cpu[r] = w[r].cpu;
		st[r] = w[r].steps;
		rj[r] = w[r].rejected;
		rh[r] = w[r].rhs;
		ou[r] = w[r].out;
	}
	s->wall = median(wall, reps);
	s->cpu = median(cpu, reps);
	s->steps = median_ul(st, reps);
	s->rejected = median_ul(rj, reps);
	s->rhs = median_ul(rh, reps);
	s->out = median_ul(ou, reps);
}

static void usage(FILE *f)
{
	fprintf(f, "usage: bench-emaref [-n N] [-t T_END] [-r RTOL] [--no-third-party]\n"
		"       [--no-harmonics] [--forces]\n"
		"  -n N    repetitions (1..64, default 5); medians are printed\n"
		"  -t T    simulated time in s (default: simulation.t_end = 10)\n"
		"  -r R    relative tolerance (default: solver.rtol = 1e-8)\n"
		"  --no-third-party   skip GSL rk8pd and ARKODE\n"
		"  --no-harmonics     skip the steady-state harmonics block\n"
		"  --forces           only the isolated loops and their floor\n");
}

static int fail(const char *what, int rc)
{
	fprintf(stderr, "bench-emaref: %s failed: %s: %s\n", what,
		ema_strerror(rc), ema_error_message());
	return 1;
}

int main(int argc, char **argv)
{
	int reps = 5, third = 1;
	double t_end = 0.0, rtol = 0.0;
	double rk_sum = 0.0, rk_cpu = 0.0;
	int harm = 1, forces_only = 0;
	force_bench fb = { 0 };
	ema_params p[2];

	for (int i = 1; i < argc; i++) {
		if (strcmp(argv[i], "-n") == 0 && i + 1 < argc) {
			reps = atoi(argv[++i]);
		} else if (strcmp(argv[i], "-t") == 0 && i + 1 < argc) {
			t_end = atof(argv[++i]);
		} else if (strcmp(argv[i], "-r") == 0 && i + 1 < argc) {
			rtol = atof(argv[++i]);
		} else if (strcmp(argv[i], "--no-third-party") == 0) {
			third = 0;
		} else if (strcmp(argv[i], "--no-harmonics") == 0) {
			harm = 0;
		} else if (strcmp(argv[i], "--forces") == 0) {
			forces_only = 1;
		} else if (strcmp(argv[i], "-h") == 0 || strcmp(argv[i], "--help") == 0) {
			usage(stdout);
			return 0;
		} else {
			usage(stderr);
			return 2;
		}
	}
	if (reps < 1 || reps > 64 || t_end < 0 || rtol < 0) {
		usage(stderr);
		return 2;
	}
	gsl_set_error_handler_off();
	for (int f = 0; f < 2; f++) {
		int rc;
		ema_params_default(&p[f]);
		if (f && (rc = ema_params_set_key(&p[f], "model.fault", "spall", "bench")))
			return fail("model.fault=spall", rc);
		if (t_end > 0 && (rc = ema_params_set_number(&p[f], "simulation.t_end", t_end, "-t")))
			return fail("-t", rc);
		if (rtol > 0 && (rc = ema_params_set_number(&p[f], "solver.rtol", rtol, "-r")))
			return fail("-r", rc);
	}
	printf("case: paper, t_end %g s, %s, rtol %g, atol_scale %g, samples at %g Hz; "
	       "%d repetitions, medians\n\n", p[0].t_end, p[0].method, p[0].rtol,
	       p[0].atol_scale, p[0].sample_rate, reps);
	fflush(stdout);

	{
		int rc = bench_forces(&p[0], reps, &fb);
		if (rc)
			return fail("force loop", rc);
	}
	/* the cost of one right-hand side, for the bounds of the ratios: the
	 * fastest repetition (CPU), the least disturbed; a disturbed figure
	 * would overstate the rhs share of every run and could leave a
	 * negative remainder (the median is the figure the target is judged
	 * on, below) */
	const double rhs_s = 1e-9 * fb.ns_call_cpu_min[1];
	const double fl = bench_floor_ns_ball(fb.M, FORCE_CALLS, reps);

	if (!forces_only) {
		double rw[2] = { 0, 0 }, rc_[2] = { 0, 0 };
		if (bench_equal_accuracy(p, reps, third, rhs_s, 1e-9 * fl * fb.M, rw, rc_))
			return 1;
		rk_sum = rw[0] + rw[1];
		rk_cpu = rc_[0] + rc_[1];
	}
	if (harm && !forces_only && bench_harmonics(p, reps, rhs_s))
		return 1;

	printf("isolated loop, normal case, segment [0, first event], %d loaded balls, "
	       "%ld calls each:\n", fb.M, FORCE_CALLS);
	for (int k = 0; k < 2; k++)
		printf("  %-17s %7.1f ns per call  %6.2f ns per ball  (CPU time: %.2f; the "
		       "fastest of %d: %.1f ns per call%s)\n",
		       k ? "ema_model_rhs:" : "ema_model_forces:", fb.ns_call[k],
		       fb.ns_ball[k], fb.ns_ball_cpu[k], reps, fb.ns_call_cpu_min[k],
		       k ? ", the rhs cost in the bounds above" : "");
	{
		printf("  floor: 4 packed square roots + 1 division per ball alone (bench-floor.c): "
		       "%.2f ns per ball (CPU)\n", fl);
		printf("\ntarget (issue 14): the whole rhs <= %.1f ns per loaded ball: %.2f ns  %s; "
		       "the floor is %.0f %% of the target\n", TARGET_NS_RHS, fb.ns_ball_cpu[1],
		       fb.ns_ball_cpu[1] <= TARGET_NS_RHS ? "met" : "not met", 100 * fl / TARGET_NS_RHS);
	}
	printf("\n");
	if (forces_only)
		return 0;

	printf("targets (issue 2):\n");
	printf("  normal + faulty rk45 runs <= %.1f s on one core: %.3f s wall "
	       "(%.3f s CPU)  %s%s\n", TARGET_BOTH_S, rk_sum, rk_cpu,
	       rk_sum <= TARGET_BOTH_S ? "met" : "not met",
	       t_end > 0 || rtol > 0 ? " (-t/-r given: not the paper case)" : "");
	printf("  ball-force evaluation <= %.1f ns (ema_model_forces loop): %.2f ns  %s\n",
	       TARGET_NS_BALL, fb.ns_ball[0],
	       fb.ns_ball[0] <= TARGET_NS_BALL ? "met" : "not met");
	return 0;
}
