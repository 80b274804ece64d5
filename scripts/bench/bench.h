/* bench.h - what the parts of the benchmark (scripts/bench/bench-*.c, one
 * program) share: timing, medians, the third-party runners and the
 * sample comparison of bench-emaref.c. */
#ifndef EMA_BENCH_H
#define EMA_BENCH_H

#include "ema_model.h"
#include "ema_params.h"

#include <stddef.h>

/* Work of one run. */
typedef struct work {
	double wall, cpu;
	unsigned long steps, rejected, rhs, out;
	double *a;		/* accelerations, 8 per sample (third party) */
	size_t ns;
} work;

/* One case prepared for a third-party integrator: the model (its segment
 * set by the caller before each segment), the initial state of §9 and the
 * tolerances.  The caller frees tc->m, also after a failed set-up. */
typedef struct tp_case {
	ema_model *m;
	enum ema_fault fault;
	double y0[EMA_NSTATE], atol[EMA_NSTATE], rtol;
	double t_end, rate;
	unsigned long nrhs;	/* right-hand sides asked for by the solver */
	int rc;			/* first model failure */
} tp_case;

/* Medians over reps of a solver's runs. */
typedef struct summary {
	double wall, cpu;
	unsigned long steps, rejected, rhs, out;
	double dev;		/* vs rk45 (third party) */
} summary;

double now_s(void);
double cpu_s(void);
double median(double *v, int n);
void summarise(const work *w, int reps, summary *s);
int tp_setup(tp_case *tc, const ema_params *p);
/* GSL rk8pd / ARKODE Dormand-Prince on the model's rhs (bench-emaref.c
 * top); the accelerations at the samples into w->a */
int run_gsl(tp_case *tc, work *w);
int run_arkode(tp_case *tc, work *w);
/* max over channels of max_n |a_n - r_n| / RMS(r); -1 if the sample
 * counts differ */
double compare(const double *a, size_t na, const double *r, size_t nr);

/* bench-accuracy.c: every integrator against a common tight reference
 * (the equal-accuracy table of issue 14), and the per-point cost of the
 * exact steady-state harmonics.  Print their tables; return 0 or 1.
 * rhs_s: the CPU seconds of one right-hand side (the fastest repetition of
 * the isolated loop), for
 * the bound of each ratio: the other side's time over the emaref run's
 * right-hand sides alone, the ratio if its integrator cost nothing else;
 * and the rhs cost a target would need, against floor_s, the CPU seconds
 * of the ball loop's floor for one call (bench_floor_ns_ball x balls). */
int bench_equal_accuracy(const ema_params p[2], int reps, int third, double rhs_s,
			 double floor_s, double rk_wall[2], double rk_cpu[2]);
int bench_harmonics(const ema_params p[2], int reps, double rhs_s);

/* CPU ns per ball of four packed square roots and one division over
 * balls balls, calls calls, median of reps (bench-floor.c). */
double bench_floor_ns_ball(int balls, long calls, int reps);

#endif
