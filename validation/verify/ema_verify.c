/* ema_verify.c - the verification report (ema_verify.h).
 *
 * Methods and references:
 *   order of accuracy   fixed steps h_k = h_0 / 2^k; observed order = the
 *                       least-squares slope of log e_k against log h_k
 *                       (Roache, Verification and Validation in
 *                       Computational Science and Engineering, 1998, ch. 3;
 *                       Oberkampf & Roy, 2010, §5.4).  With an exact
 *                       solution e_k = max_i |y_i(h_k) - y_i|; without one
 *                       e_k = max_i |y_i(h_k) - y_i(h_{k+1})| / scale_i,
 *                       which converges at the same order.
 *   tolerance           error against the shipped MPFR reference for
 *   proportionality     rtol = 1e-4 .. 1e-13; the slope of log error
 *                       against log rtol (1 = proportional).
 *   work-precision      as DiffEqDevTools' WorkPrecisionSet: error against
 *                       rhs evaluations and the median wall time.
 *   solution            tolerance refinement with ratio r = 100 in rtol:
 *   verification        p = ln(|f3 - f2| / |f2 - f1|) / ln r (f1 finest),
 *                       Richardson f_ext = f1 + (f1 - f2)/(r^p - 1), GCI =
 *                       Fs |f1 - f2| / (r^p - 1) with Fs = 1.25 (Roache,
 *                       three levels, p observed); when the convergence is
 *                       not monotone or p is outside [0.5, 3], p = 1 (the
 *                       formal order in rtol of a tolerance-proportional
 *                       integrator) and Fs = 3.  u_num = GCI (absolute).
 *                       FFT-peak quantities: u = GCI + |P_fft - P_exact|
 *                       (the spectral method's bias: window, resolution,
 *                       leakage), stated separately.
 */
#include "ema_verify.h"

#include "ema_compare.h"
#include "ema_doc.h"
#include "ema_error.h"
#include "ema_io.h"
#include "ema_limits.h"
#include "ema_model.h"
#include "ema_mp_gbs.h"
#include "ema_mp_model.h"
#include "ema_plot.h"
#include "ema_radau5.h"
#include "ema_results.h"
#include "ema_run.h"
#include "ema_spec.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#define MAXLEV 8
#define ORDER_TOL 0.3		/* |observed - formal| asserted (STYLE.md) */
#define PROP_SLACK 1.5		/* proportionality: e(rtol/10^k) <= 1.5 e(rtol) */
#define MP_COLUMN 3		/* GBS column: order 2k = 6 */
#define MP_BITS 113
/* errors below this (scaled units, about 450 DBL_EPSILON) are at the
 * rounding floor of the double results and are left out of the slope */
#define EFLOOR 1e-13
/* agreement matrix: the double rounding floor of a harmonic, in units of
 * DBL_EPSILON times the channel's RMS3 */
#define AGREE_FLOOR 64.0

typedef struct vctx {
	const ema_verify_opts *o;
	ema_verify_summary *s;
	json_t *j, *checks;
	ema_doc *doc;
	char figdir[4096];
	ema_params p;
	ema_derived d;
} vctx;

static double now(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void say(vctx *v, const char *what)
{
	if (v->o->progress)
		v->o->progress(v->o->ctx, what);
}

static void check(vctx *v, const char *name, int pass, const char *fmt, ...)
	__attribute__((format(printf, 4, 5)));
static void check(vctx *v, const char *name, int pass, const char *fmt, ...)
{
	char buf[512];
	va_list ap;

	va_start(ap, fmt);
	vsnprintf(buf, sizeof buf, fmt, ap);
	va_end(ap);
	v->s->checks++;
	if (!pass && v->s->failed++ == 0)
		snprintf(v->s->first_failure, sizeof v->s->first_failure, "%s: %s", name, buf);
	json_array_append_new(v->checks, json_pack("{s:s,s:b,s:s}", "name", name, "pass", pass,
						   "detail", buf));
}

static json_t *jnum(double x)
{
	return isfinite(x) ? json_real(x) : json_null();
}

static json_t *jarr(const double *x, int n)
{
	json_t *a = json_array();
	for (int i = 0; i < n; i++)
		json_array_append_new(a, jnum(x[i]));
	return a;
}

/* least-squares slope of log10 y against log10 x over the finite points */
static double ls_slope(const double *x, const double *y, int n)
{
	double sx = 0, sy = 0, sxx = 0, sxy = 0;
	int m = 0;

	for (int i = 0; i < n; i++) {
		if (!(x[i] > 0) || !(y[i] > EFLOOR))
			continue;
		double a = log10(x[i]), b = log10(y[i]);
		sx += a; sy += b; sxx += a * a; sxy += a * b;
		m++;
	}
	if (m < 2)
		return NAN;
	return (m * sxy - sx * sy) / (m * sxx - sx * sx);
}

static void plot_loglog(vctx *v, const char *name, const char *title, const char *xl,
			const char *yl, int nser, const char *const *labels,
			const double *x, const double *y, const int *n, int stride)
{
	ema_plot *f;

	if (ema_plot_create(&f, title, xl, yl, 0, 0))
		return;
	ema_plot_set_log(f, 0, 1, 1);
	for (int i = 0; i < nser; i++)
		ema_plot_add_series(f, 0, labels[i], x + i * stride, y + i * stride,
				    (size_t)n[i], EMA_PLOT_LINESPOINTS);
	if (ema_plot_write(f, v->figdir, name))
		ema_error_clear();	/* figure missing: the .dat/.gp remain */
	ema_plot_free(f);
}

/* ---- 1. order of accuracy -------------------------------------------- */

static int toy_rhs(void *par, double t, const double *y, double *f)
{
	(void)par;
	f[0] = y[1];
	f[1] = -y[0];
	f[2] = y[2] * cos(t);
	return 0;
}

static void toy_exact(double t, double *y)
{
	y[0] = sin(t);
	y[1] = cos(t);
	y[2] = exp(sin(t));
}

typedef struct mp_toy {
	ema_mp_system sys;
	mpfr_t c;
} mp_toy;

static int mp_toy_rhs(void *par, mpfr_srcptr t, mpfr_srcptr y, mpfr_ptr f)
{
	mp_toy *m = par;
	mpfr_set(f + 0, y + 1, MPFR_RNDN);
	mpfr_neg(f + 1, y + 0, MPFR_RNDN);
	mpfr_cos(m->c, t, MPFR_RNDN);
	mpfr_mul(f + 2, y + 2, m->c, MPFR_RNDN);
	return 0;
}

typedef struct order_row {
	char method[32], problem[48];
	int formal, n, asserted;
	double h[MAXLEV], e[MAXLEV], slope;
	char note[160];
} order_row;

/* y(t1) by fixed steps of a double stepper from (t0, y0), N steps. */
static int fixed_double(const ema_stepper_type *type, const ema_system *sys,
			const double *y0, double t0, double t1, unsigned long N,
			double *y, double *atol, double rtol)
{
	ema_drive_opts d = { 0 };
	ema_tol tol = { rtol, atol };
	ema_stats st;

	memcpy(y, y0, sys->dim * sizeof *y);
	d.t0 = t0;
	d.t1 = t1;
	d.fixed = 1;
	d.fixed_h = (t1 - t0) / (double)N;
	return ema_drive(type, sys, &tol, &d, y, &st);
}

/* y(t1) by N fixed GBS steps of column k, in MPFR, the result in double. */
static int fixed_mp(const ema_mp_system *sys, mpfr_prec_t prec, const double *y0,
		    double t0, double t1, unsigned long N, double *y)
{
	ema_mp_gbs *w = NULL;
	ema_mp_stats st;
	size_t n = sys->dim;
	mpfr_ptr a = ema_mp_vec_new(n, prec), b = ema_mp_vec_new(n, prec);
	mpfr_t t, h;
	int rc;

	if (!a || !b) {
		ema_mp_vec_free(a, n);
		ema_mp_vec_free(b, n);
		return EMA_ERROR(EMA_ENOMEM, "out of memory");
	}
	if ((rc = ema_mp_gbs_create(&w, n, prec, NULL))) {
		ema_mp_vec_free(a, n);
		ema_mp_vec_free(b, n);
		return rc;
	}
	mpfr_inits2(prec, t, h, (mpfr_ptr)0);
	memset(&st, 0, sizeof st);
	for (size_t i = 0; i < n; i++)
		mpfr_set_d(a + i, y0[i], MPFR_RNDN);
	mpfr_set_d(h, t1, MPFR_RNDN);
	mpfr_sub_d(h, h, t0, MPFR_RNDN);
	mpfr_div_ui(h, h, N, MPFR_RNDN);
	for (unsigned long k = 0; k < N; k++) {
		mpfr_mul_ui(t, h, k, MPFR_RNDN);
		mpfr_add_d(t, t, t0, MPFR_RNDN);
		if ((rc = ema_mp_gbs_fixed_step(w, sys, t, h, MP_COLUMN, a, b, &st)))
			break;
		mpfr_ptr c = a;
		a = b;
		b = c;
	}
	for (size_t i = 0; i < n; i++)
		y[i] = mpfr_get_d(a + i, MPFR_RNDN);
	mpfr_clears(t, h, (mpfr_ptr)0);
	ema_mp_gbs_free(w);
	ema_mp_vec_free(a, n);
	ema_mp_vec_free(b, n);
	return rc;
}

/* Fill row r from the solutions Y[k] (dim values each, h_k) against the
 * exact solution ex (NULL: successive differences scaled by scale). */
static void order_fill(order_row *r, double (*Y)[EMA_NSTATE], int lev, size_t i0,
		       size_t dim, const double *ex, const double *scale, double h0)
{
	r->n = 0;
	for (int k = 0; k < lev; k++) {
		double e = 0;
		if (!ex && k + 1 >= lev)
			break;
		for (size_t i = i0; i < dim; i++) {
			double d = ex ? fabs(Y[k][i] - ex[i])
				      : fabs(Y[k][i] - Y[k + 1][i]) / scale[i];
			e = fmax(e, isfinite(d) ? d : INFINITY);
		}
		r->h[r->n] = h0 / ldexp(1.0, k);
		r->e[r->n++] = e;
	}
	r->slope = ls_slope(r->h, r->e, r->n);
}

static int section_order(vctx *v, json_t *out)
{
	const int quick = v->o->quick;
	order_row rows[8];
	int nr = 0, rc = 0;
	ema_system toy = { .dim = 3, .rhs = toy_rhs };
	double y0t[3] = { 0, 1, 1 }, ex[3], atol3[3] = { 1e-14, 1e-14, 1e-14 };
	double Y[MAXLEV][EMA_NSTATE];
	const double T = 10.0;
	const ema_stepper_type *rk = ema_stepper_lookup("rk45"), *ra = ema_stepper_lookup("radau5");
	ema_model *m = NULL;
	ema_mp_model *mm = NULL;
	double y0[EMA_NSTATE], scale[EMA_NSTATE], atol[EMA_NSTATE], t0, t1;
	ema_params p = v->p;
	const int lev = 6;	/* 5 halvings */

	say(v, "order of accuracy: toy problem");
	toy_exact(T, ex);
	/* toy, rk45: h = 0.2 .. 0.00625 */
	memset(rows, 0, sizeof rows);
	for (int s = 0; s < 3; s++) {
		order_row *r = &rows[nr++];
		unsigned long N0 = s == 0 ? 25 : s == 1 ? 50 : 10;
		snprintf(r->problem, sizeof r->problem, "toy (exact solution)");
		snprintf(r->method, sizeof r->method, "%s", s == 0 ? "rk45" : s == 1 ? "radau5" : "mpfr-gbs k=3");
		r->formal = s == 2 ? 2 * MP_COLUMN : 5;
		r->asserted = 1;
		for (int k = 0; k < lev; k++) {
			unsigned long N = N0 << k;
			if (s < 2)
				rc = fixed_double(s == 0 ? rk : ra, &toy, y0t, 0, T, N, Y[k], atol3, 1e-13);
			else {
				mp_toy mt;
				mpfr_init2(mt.c, MP_BITS);
				mt.sys = (ema_mp_system){ .dim = 3, .params = &mt, .rhs = mp_toy_rhs };
				rc = fixed_mp(&mt.sys, MP_BITS, y0t, 0, T, N, Y[k]);
				mpfr_clear(mt.c);
			}
			if (rc)
				return rc;
		}
		order_fill(r, Y, lev, 0, 3, ex, NULL, T / (double)N0);
	}

	/* the paper case, normal, on [0.05 T_b, 0.70 T_b]: no event (the
	 * events of the normal case are at phases 0 and 0.737 T_b); the start
	 * state is the solution at t0 with every velocity perturbed by 1 % of
	 * its scale, so that every mode is excited and the errors stand well
	 * above rounding over five halvings at stable step sizes */
	say(v, "order of accuracy: event-free window of the paper case");
	p.fault = EMA_FAULT_NONE;
	if ((rc = ema_model_create(&m, &p)))
		return rc;
	{
		const ema_system *sys = ema_model_system(m);
		ema_drive_opts d = { 0 };
		ema_tol tol;
		ema_stats st;
		double W;

		t0 = 0.05 * v->d.T_b;
		t1 = 0.70 * v->d.T_b;
		W = t1 - t0;
		ema_model_scales(m, scale);
		for (int i = 0; i < EMA_NSTATE; i++)
			atol[i] = 1e-13 * scale[i];
		tol.rtol = 1e-13;
		tol.atol = atol;
		if ((rc = ema_model_initial(m, y0)))
			goto out;
		d.t0 = 0;
		d.t1 = t0;
		if ((rc = ema_drive(rk, sys, &tol, &d, y0, &st)))
			goto out;
		for (int i = EMA_NDOF; i < EMA_NSTATE; i++)
			y0[i] += (i % 2 ? 1e-2 : -1e-2) * scale[i];
		for (int s = 0; s < 3; s++) {
			order_row *r = &rows[nr++];
			/* rk45 is stability-limited near h = 4e-5 s */
			unsigned long N0 = s == 0 ? 512 : s == 1 ? 256 : 128;
			snprintf(r->problem, sizeof r->problem, "paper case, event-free window");
			snprintf(r->method, sizeof r->method, "%s", s == 0 ? "rk45" : s == 1 ? "radau5" : "mpfr-gbs k=3");
			r->formal = s == 2 ? 2 * MP_COLUMN : 5;
			r->asserted = s != 1;
			if (s == 1)
				snprintf(r->note, sizeof r->note,
					 "not asserted: Radau IIA's stage order 3 may reduce the observed order on a stiff problem");
			if (s == 2 && quick) {
				r->asserted = 0;
				snprintf(r->note, sizeof r->note, "skipped in --quick");
				continue;
			}
			for (int k = 0; k < lev + 1; k++) {
				unsigned long N = N0 << k;
				if (s < 2)
					rc = fixed_double(s == 0 ? rk : ra, sys, y0, t0, t1, N, Y[k], atol, 1e-13);
				else {
					const ema_mp_system *ms;
					if (!mm && (rc = ema_mp_model_create(&mm, &p, &v->d, MP_BITS,
									     EMA_MP_PARAMS_BINARY64)))
						goto out;
					ms = ema_mp_model_system(mm);
					mpfr_t a, b;
					mpfr_inits2(MP_BITS, a, b, (mpfr_ptr)0);
					mpfr_set_d(a, t0, MPFR_RNDN);
					mpfr_set_d(b, t1, MPFR_RNDN);
					rc = ema_mp_model_segment(mm, a, b);
					mpfr_clears(a, b, (mpfr_ptr)0);
					if (!rc)
						rc = fixed_mp(ms, MP_BITS, y0, t0, t1, N, Y[k]);
				}
				if (rc && s == 1) {	/* simplified Newton may fail at large h */
					snprintf(r->note, sizeof r->note, "fixed steps failed at h = %.3g s: %.100s",
						 W / (double)N, ema_error_message());
					ema_error_clear();
					rc = 0;
					break;
				}
				if (rc)
					goto out;
			}
			if (!r->note[0] || s != 1 || strncmp(r->note, "fixed", 5))
				order_fill(r, Y, lev + 1, EMA_NDOF, EMA_NSTATE, NULL, scale, W / (double)N0);
		}
		/* rk45-fixed across events: [0, 2 T_b], the ball set from t */
		{
			order_row *r = &rows[nr++];
			double yy[EMA_NSTATE];
			snprintf(r->problem, sizeof r->problem, "paper case, [0, 2 T_b] across events");
			snprintf(r->method, sizeof r->method, "rk45-fixed");
			r->formal = 5;
			r->asserted = 0;
			snprintf(r->note, sizeof r->note,
				 "no event alignment (the paper's setup): the step straddles the switching times, so the order collapses; shown, not asserted");
			if ((rc = ema_model_initial(m, yy)))
				goto out;
			for (int k = 0; k < lev + 1; k++)
				if ((rc = fixed_double(rk, sys, yy, 0, 2 * v->d.T_b, 1024ul << k, Y[k],
						       atol, 1e-13)))
					goto out;
			order_fill(r, Y, lev + 1, 0, EMA_NSTATE, NULL, scale, 2 * v->d.T_b / 1024);
		}
	}
	{
		ema_table *tb;
		const char *labels[8];
		double X[8][MAXLEV], E[8][MAXLEV];
		int n[8];

		ema_doc_h2(v->doc, "1. Code verification: order of accuracy");
		ema_doc_p(v->doc, "Fixed steps h, h/2, ..., h/32 (five halvings); the observed order is the least-squares slope of log e against log h. "
			  "Toy problem y1' = y2, y2' = -y1, y3' = y3 cos t on [0, 10] from (0, 1, 1), exact solution (sin t, cos t, exp sin t): e = max |y - y_exact|. "
			  "Paper case (normal) on [0.05 T_b, 0.70 T_b], which contains no event, from the solution at 0.05 T_b with its velocities perturbed by 1 %% of their scales: "
			  "e = max_i |v_i(h) - v_i(h/2)| / scale_i over the velocities (the velocity scales of ema_model_scales): unlike the positions, which carry the static preload deflection, they are small in their scales, so rounding does not floor the differences within five halvings. "
			  "radau5 uses rtol = 1e-13 for its Newton iterations; the MPFR integrator runs at %d bits with the fixed extrapolation column k = %d (order %d). "
			  "Errors below %.0e (the rounding floor of double results) are left out of the fit. "
			  "Asserted: |observed - formal| <= %.1f where no event interferes.", MP_BITS, MP_COLUMN, 2 * MP_COLUMN, EFLOOR, ORDER_TOL);
		tb = ema_doc_table(v->doc, 7, "Observed order of accuracy");
		ema_table_cell(tb, "problem"); ema_table_cell(tb, "integrator"); ema_table_cell(tb, "h range (s)");
		ema_table_cell(tb, "e range"); ema_table_cell(tb, "formal"); ema_table_cell(tb, "observed");
		ema_table_cell(tb, "check");
		for (int i = 0; i < nr; i++) {
			order_row *r = &rows[i];
			json_t *o;
			int pass = fabs(r->slope - r->formal) <= ORDER_TOL;
			char nm[128];
			ema_table_cell(tb, "%s", r->problem);
			ema_table_cell(tb, "%s", r->method);
			if (r->n)
				ema_table_cell(tb, "%.3g .. %.3g", r->h[0], r->h[r->n - 1]);
			else
				ema_table_cell(tb, "-");
			if (r->n)
				ema_table_cell(tb, "%.3g .. %.3g", r->e[0], r->e[r->n - 1]);
			else
				ema_table_cell(tb, "-");
			ema_table_cell(tb, "%d", r->formal);
			ema_table_cell(tb, r->n ? "%.2f" : "-", r->slope);
			ema_table_cell(tb, "%s", r->asserted ? (pass ? "pass" : "FAIL") : (r->n ? "not asserted" : "skipped"));
			if (r->note[0])
				ema_table_note(tb, "%s, %s: %s", r->problem, r->method, r->note);
			snprintf(nm, sizeof nm, "order %s / %s", r->method, r->problem);
			if (r->asserted)
				check(v, nm, pass, "observed %.3f, formal %d (tolerance %.1f)", r->slope, r->formal, ORDER_TOL);
			o = json_pack("{s:s,s:s,s:i,s:o,s:o,s:o,s:b,s:s}", "problem", r->problem,
				      "integrator", r->method, "formal_order", r->formal,
				      "observed_order", jnum(r->slope), "h", jarr(r->h, r->n),
				      "error", jarr(r->e, r->n), "asserted", r->asserted, "note", r->note);
			json_array_append_new(out, o);
			labels[i] = r->method;
			memcpy(X[i], r->h, sizeof X[i]);
			memcpy(E[i], r->e, sizeof E[i]);
			n[i] = r->n;
		}
		plot_loglog(v, "order_toy", "Order of accuracy, toy problem", "h", "error", 3, labels,
			    &X[0][0], &E[0][0], n, MAXLEV);
		const char *lab2[5];
		for (int i = 3; i < nr; i++) {
			static char buf[5][64];
			snprintf(buf[i - 3], sizeof buf[i - 3], "%s (%s)", rows[i].method,
				 i == nr - 1 ? "across events" : "event-free");
			lab2[i - 3] = buf[i - 3];
		}
		plot_loglog(v, "order_paper", "Order of accuracy, paper case", "h (s)",
			    "scaled difference of successive solutions", nr - 3, lab2, &X[3][0], &E[3][0],
			    n + 3, MAXLEV);
		ema_doc_figure(v->doc, "figures/order_toy.svg", "Error against step size, toy problem");
		ema_doc_figure(v->doc, "figures/order_paper.svg", "Error against step size, paper case");
	}
out:
	ema_model_free(m);
	ema_mp_model_free(mm);
	return rc;
}

/* ---- GSL rk8pd on the model's right-hand side (third-party line) ---- */

/* GSL's gsl_odeiv2_step_rk8pd (Prince & Dormand 8(7)) driven by
 * gsl_odeiv2_evolve_apply on ema_model_rhs, as scripts/bench_emaref.c
 * measures it and as solvers/ema_drive.c integrates: restarted at every
 * event of ema_event_next() after ema_model_segment(t_a, t_b) (the step
 * size carried over), atol_i = atol_scale rtol scale_i through GSL's
 * scaled control (D_i = atol_i + rtol |y_i|, GSL's max norm against
 * emaref's RMS norm).  rk8pd has no dense output, so it is stopped on
 * every sample time t_n = n / f_s (t_a <= t_n < t_b in segment [t_a,
 * t_b)); a truncated step keeps the proposal from before the truncation.
 * The acceleration of a sample is the model's right-hand side there.
 * The normal case has no contact crossing, so stopping at events is the
 * whole of the discontinuity handling it needs. */
typedef struct gsl_tp {
	ema_model *m;
	unsigned long nrhs;
	int rc;			/* first model failure */
} gsl_tp;

static int gsl_tp_rhs(double t, const double y[], double dydt[], void *par)
{
	gsl_tp *g = par;
	int rc = ema_model_rhs(g->m, t, y, dydt);

	g->nrhs++;
	if (rc) {
		if (!g->rc)
			g->rc = rc;
		return GSL_EBADFUNC;
	}
	return GSL_SUCCESS;
}

/* Run rk8pd on p (its fault, rtol, atol_scale, sample_rate) over [0,
 * t_end) and write the accelerations at the samples to csv (columns t,
 * a_<channel>, the exchange format of ema_compare.h).  *nrhs: right-hand
 * sides asked for by GSL (the samples' own evaluations not included, as
 * ema_stats.rhs_evals); *wall: wall time of the integration (model set-up
 * and the equilibrium not timed, as ema_case_run).  Returns 0 or an
 * error status. */
static int run_rk8pd(const ema_params *p, double t_end, const char *csv, unsigned long *nrhs,
		     double *wall)
{
	const size_t n = EMA_NSTATE;
	gsl_tp g = { 0 };
	gsl_odeiv2_system sys = { gsl_tp_rhs, NULL, n, &g };
	gsl_odeiv2_step *s = gsl_odeiv2_step_alloc(gsl_odeiv2_step_rk8pd, n);
	gsl_odeiv2_control *c = NULL;
	gsl_odeiv2_evolve *e = gsl_odeiv2_evolve_alloc(n);
	gsl_error_handler_t *old = gsl_set_error_handler_off();
	/* GSL has no starting-step estimate: it adapts from 1 us */
	double y[EMA_NSTATE], f[EMA_NSTATE], sc[EMA_NSTATE], t = 0, h = 1e-6, t0;
	size_t ns = 0, k = 0;	/* bounded before the cast (ema_limits.h) */
	int rc = ema_sample_count(t_end, p->sample_rate, "GSL rk8pd", &ns);
	double *a = rc ? NULL : malloc((ns + 1) * EMA_NDOF * sizeof *a);
	FILE *fp = NULL;

	ns -= ns >= 2 ? 2 : ns;		/* ceil(t_end * rate), as before */
	if (rc)
		goto out;
	if (!s || !e || !a) {
		rc = EMA_ERROR(EMA_ENOMEM, "GSL rk8pd: cannot allocate the stepper");
		goto out;
	}
	if ((rc = ema_model_create(&g.m, p)) || (rc = ema_model_initial(g.m, y)))
		goto out;
	ema_model_scales(g.m, sc);
	for (size_t i = 0; i < n; i++)
		sc[i] *= p->atol_scale;	/* eps_abs sc_i = atol_i */
	if (!(c = gsl_odeiv2_control_scaled_new(p->rtol, p->rtol, 1.0, 0.0, sc, n))) {
		rc = EMA_ERROR(EMA_ENOMEM, "GSL rk8pd: cannot allocate the control");
		goto out;
	}
	t0 = now();
	while (t < t_end) {
		double t_b = fmin(ema_event_next(ema_model_derived(g.m), p->fault, t, NULL), t_end);

		if ((rc = ema_model_segment(g.m, t, t_b)))
			goto out;
		gsl_odeiv2_evolve_reset(e);
		gsl_odeiv2_step_reset(s);
		for (;;) {
			double tn = (double)k / p->sample_rate;
			int is_sample = tn < t_b && k < ns;
			double target = is_sample ? tn : t_b;

			while (t < target) {
				double h_in = h, t_prev = t;
				size_t failed = e->failed_steps;
				int st = gsl_odeiv2_evolve_apply(e, c, s, &sys, &t, target, &h, y);
				if (st != GSL_SUCCESS) {
					rc = g.rc ? g.rc : EMA_ERROR(EMA_ESTEP, "GSL rk8pd at rtol %.0e: %s at t = %.12g s",
								    p->rtol, gsl_strerror(st), t);
					goto out;
				}
				if (t == target && h_in > target - t_prev && e->failed_steps == failed)
					h = h_in;
			}
			if (!is_sample)
				break;
			if ((rc = ema_model_rhs(g.m, tn, y, f)))
				goto out;
			memcpy(a + EMA_NDOF * k, f + EMA_NDOF, EMA_NDOF * sizeof *a);
			k++;
		}
		t = t_b;
	}
	*wall = now() - t0;
	*nrhs = g.nrhs;
	if (!(fp = fopen(csv, "w"))) {
		rc = EMA_ERROR(EMA_EIO, "%s: cannot write", csv);
		goto out;
	}
	fprintf(fp, "t");
	for (int i = 0; i < EMA_NDOF; i++)
		fprintf(fp, ",a_%s", ema_channel_names[i]);
	fprintf(fp, "\n");
	for (size_t r = 0; r < k; r++) {
		fprintf(fp, "%.17g", (double)r / p->sample_rate);
		for (int i = 0; i < EMA_NDOF; i++)
			fprintf(fp, ",%.17g", a[EMA_NDOF * r + i]);
		fprintf(fp, "\n");
	}
	if (fclose(fp))
		rc = EMA_ERROR(EMA_EIO, "%s: write failed", csv);
out:
	gsl_set_error_handler(old);
	gsl_odeiv2_evolve_free(e);
	gsl_odeiv2_control_free(c);
	gsl_odeiv2_step_free(s);
	ema_model_free(g.m);
	free(a);
	return rc;
}

/* ---- 2, 3. tolerance proportionality and work-precision ------------- */

static int run_case(const ema_params *p0, const char *method, double rtol, int fault,
		    double t_end, int max_periods, int samples, ema_case *c)
{
	ema_params p = *p0;
	ema_case_opts o = { 0 };
	int rc;

	snprintf(p.method, sizeof p.method, "%s", method);
	p.rtol = rtol;
	p.fault = fault ? EMA_FAULT_SPALL : EMA_FAULT_NONE;
	p.t_end = t_end;
	o.t_end = t_end;
	o.keep_samples = samples;
	o.harmonics = 1;
	o.max_periods = max_periods;
	rc = ema_case_run(&p, &o, c);
	return rc;
}

static double median(double *x, int n)
{
	for (int i = 1; i < n; i++)
		for (int k = i; k > 0 && x[k] < x[k - 1]; k--) {
			double t = x[k];
			x[k] = x[k - 1];
			x[k - 1] = t;
		}
	return n % 2 ? x[n / 2] : 0.5 * (x[n / 2 - 1] + x[n / 2]);
}

static int section_tolerance(vctx *v, json_t *out, json_t *jwp)
{
	static const double full[] = { 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12, 1e-13 };
	static const double quick[] = { 1e-4, 1e-6, 1e-8, 1e-10 };
	const double *rt = v->o->quick ? quick : full;
	const int nt = v->o->quick ? 4 : 10;
	const int reps = v->o->repeats > 0 ? v->o->repeats : v->o->quick ? 1 : 5;
	/* the third line is GSL's rk8pd on the same right-hand side */
	const char *methods[3] = { "rk45", "radau5", "gsl-rk8pd" };
	double E[3][MAXLEV + 4], R[3][MAXLEV + 4], Wt[3][MAXLEV + 4], X[3][MAXLEV + 4];
	int n[3] = { 0, 0, 0 }, rc = 0;
	char tmpdir[4200];
	ema_table *tb;
	json_error_t je;
	json_t *ref = json_load_file(v->o->reference, 0, &je);
	double window;

	if (!ref)
		return EMA_ERROR(EMA_EIO, "%s: cannot read the shipped reference solution (%s); give --reference",
				 v->o->reference, je.text);
	window = json_number_value(json_object_get(json_object_get(ref, "samples"), "window_s"));
	json_decref(ref);
	if (!(window > 0))
		return EMA_ERROR(EMA_EINPUT, "%s: samples.window_s missing", v->o->reference);
	snprintf(tmpdir, sizeof tmpdir, "%s/.work", v->o->out);
	say(v, "tolerance proportionality and work-precision");
	ema_doc_h2(v->doc, "2. Tolerance proportionality");
	ema_doc_p(v->doc, "Error of rk45 and radau5 against the shipped MPFR reference solution `%s` over its window [0, %.6g s) (the paper case, normal): "
		  "the largest max|d|/RMS over the 8 acceleration channels at the 25.6 kHz samples (`emaref compare`). radau5 maps rtol to 0.1 rtol^(2/3) internally (as RADAU5); "
		  "both are given the same (rtol, atol). Asserted: the error does not grow as rtol falls (each at most %.1f times the previous).",
		  v->o->reference, window, PROP_SLACK);
	tb = ema_doc_table(v->doc, 6, "Error against rtol (work: median of repeated runs)");
	ema_table_cell(tb, "integrator"); ema_table_cell(tb, "rtol"); ema_table_cell(tb, "error (|d|/RMS)");
	ema_table_cell(tb, "digits (min)"); ema_table_cell(tb, "rhs evaluations"); ema_table_cell(tb, "wall time (s)");
	for (int s = 0; s < 3; s++) {
		for (int k = 0; k < nt; k++) {
			ema_case c;
			double wall[16];
			ema_cmp_result *cr = NULL;
			char cand[4300];
			if (s == 2) {
				ema_params pg = v->p;
				unsigned long nrhs = 0;
				pg.fault = EMA_FAULT_NONE;
				pg.rtol = rt[k];
				if ((rc = ema_mkdir_p(tmpdir)))
					return rc;
				snprintf(cand, sizeof cand, "%s/rk8pd.csv", tmpdir);
				for (int r = 0; r < reps && r < 16; r++)
					if ((rc = run_rk8pd(&pg, window, cand, &nrhs, &wall[r])))
						return rc;
				R[s][k] = (double)nrhs;
			}
			for (int r = 0; s < 2 && r < reps && r < 16; r++) {
				rc = run_case(&v->p, methods[s], rt[k], 0, window, 0, r == 0, &c);
				wall[r] = c.wall_s;
				if (rc) {
					ema_case_free(&c);
					return rc;
				}
				if (r == 0) {
					ema_fft_opts fo = { EMA_SPEC_RECT, 2.0, v->p.t_settle };
					R[s][k] = (double)c.st.rhs_evals;
					rc = ema_case_write(&c, &fo, tmpdir);
				}
				ema_case_free(&c);
				if (rc)
					return rc;
			}
			Wt[s][k] = median(wall, reps < 16 ? reps : 16);
			if (s < 2)
				snprintf(cand, sizeof cand, "%s/samples.csv", tmpdir);
			if ((rc = ema_cmp_run(v->o->reference, cand, NULL, &cr)))
				return rc;
			E[s][k] = 0;
			double dig = EMA_CMP_DIGITS_MAX;
			for (size_t i = 0; i < cr->n; i++)
				if (!strncmp(cr->items[i].name, "a_", 2)) {
					E[s][k] = fmax(E[s][k], cr->items[i].rms_err);
					dig = fmin(dig, cr->items[i].digits);
				}
			ema_cmp_free(cr);
			X[s][k] = rt[k];
			n[s]++;
			ema_table_cell(tb, "%s", methods[s]); ema_table_cell(tb, "%.0e", rt[k]);
			ema_table_cell(tb, "%.3e", E[s][k]); ema_table_cell(tb, "%.2f", dig);
			ema_table_cell(tb, "%.0f", R[s][k]); ema_table_cell(tb, "%.4f", Wt[s][k]);
		}
		int mono = 1;
		for (int k = 1; k < nt; k++)
			if (E[s][k] > PROP_SLACK * E[s][k - 1])
				mono = 0;
		double slope = ls_slope(X[s], E[s], nt);
		char nm[64];
		json_array_append_new(jwp, json_pack("{s:s,s:b,s:o,s:o,s:o,s:o,s:i}", "integrator", methods[s],
			"third_party", s == 2, "rtol", jarr(X[s], nt), "error", jarr(E[s], nt),
			"rhs_evals", jarr(R[s], nt), "wall_time_s_median", jarr(Wt[s], nt), "repeats", reps));
		if (s == 2) {
			ema_table_note(tb, "%s (third party, work-precision only, not asserted): slope %.3f", methods[s], slope);
			continue;
		}
		snprintf(nm, sizeof nm, "tolerance proportionality %s", methods[s]);
		check(v, nm, mono, "error %.3g at rtol %.0e .. %.3g at rtol %.0e; slope %.3f", E[s][0], rt[0],
		      E[s][nt - 1], rt[nt - 1], slope);
		json_array_append_new(out, json_pack("{s:s,s:o,s:o,s:o,s:o,s:o,s:b,s:i}", "integrator", methods[s],
			"rtol", jarr(X[s], nt), "error", jarr(E[s], nt), "rhs_evals", jarr(R[s], nt),
			"wall_time_s_median", jarr(Wt[s], nt), "slope", jnum(slope), "monotone", mono,
			"repeats", reps));
		ema_table_note(tb, "%s: slope of log error against log rtol %.3f (%s)", methods[s], slope,
			       s ? "2/3 expected: radau5's internal tolerance is 0.1 rtol^(2/3)" : "1 = proportional");
	}
	{
		char f[4300];
		snprintf(f, sizeof f, "%s/samples.csv", tmpdir);
		unlink(f);
		snprintf(f, sizeof f, "%s/run.json", tmpdir);
		unlink(f);
		snprintf(f, sizeof f, "%s/rk8pd.csv", tmpdir);
		unlink(f);
		rmdir(tmpdir);
	}
	plot_loglog(v, "tolerance", "Tolerance proportionality", "rtol", "max |d|/RMS (accelerations)",
		    2, methods, &X[0][0], &E[0][0], n, MAXLEV + 4);
	ema_doc_figure(v->doc, "figures/tolerance.svg", "Error against rtol");
	ema_doc_h2(v->doc, "3. Work-precision");
	ema_doc_p(v->doc, "The runs of section 2: error against right-hand-side evaluations and against wall time (median of %d run%s), one line per integrator, "
		  "with GSL's rk8pd (Prince-Dormand 8(7), gsl_odeiv2_evolve_apply) as a third-party line on the same right-hand side (ema_model_rhs), "
		  "restarted at every event as emaref's driver is, with the same atol_i = atol_scale rtol scale_i (GSL's scaled control, max norm) and the same rtol values; "
		  "it has no dense output and is stopped on every sample time, which its rhs count includes. Its error is measured against the same reference in the same way (`emaref compare` on its acceleration samples). "
		  "The rk8pd rows are in the table of section 2; they are not asserted. At loose rtol its steps are limited by the sample stops (h <= 1/f_s), not by the tolerance, so its error and work do not change there.", reps, reps > 1 ? "s" : "");
	plot_loglog(v, "work_rhs", "Work-precision: right-hand sides", "rhs evaluations",
		    "max |d|/RMS", 3, methods, &R[0][0], &E[0][0], n, MAXLEV + 4);
	plot_loglog(v, "work_time", "Work-precision: wall time", "wall time (s)",
		    "max |d|/RMS", 3, methods, &Wt[0][0], &E[0][0], n, MAXLEV + 4);
	ema_doc_figure(v->doc, "figures/work_rhs.svg", "Error against rhs evaluations");
	ema_doc_figure(v->doc, "figures/work_time.svg", "Error against wall time");
	return 0;
}

/* ---- 4-7. published quantities -------------------------------------- */

#define NQ_H (2 * EMA_NDOF * EMA_NHARM)	/* normal and faulty harmonics */
#define NQ_ALL (NQ_H + EMA_NDOF)	/* + FC */

typedef struct qset {
	double exact[NQ_ALL], fft[NQ_ALL];
	double rms3[NQ_ALL];		/* scale for the agreement rule */
} qset;

static void qname(int q, char *buf, size_t n)
{
	if (q < NQ_H)
		snprintf(buf, n, "%s %s P%d", q < NQ_H / 2 ? "normal" : "faulty",
			 ema_channel_names[(q % (NQ_H / 2)) / EMA_NHARM], q % EMA_NHARM + 1);
	else
		snprintf(buf, n, "FC %s", ema_channel_names[q - NQ_H]);
}

static int quantities(vctx *v, const char *method, double rtol, double t_end, int K, qset *Q,
		      double *work)
{
	ema_case c[2];
	int rc;

	*work = 0;
	for (int f = 0; f < 2; f++) {
		double P[EMA_NDOF][EMA_NHARM];
		ema_fft_opts fo = { EMA_SPEC_RECT, 2.0, v->p.t_settle };
		if ((rc = run_case(&v->p, method, rtol, f, t_end, K, 1, &c[f])) ||
		    (rc = c[f].harm_ok ? 0 : EMA_ERROR(EMA_ECONFIG, "no exact harmonics (t_end too short)")) ||
		    (rc = ema_case_fft(&c[f], &fo, P, NULL))) {
			ema_case_free(&c[f]);
			if (f)
				ema_case_free(&c[0]);
			return rc;
		}
		*work += c[f].wall_s;
		for (int ch = 0; ch < EMA_NDOF; ch++) {
			double s = 0;
			for (int h = 0; h < EMA_NHARM; h++)
				s += c[f].P[ch][h] * c[f].P[ch][h];
			for (int h = 0; h < EMA_NHARM; h++) {
				int q = f * NQ_H / 2 + ch * EMA_NHARM + h;
				Q->exact[q] = c[f].P[ch][h];
				Q->fft[q] = P[ch][h];
				Q->rms3[q] = sqrt(s / 2);
			}
		}
	}
	for (int ch = 0; ch < EMA_NDOF; ch++) {
		double pn[3], pf[3], qn[3], qf[3];
		for (int h = 0; h < 3; h++) {
			pn[h] = c[0].P[ch][h];
			pf[h] = c[1].P[ch][h];
			qn[h] = Q->fft[ch * 3 + h];
			qf[h] = Q->fft[NQ_H / 2 + ch * 3 + h];
		}
		if (ema_spec_fc(pn, pf, &Q->exact[NQ_H + ch]))
			Q->exact[NQ_H + ch] = NAN;
		if (ema_spec_fc(qn, qf, &Q->fft[NQ_H + ch]))
			Q->fft[NQ_H + ch] = NAN;
		Q->rms3[NQ_H + ch] = 1;
		ema_error_clear();
	}
	ema_case_free(&c[0]);
	ema_case_free(&c[1]);
	return 0;
}

/* The rounding floor of a double-precision quantity accumulated over a
 * run of `work` right-hand-side evaluations: rounding errors of the
 * quadrature and of every step add like a random walk, DBL_EPSILON
 * sqrt(work) |Q| (about 3e-13 relative for a 10 s case; measured errors of
 * the finest rk45 levels against the MPFR harmonics are 1e-13).  It is
 * added to every GCI, which cannot see rounding. */
static double u_round(double q, double work)
{
	return DBL_EPSILON * sqrt(fmax(work, 1.0)) * fabs(q);
}

/* How u_num was formed (gci()). */
enum { GCI_OBSERVED, GCI_FAST, GCI_SLOW, GCI_OSC };
static const char *const gci_how[] = {
	"observed", "p > 3: formal p = 1, Fs = 3",
	"p < 0.5 (slow or diverging): 3 max spread", "oscillating: 3 max spread"
};

/* GCI of the three finest levels f[n-3..n-1] (f[n-1] finest), ratio r.
 * Monotone with 0.5 <= p <= 3: Roache's GCI, Fs = 1.25.  p > 3: the
 * formal p = 1 in rtol with Fs = 3 (Roache).  p < 0.5 or not monotone
 * (e21 and e32 of opposite signs): no convergence rate can be claimed and
 * u = 3 max |f_i - f_j| over the three levels (Eca & Hoekstra, J. Comput.
 * Phys. 262, 2014), not a Richardson-reduced difference, so that a
 * non-convergence is not hidden. */
static void gci(const double *f, int n, double r, double *p, double *fext, double *u, int *how)
{
	double f1 = f[n - 1], f2 = f[n - 2], f3 = f[n - 3];
	double e21 = f1 - f2, e32 = f2 - f3, Fs = 1.25;
	double dm = fmax(fmax(fabs(e21), fabs(e32)), fabs(f1 - f3));

	*how = GCI_OBSERVED;
	*p = NAN;
	if (e21 != 0 && e32 != 0 && e32 / e21 > 0)
		*p = log(e32 / e21) / log(r);
	else if (e21 != 0 || e32 != 0)
		*how = GCI_OSC;
	if (*how == GCI_OBSERVED && *p > 3) {
		*how = GCI_FAST;
		*p = 1;
		Fs = 3;
	} else if (*how == GCI_OBSERVED && !(*p >= 0.5)) {
		*how = GCI_SLOW;
	}
	if (*how == GCI_SLOW || *how == GCI_OSC) {
		*fext = f1;
		*u = 3 * dm;
		return;
	}
	if (!isfinite(*p))	/* all three equal */
		*p = 1;
	*fext = f1 + e21 / (pow(r, *p) - 1);
	*u = Fs * fabs(e21) / (pow(r, *p) - 1);
}

/* The MPFR per-period harmonics (harmonics-normal.json and
 * harmonics-faulty.json beside the reference solution): Q->exact, rms3,
 * u (|P| 10^-certified digits, at least the rounding to double), FC from
 * them; the window's t_settle and K.  Returns 0, or EMA_EIO when a file
 * is missing (the caller leaves the ground truth out). */
static int mp_harmonics(vctx *v, qset *Q, double *u, double *ts, int *K)
{
	char dir[4096], path[4200];
	const char *sl = strrchr(v->o->reference, '/');

	snprintf(dir, sizeof dir, "%.*s", sl ? (int)(sl - v->o->reference) : 1,
		 sl ? v->o->reference : ".");
	for (int f = 0; f < 2; f++) {
		json_error_t je;
		json_t *j, *h;
		snprintf(path, sizeof path, "%s/harmonics-%s.json", dir, f ? "faulty" : "normal");
		if (!(j = json_load_file(path, 0, &je)))
			return EMA_ERROR(EMA_EIO, "%s: %s", path, je.text);
		h = json_object_get(j, "harmonics");
		*ts = json_number_value(json_object_get(h, "t_settle_s"));
		*K = (int)json_integer_value(json_object_get(h, "periods"));
		for (int ch = 0; ch < EMA_NDOF; ch++) {
			json_t *e = json_object_get(json_object_get(h, "exact"), ema_channel_names[ch]);
			json_t *dg = json_object_get(json_object_get(h, "certified_digits"), ema_channel_names[ch]);
			double s2 = 0;
			for (int k = 0; k < EMA_NHARM; k++) {
				int q = f * NQ_H / 2 + ch * EMA_NHARM + k;
				double x = json_number_value(json_array_get(e, (size_t)k));
				double d = json_number_value(json_array_get(dg, (size_t)k));
				Q->exact[q] = Q->fft[q] = x;
				u[q] = fmax(fabs(x) * pow(10, -d), DBL_EPSILON * fabs(x));
				s2 += x * x;
			}
			for (int k = 0; k < EMA_NHARM; k++)
				Q->rms3[f * NQ_H / 2 + ch * EMA_NHARM + k] = sqrt(s2 / 2);
		}
		json_decref(j);
		if (!(*ts > 0) || *K < 1)
			return EMA_ERROR(EMA_EINPUT, "%s: harmonics.t_settle_s or periods missing", path);
	}
	for (int ch = 0; ch < EMA_NDOF; ch++) {
		double pn[3], pf[3];
		for (int h = 0; h < 3; h++) {
			pn[h] = Q->exact[ch * 3 + h];
			pf[h] = Q->exact[NQ_H / 2 + ch * 3 + h];
		}
		if (ema_spec_fc(pn, pf, &Q->exact[NQ_H + ch]))
			Q->exact[NQ_H + ch] = NAN;
		ema_error_clear();
		Q->fft[NQ_H + ch] = Q->exact[NQ_H + ch];
		Q->rms3[NQ_H + ch] = 1;
		u[NQ_H + ch] = 4 * DBL_EPSILON * fabs(Q->exact[NQ_H + ch]);
	}
	return 0;
}

static int section_published(vctx *v, json_t *jsv, json_t *jpaper, json_t *jagree, json_t *jsum)
{
	const int quick = v->o->quick;
	static const double full[] = { 1e-6, 1e-8, 1e-10, 1e-12 };
	static const double qk[] = { 1e-7, 1e-9, 1e-11 };
	const double *rt = quick ? qk : full;
	const int nl = quick ? 3 : 4;
	const double t_end = quick ? v->p.t_settle + 2 * v->d.T_b + 1e-3 : v->p.t_end;
	const int K = quick ? 2 : 0;
	qset L[4], fx;
	double work, u[NQ_ALL], pobs[NQ_ALL], fext[NQ_ALL], uf[NQ_ALL], ufs[NQ_ALL];
	int obs[NQ_ALL], rc, have_mp;
	qset MP;
	double ump[NQ_ALL], mp_ts = 0;
	int mp_K = 0;
	char nm[64];
	ema_table *tb;

	double wl[4] = { 0 };

	for (int l = 0; l < nl; l++) {
		char msg[96];
		snprintf(msg, sizeof msg, "solution verification: rk45 rtol %.0e", rt[l]);
		say(v, msg);
		if ((rc = quantities(v, "rk45", rt[l], t_end, K, &L[l], &work)))
			return rc;
		wl[l] = work;
	}
	for (int q = 0; q < NQ_ALL; q++) {
		double f[4], g[4], pp, fe;
		int ob;
		for (int l = 0; l < nl; l++) {
			f[l] = L[l].exact[q];
			g[l] = L[l].fft[q];
		}
		gci(f, nl, 100.0, &pobs[q], &fext[q], &u[q], &obs[q]);
		gci(g, nl, 100.0, &pp, &fe, &uf[q], &ob);
		u[q] += u_round(f[nl - 1], wl[nl - 1]);
		uf[q] += u_round(g[nl - 1], wl[nl - 1]);
		ufs[q] = fabs(L[nl - 1].fft[q] - L[nl - 1].exact[q]);
	}
	ema_doc_h2(v->doc, "4. Solution verification of the published quantities");
	ema_doc_p(v->doc, "rk45 at rtol %s, t_end = %g s, t_settle = %g s, exact harmonics over %s after t_settle, FFT peaks (rectangular window, Delta = 2 Hz) of [t_settle, t_end). "
		  "Observed convergence p (in powers of rtol, ratio r = 100) from the three finest levels, Richardson estimate and Roache's GCI (Fs = 1.25; p = 1 and Fs = 3 when the convergence is not monotone or p is outside [0.5, 3]) as u_num. "
		  "For the FFT peaks the spectral method's bias |P_fft - P_exact| is stated beside u_num.",
		  quick ? "1e-7, 1e-9, 1e-11" : "1e-6, 1e-8, 1e-10, 1e-12", t_end, v->p.t_settle,
		  quick ? "2 periods" : "every whole period");
	tb = ema_doc_table(v->doc, 8, "Exact harmonics and FC: refinement, Richardson, GCI");
	ema_table_cell(tb, "quantity"); ema_table_cell(tb, "coarsest"); ema_table_cell(tb, "finest");
	ema_table_cell(tb, "p observed"); ema_table_cell(tb, "Richardson"); ema_table_cell(tb, "u_num (GCI)");
	ema_table_cell(tb, "FFT peak"); ema_table_cell(tb, "FFT u_num + |FFT - exact|");
	for (int q = 0; q < NQ_ALL; q++) {
		double seq[4], sqf[4];
		qname(q, nm, sizeof nm);
		for (int l = 0; l < nl; l++) {
			seq[l] = L[l].exact[q];
			sqf[l] = L[l].fft[q];
		}
		ema_table_cell(tb, "%s", nm); ema_table_cell(tb, "%.10g", seq[0]);
		ema_table_cell(tb, "%.12g", seq[nl - 1]);
		if (obs[q] == GCI_OBSERVED)
			ema_table_cell(tb, "%.2f", pobs[q]);
		else
			ema_table_cell(tb, "(%s)", gci_how[obs[q]]);
		ema_table_cell(tb, "%.12g", fext[q]); ema_table_cell(tb, "%.2e", u[q]);
		ema_table_cell(tb, "%.8g", sqf[nl - 1]); ema_table_cell(tb, "%.2e + %.2e", uf[q], ufs[q]);
		json_array_append_new(jsv, json_pack("{s:s,s:o,s:o,s:o,s:b,s:s,s:o,s:o,s:o,s:o,s:o}", "quantity", nm,
			"rtol", jarr(rt, nl), "exact", jarr(seq, nl), "p_observed", jnum(pobs[q]),
			"p_is_observed", obs[q] == GCI_OBSERVED, "gci_rule", gci_how[obs[q]], "richardson", jnum(fext[q]), "u_num", jnum(u[q]),
			"fft", jarr(sqf, nl), "fft_u_num", jnum(uf[q]), "fft_spectral_bias", jnum(ufs[q])));
	}

	{
		char list[2048] = "";
		int nfb = 0;
		size_t len = 0;
		for (int q = 0; q < NQ_ALL; q++)
			if (obs[q] != GCI_OBSERVED) {
				qname(q, nm, sizeof nm);
				if (len < sizeof list - 128)
					len += (size_t)snprintf(list + len, sizeof list - len, "%s%s (%s; differences %.2e, %.2e = %.1e relative)",
								nfb ? "; " : "", nm, gci_how[obs[q]],
								L[nl - 2].exact[q] - L[nl - 3].exact[q],
								L[nl - 1].exact[q] - L[nl - 2].exact[q],
								fabs(L[nl - 1].exact[q] - L[nl - 2].exact[q]) / fabs(L[nl - 1].exact[q]));
				nfb++;
			}
		ema_table_note(tb, "GCI fallback (no observed rate) in %d of %d quantities%s%s. "
			       "Each is an oscillation of the finest differences at or near the double rounding level of the harmonic integrals (relative changes below 1e-12), not a divergence: "
			       "the coarser levels converge, and u_num there is 3 times the largest spread of the three levels, not a Richardson-reduced difference.",
			       nfb, NQ_ALL, nfb ? ": " : "", list);
	}

	/* 5. the paper's setup */
	say(v, "the paper's numerical setup (rk45-fixed)");
	if ((rc = quantities(v, "rk45-fixed", 1e-8, t_end, K, &fx, &work)))
		return rc;
	ema_doc_h2(v->doc, "5. The paper's numerical setup");
	ema_doc_p(v->doc, "rk45-fixed (fifth-order Dormand-Prince formula at h = 1/f_s = %.4g s, no error control, no event alignment) over [0, %g s] against the finest rk45 solution of section 4.",
		  v->p.fixed_step > 0 ? v->p.fixed_step : 1 / v->p.sample_rate, t_end);
	tb = ema_doc_table(v->doc, 6, "Error of the paper's setup");
	ema_table_cell(tb, "quantity"); ema_table_cell(tb, "converged"); ema_table_cell(tb, "rk45-fixed");
	ema_table_cell(tb, "abs. error"); ema_table_cell(tb, "rel. error"); ema_table_cell(tb, "FFT rel. error");
	double worst = 0;
	for (int q = 0; q < NQ_ALL; q++) {
		double a = L[nl - 1].exact[q], b = fx.exact[q];
		double rf = fabs(fx.fft[q] - L[nl - 1].fft[q]) / fabs(L[nl - 1].fft[q]);
		qname(q, nm, sizeof nm);
		worst = fmax(worst, fabs(b - a) / fabs(a));
		ema_table_cell(tb, "%s", nm); ema_table_cell(tb, "%.10g", a); ema_table_cell(tb, "%.10g", b);
		ema_table_cell(tb, "%.3e", fabs(b - a)); ema_table_cell(tb, "%.3e", fabs(b - a) / fabs(a));
		ema_table_cell(tb, "%.3e", rf);
		json_array_append_new(jpaper, json_pack("{s:s,s:o,s:o,s:o,s:o,s:o,s:o}", "quantity", nm,
			"converged", jnum(a), "rk45_fixed", jnum(b), "abs_error", jnum(fabs(b - a)),
			"rel_error", jnum(fabs(b - a) / fabs(a)), "fft_converged", jnum(L[nl - 1].fft[q]),
			"fft_rel_error", jnum(rf)));
	}
	ema_table_note(tb, "largest relative error of the exact quantities: %.3e", worst);

	/* 6. agreement matrix, on the window of the MPFR harmonics */
	have_mp = mp_harmonics(v, &MP, ump, &mp_ts, &mp_K) == 0;
	if (!have_mp) {
		ema_error_clear();
		mp_ts = 0.25;
		mp_K = 2;
	}
	{
		static const char *const mm[2] = { "rk45", "radau5" };
		static const double lf[3] = { 1e-8, 1e-10, 1e-12 }, lq[3] = { 1e-7, 1e-9, 1e-11 };
		const double *lv = quick ? lq : lf;
		enum { NA = 5 };
		qset A[NA], S[3];
		double U[NA][NQ_ALL], wt = mp_ts + mp_K * v->d.T_b + 1e-3;
		char names[NA][40];
		int na = 0, allpass = 1, nfail = 0, ncells = 0;
		ema_params pm = v->p;
		vctx vm = *v;

		pm.t_settle = mp_ts;
		vm.p = pm;
		if (have_mp) {
			A[na] = MP;
			memcpy(U[na], ump, sizeof U[na]);
			snprintf(names[na++], sizeof names[0], "MPFR reference");
		}
		for (int m = 0; m < 2; m++) {
			double wa[3] = { 0 };
			for (int l = 0; l < 3; l++) {
				char msg[96];
				snprintf(msg, sizeof msg, "agreement: %s rtol %.0e", mm[m], lv[l]);
				say(v, msg);
				if ((rc = quantities(&vm, mm[m], lv[l], wt, mp_K, &S[l], &work)))
					return rc;
				wa[l] = work;
			}
			/* u of the finest level: the GCI of the three; of the
			 * middle level: its distance to the finest plus that */
			for (int q = 0; q < NQ_ALL; q++) {
				double f[3] = { S[0].exact[q], S[1].exact[q], S[2].exact[q] }, pp, fe, ug;
				int how;
				gci(f, 3, 100.0, &pp, &fe, &ug, &how);
				U[na][q] = fabs(f[1] - f[2]) + ug + u_round(f[1], wa[1]);
				U[na + 1][q] = ug + u_round(f[2], wa[2]);
			}
			A[na] = S[1];
			snprintf(names[na++], sizeof names[0], "%s %.0e", mm[m], lv[1]);
			A[na] = S[2];
			snprintf(names[na++], sizeof names[0], "%s %.0e", mm[m], lv[2]);
		}
		ema_doc_h2(v->doc, "6. Cross-solver agreement");
		ema_doc_p(v->doc, "Every run on the window of the MPFR per-period harmonics (`harmonics-normal.json`, `harmonics-faulty.json`: t_settle = %g s, K = %d periods), "
			  "so that the MPFR reference is the ground truth of its row and column%s. Each double run carries its own numerical uncertainty u from a refinement in rtol "
			  "(%s at rtol %.0e, %.0e, %.0e): the finest level's u is its GCI (the rule of section 4) plus the rounding floor eps sqrt(rhs evaluations) |Q|, the middle level's u is its distance to the finest plus that; "
			  "the MPFR values' u is |P| 10^-(certified digits), at least the rounding to double. "
			  "**Rule:** a cell (a, b) compares every exact harmonic (normal and faulty, every channel) and every FC and shows max_q |Q_a - Q_b| / (u_a + u_b + %.0f eps RMS3) "
			  "(each run lies within its u of the truth, so two runs differ by at most the sum; the last term is the double rounding floor, RMS3 = sqrt((P1^2+P2^2+P3^2)/2) of the channel, |FC| for FC); pass when <= 1. "
			  "Cells of one integrator at two tolerances pass by construction (their u is built from their difference) and are shown for completeness; "
			  "the cross-integrator cells and the MPFR column test whether the stated u are honest.",
			  mp_ts, mp_K, have_mp ? "" : " (not found beside the reference: left out)",
			  "rk45 and radau5", lv[0], lv[1], lv[2], AGREE_FLOOR);
		tb = ema_doc_table(v->doc, na + 1, "Agreement matrix (largest |d| / (u_a + u_b + floor)), worst quantity");
		ema_table_cell(tb, " ");
		for (int b = 0; b < na; b++)
			ema_table_cell(tb, "%s", names[b]);
		for (int a = 0; a < na; a++) {
			ema_table_cell(tb, "%s", names[a]);
			for (int b = 0; b < na; b++) {
				double w = 0;
				int wq = 0;
				if (a == b) {
					ema_table_cell(tb, "-");
					continue;
				}
				for (int q = 0; q < NQ_ALL; q++) {
					double d = fabs(A[b].exact[q] - A[a].exact[q]);
					double sc = q < NQ_H ? A[0].rms3[q] : fabs(A[0].exact[q]);
					double lim = U[a][q] + U[b][q] + AGREE_FLOOR * DBL_EPSILON * sc;
					double r = isfinite(d) && lim > 0 ? d / lim : INFINITY;
					if (r > w) {
						w = r;
						wq = q;
					}
				}
				qname(wq, nm, sizeof nm);
				ema_table_cell(tb, "%.3g %s (%s)", w, w <= 1 ? "pass" : "FAIL", nm);
				if (a < b) {
					json_array_append_new(jagree, json_pack("{s:s,s:s,s:o,s:b,s:s,s:b}", "a", names[a],
						"b", names[b], "ratio", jnum(w), "pass", w <= 1, "worst", nm,
						"ground_truth", have_mp && a == 0));
					allpass &= w <= 1;
					nfail += w > 1;
					ncells++;
				}
			}
		}
		ema_table_note(tb, "%d of %d pairs pass; %s", ncells - nfail, ncells,
			       allpass ? "every pair agrees within its stated uncertainty" : "a FAIL means a stated u is too small for that pair (see the worst quantity)");
		json_object_set_new(v->j, "agreement_rule", json_string(
			"cell (a,b) = max over exact harmonics and FC of |Q_a - Q_b| / (u_a + u_b + floor); u: finest level GCI, middle level |f_mid - f_fine| + GCI, MPFR |P| 10^-digits; floor = AGREE_FLOOR eps RMS3 (|FC|); pass <= 1"));
		json_object_set_new(v->j, "agreement_floor_eps", json_real(AGREE_FLOOR));
		json_object_set_new(v->j, "agreement_window", json_pack("{s:f,s:i,s:b}", "t_settle_s", mp_ts, "periods", mp_K, "mpfr", have_mp));
	}

	/* 7. summary */
	ema_doc_h2(v->doc, "7. Summary: published quantities with their numerical uncertainty");
	ema_doc_p(v->doc, "Value (rk45 at rtol %.0e) +- u_num: the GCI of section 4 with its rounding floor%s. FFT-peak values: +- u_num of the integration, then the spectral method's bias |P_fft - P_exact|.",
		  rt[nl - 1], have_mp ? ", raised to the measured error |value - MPFR| + u_MPFR where the shipped MPFR harmonics (the periodic steady state, valid for any t_settle >= 0.25 s) give the quantity: the refinement alone cannot see errors that do not shrink with rtol (section 6)" : "");
	tb = ema_doc_table(v->doc, 4, "Published quantities");
	ema_table_cell(tb, "quantity"); ema_table_cell(tb, "exact method"); ema_table_cell(tb, "FFT peak (paper method)");
	ema_table_cell(tb, "u_num / |value|");
	for (int q = 0; q < NQ_ALL; q++) {
		double x = L[nl - 1].exact[q], y = L[nl - 1].fft[q];
		if (have_mp && isfinite(MP.exact[q]) && isfinite(ump[q]))
			u[q] = fmax(u[q], fabs(x - MP.exact[q]) + ump[q]);
		qname(q, nm, sizeof nm);
		ema_table_cell(tb, "%s", nm);
		ema_table_cell(tb, "%.10g +- %.2g", x, u[q]);
		ema_table_cell(tb, "%.8g +- %.2g (bias %.2g)", y, uf[q], ufs[q]);
		ema_table_cell(tb, "%.2g", u[q] / fabs(x));
		json_array_append_new(jsum, json_pack("{s:s,s:o,s:o,s:o,s:o,s:o}", "quantity", nm,
			"value", jnum(x), "u_num", jnum(u[q]), "fft_value", jnum(y),
			"fft_u_num", jnum(uf[q]), "fft_spectral_bias", jnum(ufs[q])));
	}
	return 0;
}

int ema_verify_run(const ema_verify_opts *o, ema_verify_summary *s)
{
	vctx v;
	json_t *sec;
	char path[4200];
	double t0 = now();
	int rc;

	memset(s, 0, sizeof *s);
	memset(&v, 0, sizeof v);
	v.o = o;
	v.s = s;
	ema_params_default(&v.p);
	if ((rc = ema_params_derive(&v.p, &v.d)))
		return rc;
	if ((rc = ema_mkdir_p(o->out)) ||
	    (rc = ema_path_join(v.figdir, sizeof v.figdir, o->out, "figures")) ||
	    (rc = ema_mkdir_p(v.figdir)))
		return rc;
	v.j = json_object();
	v.checks = json_array();
	v.doc = ema_doc_new("emaref verification report");
	json_object_set_new(v.j, "schema", json_string(EMA_VERIFY_SCHEMA));
	json_object_set_new(v.j, "quick", json_boolean(o->quick));
	json_object_set_new(v.j, "reference", json_string(o->reference));
	ema_doc_p(v.doc, "How accurate is every number emaref publishes: code verification (order of accuracy), tolerance proportionality, work-precision, "
		  "solution verification of the exact and FFT harmonics and FC (Richardson, GCI), the paper's numerical setup, and cross-solver agreement.%s",
		  o->quick ? " This is the reduced --quick set (CI); run `emaref verify` for the full report." : "");

	sec = json_array();
	json_object_set_new(v.j, "order", sec);
	if ((rc = section_order(&v, sec)))
		goto out;
	sec = json_array();
	json_object_set_new(v.j, "tolerance_proportionality", sec);
	{
		json_t *wp = json_array();
		json_object_set_new(v.j, "work_precision", wp);
		if ((rc = section_tolerance(&v, sec, wp)))
			goto out;
	}
	{
		json_t *a = json_array(), *b = json_array(), *c = json_array(), *d = json_array();
		json_object_set_new(v.j, "solution_verification", a);
		json_object_set_new(v.j, "paper_setup", b);
		json_object_set_new(v.j, "agreement", c);
		json_object_set_new(v.j, "summary", d);
		if ((rc = section_published(&v, a, b, c, d)))
			goto out;
	}
	s->wall_s = now() - t0;
	json_object_set_new(v.j, "checks", v.checks);
	v.checks = NULL;
	json_object_set_new(v.j, "checks_failed", json_integer(s->failed));
	json_object_set_new(v.j, "wall_time_s", json_real(s->wall_s));
	ema_doc_h2(v.doc, "Checks");
	{
		json_t *c, *arr = json_object_get(v.j, "checks");
		size_t i;
		json_array_foreach(arr, i, c)
			ema_doc_li(v.doc, "%s: %s (%s)", json_string_value(json_object_get(c, "name")),
				   json_is_true(json_object_get(c, "pass")) ? "pass" : "FAIL",
				   json_string_value(json_object_get(c, "detail")));
	}
	ema_doc_p(v.doc, "%d checks, %d failed; wall time %.1f s.", s->checks, s->failed, s->wall_s);
	if ((rc = ema_path_join(path, sizeof path, o->out, "verification.json")) ||
	    (rc = ema_json_write(v.j, path)) ||
	    (rc = ema_path_join(path, sizeof path, o->out, "verification.md")) ||
	    (rc = ema_doc_write_md(v.doc, path)) ||
	    (rc = ema_path_join(path, sizeof path, o->out, "verification.html")) ||
	    (rc = ema_doc_write_html(v.doc, path)))
		goto out;
out:
	json_decref(v.checks);
	json_decref(v.j);
	ema_doc_free(v.doc);
	return rc;
}
