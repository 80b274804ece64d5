/* bench-floor.c - the floor of the right-hand side's ball loop: the five
 * correctly rounded operations of every ball that no rewriting of the
 * formula removes (the square roots of D_a, D_r, delta_a, delta_r and the
 * one division, reference/ema_model.c ball_forces()), alone, packed, over
 * the same number of balls and with the same target clones, so that `make
 * bench` states what bounds the rhs's ns per ball on this processor. */
#include "bench.h"

#include <math.h>
#include <stdlib.h>

static volatile double floor_sink;

__attribute__((target_clones("avx512f", "avx2", "default")))
static void floor_kernel(const double *a, const double *b, int n, double *out)
{
#pragma omp simd
	for (int i = 0; i < n; i++) {
		const double x = a[i], y = b[i];
		const double da = sqrt(x), dr = sqrt(y);
		const double r = 1.0 / (da * dr);
		out[i] = sqrt(x * r) + sqrt(y * r);
	}
}

double bench_floor_ns_ball(int balls, long calls, int reps)
{
	double *a = malloc(3 * (size_t)balls * sizeof *a), *t = malloc((size_t)reps * sizeof *t);
	double r;

	if (!a || !t) {
		free(a);
		free(t);
		return NAN;
	}
	for (int i = 0; i < balls; i++) {
		a[i] = 1.0 + 1e-3 * i;
		a[balls + i] = 2.0 + 1e-3 * i;
	}
	for (int k = 0; k < reps; k++) {
		double c0 = cpu_s(), acc = 0;
		for (long c = 0; c < calls; c++) {
			a[c % balls] += 1e-300;	/* not loop-invariant */
			floor_kernel(a, a + balls, balls, a + 2 * balls);
			acc += a[2 * balls + (int)(c % balls)];
		}
		t[k] = (cpu_s() - c0) / ((double)calls * balls);
		floor_sink = acc;
	}
	r = 1e9 * median(t, reps);
	free(a);
	free(t);
	return r;
}
