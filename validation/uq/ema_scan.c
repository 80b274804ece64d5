/* ema_scan.c - the spall's arc coordinate and the global scan over it
 * (ema_scan.h), with the structural identities of the exact harmonics
 * measured on every point the study evaluates. */
#include "ema_scan.h"

#include "ema_error.h"
#include "ema_spec.h"
#include "ema_uq_study.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* ---- the position ---------------------------------------------------- */

int ema_spall_arc_range(const ema_params *p, double *lo, double *hi)
{
	ema_params q = *p;
	ema_derived d;
	int rc = ema_params_derive(&q, &d);
	if (rc)
		return rc;
	*lo = d.span_f / 2;
	*hi = d.loaded_arc - d.span_f / 2;
	return 0;
}

void ema_spall_from_arc(double s_f, double theta_pr, double *phi_f, int *k_f)
{
	double k = floor(s_f / (2 * M_PI));
	double phi = (s_f - 2 * M_PI * k) - theta_pr;
	if (phi <= -M_PI)
		phi += 2 * M_PI;
	else if (phi > M_PI)
		phi -= 2 * M_PI;
	*phi_f = phi;
	*k_f = (int)k;
}

int ema_spall_set_arc(ema_params *p, double s_f, const char *origin)
{
	double phi;
	int k;
	ema_spall_from_arc(s_f, p->theta_pr, &phi, &k);
	for (int pass = 0; pass < 2; pass++) {
		char set[64];
		int rc;
		snprintf(set, sizeof set, "spall.crossing=%d", k < 0 ? 0 : k);
		if ((rc = ema_params_set_number(p, "spall.angle", phi, origin)) ||
		    (rc = ema_params_set(p, set, origin)))
			return rc;
		ema_params q = *p;
		ema_derived d;
		if ((rc = ema_params_derive(&q, &d)))
			return rc;
		/* at s_f next to a multiple of 2 pi the rounding of
		 * phi_f - phi_en may put the spall one turn off: one correction */
		double turns = nearbyint((s_f - d.s_f) / (2 * M_PI));
		if (turns == 0)
			return 0;
		k += (int)turns;
	}
	return EMA_ERROR(EMA_ECONFIG, "%s: arc coordinate s_f = %.17g rad has no spall angle and "
			 "crossing", origin, s_f);
}

/* ---- identities ------------------------------------------------------ */

void ema_uq_identity_add(uq_study *s, const double *q)
{
	double ys = q[EMA_UQ_Q_FC(2)], yn = q[EMA_UQ_Q_FC(3)];
	static const int zc[4] = { 4, 5, 6, 7 };	/* z_s, z_n, theta_s, theta_m */
	double lo = INFINITY, hi = -INFINITY;
	int ok = 1;
	for (int i = 0; i < 4; i++) {
		double v = q[EMA_UQ_Q_FC(zc[i])];
		ok &= isfinite(v);
		lo = fmin(lo, v);
		hi = fmax(hi, v);
	}
	if (isfinite(ys) && isfinite(yn)) {
		double d = fabs(ys - yn);
		s->ident_y = fmax(s->ident_y, d);
		s->ident_y_rel = fmax(s->ident_y_rel, d / fmax(fabs(yn), DBL_MIN));
		s->ident_n++;
	}
	if (ok) {
		s->ident_z = fmax(s->ident_z, hi - lo);
		s->ident_z_rel = fmax(s->ident_z_rel, (hi - lo) / fmax(fabs(lo), DBL_MIN));
	}
}

/* ---- the scan -------------------------------------------------------- */

void uq_scan_free(uq_scan *sc)
{
	if (!sc)
		return;
	free(sc->pt);
	free(sc->reg);
	sc->pt = NULL;
	sc->reg = NULL;
}

typedef struct scan_ctx {
	uq_study *s;
	uq_scan *sc;
} scan_ctx;

static int scan_store(uq_scan *sc, const uq_scan_point *p)
{
	if (sc->npt == sc->cap) {
		size_t cap = sc->cap ? 2 * sc->cap : 1024;
		uq_scan_point *n = realloc(sc->pt, cap * sizeof *n);
		if (!n)
			return EMA_ERROR(EMA_ENOMEM, "scan of %zu points", cap);
		sc->pt = n;
		sc->cap = cap;
	}
	sc->pt[sc->npt++] = *p;
	return 0;
}

/* the refinement's batch: the faulty case at each (slice, s_f), FC against
 * the slice's normal case */
static int scan_eval(void *ctx, const size_t *slice, const double *x, size_t n, int *feat)
{
	scan_ctx *c = ctx;
	uq_study *s = c->s;
	uq_scan *sc = c->sc;
	ema_params *P = malloc((n ? n : 1) * sizeof *P);
	double *Q = malloc((n ? n : 1) * UQ_NQ * sizeof *Q);
	int *st = calloc(n ? n : 1, sizeof *st), rc = 0;
	if (!P || !Q || !st) {
		rc = EMA_ERROR(EMA_ENOMEM, "a scan batch of %zu points", n);
		goto out;
	}
	for (size_t i = 0; i < n; i++) {
		P[i] = s->base;
		if ((rc = ema_params_set_number(&P[i], "geometry.return_tube_angle",
						sc->theta[slice[i]], "uq scan")) ||
		    (rc = ema_spall_set_arc(&P[i], x[i], "uq scan")))
			goto out;
	}
	int cases = s->set.cases;
	s->set.cases = 2;	/* the faulty case only */
	rc = ema_uq_eval_batch(s, sc->npt ? "scan refinement" : "scan", P, NULL, n, Q, st);
	s->set.cases = cases;
	if (rc)
		goto out;
	for (size_t i = 0; i < n; i++) {
		uq_scan_point p = { .slice = slice[i], .s_f = x[i], .status = st[i] };
		double *q = Q + i * UQ_NQ;
		ema_spall_from_arc(x[i], sc->theta[slice[i]], &p.phi_f, &p.k_f);
		for (int ch = 0; ch < UQ_SCAN_NCH; ch++) {
			const double *pn = sc->normal[slice[i]][ch];
			double pf[3], fc = NAN;
			for (int h = 0; h < 3; h++) {
				pf[h] = q[EMA_UQ_Q_P(1, ch, h)];
				q[EMA_UQ_Q_P(0, ch, h)] = pn[h];
			}
			int ok = !st[i] && isfinite(pn[0] + pn[1] + pn[2] + pf[0] + pf[1] + pf[2]);
			if (ok && ema_spec_fc(pn, pf, &fc))
				fc = NAN;
			ema_error_clear();
			q[EMA_UQ_Q_FC(ch)] = fc;
			p.fc[ch] = fc;
			p.pattern[ch] = ok ? (pf[0] < pn[0] && pf[1] < pn[1] && pf[2] > pn[2]) : -1;
			feat[i * UQ_SCAN_NFEAT + ch] = isfinite(fc) ? (fc > 0 ? 1 : -1) : EMA_REFINE_UNKNOWN;
			feat[i * UQ_SCAN_NFEAT + UQ_SCAN_NCH + ch] =
				p.pattern[ch] < 0 ? EMA_REFINE_UNKNOWN : p.pattern[ch];
			if (isfinite(fc)) {
				s->qmin[EMA_UQ_Q_FC(ch)] = fmin(s->qmin[EMA_UQ_Q_FC(ch)], fc);
				s->qmax[EMA_UQ_Q_FC(ch)] = fmax(s->qmax[EMA_UQ_Q_FC(ch)], fc);
			}
		}
		if (st[i])
			sc->failed++;
		ema_uq_identity_add(s, q);
		if ((rc = scan_store(sc, &p)))
			goto out;
	}
out:
	free(P);
	free(Q);
	free(st);
	return rc;
}

static int point_cmp(const void *a, const void *b)
{
	const uq_scan_point *x = a, *y = b;
	if (x->slice != y->slice)
		return x->slice < y->slice ? -1 : 1;
	return (x->s_f > y->s_f) - (x->s_f < y->s_f);
}

static int add_region(uq_scan *sc, int ch, size_t slice, double a, double b, size_t *cap)
{
	/* split [a, b] at every crossing boundary 2 pi k and at phi_f = pi */
	const double th = sc->theta[slice];
	while (a < b) {
		double k = floor(a / (2 * M_PI));
		double cut = 2 * M_PI * (k + 1);
		double wrap = 2 * M_PI * k + M_PI + th;	/* phi_f = pi */
		if (wrap > a && wrap < cut)
			cut = wrap;
		double e = fmin(b, cut);
		if (sc->nreg == *cap) {
			*cap = *cap ? 2 * *cap : 64;
			uq_scan_region *n = realloc(sc->reg, *cap * sizeof *n);
			if (!n)
				return EMA_ERROR(EMA_ENOMEM, "%zu scan regions", *cap);
			sc->reg = n;
		}
		uq_scan_region *r = &sc->reg[sc->nreg++];
		r->ch = ch;
		r->slice = slice;
		r->s_lo = a;
		r->s_hi = e;
		ema_spall_from_arc(a, th, &r->phi_lo, &r->k_f);
		r->phi_hi = r->phi_lo + (e - a);	/* one branch of phi_f */
		a = e;
		if (e == cut && e < b)
			a = nextafter(e, INFINITY);
	}
	return 0;
}

/* the pattern regions: maximal runs of points where the pattern holds,
 * each end halfway to the neighbour where it does not (the bracket is no
 * wider than the refinement step, so the end is known to half of it) */
static int scan_regions(uq_scan *sc)
{
	size_t cap = 0;
	for (int ch = 0; ch < UQ_SCAN_NCH; ch++)
		for (size_t i = 0; i < sc->npt;) {
			const uq_scan_point *p = &sc->pt[i];
			if (p->pattern[ch] != 1) {
				i++;
				continue;
			}
			size_t j = i;
			while (j + 1 < sc->npt && sc->pt[j + 1].slice == p->slice &&
			       sc->pt[j + 1].pattern[ch] == 1)
				j++;
			double a = i > 0 && sc->pt[i - 1].slice == p->slice
					   ? 0.5 * (sc->pt[i - 1].s_f + p->s_f) : p->s_f;
			double b = j + 1 < sc->npt && sc->pt[j + 1].slice == p->slice
					   ? 0.5 * (sc->pt[j].s_f + sc->pt[j + 1].s_f) : sc->pt[j].s_f;
			int rc = add_region(sc, ch, p->slice, a, b, &cap);
			if (rc)
				return rc;
			i = j + 1;
		}
	return 0;
}

int ema_uq_scan(uq_study *s, uq_scan *sc)
{
	const ema_uq_opts *o = s->o;
	struct timespec t0, t1;
	clock_gettime(CLOCK_MONOTONIC, &t0);
	memset(sc, 0, sizeof *sc);
	int rc = ema_spall_arc_range(&s->base, &sc->s_lo, &sc->s_hi);
	if (rc)
		return rc;
	const double deg = M_PI / 180;
	sc->base_step = o->scan_step > 0 ? o->scan_step : (o->quick ? 8 : 2) * deg;
	sc->refine_step = o->scan_refine > 0 ? o->scan_refine : (o->quick ? 2 : 0.25) * deg;
	size_t nth = o->scan_slices ? o->scan_slices : (o->quick ? 2 : 5);
	if (s->alt_hyp && !o->quick) {
		/* an alternative hypothesis: twice the base step, the changes to
		 * 1 deg, three theta_pr slices (the cost of the study of record) */
		sc->base_step *= 2;
		sc->refine_step = fmax(sc->refine_step, 1 * deg);
		nth = nth < 3 ? nth : 3;
	} else if (s->alt_hyp) {
		nth = 1;	/* quick: the first slice only */
	}
	if (nth > UQ_SCAN_MAXSLICE)
		return EMA_ERROR(EMA_ECONFIG, "uq scan: %zu return-tube slices (at most %d)", nth,
				 UQ_SCAN_MAXSLICE);
	/* theta_pr over its range in the ranges file (else its base value) */
	double tlo = s->base.theta_pr, thi = s->base.theta_pr;
	for (size_t i = 0; i < s->R.n; i++)
		if (!strcmp(s->R.r[i].key, "geometry.return_tube_angle") &&
		    s->R.r[i].dist != EMA_DIST_DISCRETE) {
			tlo = s->R.r[i].lo;
			thi = s->R.r[i].hi;
		}
	if (!(thi > tlo))
		nth = 1;
	sc->nslice = nth;
	for (size_t i = 0; i < nth; i++)
		sc->theta[i] = nth == 1 ? tlo : tlo + (thi - tlo) * (double)i / (double)(nth - 1);
	/* the normal case once per slice */
	ema_params P[UQ_SCAN_MAXSLICE];
	double Qn[UQ_SCAN_MAXSLICE * UQ_NQ];
	int st[UQ_SCAN_MAXSLICE];
	for (size_t i = 0; i < nth; i++) {
		P[i] = s->base;
		if ((rc = ema_params_set_number(&P[i], "geometry.return_tube_angle", sc->theta[i],
						"uq scan")))
			return rc;
	}
	int cases = s->set.cases;
	s->set.cases = 1;
	rc = ema_uq_eval_batch(s, NULL, P, NULL, nth, Qn, st);
	s->set.cases = cases;
	if (rc)
		return rc;
	for (size_t i = 0; i < nth; i++)
		for (int ch = 0; ch < UQ_SCAN_NCH; ch++)
			for (int h = 0; h < 3; h++)
				sc->normal[i][ch][h] = st[i] ? NAN : Qn[i * UQ_NQ + EMA_UQ_Q_P(0, ch, h)];
	/* the base grid: the whole valid range, ends included */
	size_t nb = (size_t)ceil((sc->s_hi - sc->s_lo) / sc->base_step) + 1;
	size_t *off = malloc((nth + 1) * sizeof *off);
	double *x0 = malloc(nth * nb * sizeof *x0);
	if (!off || !x0) {
		free(off);
		free(x0);
		return EMA_ERROR(EMA_ENOMEM, "scan base grid of %zu points", nth * nb);
	}
	for (size_t i = 0; i <= nth; i++)
		off[i] = i * nb;
	for (size_t i = 0; i < nth; i++)
		for (size_t j = 0; j < nb; j++)
			x0[i * nb + j] = j + 1 == nb ? sc->s_hi : sc->s_lo + (double)j * sc->base_step;
	ema_uq_say(s, "scan: s_f over [%.4f, %.4f] rad at %.3g deg x %zu theta_pr slices (%zu points), "
		   "refined to %.3g deg", sc->s_lo, sc->s_hi, sc->base_step / deg, nth, nth * nb,
		   sc->refine_step / deg);
	scan_ctx c = { s, sc };
	ema_refine R;
	rc = ema_refine_run(nth, off, x0, UQ_SCAN_NFEAT, sc->refine_step, 40, scan_eval, &c, &R);
	free(off);
	free(x0);
	if (rc)
		return rc;
	sc->base_points = R.base_points;
	sc->added = R.added;
	sc->rounds = R.rounds;
	sc->finest = R.finest;
	sc->complete = R.complete;
	ema_refine_free(&R);
	qsort(sc->pt, sc->npt, sizeof *sc->pt, point_cmp);
	for (int ch = 0; ch < UQ_SCAN_NCH; ch++) {
		uq_scan_extreme *e = &sc->ext[ch];
		e->min = INFINITY;
		e->max = -INFINITY;
		for (size_t i = 0; i < sc->npt; i++) {
			double v = sc->pt[i].fc[ch];
			if (!isfinite(v))
				continue;
			if (v < e->min) {
				e->min = v;
				e->at_min = i;
			}
			if (v > e->max) {
				e->max = v;
				e->at_max = i;
			}
		}
	}
	if ((rc = scan_regions(sc)))
		return rc;
	sc->done = 1;
	clock_gettime(CLOCK_MONOTONIC, &t1);
	sc->wall_s = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
	return 0;
}
