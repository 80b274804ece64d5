/* ema_toys.h - toy problems shared by the stepper suites (test_steppers.c
 * runs the contract on them, test_solvers.c rk45's own accuracy). */
#ifndef EMA_TOYS_H
#define EMA_TOYS_H

/* y' = 1 + 2 max(y - 1/2, 0), y(0) = 0: a kink (f only C^0 in y) when y
 * reaches 1/2 at t* = 1/2; after it y = 1/2 + (exp(2 (t - t*)) - 1)/2,
 * so y(2) = EMA_TOY_KINK_Y2.  The switching function is y - 1/2. */
int ema_toy_kink_rhs(void *p, double t, const double *y, double *f);
int ema_toy_kink_switch(void *p, double t, const double *y, double *g);
#define EMA_TOY_KINK_Y2 (0.5 + 0.5 * (exp(2.0 * 1.5) - 1.0))

#endif
