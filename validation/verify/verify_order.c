/* verify_order.c - section 1 of the verification report: code
 * verification, the fixed-step order of accuracy of rk45, radau5 and the
 * MPFR extrapolation integrator on a toy problem with an exact solution
 * and on an event-free window of the paper case; the paper's rk45-fixed
 * across events (verify_internal.h). */
#include "verify_internal.h"

#include "ema_error.h"
#include "ema_mp_gbs.h"
#include "ema_mp_model.h"
#include "ema_ode.h"
#include "ema_plot.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* dop853's first step count on the event-free window (h = W / N0):
 * W / 32 (5e-4 s) is unstable; from W / 64 the differences fall 2^7.7 ..
 * 2^8.1 per halving and reach EFLOOR after two */
#define DP_WINDOW_N0 64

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
	ema_stats st;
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
	r->slope = ema_vf_slope(r->h, r->e, r->n);
}

/* The order figure: each integrator's error against h (log-log) and, dashed
 * in the same colour, a reference line of its formal order p through its
 * finest point above EFLOOR (the end the asymptotic regime is nearest),
 * spanning its h range and labelled "slope p" just above its coarse end
 * (the key outside, clear of lines and labels), so the observed slope
 * reads against the formal one.  gnuplot's svg terminal colours line types
 * 1..8 in this order. */
static void plot_order(vctx *v, const char *name, const char *title, const char *xl,
		       const char *yl, int nser, const char *const *labels,
		       double (*X)[MAXLEV], double (*E)[MAXLEV], const int *n,
		       const order_row *rows)
{
	static const char *const colour[8] = { "#9400d3", "#009e73", "#56b4e9", "#e69f00",
						"#f0e442", "#0072b2", "#e51e10", "#000000" };
	ema_plot *f;
	int rc;

	if (ema_plot_create(&f, title, xl, yl, 0, 0))
		return;
	int lt[16], k = 0;	/* the line type (plot order) of each drawn series */
	rc = ema_plot_set_log(f, 0, 1, 1);
	for (int i = 0; i < nser && i < 16 && !rc; i++)
		if (n[i] > 0) {	/* a skipped integrator has no points */
			lt[i] = ++k;
			rc = ema_plot_add_series(f, 0, labels[i], X[i], E[i], (size_t)n[i],
						 EMA_PLOT_LINESPOINTS);
		}
	for (int i = 0; i < nser && i < 16 && !rc; i++) {
		int last = -1;
		for (int j = 0; j < n[i]; j++)
			if (X[i][j] > 0 && E[i][j] > EFLOOR)
				last = j;
		if (last < 1)
			continue;	/* fewer than two points: no slope to read */
		double p = rows[i].formal, h0 = X[i][0], h1 = X[i][last];
		double hx[2] = { h0, h1 }, ey[2] = { E[i][last] * pow(h0 / h1, p), E[i][last] };
		char cmd[256];
		k++;
		snprintf(cmd, sizeof cmd, "set linetype %d lc rgb '%s' dashtype 2 lw 1 "
			 "pointtype -1", k, colour[(lt[i] - 1) % 8]);
		rc = ema_plot_add_command(f, 0, cmd);
		if (!rc)
			rc = ema_plot_add_series(f, 0, NULL, hx, ey, 2, EMA_PLOT_LINES);
		snprintf(cmd, sizeof cmd, "set label 'slope %d' at first %.17g, first %.17g "
			 "right offset character 0, 0.8 textcolor rgb '%s' front",
			 rows[i].formal, h0, ey[0], colour[(lt[i] - 1) % 8]);
		if (!rc)
			rc = ema_plot_add_command(f, 0, cmd);
	}
	if (!rc)
		rc = ema_plot_add_command(f, 0, "set key outside right top");
	if (!rc)
		rc = ema_plot_write(f, v->figdir, name);
	if (rc)
		ema_error_clear();	/* figure missing: the .dat/.gp remain */
	ema_plot_free(f);
}

int ema_vf_section_order(vctx *v, json_t *out)
{
	const int quick = v->o->quick;
	order_row rows[10];
	int nr = 0, rc = 0;
	ema_system toy = { .dim = 3, .rhs = toy_rhs };
	double y0t[3] = { 0, 1, 1 }, ex[3], atol3[3] = { 1e-14, 1e-14, 1e-14 };
	double Y[MAXLEV][EMA_NSTATE];
	const double T = 10.0;
	const ema_stepper_type *rk = ema_stepper_lookup("rk45"), *ra = ema_stepper_lookup("radau5");
	/* the integrators of the order rows: rk45, radau5, MPFR GBS, dop853 */
	const ema_stepper_type *dp = ema_stepper_lookup("dop853");
	static const char *const oname[4] = { "rk45", "radau5", "mpfr-gbs k=3", "dop853" };
	ema_model *m = NULL;
	ema_mp_model *mm = NULL;
	double y0[EMA_NSTATE], scale[EMA_NSTATE], atol[EMA_NSTATE], t0, t1;
	ema_params p = v->p;
	const int lev = 6;	/* 5 halvings */

	ema_vf_say(v, "order of accuracy: toy problem");
	toy_exact(T, ex);
	/* toy, rk45: h = 0.2 .. 0.00625 */
	memset(rows, 0, sizeof rows);
	for (int s = 0; s < 4; s++) {
		order_row *r = &rows[nr++];
		/* dop853: h = 1 .. 1/32; only h = 1, 1/2, 1/4 (errors 1.7e-6 ..
		 * 2e-11) stand above EFLOOR: 2^8 per halving reaches rounding
		 * within three; at h = 2 it is not yet asymptotic (slope 8.7) */
		unsigned long N0 = s == 0 ? 25 : s == 1 ? 50 : 10;
		snprintf(r->problem, sizeof r->problem, "toy (exact solution)");
		snprintf(r->method, sizeof r->method, "%s", oname[s]);
		r->formal = s == 2 ? 2 * MP_COLUMN : s == 3 ? 8 : 5;
		r->asserted = 1;
		for (int k = 0; k < lev; k++) {
			unsigned long N = N0 << k;
			if (s != 2)
				rc = fixed_double(s == 0 ? rk : s == 1 ? ra : dp, &toy, y0t, 0, T, N, Y[k], atol3, 1e-13);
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
	ema_vf_say(v, "order of accuracy: event-free window of the paper case");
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
		for (int s = 0; s < 4; s++) {
			order_row *r = &rows[nr++];
			/* rk45 is stability-limited near h = 4e-5 s */
			unsigned long N0 = s == 0 ? 512 : s == 1 ? 256 : s == 2 ? 128 : DP_WINDOW_N0;
			snprintf(r->problem, sizeof r->problem, "paper case, event-free window");
			snprintf(r->method, sizeof r->method, "%s", oname[s]);
			r->formal = s == 2 ? 2 * MP_COLUMN : s == 3 ? 8 : 5;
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
				if (s != 2)
					rc = fixed_double(s == 0 ? rk : s == 1 ? ra : dp, sys, y0, t0, t1, N, Y[k], atol, 1e-13);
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
		const char *labels[10];
		double X[10][MAXLEV], E[10][MAXLEV];
		int n[10];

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
		ema_table_end_row(tb);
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
			ema_table_end_row(tb);
			if (r->note[0])
				ema_table_note(tb, "%s, %s: %s", r->problem, r->method, r->note);
			snprintf(nm, sizeof nm, "order %s / %s", r->method, r->problem);
			if (r->asserted)
				ema_vf_check(v, nm, pass, "observed %.3f, formal %d (tolerance %.1f)", r->slope, r->formal, ORDER_TOL);
			o = json_pack("{s:s,s:s,s:i,s:o,s:o,s:o,s:b,s:s}", "problem", r->problem,
				      "integrator", r->method, "formal_order", r->formal,
				      "observed_order", ema_vf_jnum(r->slope), "h", ema_vf_jarr(r->h, r->n),
				      "error", ema_vf_jarr(r->e, r->n), "asserted", r->asserted, "note", r->note);
			json_array_append_new(out, o);
			labels[i] = r->method;
			memcpy(X[i], r->h, sizeof X[i]);
			memcpy(E[i], r->e, sizeof E[i]);
			n[i] = r->n;
		}
		plot_order(v, "order_toy", "Order of accuracy, toy problem (dashed: formal order)",
			   "h", "error", 4, labels, X, E, n, rows);
		const char *lab2[6];
		for (int i = 4; i < nr; i++) {
			static char buf[6][64];
			snprintf(buf[i - 4], sizeof buf[i - 4], "%s (%s)", rows[i].method,
				 i == nr - 1 ? "across events" : "event-free");
			lab2[i - 4] = buf[i - 4];
		}
		plot_order(v, "order_paper", "Order of accuracy, paper case (dashed: formal order)",
			   "h (s)", "scaled difference of successive solutions", nr - 4, lab2,
			   X + 4, E + 4, n + 4, rows + 4);
		ema_doc_figure(v->doc, "figures/order_toy.svg", "Error against step size, toy problem");
		ema_doc_figure(v->doc, "figures/order_paper.svg", "Error against step size, paper case");
	}
out:
	ema_model_free(m);
	ema_mp_model_free(mm);
	return rc;
}
