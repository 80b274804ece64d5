/* ema_mp_gbs.c - Gragg-Bulirsch-Stoer extrapolation in MPFR (ema_mp_gbs.h).
 *
 * Method.  One basic step of size H from (t, y): for j = 1, 2, ... the
 * explicit midpoint rule (Gragg 1965) with n_j = 2j substeps,
 *     z_0 = y,  z_1 = z_0 + h f(t, z_0),  z_{i+1} = z_{i-1} + 2h f(t_i, z_i),
 * h = H / n_j, gives T_{j,1} = z_{n_j}; since n_j is even its error has an
 * expansion in powers of h^2 (HNW I, Thm. II.9.2), and the Aitken-Neville
 * scheme
 *     T_{j,l+1} = T_{j,l} + (T_{j,l} - T_{j-1,l}) / ((n_j/n_{j-l})^2 - 1)
 * builds T_{j,j} of order 2j.  No Gragg smoothing step (as ODEX).
 *
 * Error, order and step-size control: exactly the scheme of ODEX (HNW I
 * §II.9, "Order and step size control", and the code ODEX of Hairer &
 * Wanner): err_j = ||T_{j,j} - T_{j,j-1}|| in the weighted RMS norm,
 * H_j = H / min(fac2/f, max(f, (err_j/safe1)^(1/(2j-1)) / safe2)) with
 * f = fac1^(1/(2j-1)), work per unit step W_j = A_j / H_j with
 * A_1 = n_1 + 1, A_j = A_{j-1} + n_j; convergence monitor in lines k-1, k
 * and k+1 and the order choice through W_{k-1} < fac3 W_k (decrease),
 * W_k < fac4 W_{k-1} (increase).  The target column k starts from the
 * tolerance (ema_mp_gbs_initial_column), so the order rises as rtol
 * falls.  The table is taken as divergent (step reduced by safe3) when
 * err_j grows for j > 2, as in ODEX.
 *
 * Departures from ODEX: no dense output; instead the driver
 * (ema_mp_drive.c) stops exactly on every sample time and event, so every
 * output is a step end point, and the type object's dense output is a
 * fixed-column re-step (used to locate state events).
 * All arithmetic of the solution is MPFR at the workspace precision; only
 * the error norm and step-size factors (which need no more) are doubles.
 * The midpoint substeps never evaluate f at t + H, so a segment's right
 * end point is reached only as the step's result, never as a stage.
 */
#include "ema_mp_gbs.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>

#include "ema_error.h"

struct ema_mp_gbs {
	size_t dim;
	mpfr_prec_t prec;
	ema_mp_gbs_opts o;
	mpfr_ptr *T;		/* T[1..kmax]: the extrapolation table */
	mpfr_ptr f0, fz, za, zb;
	mpfr_t hh, h2, ts, tmp;
	double *err, *HH, *W, *A;	/* by column 1..kmax+1 */
	int first;		/* next attempt is a first step */
};

void ema_mp_gbs_opts_default(ema_mp_gbs_opts *o)
{
	o->kmax = 16;
	o->safe1 = 0.65;
	o->safe2 = 0.94;
	o->fac1 = 0.02;
	o->fac2 = 4.0;
	o->fac3 = 0.8;
	o->fac4 = 0.9;
	o->safe3 = 0.5;
}

int ema_mp_gbs_seq(int j)
{
	return 2 * j;
}

int ema_mp_gbs_create(ema_mp_gbs **wp, size_t dim, mpfr_prec_t prec,
		      const ema_mp_gbs_opts *opts)
{
	ema_mp_gbs *w;

	*wp = NULL;
	if (dim == 0)
		return EMA_ERROR(EMA_ECONFIG, "mpfr gbs: dimension must be positive");
	if (prec < MPFR_PREC_MIN || prec > 65536)
		return EMA_ERROR(EMA_ECONFIG,
				 "mpfr gbs: precision %ld bits must be in [%d, 65536]",
				 (long)prec, (int)MPFR_PREC_MIN);
	w = calloc(1, sizeof *w);
	if (!w)
		return EMA_ERROR(EMA_ENOMEM, "mpfr gbs: out of memory");
	if (opts)
		w->o = *opts;
	else
		ema_mp_gbs_opts_default(&w->o);
	if (w->o.kmax < 3 || w->o.kmax > 64) {
		int kmax = w->o.kmax;
		free(w);
		return EMA_ERROR(EMA_ECONFIG,
				 "mpfr gbs: kmax = %d must be in [3, 64]", kmax);
	}
	w->dim = dim;
	w->prec = prec;
	mpfr_inits2(prec, w->hh, w->h2, w->ts, w->tmp, (mpfr_ptr)0);
	w->T = calloc((size_t)w->o.kmax + 2, sizeof *w->T);
	w->err = calloc((size_t)w->o.kmax + 3, sizeof *w->err);
	w->HH = calloc((size_t)w->o.kmax + 3, sizeof *w->HH);
	w->W = calloc((size_t)w->o.kmax + 3, sizeof *w->W);
	w->A = calloc((size_t)w->o.kmax + 3, sizeof *w->A);
	w->f0 = ema_mp_vec_new(dim, prec);
	w->fz = ema_mp_vec_new(dim, prec);
	w->za = ema_mp_vec_new(dim, prec);
	w->zb = ema_mp_vec_new(dim, prec);
	if (!w->T || !w->err || !w->HH || !w->W || !w->A || !w->f0 ||
	    !w->fz || !w->za || !w->zb) {
		ema_mp_gbs_free(w);
		return EMA_ERROR(EMA_ENOMEM, "mpfr gbs: out of memory");
	}
	for (int j = 1; j <= w->o.kmax; j++) {
		w->T[j] = ema_mp_vec_new(dim, prec);
		if (!w->T[j]) {
			ema_mp_gbs_free(w);
			return EMA_ERROR(EMA_ENOMEM, "mpfr gbs: out of memory");
		}
	}
	w->A[1] = ema_mp_gbs_seq(1) + 1;
	for (int j = 2; j <= w->o.kmax + 1; j++)
		w->A[j] = w->A[j - 1] + ema_mp_gbs_seq(j);
	w->first = 1;
	*wp = w;
	return 0;
}

void ema_mp_gbs_free(ema_mp_gbs *w)
{
	if (!w)
		return;
	if (w->T)
		for (int j = 1; j <= w->o.kmax; j++)
			ema_mp_vec_free(w->T[j], w->dim);
	free(w->T);
	ema_mp_vec_free(w->f0, w->dim);
	ema_mp_vec_free(w->fz, w->dim);
	ema_mp_vec_free(w->za, w->dim);
	ema_mp_vec_free(w->zb, w->dim);
	free(w->err);
	free(w->HH);
	free(w->W);
	free(w->A);
	mpfr_clears(w->hh, w->h2, w->ts, w->tmp, (mpfr_ptr)0);
	free(w);
}

mpfr_prec_t ema_mp_gbs_prec(const ema_mp_gbs *w)
{
	return w->prec;
}

int ema_mp_gbs_initial_column(const ema_mp_gbs *w, double rtol)
{
	double r = rtol > 0 ? rtol : DBL_MIN;
	int k = (int)floor(-0.6 * log10(r) + 1.5);

	if (k > w->o.kmax - 1)
		k = w->o.kmax - 1;
	return k < 2 ? 2 : k;
}

/* T_{j,1} by n_j midpoint substeps from (t, y) with f0 = f(t, y) already
 * in w->f0, then the Aitken-Neville update of row j: afterwards T[1] holds
 * T_{j,j} and T[2] holds T_{j,j-1}. */
static int gbs_row(ema_mp_gbs *w, const ema_mp_system *sys, mpfr_srcptr t,
		   mpfr_srcptr H, mpfr_srcptr y, int j, ema_stats *st)
{
	size_t n = w->dim;
	int nj = ema_mp_gbs_seq(j);
	mpfr_ptr z0 = w->za, z1 = w->zb, sw;
	mpfr_ptr Tj = w->T[j];
	int rc;

	mpfr_div_ui(w->hh, H, (unsigned long)nj, MPFR_RNDN);
	mpfr_mul_2ui(w->h2, w->hh, 1, MPFR_RNDN);
	for (size_t i = 0; i < n; i++) {
		mpfr_set(z0 + i, y + i, MPFR_RNDN);
		mpfr_fma(z1 + i, w->hh, w->f0 + i, y + i, MPFR_RNDN);
	}
	for (int m = 1; m < nj; m++) {
		mpfr_mul_ui(w->ts, w->hh, (unsigned long)m, MPFR_RNDN);
		mpfr_add(w->ts, w->ts, t, MPFR_RNDN);
		rc = sys->rhs(sys->params, w->ts, z1, w->fz);
		if (st)
			st->rhs_evals++;
		if (rc)
			return rc;
		for (size_t i = 0; i < n; i++)
			mpfr_fma(z0 + i, w->h2, w->fz + i, z0 + i, MPFR_RNDN);
		sw = z0;
		z0 = z1;
		z1 = sw;
	}
	for (size_t i = 0; i < n; i++)
		mpfr_set(Tj + i, z1 + i, MPFR_RNDN);
	/* Aitken-Neville: T[l-1] = T[l] + (T[l] - T[l-1]) n_{l-1}^2 / (n_j^2 - n_{l-1}^2) */
	for (int l = j; l >= 2; l--) {
		unsigned long a = (unsigned long)ema_mp_gbs_seq(l - 1);
		unsigned long b = (unsigned long)nj;
		mpfr_ptr Tl = w->T[l], Tm = w->T[l - 1];
		for (size_t i = 0; i < n; i++) {
			mpfr_sub(w->tmp, Tl + i, Tm + i, MPFR_RNDN);
			mpfr_mul_ui(w->tmp, w->tmp, a * a, MPFR_RNDN);
			mpfr_div_ui(w->tmp, w->tmp, b * b - a * a, MPFR_RNDN);
			mpfr_add(Tm + i, Tl + i, w->tmp, MPFR_RNDN);
		}
	}
	return 0;
}

/* err_j, H_j and W_j after row j >= 2; returns 1 if the table diverges. */
static int gbs_control(ema_mp_gbs *w, const ema_tol *tol, mpfr_srcptr y,
		       int j, double habs, double hmax, double *errold)
{
	size_t n = w->dim;
	double s = 0, e, expo, facmin, fac;

	for (size_t i = 0; i < n; i++) {
		double yi = fabs(mpfr_get_d(y + i, MPFR_RNDN));
		double ti = fabs(mpfr_get_d(w->T[1] + i, MPFR_RNDN));
		double sc = tol->atol[i] + tol->rtol * (yi > ti ? yi : ti);
		double d;
		mpfr_sub(w->tmp, w->T[1] + i, w->T[2] + i, MPFR_RNDN);
		d = mpfr_get_d(w->tmp, MPFR_RNDN) / sc;
		s += d * d;
	}
	e = sqrt(s / (double)n);
	w->err[j] = e;
	if (!isfinite(e))
		return 1;
	if (j > 2 && e >= *errold)
		return 1;
	*errold = fmax(4 * e, 1.0);
	expo = 1.0 / (2 * j - 1);
	facmin = pow(w->o.fac1, expo);
	fac = fmin(w->o.fac2 / facmin,
		   fmax(facmin, pow(e / w->o.safe1, expo) / w->o.safe2));
	w->HH[j] = fmin(habs / fac, hmax);
	w->W[j] = w->A[j] / w->HH[j];
	return 0;
}

int ema_mp_gbs_fixed_step(ema_mp_gbs *w, const ema_mp_system *sys,
			  mpfr_srcptr t, mpfr_srcptr h, int k, mpfr_srcptr y,
			  mpfr_ptr y1, ema_stats *st)
{
	int rc;

	if (k < 1 || k > w->o.kmax)
		return EMA_ERROR(EMA_ECONFIG, "mpfr gbs: column %d not in [1, %d]",
				 k, w->o.kmax);
	rc = sys->rhs(sys->params, t, y, w->f0);
	if (st)
		st->rhs_evals++;
	if (rc)
		return rc;
	for (int j = 1; j <= k; j++) {
		rc = gbs_row(w, sys, t, h, y, j, st);
		if (rc)
			return rc;
	}
	for (size_t i = 0; i < w->dim; i++)
		mpfr_set(y1 + i, w->T[1] + i, MPFR_RNDN);
	return 0;
}

/* One basic step of ODEX from (t, y) with the step H (habs = |H| as a
 * double).  On acceptance *accepted = 1 and T[1] holds the new solution;
 * *k and *hnew are the next column and step.  *reject carries ODEX's
 * REJECT flag between attempts.  Returns 0 or an rhs status. */
static int gbs_step(ema_mp_gbs *w, const ema_mp_system *sys,
		    const ema_tol *tol, mpfr_srcptr t, mpfr_srcptr H,
		    double habs, double hmax, mpfr_srcptr y, int *kp,
		    int *reject, int *accepted, double *hnew, int *kacc,
		    ema_stats *st)
{
	const int kmax = w->o.kmax;
	int k = *kp, kc = 0, kopt, j, rc;
	double errold = 1e300, e = 0;

	*accepted = 0;
	rc = sys->rhs(sys->params, t, y, w->f0);
	st->rhs_evals++;
	if (rc)
		return rc;

#define ROW(jj) do { \
		rc = gbs_row(w, sys, t, H, y, (jj), st); \
		if (rc) \
			return rc; \
		if ((jj) > 1) { \
			if (gbs_control(w, tol, y, (jj), habs, hmax, &errold)) \
				goto diverge; \
			e = w->err[(jj)]; \
		} \
	} while (0)

	if (w->first) {
		for (j = 1; j <= k; j++) {
			kc = j;
			ROW(j);
			if (j > 1 && e <= 1)
				goto accept;
		}
		goto hope;
	}
	kc = k - 1;
	for (j = 1; j <= kc; j++)
		ROW(j);
	if (!(k == 2 || *reject)) {
		if (e <= 1)
			goto accept;
		{
			double q = (double)ema_mp_gbs_seq(k + 1) * ema_mp_gbs_seq(k) / 4.0;
			if (e > q * q)
				goto rejected;
		}
	}
	kc = k;
	ROW(k);
	if (e <= 1)
		goto accept;
hope:
	{
		double q = ema_mp_gbs_seq(k + 1) / 2.0;
		if (e > q * q)
			goto rejected;
	}
	kc = k + 1;
	ROW(kc);
	if (e > 1)
		goto rejected;
#undef ROW

accept:
	w->first = 0;
	*accepted = 1;
	*kacc = kc;
	if (kc == 2) {
		kopt = 3 < kmax - 1 ? 3 : kmax - 1;
		if (*reject)
			kopt = 2;
	} else if (kc <= k) {
		kopt = kc;
		if (w->W[kc - 1] < w->W[kc] * w->o.fac3)
			kopt = kc - 1;
		if (w->W[kc] < w->W[kc - 1] * w->o.fac4)
			kopt = kc + 1 < kmax - 1 ? kc + 1 : kmax - 1;
	} else {
		kopt = kc - 1;
		if (kc > 3 && w->W[kc - 2] < w->W[kc - 1] * w->o.fac3)
			kopt = kc - 2;
		if (w->W[kc] < w->W[kopt] * w->o.fac4)
			kopt = kc < kmax - 1 ? kc : kmax - 1;
	}
	if (*reject) {
		*kp = kopt < kc ? kopt : kc;
		*hnew = fmin(habs, w->HH[*kp]);
		*reject = 0;
		return 0;
	}
	if (kopt <= kc)
		*hnew = w->HH[kopt];
	else if (kc < k && w->W[kc] < w->W[kc - 1] * w->o.fac4)
		*hnew = w->HH[kc] * w->A[kopt + 1] / w->A[kc];
	else
		*hnew = w->HH[kc] * w->A[kopt] / w->A[kc];
	*hnew = fmin(*hnew, hmax);
	*kp = kopt;
	return 0;

rejected:
	if (kc < k)
		k = kc;
	if (k > kmax - 1)
		k = kmax - 1;
	if (k < 2)
		k = 2;
	if (k > 2 && w->W[k - 1] < w->W[k] * w->o.fac3)
		k--;
	*kp = k;
	*hnew = w->HH[k];
	*reject = 1;
	st->rejected++;
	return 0;

diverge:
	*hnew = habs * w->o.safe3;
	*reject = 1;
	st->rejected++;
	return 0;
}


/* The stepper type object (ema_mp_ode.h).  One attempt is one basic step
 * of ODEX with its order control: the column k, ODEX's REJECT flag and
 * the proposed step travel in the state between attempts; the error norm
 * handed back is the accepted column's (<= 1) or +Inf for a rejection.
 * The dense output is a fixed-column re-step from the attempt's start with
 * its accepted column (the method has no interpolant; such a re-step to a
 * point before a zero of a switching function is exactly as accurate as
 * the accepted step).  The step-size cap hmax is the driver's: the
 * candidate steps H_j of the order control are not capped here, only the
 * proposal by the driver (the same as ODEX's cap whenever no H_j exceeds
 * hmax, i.e. whenever steps are shorter than the interval). */
typedef struct gbs_state {
	ema_mp_gbs *w;
	int k, reject, kacc;
	double hnew, ksum;
	mpfr_srcptr t0, y0;	/* the last attempt's start (the caller's) */
	const ema_mp_system *sys;
	mpfr_t dt;
} gbs_state;

static int gbs_alloc(void **state, size_t dim, mpfr_prec_t prec)
{
	gbs_state *s = calloc(1, sizeof *s);
	int rc;

	*state = NULL;
	if (!s)
		return EMA_ERROR(EMA_ENOMEM, "mpfr gbs: out of memory");
	if ((rc = ema_mp_gbs_create(&s->w, dim, prec, NULL))) {
		free(s);
		return rc;
	}
	mpfr_init2(s->dt, prec);
	*state = s;
	return 0;
}

static int gbs_type_step(void *state, const ema_mp_system *sys,
			 const ema_tol *tol, mpfr_srcptr t, mpfr_srcptr h,
			 double h_d, mpfr_srcptr y, mpfr_ptr y_new, double *err,
			 ema_stats *st)
{
	gbs_state *s = state;
	int accepted = 0, rc;

	if (s->k == 0)
		s->k = ema_mp_gbs_initial_column(s->w, tol->rtol);
	s->t0 = t;
	s->y0 = y;
	s->sys = sys;
	rc = gbs_step(s->w, sys, tol, t, h, h_d, INFINITY, y, &s->k,
		      &s->reject, &accepted, &s->hnew, &s->kacc, st);
	if (rc)
		return rc;
	*err = INFINITY;
	if (accepted) {
		for (size_t i = 0; i < s->w->dim; i++)
			mpfr_set(y_new + i, s->w->T[1] + i, MPFR_RNDN);
		*err = fmin(s->w->err[s->kacc], 1.0);
	}
	return 0;
}

static void gbs_accept(void *state, ema_stats *st)
{
	gbs_state *s = state;

	s->ksum += s->kacc;
	if (st->steps == 1 || s->kacc < st->column_min)
		st->column_min = s->kacc;
	if (s->kacc > st->column_max)
		st->column_max = s->kacc;
	st->column_mean = s->ksum / (double)st->steps;
}

static int gbs_dense(void *state, mpfr_srcptr t, mpfr_ptr y, ema_stats *st)
{
	gbs_state *s = state;
	unsigned long before = st->rhs_evals;
	int rc;

	mpfr_sub(s->dt, t, s->t0, MPFR_RNDN);
	rc = ema_mp_gbs_fixed_step(s->w, s->sys, s->t0, s->dt, s->kacc, s->y0,
				   y, st);
	st->root_rhs_evals += st->rhs_evals - before;
	st->rhs_evals = before;
	st->root_steps++;
	return rc;
}

static void gbs_reset(void *state)
{
	gbs_state *s = state;

	s->w->first = 1;
	s->reject = 0;
}

static double gbs_propose(void *state, double h, double err, int accepted)
{
	gbs_state *s = state;

	(void)h;
	(void)err;
	(void)accepted;
	return s->hnew;
}

static void gbs_free(void *state)
{
	gbs_state *s = state;

	if (!s)
		return;
	ema_mp_gbs_free(s->w);
	mpfr_clear(s->dt);
	free(s);
}

const ema_mp_stepper_type ema_mp_gbs_type = {
	.name = "mpfr-gbs",
	.order = 0,		/* 2 k, k chosen per step */
	.err_order = 0,
	.alloc = gbs_alloc,
	.step = gbs_type_step,
	.accept = gbs_accept,
	.dense = gbs_dense,
	.reset = gbs_reset,
	.propose = gbs_propose,
	.free = gbs_free,
	.nodes = NULL,		/* quadratures ride along as extra components */
};
