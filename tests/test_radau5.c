/* test_radau5.c - the Radau IIA stepper (solvers/ema_radau5.c).
 *
 * Layers: (1) the coefficients computed from sqrt(6) against the decimals
 * of the RADAU5 code and against their defining identities; (2) fixed-step
 * order of the solution and of the dense output on a smooth nonlinear toy
 * problem with an exact solution; the Newton failure; the type object's
 * quadrature nodes (the generic stepper contract is tests/test_steppers.c);
 * (3) the
 * stiff Van der Pol problem of the Test Set for IVP Solvers through
 * ema_drive against its published reference values, with the work
 * compared with rk45.
 */
#include "ema_test.h"
#include "ema_ode.h"
#include "ema_error.h"
#include "ema_radau5.h"

#include <float.h>
#include <string.h>

/* ---- toy problem: y1' = d y1 y2, y2' = -y3, y3' = y2, y(0) = (1, 1, 0),
 * exact y = (exp(d sin t), cos t, sin t), d = TOY_D ------------------
 *
 * d is small so that the simplified Newton iteration (Jacobian frozen at
 * the start of the step) converges to the tight tolerance of the order
 * test within nit = 7 iterations even at h = 0.5 from zero starting
 * values; with d = 1 it needs about 13 there. */
#define TOY_D 0.1

typedef struct counts {
	unsigned long rhs, jac;
} counts;

static int toy_rhs(void *p, double t, const double *y, double *f)
{
	(void)t;
	((counts *)p)->rhs++;
	f[0] = TOY_D * y[0] * y[1];
	f[1] = -y[2];
	f[2] = y[1];
	return 0;
}

static int toy_jac(void *p, double t, const double *y, double *J)
{
	(void)t;
	((counts *)p)->jac++;
	J[0] = TOY_D * y[1]; J[1] = TOY_D * y[0]; J[2] = 0;
	J[3] = 0;    J[4] = 0;    J[5] = -1;
	J[6] = 0;    J[7] = 1;    J[8] = 0;
	return 0;
}

static void toy_exact(double t, double *y)
{
	y[0] = exp(TOY_D * sin(t));
	y[1] = cos(t);
	y[2] = sin(t);
}

static double max_err(const double *y, const double *ye, size_t n)
{
	double m = 0;

	for (size_t i = 0; i < n; i++)
		m = fmax(m, fabs(y[i] - ye[i]));
	return m;
}

/* ---- layer 1: coefficients ------------------------------------------ */

START_TEST(coefficients)
{
	/* the decimals of the RADAU5 code (Hairer & Wanner, radau5.f) */
	static const double t_r5[3][3] = {
		{ 9.1232394870892942792e-02, -0.14125529502095420843,
		  -3.0029194105147424492e-02 },
		{ 0.24171793270710701896, 0.20412935229379993199,
		  0.38294211275726193779 },
		{ 0.96604818261509293619, 1.0, 0.0 } };
	static const double ti_r5[3][3] = {
		{ 4.3255798900631553510, 0.33919925181580986954,
		  0.54177053993587487119 },
		{ -4.1787185915519047273, -0.32768282076106238708,
		  0.47662355450055045196 },
		{ -0.50287263494578687595, 2.5719269498556054292,
		  -0.59603920482822492497 } };
	ema_radau_coef k;
	double ainv[3][3], lam[3][3], det;

	ema_radau_coefficients(&k);
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++) {
			ck_assert_abs(k.t[i][j], t_r5[i][j], 4 * DBL_EPSILON);
			ck_assert_abs(k.ti[i][j], ti_r5[i][j], 32 * DBL_EPSILON);
		}
	/* row sums of A are the nodes; c3 = 1; b = last row (stiffly
	 * accurate): sum b = 1, sum b c = 1/2, sum b c^4 = 1/5 (order 5) */
	for (int i = 0; i < 3; i++)
		ck_assert_abs(k.a[i][0] + k.a[i][1] + k.a[i][2], k.c[i],
			      4 * DBL_EPSILON);
	{
		double s0 = 0, s1 = 0, s4 = 0;
		for (int j = 0; j < 3; j++) {
			s0 += k.a[2][j];
			s1 += k.a[2][j] * k.c[j];
			s4 += k.a[2][j] * pow(k.c[j], 4);
		}
		ck_assert_abs(s0, 1.0, 4 * DBL_EPSILON);
		ck_assert_abs(s1, 0.5, 4 * DBL_EPSILON);
		ck_assert_abs(s4, 0.2, 4 * DBL_EPSILON);
	}
	/* A^-1 by the adjugate, then T^-1 A^-1 T = Lambda */
	det = 0;
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++) {
			int r0 = (j + 1) % 3, r1 = (j + 2) % 3;
			int c0 = (i + 1) % 3, c1 = (i + 2) % 3;
			ainv[i][j] = k.a[r0][c0] * k.a[r1][c1] -
				     k.a[r0][c1] * k.a[r1][c0];
		}
	for (int j = 0; j < 3; j++)
		det += k.a[0][j] * ainv[j][0];
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++)
			ainv[i][j] /= det;
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++) {
			double s = 0;
			for (int p = 0; p < 3; p++)
				for (int q = 0; q < 3; q++)
					s += k.ti[i][p] * ainv[p][q] * k.t[q][j];
			lam[i][j] = s;
		}
	ck_assert_abs(lam[0][0], k.gamma, 1e-13);
	ck_assert_abs(lam[1][1], k.alpha, 1e-13);
	ck_assert_abs(lam[2][2], k.alpha, 1e-13);
	ck_assert_abs(lam[1][2], -k.beta, 1e-13);
	ck_assert_abs(lam[2][1], k.beta, 1e-13);
	ck_assert_abs(lam[0][1], 0, 1e-13);
	ck_assert_abs(lam[0][2], 0, 1e-13);
	ck_assert_abs(lam[1][0], 0, 1e-13);
	ck_assert_abs(lam[2][0], 0, 1e-13);
	/* eigenvalues of A^-1, the roots of x^3 - 9 x^2 + 36 x - 60 (the
	 * characteristic polynomial of A^-1 for three-stage Radau IIA), to
	 * 20 digits */
	ck_assert_rel(k.gamma, 3.6378342527444957322, 4 * DBL_EPSILON);
	ck_assert_rel(k.alpha, 2.6810828736277521339, 4 * DBL_EPSILON);
	ck_assert_rel(k.beta, 3.0504301992474105694, 4 * DBL_EPSILON);
	/* trace and determinant of A^-1: gamma + 2 alpha = 9 (= tr A^-1),
	 * gamma (alpha^2 + beta^2) = 60 = 1/det A */
	ck_assert_rel(k.gamma + 2 * k.alpha, 9.0, 8 * DBL_EPSILON);
	ck_assert_rel(k.gamma * (k.alpha * k.alpha + k.beta * k.beta), 60.0,
		      8 * DBL_EPSILON);
	ck_assert_rel(2 * k.alpha * k.gamma + k.alpha * k.alpha + k.beta * k.beta,
		      36.0, 8 * DBL_EPSILON);
	/* the tolerance map: the identity (RADAU5's 0.1 rtol^(2/3) dropped,
	 * issue 10, ema_radau5.h) */
	ck_assert(ema_radau_internal_rtol(1e-6) == 1e-6);
	ck_assert(ema_radau_internal_rtol(1e-9) == 1e-9);
	ck_assert(ema_radau_internal_atol(1e-8, 1e-6) == 1e-8);
}
END_TEST

/* ---- layer 2: fixed-step order -------------------------------------- */

#define TOY_T1 2.0
#define NRUN 6		/* N = 4, 8, ..., 128 steps: 5 halvings */

/* Integrate the toy problem with N fixed steps, calling step/accept
 * directly (err ignored).  *eend: max-norm error at T1; *enl: error of
 * the nonlinear component y1 at T1; *edense: largest error of the dense
 * output at three interior points of every step. */
static void toy_fixed(int N, int use_jac, double *eend, double *enl,
		      double *edense, ema_stats *st)
{
	const ema_stepper_type *T = &ema_radau5_type;
	counts c = { 0, 0 };
	ema_system sys = { .dim = 3, .params = &c, .rhs = toy_rhs, .jac = use_jac ? toy_jac : NULL };
	double atol[3] = { 1e-13, 1e-13, 1e-13 };
	ema_tol tol = { 1e-13, atol };
	double y[3] = { 1, 1, 0 }, y1[3], ye[3], yd[3], err;
	const double h = TOY_T1 / N;
	void *s;

	memset(st, 0, sizeof *st);
	ck_assert_int_eq(T->alloc(&s, 3), 0);
	T->reset(s);
	*edense = 0;
	for (int k = 0; k < N; k++) {
		double t = k * h;
		int rc = T->step(s, &sys, &tol, t, h, y, y1, &err, st);

		ck_assert_msg(rc == 0, "step %d of %d failed: %s", k, N,
			      ema_error_message());
		ck_assert_int_eq(ema_step_accept(T, s, &sys, st), 0);
		for (int q = 1; q <= 3; q++) {
			double tq = t + 0.25 * q * h;
			T->dense(s, tq, yd);
			toy_exact(tq, ye);
			*edense = fmax(*edense, max_err(yd, ye, 3));
		}
		memcpy(y, y1, sizeof y);
	}
	toy_exact(TOY_T1, ye);
	*eend = max_err(y, ye, 3);
	*enl = fabs(y[0] - ye[0]);
	if (use_jac) {
		/* the analytic Jacobian was used, never differences */
		ck_assert_uint_eq(c.jac, st->jac_evals);
		ck_assert_uint_gt(c.jac, 0);
	}
	ck_assert_uint_eq(c.rhs, st->rhs_evals);
	T->free(s);
}

START_TEST(fixed_order)
{
	double hs[NRUN], e[NRUN], enl[NRUN], ed[NRUN], p, pnl, pd;
	ema_stats st;

	for (int i = 0; i < NRUN; i++) {
		int N = 4 << i;
		hs[i] = TOY_T1 / N;
		toy_fixed(N, 1, &e[i], &enl[i], &ed[i], &st);
		fprintf(stderr, "radau5 fixed N=%4d  err(T)=%.3e  y1 %.3e  dense=%.3e  "
			"newton=%lu lu=%lu jac=%lu\n", N, e[i], enl[i], ed[i],
			st.newton_iters, st.lu_decomps, st.jac_evals);
	}
	p = ema_test_order(hs, e, NRUN);
	/* the nonlinear component reaches the Newton stopping floor
	 * (fnewt of the internal tolerance, about 1e-14 per step) at
	 * N = 128: its slope is taken over N = 4..64, 4 halvings */
	pnl = ema_test_order(hs, enl, NRUN - 1);
	pd = ema_test_order(hs, ed, NRUN);
	fprintf(stderr, "radau5 observed order %.3f (y1 alone %.3f), dense output %.3f\n",
		p, pnl, pd);
	ck_assert_msg(fabs(p - 5.0) <= 0.3, "observed order %.17g, want 5 +- 0.3", p);
	ck_assert_msg(fabs(pnl - 5.0) <= 0.3, "observed order of y1 %.17g, want 5 +- 0.3", pnl);
	/* the collocation polynomial of a method of stage order 3 is
	 * accurate to O(h^4) inside the step */
	ck_assert_msg(fabs(pd - 4.0) <= 0.3, "dense output order %.17g, want 4 +- 0.3", pd);
}
END_TEST

START_TEST(fixed_fd_jacobian)
{
	/* the finite-difference Jacobian gives the same accuracy; its
	 * right-hand sides are counted (n per Jacobian) */
	double e1, n1, ed1, e2, n2, ed2;
	ema_stats s1, s2;

	toy_fixed(32, 1, &e1, &n1, &ed1, &s1);
	toy_fixed(32, 0, &e2, &n2, &ed2, &s2);
	ck_assert_rel(e2, e1, 1e-2);
	ck_assert_uint_eq(s1.jac_evals, s2.jac_evals);
	/* f(t, y0) per step, 3 per Newton iteration, n = 3 per Jacobian,
	 * and at most one second error estimate per step */
	ck_assert_uint_ge(s2.rhs_evals, 32 + 3 * s2.newton_iters + 3 * s2.jac_evals);
	ck_assert_uint_le(s2.rhs_evals, 64 + 3 * s2.newton_iters + 3 * s2.jac_evals);
}
END_TEST

/* ---- the failure contract ------------------------------------------- */

/* y' = y^2, y(0) = 1: blows up at t = 1; a step of h = 10 has no
 * Radau solution near y0 and Newton must fail. */
static int blowup_rhs(void *p, double t, const double *y, double *f)
{
	(void)p; (void)t;
	f[0] = y[0] * y[0];
	return 0;
}

/* RADAU5's own failure: the simplified Newton diverges at a large step
 * (EMA_ERETRY); the generic failure contract is tests/test_steppers.c */
START_TEST(newton_failure_retry)
{
	const ema_stepper_type *T = &ema_radau5_type;
	ema_system sys = { .dim = 1, .params = NULL, .rhs = blowup_rhs, .jac = NULL };
	double atol = 1e-8;
	ema_tol tol = { 1e-6, &atol };
	double y[1] = { 1.0 }, ycopy[1], y1[1] = { 12345.0 }, yd0[1], yd1[1];
	double err = 42, t = 0.0;
	ema_stats st = { 0 };
	void *s;
	int rc;

	ck_assert_int_eq(T->alloc(&s, 1), 0);
	T->reset(s);
	/* one good step first, so that there is dense output to protect */
	ck_assert_int_eq(T->step(s, &sys, &tol, t, 0.01, y, y1, &err, &st), 0);
	ck_assert_int_eq(ema_step_accept(T, s, &sys, &st), 0);
	y[0] = y1[0];
	t = 0.01;
	T->dense(s, 0.005, yd0);
	memcpy(ycopy, y, sizeof y);
	y1[0] = 12345.0;
	err = 42;
	rc = T->step(s, &sys, &tol, t, 10.0, y, y1, &err, &st);
	ck_assert_int_eq(rc, EMA_ERETRY);
	ck_assert_msg(memcmp(y, ycopy, sizeof y) == 0,
		      "y changed by a failed step: %.17g", y[0]);
	ck_assert_msg(t == 0.01, "t changed");
	/* the last accepted step's dense output is untouched too */
	T->dense(s, 0.005, yd1);
	ck_assert_msg(memcmp(yd0, yd1, sizeof yd0) == 0,
		      "dense output changed: %.17g vs %.17g", yd1[0], yd0[0]);
	/* propose() returns the smaller size suggested by the failure */
	{
		double hn = T->propose(s, 10.0, INFINITY, 0);
		ck_assert_msg(hn > 0 && hn < 10.0, "proposed %.17g after failure", hn);
	}
	/* a sensible step from the same point succeeds and is accurate:
	 * exact y = 1/(1 - t) */
	ck_assert_int_eq(T->step(s, &sys, &tol, t, 0.01, y, y1, &err, &st), 0);
	ck_assert_msg(memcmp(y, ycopy, sizeof y) == 0, "y changed by a step");
	ck_assert_rel(y1[0], 1.0 / (1.0 - 0.02), 1e-9);
	T->free(s);
	T->free(NULL);	/* destructor accepts NULL */
}
END_TEST

static int lin_jac(void *p, double t, const double *y, double *J)
{
	(void)t; (void)y;
	J[0] = *(const double *)p;
	return 0;
}

/* y' = lambda y with lambda = gamma: at h = 1 the real iteration matrix
 * gamma/h - lambda is exactly singular. */
static int lin_rhs(void *p, double t, const double *y, double *f)
{
	(void)t;
	f[0] = *(const double *)p * y[0];
	return 0;
}

/* the natural quadrature of the type object (ema_quad.h uses it) is the
 * Radau IIA one: nodes bit for bit those of the coefficients, weights the
 * last row of A (stiffly accurate) */
START_TEST(type_nodes)
{
	const ema_quad_nodes *q = ema_radau5_type.nodes;
	ema_radau_coef k;

	ema_radau_coefficients(&k);
	ck_assert_ptr_nonnull(q);
	ck_assert_int_eq(q->n, 3);
	for (int i = 0; i < 3; i++) {
		ck_assert_msg(q->c[i] == k.c[i], "c[%d] = %.17g, coefficients %.17g", i, q->c[i], k.c[i]);
		ck_assert_msg(q->b[i] == k.a[2][i], "b[%d] = %.17g, a[2][%d] = %.17g", i, q->b[i], i, k.a[2][i]);
	}
}
END_TEST

START_TEST(singular_matrix)
{
	const ema_stepper_type *T = &ema_radau5_type;
	ema_radau_coef k;
	double lambda, atol = 1e-8, y[1] = { 1.0 }, y1[1], err;
	ema_system sys = { .dim = 1, .params = &lambda, .rhs = lin_rhs, .jac = NULL };
	ema_tol tol = { 1e-6, &atol };
	ema_stats st = { 0 };
	void *s;

	ema_radau_coefficients(&k);
	lambda = k.gamma;
	ck_assert_int_eq(T->alloc(&s, 1), 0);
	T->reset(s);
	sys.jac = lin_jac;	/* exact: differences would miss lambda */
	ck_assert_int_eq(T->step(s, &sys, &tol, 0.0, 1.0, y, y1, &err, &st),
			 EMA_ERETRY);
	ck_assert(y[0] == 1.0);
	ck_assert_msg(strstr(ema_error_message(), "singular") != NULL, "%s",
		      ema_error_message());
	ck_assert_rel(T->propose(s, 1.0, INFINITY, 0), 0.5, 0);
	T->free(s);
}
END_TEST

/* ---- adaptive runs through the driver ------------------------------- */

static int drive_toy(double rtol, const double *tstops, size_t nst,
		     double *y, ema_stats *st)
{
	counts c = { 0, 0 };
	ema_system sys = { .dim = 3, .params = &c, .rhs = toy_rhs, .jac = toy_jac };
	double atol[3] = { rtol, rtol, rtol };
	ema_tol tol = { rtol, atol };
	ema_drive_opts o = { 0 };

	o.t0 = 0;
	o.t1 = TOY_T1;
	o.tstops = tstops;
	o.n_tstops = nst;
	y[0] = 1; y[1] = 1; y[2] = 0;
	return ema_drive(&ema_radau5_type, &sys, &tol, &o, y, st);
}

START_TEST(adaptive_toy)
{
	static const double stops[] = { 0.5, 1.0, 1.5 };
	double y[3], ye[3];
	ema_stats st;

	toy_exact(TOY_T1, ye);
	for (int k = 0; k < 3; k++) {
		double rtol = k == 0 ? 1e-6 : k == 1 ? 1e-9 : 1e-12;
		int rc = drive_toy(rtol, NULL, 0, y, &st);
		double e = max_err(y, ye, 3);

		ck_assert_msg(rc == 0, "%s", ema_error_message());
		fprintf(stderr, "radau5 toy rtol=%.0e: err %.3e, %lu steps, %lu rejected, "
			"%lu rhs, %lu jac, %lu lu, %lu newton\n", rtol, e, st.steps,
			st.rejected, st.rhs_evals, st.jac_evals, st.lu_decomps,
			st.newton_iters);
		/* global error within 10 x the requested tolerance */
		ck_assert_msg(e <= 10 * rtol * 3.0, "err %.17g at rtol %.3g", e, rtol);
	}
	/* with stops (reset() at each) the result is as accurate */
	ck_assert_int_eq(drive_toy(1e-9, stops, 3, y, &st), 0);
	ck_assert_uint_eq(st.events, 3);
	ck_assert_msg(max_err(y, ye, 3) <= 3e-8, "err %.17g with stops",
		      max_err(y, ye, 3));
}
END_TEST

/* ---- layer 3: stiff Van der Pol ------------------------------------- */

/* Problem VDPOL of the Test Set for IVP Solvers (Mazzia, Magherini,
 * Bari), the scaled form of Hairer & Wanner II §IV.1 (1.5'):
 *   y1' = y2,  y2' = ((1 - y1^2) y2 - y1) / eps,  eps = 1e-6
 * (mu = 1e3, i.e. 1/eps = mu^2 = 1e6), y(0) = (2, 0), t in [0, 2].
 * Reference y(2), computed by the Test Set authors with RADAU in
 * quadruple precision. */
#define VDP_EPS 1e-6
static const double vdp_ref[2] = { 0.1706167732170483e+01, -0.8928097010247975e+00 };

static int vdp_rhs(void *p, double t, const double *y, double *f)
{
	(void)t;
	if (p)
		((counts *)p)->rhs++;
	f[0] = y[1];
	f[1] = ((1 - y[0] * y[0]) * y[1] - y[0]) / VDP_EPS;
	return 0;
}

static int vdp_jac(void *p, double t, const double *y, double *J)
{
	(void)t;
	if (p)
		((counts *)p)->jac++;
	J[0] = 0;
	J[1] = 1;
	J[2] = (-2 * y[0] * y[1] - 1) / VDP_EPS;
	J[3] = (1 - y[0] * y[0]) / VDP_EPS;
	return 0;
}

static int drive_vdp(const ema_stepper_type *T, double rtol, int jac,
		     unsigned long max_steps, double *y, ema_stats *st,
		     counts *c)
{
	ema_system sys = { .dim = 2, .params = c, .rhs = vdp_rhs, .jac = jac ? vdp_jac : NULL };
	double atol[2] = { rtol, rtol };
	ema_tol tol = { rtol, atol };
	ema_drive_opts o = { 0 };

	o.t0 = 0;
	o.t1 = 2;
	o.max_steps = max_steps;
	y[0] = 2;
	y[1] = 0;
	return ema_drive(T, &sys, &tol, &o, y, st);
}

START_TEST(stiff_vdp)
{
	const ema_stepper_type *rk = ema_stepper_lookup("rk45");
	double y[2];
	ema_stats st, st2;
	counts c = { 0, 0 };

	for (int k = 0; k < 3; k++) {
		const double rtol = k == 0 ? 1e-4 : k == 1 ? 1e-6 : 1e-8;
		int rc;

		memset(&c, 0, sizeof c);
		rc = drive_vdp(&ema_radau5_type, rtol, 1, 0, y, &st, &c);
		ck_assert_msg(rc == 0, "rtol %.1e: %s", rtol, ema_error_message());
		fprintf(stderr, "radau5 vdp rtol=atol=%.0e: y1 err %.3e, y2 err %.3e "
			"(scaled %.2f, %.2f); %lu steps, %lu rejected, %lu rhs, "
			"%lu jac, %lu lu, %lu newton\n", rtol,
			fabs(y[0] - vdp_ref[0]), fabs(y[1] - vdp_ref[1]),
			fabs(y[0] - vdp_ref[0]) / (rtol * (1 + fabs(vdp_ref[0]))),
			fabs(y[1] - vdp_ref[1]) / (rtol * (1 + fabs(vdp_ref[1]))),
			st.steps, st.rejected, st.rhs_evals, st.jac_evals,
			st.lu_decomps, st.newton_iters);
		/* within the requested tolerance: |y_i - ref_i| <=
		 * atol + rtol |ref_i| times a factor 10 for the global
		 * accumulation over [0, 2] (one sharp transition) */
		for (int i = 0; i < 2; i++)
			ck_assert_msg(fabs(y[i] - vdp_ref[i]) <=
				      10 * (rtol + rtol * fabs(vdp_ref[i])),
				      "rtol %.1e: y%d = %.17g, ref %.17g", rtol,
				      i + 1, y[i], vdp_ref[i]);
		/* the analytic Jacobian was used */
		ck_assert_uint_eq(c.jac, st.jac_evals);
		ck_assert_uint_gt(c.jac, 0);
		/* far fewer steps than an explicit method: the stability
		 * bound |h lambda| <= 3.3 of DOPRI5 with |lambda| ~ 1e6
		 * alone needs > 2e5 steps on [0, 2]; 2739 at rtol 1e-8
		 * since the estimate is held to rtol itself (issue 10) */
		ck_assert_uint_lt(st.steps, 4000);
	}

	/* finite-difference Jacobian: same accuracy at rtol 1e-6 */
	memset(&c, 0, sizeof c);
	ck_assert_int_eq(drive_vdp(&ema_radau5_type, 1e-6, 0, 0, y, &st2, &c), 0);
	ck_assert_uint_eq(c.jac, 0);
	for (int i = 0; i < 2; i++)
		ck_assert_msg(fabs(y[i] - vdp_ref[i]) <= 10 * 1e-6 * (1 + fabs(vdp_ref[i])),
			      "FD Jacobian: y%d = %.17g", i + 1, y[i]);

	/* rk45 at the same nominal tolerance exhausts a budget of 50 times
	 * the steps radau5 needed */
	if (rk) {
		unsigned long budget;
		ema_stats sr;
		int rc;

		ck_assert_int_eq(drive_vdp(&ema_radau5_type, 1e-6, 1, 0, y, &st, NULL), 0);
		budget = 50 * st.steps;
		rc = drive_vdp(rk, 1e-6, 0, budget, y, &sr, NULL);
		fprintf(stderr, "rk45 vdp rtol=1e-6 with a budget of %lu steps: %s (%s)\n",
			budget, ema_strerror(rc), rc ? ema_error_message() : "");
		ck_assert_int_eq(rc, EMA_EMAXSTEP);
	} else {
		fprintf(stderr, "rk45 not registered: explicit comparison skipped\n");
	}
}
END_TEST

START_TEST(short_memcheck)
{
	/* a short adaptive run with stops and an FD Jacobian, for Valgrind */
	static const double stops[] = { 0.7 };
	counts c = { 0, 0 };
	ema_system sys = { .dim = 3, .params = &c, .rhs = toy_rhs, .jac = NULL };
	double atol[3] = { 1e-8, 1e-8, 1e-8 };
	ema_tol tol = { 1e-8, atol };
	ema_drive_opts o = { 0 };
	double y[3] = { 1, 1, 0 }, ye[3];
	ema_stats st;

	o.t0 = 0;
	o.t1 = 1.0;
	o.tstops = stops;
	o.n_tstops = 1;
	ck_assert_int_eq(ema_drive(&ema_radau5_type, &sys, &tol, &o, y, &st), 0);
	toy_exact(1.0, ye);
	ck_assert_msg(max_err(y, ye, 3) <= 1e-7, "err %.17g", max_err(y, ye, 3));
	ck_assert_ptr_eq(ema_stepper_lookup("radau5"), &ema_radau5_type);
}
END_TEST

Suite *make_suite(void)
{
	Suite *s = suite_create("radau5");
	TCase *tc;

	tc = ema_tcase(s, "coefficients", 1, 10);
	tcase_add_test(tc, coefficients);
	tc = ema_tcase(s, "fixed", 0, 60);
	tcase_add_test(tc, fixed_order);
	tcase_add_test(tc, fixed_fd_jacobian);
	tc = ema_tcase(s, "contract", 1, 10);
	tcase_add_test(tc, newton_failure_retry);
	tcase_add_test(tc, singular_matrix);
	tcase_add_test(tc, type_nodes);
	tc = ema_tcase(s, "adaptive", 0, 60);
	tcase_add_test(tc, adaptive_toy);
	tc = ema_tcase(s, "stiff", 0, 120);
	tcase_add_test(tc, stiff_vdp);
	tc = ema_tcase(s, "memcheck", 1, 60);
	tcase_add_test(tc, short_memcheck);
	return s;
}

EMA_TEST_MAIN()
