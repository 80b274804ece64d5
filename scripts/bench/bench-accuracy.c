/* bench-accuracy.c - speed at equal accuracy (issue 14), part of the
 * benchmark program (scripts/bench/bench-emaref.c has the third-party runners).
 *
 * bench_equal_accuracy: for the paper case (normal, faulty; samples at
 * f_s kept), every run is compared with one common tight reference, emaref
 * dop853 at rtol = BENCH_REF_RTOL: the largest |a - a_ref| over the
 * samples divided by that channel's RMS, maximised over the 8 channels.
 * emaref's rk45 runs at rtol x {1, 1/10, 1/100} and dop853 at rtol x {10,
 * 1, 1/10, ..., 1/10^4}, the peers (GSL rk8pd, ARKODE Dormand-Prince, on
 * the same right-hand side) at rtol.  For each peer the table names the
 * fastest emaref run at least as accurate and the ratio of the times,
 * per case and for both cases together, against the targets of issue 14
 * (>= 3 x rk8pd, >= 4 x ARKODE).  The ratios use the medians (-n
 * repetitions) of the thread CPU time, which other jobs on a shared
 * machine disturb far less than the wall time (both are printed); emaref's
 * CPU time includes its model set-up and equilibrium, the peers' not.
 *
 * bench_harmonics: the exact steady-state harmonics of one point (MODEL_SPEC
 * §10), normal + faulty at rtol BENCH_HARM_RTOL: t_end = t_settle + T_b,
 * one period, the default (quadrature-component) method, with no samples
 * (as a sweep or uq point computes its harmonics: ema_steady.c) and again
 * with the samples at f_s (as simulate).  The per-point cost is the sum of
 * both cases' median thread CPU times, and the target is judged on the
 * no-samples form: the samples are not part of a point's harmonics; the accuracy is the largest |P - P_ref| over the 24 amplitudes
 * of a case, relative to the largest amplitude of its channel, against
 * dop853 at BENCH_REF_RTOL.  Target: dop853 <= rk45 / 2.
 */
#include "ema_error.h"
#include "ema_run.h"
#include "bench.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define BENCH_REF_RTOL 1e-13
#define BENCH_HARM_RTOL 1e-9
#define TARGET_GSL 3.0
#define TARGET_ARK 4.0
#define TARGET_HARM 2.0

typedef struct erun {
	const char *method;
	double rtol_factor;
} erun;

static const erun eruns[] = {
	{ "rk45", 1.0 }, { "rk45", 0.1 }, { "rk45", 0.01 },
	{ "dop853", 10.0 }, { "dop853", 1.0 }, { "dop853", 0.1 }, { "dop853", 0.01 },
	{ "dop853", 1e-3 }, { "dop853", 1e-4 },
};
#define NERUN (sizeof eruns / sizeof eruns[0])

static int set_method(ema_params *q, const char *method, double rtol)
{
	char kv[64];
	int rc;

	snprintf(kv, sizeof kv, "solver.method=%s", method);
	if ((rc = ema_params_set(q, kv, "bench")))
		return rc;
	snprintf(kv, sizeof kv, "solver.rtol=%.17g", rtol);
	return ema_params_set(q, kv, "bench");
}

static int report_fail(const char *what, const ema_case *c, int rc)
{
	fprintf(stderr, "bench-emaref: %s: %s: %s\n", what, ema_strerror(rc),
		c && c->message[0] ? c->message : ema_error_message());
	return 1;
}

/* reps runs of q, samples kept from the first; median into s */
static int time_case(const ema_params *q, const ema_case_opts *o, int reps,
		     summary *s, ema_case *first)
{
	work w[64];

	for (int r = 0; r < reps; r++) {
		ema_case c;
		double c0 = cpu_s();
		int rc = ema_case_run(q, o, &c);
		c0 = cpu_s() - c0;
		if (rc) {
			report_fail(q->method, &c, rc);
			ema_case_free(&c);
			return rc;
		}
		w[r] = (work){ c.wall_s, c0, c.st.steps, c.st.rejected,
			       c.st.rhs_evals, c.st.sample_evals, NULL, c.ns };
		if (r == 0)
			*first = c;
		else
			ema_case_free(&c);
	}
	summarise(w, reps, s);
	return EMA_OK;
}

static void row(const char *cs, const char *solver, double rtol,
		const summary *s)
{
	char dev[32];

	if (s->dev < 0)
		snprintf(dev, sizeof dev, "n/a");
	else
		snprintf(dev, sizeof dev, "%.2e", s->dev);
	printf("%-7s %-12s %7.0e %7.3f %7.3f %8lu %6lu %9lu %8lu %11s\n", cs,
	       solver, rtol, s->wall, s->cpu, s->steps, s->rejected, s->rhs,
	       s->out, dev);
}

/* Both sides' time as N c + O: N right-hand sides (samples included) at
 * c seconds each and O, everything else, measured at c = rhs_s.  The
 * ratio (N_p c + O_p) / (N_e c + O_e) reaches target at
 * c = (O_p - target O_e) / (target N_e - N_p), and with no emaref work but
 * its right-hand sides (O_e = 0) at c = O_p / (target N_e - N_p): printed
 * against the floor of the ball loop alone. */
static void rhs_needed(double target, double t_p, double n_p, double t_e,
		       double n_e, double rhs_s, double floor_s)
{
	const double o_p = t_p - n_p * rhs_s, o_e = t_e - n_e * rhs_s;
	const double den = target * n_e - n_p;

	printf("     the rest: the peer %.3f s beyond its %.0f right-hand sides, emaref "
	       "%.3f s beyond its %.0f;\n", o_p, n_p, o_e, n_e);
	if (!(den > 0)) {	/* the ratio tends to n_p / n_e >= target */
		printf("     the peer makes %.2f x emaref's right-hand sides: the ratio rises "
		       "towards that as the rhs gets dearer\n", n_p / n_e);
		return;
	}
	const double c1 = (o_p - target * o_e) / den, c0 = o_p / den;
	if (c1 > 0)
		printf("     %.0f x needs an rhs of <= %.0f ns per call at emaref's present "
		       "overhead", target, 1e9 * c1);
	else
		printf("     %.0f x is out of reach at emaref's present overhead for any rhs "
		       "cost (%.3f s < %.0f x %.3f s)", target, o_p, target, o_e);
	printf(", <= %.0f ns with no emaref work but its right-hand sides;\n", 1e9 * c0);
	printf("     the ball loop's floor alone is %.0f ns per call (the rhs now %.0f ns): ",
	       1e9 * floor_s, 1e9 * rhs_s);
	if (c0 < floor_s)
		printf("not reachable on this processor at these right-hand-side counts, "
		       "whatever the integrator's overhead\n");
	else if (c1 < floor_s)
		printf("reachable only with emaref's overhead cut to <= %.3f s and the rhs "
		       "at its floor,\n     or to <= %.3f s with the rhs as now\n",
		       (o_p - floor_s * den) / target, fmax(0.0, (o_p - rhs_s * den) / target));
	else
		printf("reachable by a faster rhs alone\n");
}

int bench_equal_accuracy(const ema_params p[2], int reps, int third, double rhs_s,
			 double floor_s, double rk_wall[2], double rk_cpu[2])
{
	static const char *const case_name[2] = { "normal", "faulty" };
	static const char *const peer_name[2] = { "GSL rk8pd", "ARKODE DP5" };
	summary es[2][NERUN], ps[2][2];
	double best_sum[2] = { 0, 0 }, peer_sum[2] = { 0, 0 }, best_rhs[2] = { 0, 0 },
	       peer_rhs[2] = { 0, 0 };
	int best[2][2], ok_all[2] = { 1, 1 };

	memset(ps, 0, sizeof ps);
	printf("speed at equal accuracy: every run against emaref dop853 at rtol %g "
	       "(max over channels of max|a - a_ref| / RMS(a_ref), the accelerations "
	       "at the samples)\n\n", BENCH_REF_RTOL);
	printf("%-7s %-12s %7s %7s %7s %8s %6s %9s %8s %11s\n", "case", "solver",
	       "rtol", "time_s", "cpu_s", "steps", "rejct", "rhs", "out_rhs",
	       "max|da|/rms");
	fflush(stdout);
	for (int f = 0; f < 2; f++) {
		ema_case_opts o;
		ema_params q = p[f];
		ema_case ref;
		summary rs;
		int rc;

		memset(&o, 0, sizeof o);
		o.keep_samples = 1;
		if ((rc = set_method(&q, "dop853", BENCH_REF_RTOL)) ||
		    (rc = time_case(&q, &o, 1, &rs, &ref)))
			return report_fail("reference run", NULL, rc);
		for (size_t k = 0; k < NERUN; k++) {
			ema_case c;
			q = p[f];
			if ((rc = set_method(&q, eruns[k].method,
					     eruns[k].rtol_factor * p[f].rtol)) ||
			    (rc = time_case(&q, &o, reps, &es[f][k], &c))) {
				ema_case_free(&ref);
				return report_fail(eruns[k].method, NULL, rc);
			}
			es[f][k].dev = compare(c.a, c.ns, ref.a, ref.ns);
			ema_case_free(&c);
			if (k == 0) {
				rk_wall[f] = es[f][k].wall;
				rk_cpu[f] = es[f][k].cpu;
			}
			row(case_name[f], eruns[k].method, q.rtol, &es[f][k]);
			fflush(stdout);
		}
		if (third) {
			tp_case tc;
			size_t cap;
			double *buf;
			if ((rc = tp_setup(&tc, &p[f]))) {
				ema_model_free(tc.m);
				ema_case_free(&ref);
				return report_fail("third-party set-up", NULL, rc);
			}
			cap = (size_t)ceil(tc.t_end * tc.rate) + 2;
			buf = malloc(cap * EMA_NDOF * sizeof(double));
			for (int k = 0; k < 2 && buf && !rc; k++) {
				work w[64];
				for (int r = 0; r < reps && !rc; r++) {
					w[r].a = buf;
					rc = k ? run_arkode(&tc, &w[r]) : run_gsl(&tc, &w[r]);
				}
				if (rc)
					break;
				summarise(w, reps, &ps[f][k]);
				ps[f][k].dev = compare(buf, w[0].ns, ref.a, ref.ns);
				row(case_name[f], peer_name[k], p[f].rtol, &ps[f][k]);
				fflush(stdout);
			}
			free(buf);
			ema_model_free(tc.m);
			if (!buf)
				rc = EMA_ERROR(EMA_ENOMEM, "sample buffer");
			if (rc) {
				ema_case_free(&ref);
				return report_fail(peer_name[0], NULL, rc);
			}
		}
		ema_case_free(&ref);
	}
	printf("\n(time_s: median wall time of the integration, sampling included; "
	       "cpu_s: its thread CPU\n time (emaref: set-up included); rhs: "
	       "right-hand sides inside the integrator;\n out_rhs: for the "
	       "samples; rk8pd is stopped on every sample time.)\n\n");
	if (!third)
		return 0;
	for (int k = 0; k < 2; k++)
		for (int f = 0; f < 2; f++) {
			best[f][k] = -1;
			for (size_t j = 0; j < NERUN; j++)
				if (es[f][j].dev >= 0 && es[f][j].dev <= ps[f][k].dev &&
				    (best[f][k] < 0 || es[f][j].cpu < es[f][best[f][k]].cpu))
					best[f][k] = (int)j;
			if (best[f][k] < 0) {
				ok_all[k] = 0;
				printf("  %s %s (%.2e): no emaref run is as accurate\n",
				       case_name[f], peer_name[k], ps[f][k].dev);
				continue;
			}
			const summary *b = &es[f][best[f][k]];
			printf("  %-7s %-10s %7.3f s CPU (%.2e): fastest emaref run as accurate: "
			       "%s rtol %.0e, %7.3f s CPU (%.2e), ratio %.2f\n", case_name[f],
			       peer_name[k], ps[f][k].cpu, ps[f][k].dev,
			       eruns[best[f][k]].method, eruns[best[f][k]].rtol_factor * p[f].rtol,
			       b->cpu, b->dev, ps[f][k].cpu / b->cpu);
			best_sum[k] += b->cpu;
			best_rhs[k] += (double)(b->rhs + b->out);
			peer_sum[k] += ps[f][k].cpu;
			peer_rhs[k] += (double)(ps[f][k].rhs + ps[f][k].out);
		}
	printf("\ntargets (issue 14, normal + faulty, at equal or better accuracy):\n");
	for (int k = 0; k < 2; k++) {
		double target = k ? TARGET_ARK : TARGET_GSL;
		if (!ok_all[k]) {
			printf("  >= %.0f x faster than %s: not met (no emaref run as accurate)\n",
			       target, peer_name[k]);
			continue;
		}
		printf("  >= %.0f x faster than %s: %.3f s CPU against %.3f s, ratio %.2f  %s\n",
		       target, peer_name[k], best_sum[k], peer_sum[k],
		       peer_sum[k] / best_sum[k],
		       peer_sum[k] / best_sum[k] >= target ? "met" : "not met");
		printf("     bound: those emaref runs make %.0f right-hand sides (samples included); "
		       "at %.0f ns each, with nothing else, they would take %.3f s: ratio <= %.2f%s\n",
		       best_rhs[k], 1e9 * rhs_s, best_rhs[k] * rhs_s,
		       peer_sum[k] / (best_rhs[k] * rhs_s),
		       peer_sum[k] / (best_rhs[k] * rhs_s) < target
		       ? " (below the target: fewer right-hand sides needed, not a faster integrator)" : "");
		rhs_needed(target, peer_sum[k], peer_rhs[k], best_sum[k], best_rhs[k],
			   rhs_s, floor_s);
	}
	printf("\n");
	return 0;
}

/* largest |P - P_ref| over the amplitudes, relative to the channel's
 * largest reference amplitude */
static double harm_dev(const ema_case *c, const ema_case *r)
{
	double worst = 0.0;

	for (int ch = 0; ch < EMA_NDOF; ch++) {
		double top = 0.0;
		for (int h = 0; h < EMA_NHARM; h++)
			top = fmax(top, r->P[ch][h]);
		for (int h = 0; h < EMA_NHARM && top > 0; h++)
			worst = fmax(worst, fabs(c->P[ch][h] - r->P[ch][h]) / top);
	}
	return worst;
}

/* The harmonics table for one sampling mode (samples: 0 none, as a sweep
 * or uq point; 1 at f_s, as simulate); the two methods' CPU seconds and
 * right-hand sides (samples included), normal + faulty, into cost and nrhs. */
static int harm_table(const ema_params p[2], int reps, int samples,
		      double cost[2], double nrhs[2])
{
	static const char *const case_name[2] = { "normal", "faulty" };
	static const char *const method[2] = { "rk45", "dop853" };

	cost[0] = cost[1] = nrhs[0] = nrhs[1] = 0.0;
	for (int f = 0; f < 2; f++) {
		ema_case_opts o;
		ema_params q = p[f];
		ema_case ref, c;
		summary s;
		ema_model *m = NULL;
		char kv[64];
		int rc;

		if ((rc = ema_model_create(&m, &p[f])))
			return report_fail("model", NULL, rc);
		snprintf(kv, sizeof kv, "simulation.t_end=%.17g",
			 p[f].t_settle + ema_model_derived(m)->T_b);
		ema_model_free(m);
		memset(&o, 0, sizeof o);
		o.harmonics = 1;
		o.max_periods = 1;
		o.no_samples = !samples;
		if ((rc = ema_params_set(&q, kv, "bench")))
			return report_fail("t_end", NULL, rc);
		ema_params base = q;
		if ((rc = set_method(&q, "dop853", BENCH_REF_RTOL)) ||
		    (rc = time_case(&q, &o, 1, &s, &ref)))
			return report_fail("harmonics reference", NULL, rc);
		for (int k = 0; k < 2; k++) {
			q = base;
			if ((rc = set_method(&q, method[k], BENCH_HARM_RTOL)) ||
			    (rc = time_case(&q, &o, reps, &s, &c)))
				return report_fail(method[k], NULL, rc);
			if (!c.harm_ok || !ref.harm_ok) {
				fprintf(stderr, "bench-emaref: no harmonics (%s)\n", method[k]);
				ema_case_free(&c);
				ema_case_free(&ref);
				return 1;
			}
			printf("%-7s %-8s %-7s %7.3f %7.3f %8lu %6lu %9lu %8lu %10.2e\n",
			       case_name[f], method[k], samples ? "f_s" : "none",
			       s.wall, s.cpu, s.steps, s.rejected, s.rhs, s.out,
			       harm_dev(&c, &ref));
			fflush(stdout);
			cost[k] += s.cpu;
			nrhs[k] += (double)(s.rhs + s.out);
			ema_case_free(&c);
		}
		ema_case_free(&ref);
	}
	return 0;
}

int bench_harmonics(const ema_params p[2], int reps, double rhs_s)
{
	double cost[2][2], nrhs[2][2];

	printf("exact steady-state harmonics of one point: t_settle + one period, "
	       "rtol %g, quadrature components;\naccuracy against dop853 at rtol %g "
	       "(max |P - P_ref| / max_h P_ref over the 24 amplitudes);\n"
	       "samples: none (as a sweep or uq point computes its harmonics) or "
	       "at f_s as well (as simulate)\n\n", BENCH_HARM_RTOL, BENCH_REF_RTOL);
	printf("%-7s %-8s %-7s %7s %7s %8s %6s %9s %8s %10s\n", "case", "solver",
	       "samples", "time_s", "cpu_s", "steps", "rejct", "rhs", "out_rhs",
	       "max|dP|/P");
	for (int smp = 0; smp < 2; smp++)
		if (harm_table(p, reps, smp, cost[smp], nrhs[smp]))
			return 1;
	printf("\nper-point cost (normal + faulty, CPU), no samples: rk45 %.3f s, "
	       "dop853 %.3f s, ratio %.2f\n", cost[0][0], cost[0][1],
	       cost[0][0] / cost[0][1]);
	printf("  with the samples at f_s as well: rk45 %.3f s, dop853 %.3f s, ratio %.2f\n",
	       cost[1][0], cost[1][1], cost[1][0] / cost[1][1]);
	printf("target (issue 14): dop853 >= %.0f x below rk45 per point: %s\n",
	       TARGET_HARM, cost[0][0] / cost[0][1] >= TARGET_HARM ? "met" : "not met");
	for (int smp = 0; smp < 2; smp++) {
		const double *c = cost[smp], *r = nrhs[smp];
		printf("  %s: right-hand sides rk45 %.0f, dop853 %.0f: count ratio %.2f "
		       "(the time ratio at equal cost per evaluation);\n    cost per "
		       "evaluation (integrator and quadrature included) rk45 %.0f ns, "
		       "dop853 %.0f ns (the rhs alone %.0f ns): dop853/rk45 %.2f, "
		       "%.0f x needs <= %.2f; with nothing but its rhs, ratio <= %.2f\n",
		       smp ? "samples at f_s" : "no samples", r[0], r[1], r[0] / r[1],
		       1e9 * c[0] / r[0], 1e9 * c[1] / r[1], 1e9 * rhs_s,
		       (c[1] / r[1]) / (c[0] / r[0]), TARGET_HARM, r[0] / r[1] / TARGET_HARM,
		       c[0] / (r[1] * rhs_s));
	}
	printf("\n");
	return 0;
}
