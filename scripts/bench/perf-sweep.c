/* perf-sweep.c - the per-point cost of `emaref sweep` (issue 12), run by
 * scripts/bench/bench-sweep.sh from `make bench`: the paper's operating point,
 * normal + faulty, rk45 at rtol 1e-9, exact harmonics (quadrature
 * components), integrated
 *   fixed:  from t = 0 over t_settle = 0.25 s plus two periods, the window
 *           of the shipped references (ema_case_run, as before the sweep);
 *   steady: to the detected periodic steady state (ema_steady_run).
 * Prints the median integration wall time of each over -n N repetitions
 * (default 5), steps, right-hand sides, the settling used, the ratio, and
 * the largest relative difference of the 48 harmonics between the two.
 *   build/perf-sweep [-n N] [-r RTOL] */
#include "ema_error.h"
#include "ema_run.h"
#include "ema_steady.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int cmp(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;

	return (x > y) - (x < y);
}

static double median(double *v, int n)
{
	qsort(v, (size_t)n, sizeof *v, cmp);
	return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

int main(int argc, char **argv)
{
	int n = 5;
	double rtol = 1e-9, wf[101], ws[101], worst = 0;
	unsigned long sf = 0, ss = 0, rf = 0, rs = 0;
	double settle[2] = { 0, 0 };
	int periods[2] = { 0, 0 };

	for (int i = 1; i < argc; i++) {
		if (!strcmp(argv[i], "-n") && i + 1 < argc)
			n = atoi(argv[++i]);
		else if (!strcmp(argv[i], "-r") && i + 1 < argc)
			rtol = atof(argv[++i]);
		else {
			fprintf(stderr, "usage: perf-sweep [-n N] [-r RTOL]\n");
			return 2;
		}
	}
	if (n < 1 || n > 101) {
		fprintf(stderr, "perf-sweep: -n must be in [1, 101]\n");
		return 2;
	}
	for (int rep = 0; rep < n; rep++) {
		wf[rep] = ws[rep] = 0;
		for (int c = 0; c < 2; c++) {
			ema_params p;
			ema_case fc;
			ema_steady st;
			ema_case_opts o = { .harmonics = 1, .max_periods = 2 };
			char b[64];
			ema_params_default(&p);
			snprintf(b, sizeof b, "solver.rtol=%.17g", rtol);
			if (ema_params_set(&p, b, "perf") ||
			    ema_params_set(&p, c ? "model.fault=spall" : "model.fault=none", "perf") ||
			    ema_params_set(&p, "simulation.t_settle=0.25", "perf")) {
				fprintf(stderr, "perf-sweep: %s\n", ema_error_message());
				return 2;
			}
			{
				ema_params q = p;
				ema_derived d;
				ema_params_derive(&q, &d);
				o.t_end = 0.25 + 2.0 / d.f_b;
			}
			if (ema_case_run(&p, &o, &fc) || ema_steady_run(&p, NULL, &st)) {
				fprintf(stderr, "perf-sweep: %s\n", ema_error_message());
				return 1;
			}
			wf[rep] += fc.wall_s;
			ws[rep] += st.wall_s;
			if (rep == 0) {
				sf += fc.st.steps;
				rf += fc.st.rhs_evals + fc.st.sample_evals;
				ss += st.st.steps;
				rs += st.st.rhs_evals + st.st.sample_evals;
				settle[c] = st.t_settle;
				periods[c] = st.periods;
				for (int ch = 0; ch < 8; ch++)
					for (int h = 0; h < 3; h++) {
						double e = fabs(st.c.P[ch][h] - fc.P[ch][h]) /
							   fabs(fc.P[ch][h]);
						if (e > worst)
							worst = e;
					}
			}
			ema_case_free(&fc);
			ema_case_free(&st.c);
		}
	}
	{
		double mf = median(wf, n), ms = median(ws, n);
		printf("per point at the paper's operating point (normal + faulty, rk45, "
		       "rtol %.0e, exact harmonics), median of %d:\n", rtol, n);
		printf("  fixed t_settle 0.25 s + 2 periods: %.4f s integration, %lu steps, "
		       "%lu rhs\n", mf, sf, rf);
		printf("  steady state detected:             %.4f s integration, %lu steps, "
		       "%lu rhs (settling %.4f s normal, %.4f s faulty; %d + %d periods)\n",
		       ms, ss, rs, settle[0], settle[1], periods[0], periods[1]);
		printf("  ratio steady/fixed %.3f; target <= 0.12 s: %s; harmonics of the "
		       "two within %.2g relative\n", ms / mf, ms <= 0.12 ? "met" : "NOT met",
		       worst);
	}
	return 0;
}
