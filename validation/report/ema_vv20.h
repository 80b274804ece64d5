/* ema_vv20.h - the ASME V&V 20 verdict of one comparison of a model
 * value S with a datum D (issue 24): the single rule every report uses
 * (`emaref uq` decides it for every row of its "vv20" table; the
 * paper-case report and uq.md/html only read those rows).
 *
 * E = S - D, u_val = sqrt(u_num^2 + u_input^2 + u_D^2), ratio = |E|/u_val,
 * and the verdict, decided in this order:
 *   "inconsistent"       |E| > 2 u_val;
 *   "not discriminating" |D| <= 2 u_val, or |S| <= w_model: the data
 *                        cannot tell the model right or wrong; w_model is
 *                        2 sqrt(u_num^2 + u_input^2), or, where the
 *                        propagated distribution of S is far from normal,
 *                        sqrt(u_num^2 + h95^2) with h95 the half-width of
 *                        the propagated sample's central 95 % interval
 *                        (ema_vv20_far_from_normal);
 *   "consistent"         otherwise.
 * With a far-from-normal distribution the same h95 replaces 2 u_input in
 * the |E| and |D| tests too: 2 u_val becomes
 * 2 sqrt(u_num^2 + (h95/2)^2 + u_D^2).
 */
#ifndef EMA_VV20_H
#define EMA_VV20_H

#include <stddef.h>

#define EMA_VV20_INCONSISTENT "inconsistent"
#define EMA_VV20_NOT_DISCRIMINATING "not discriminating"
#define EMA_VV20_CONSISTENT "consistent"

typedef struct ema_vv20 {
	/* in */
	double S, D, u_num, u_input, u_D;
	double h95;		/* NaN: the sample is close to normal (use 2 u_input) */
	/* out */
	double E, u_val, ratio;
	double k_val;		/* the half-width of the |E| interval: 2 u_val, or with h95 */
	const char *verdict;	/* one of the three words */
	const char *why;	/* the test that decided it, one clause */
} ema_vv20;

/* Decide v->verdict (and E, u_val, ratio, k_val, why) from the inputs.
 * NaN uncertainties count as 0; a NaN S or D gives "inconsistent" with
 * why "no model value" / "no datum". */
void ema_vv20_decide(ema_vv20 *v);

/* The normality test of the propagated sample x[0..n) (NaN entries
 * skipped): far from normal when |skewness| > 1 or |excess kurtosis| > 2
 * (sample moments; thresholds on the scale where a normal sample of
 * n >= 100 lies well inside: the standard errors are sqrt(6/n) and
 * sqrt(24/n)).  Returns 1 (far from normal) and the half-width h95 of the
 * central 95 % interval (the 2.5 and 97.5 % order statistics), 0 (close
 * to normal; h95 set too), or -1 (fewer than 8 finite values). */
int ema_vv20_far_from_normal(const double *x, size_t n, double *skew, double *exkurt,
			     double *h95);

/* "S ± u" with u to two significant digits and S to the same decimal
 * place ("-10.30 ± 1.5"); NaN parts as "-". */
const char *ema_vv20_pm(double S, double u, char *buf, size_t n);

/* The count of each verdict over rows i with primary[i] set (count[0]
 * inconsistent, [1] not discriminating, [2] consistent; primary may be
 * NULL: every row) and one sentence of conclusion generated from them
 * into buf (names "<quantity> (<source>)" listed for the inconsistent and
 * the consistent ones).  The paper-case report and the uncertainty report
 * both call this on the same rows, so their first screens agree. */
void ema_vv20_conclude(size_t n, const char *const *quantity, const char *const *source,
		       const char *const *verdict, const int *primary, size_t count[3],
		       char *buf, size_t nb);

#endif
