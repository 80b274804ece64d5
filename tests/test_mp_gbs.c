/* test_mp_gbs.c - the MPFR Gragg-Bulirsch-Stoer integrator on toy ODEs
 * (solvers/ema_mp_gbs.h): observed order of the fixed-column step at 256
 * bits, the adaptive driver against exact solutions at falling tolerances
 * (the order must rise), event and sample stops, and state events: a
 * right-hand side that is only C^1 where the switching function crosses
 * zero (the order is lost across the kink and restored by stepping onto
 * it; the driver's root finder locates it to the solution's accuracy). */
#include "ema_test.h"

#include <mpfr.h>

#include "ema_error.h"
#include "ema_mp_gbs.h"

/* Toy 1: y0' = -y1, y1' = y0, y2' = -2 t y2^2; exact (cos t, sin t,
 * 1/(1+t^2)) from (1, 0, 1). */
static int toy_rhs(void *p, mpfr_srcptr t, mpfr_srcptr y, mpfr_ptr f)
{
	(void)p;
	mpfr_neg(f + 0, y + 1, MPFR_RNDN);
	mpfr_set(f + 1, y + 0, MPFR_RNDN);
	mpfr_sqr(f + 2, y + 2, MPFR_RNDN);
	mpfr_mul(f + 2, f + 2, t, MPFR_RNDN);
	mpfr_mul_si(f + 2, f + 2, -2, MPFR_RNDN);
	return 0;
}

static double toy_error(mpfr_srcptr y, mpfr_srcptr t, mpfr_prec_t prec)
{
	mpfr_t e, d;
	double m = 0;

	mpfr_inits2(prec, e, d, (mpfr_ptr)0);
	mpfr_cos(e, t, MPFR_RNDN);
	mpfr_sub(d, y + 0, e, MPFR_RNDN);
	m = fmax(m, fabs(mpfr_get_d(d, MPFR_RNDN)));
	mpfr_sin(e, t, MPFR_RNDN);
	mpfr_sub(d, y + 1, e, MPFR_RNDN);
	m = fmax(m, fabs(mpfr_get_d(d, MPFR_RNDN)));
	mpfr_sqr(e, t, MPFR_RNDN);
	mpfr_add_ui(e, e, 1, MPFR_RNDN);
	mpfr_ui_div(e, 1, e, MPFR_RNDN);
	mpfr_sub(d, y + 2, e, MPFR_RNDN);
	m = fmax(m, fabs(mpfr_get_d(d, MPFR_RNDN)));
	mpfr_clears(e, d, (mpfr_ptr)0);
	return m;
}

static void toy_init(mpfr_ptr y)
{
	mpfr_set_ui(y + 0, 1, MPFR_RNDN);
	mpfr_set_ui(y + 1, 0, MPFR_RNDN);
	mpfr_set_ui(y + 2, 1, MPFR_RNDN);
}

START_TEST(test_fixed_order)
{
	const mpfr_prec_t prec = 256;
	ema_mp_system sys = { 3, NULL, toy_rhs, NULL, NULL, 0, NULL };
	ema_mp_gbs *w;
	mpfr_ptr y = ema_mp_vec_new(3, prec), y1 = ema_mp_vec_new(3, prec);
	mpfr_t t, h;

	mpfr_inits2(prec, t, h, (mpfr_ptr)0);
	ck_assert_int_eq(ema_mp_gbs_create(&w, 3, prec, NULL), 0);
	for (int k = 2; k <= 5; k++) {
		double hs[5], es[5], slope;
		for (int m = 0; m < 5; m++) {
			int nsteps = 4 << m;
			toy_init(y);
			mpfr_set_ui(t, 0, MPFR_RNDN);
			mpfr_set_ui(h, 1, MPFR_RNDN);
			mpfr_div_ui(h, h, (unsigned long)nsteps, MPFR_RNDN);
			for (int s = 0; s < nsteps; s++) {
				ck_assert_int_eq(ema_mp_gbs_fixed_step(w, &sys, t, h, k,
								      y, y1, NULL), 0);
				for (int i = 0; i < 3; i++)
					mpfr_set(y + i, y1 + i, MPFR_RNDN);
				mpfr_add(t, t, h, MPFR_RNDN);
			}
			hs[m] = 1.0 / nsteps;
			es[m] = toy_error(y, t, prec);
		}
		slope = ema_test_order(hs, es, 5);
		fprintf(stderr, "gbs fixed column %d: observed order %.3f (formal %d)\n",
			k, slope, 2 * k);
		ck_assert_msg(fabs(slope - 2 * k) <= 0.3,
			      "column %d: observed order %.17g, formal %d", k, slope, 2 * k);
	}
	ema_mp_gbs_free(w);
	ema_mp_vec_free(y, 3);
	ema_mp_vec_free(y1, 3);
	mpfr_clears(t, h, (mpfr_ptr)0);
}
END_TEST

START_TEST(test_adaptive)
{
	const mpfr_prec_t prec = 256;
	const double rtols[] = { 1e-10, 1e-20, 1e-40 };
	ema_mp_system sys = { 3, NULL, toy_rhs, NULL, NULL, 0, NULL };
	double kprev = 0;
	mpfr_ptr y = ema_mp_vec_new(3, prec);
	mpfr_t t0, t1;

	mpfr_inits2(prec, t0, t1, (mpfr_ptr)0);
	mpfr_set_ui(t0, 0, MPFR_RNDN);
	mpfr_set_ui(t1, 10, MPFR_RNDN);
	for (int r = 0; r < 3; r++) {
		double atol[3] = { rtols[r], rtols[r], rtols[r] };
		ema_tol tol = { rtols[r], atol };
		ema_mp_drive_opts o = { .t0 = t0, .t1 = t1 };
		ema_stats st;
		ema_mp_gbs *w;
		double e;
		ck_assert_int_eq(ema_mp_gbs_create(&w, 3, prec, NULL), 0);
		toy_init(y);
		ck_assert_int_eq(ema_mp_drive(&ema_mp_gbs_type, &sys, &tol, &o, y, &st), 0);
		e = toy_error(y, t1, prec);
		fprintf(stderr, "gbs rtol %.0e: error %.3e, %lu steps, %lu rejected, "
			"%lu f, mean column %.2f (max %d)\n", rtols[r], e, st.steps,
			st.rejected, st.rhs_evals, st.column_mean, st.column_max);
		ck_assert_msg(e <= 1e3 * rtols[r], "rtol %.3g: error %.17g", rtols[r], e);
		ck_assert_msg(st.column_mean > kprev, "mean column %.17g did not rise (prev %.17g)",
			      st.column_mean, kprev);
		kprev = st.column_mean;
		ema_mp_gbs_free(w);
	}
	ema_mp_vec_free(y, 3);
	mpfr_clears(t0, t1, (mpfr_ptr)0);
}
END_TEST

/* Toy 2: y' = 1 before the event at 3/10, 2 after (decided per segment,
 * at the segment's mid point); samples at n/10. */
typedef struct { mpfr_t ev, slope; int segs; double samp[16]; double dsamp[16];
	int ns; } step_ctx;

static int st_rhs(void *p, mpfr_srcptr t, mpfr_srcptr y, mpfr_ptr f)
{
	step_ctx *c = p;
	(void)t; (void)y;
	mpfr_set(f, c->slope, MPFR_RNDN);
	return 0;
}

static int st_segment(void *p, mpfr_srcptr t0, mpfr_srcptr t1)
{
	step_ctx *c = p;
	c->segs++;
	/* mid point rule: t0 < ev <= ... */
	(void)t1;
	mpfr_set_ui(c->slope, mpfr_less_p(t0, c->ev) ? 1 : 2, MPFR_RNDN);
	return 0;
}

static int st_next(void *p, mpfr_srcptr t, mpfr_ptr tn)
{
	step_ctx *c = p;
	if (mpfr_less_p(t, c->ev))
		mpfr_set(tn, c->ev, MPFR_RNDN);
	else
		mpfr_set_inf(tn, 1);
	return 0;
}

static int st_sample(void *p, mpfr_srcptr t, mpfr_srcptr y, mpfr_srcptr f)
{
	step_ctx *c = p;
	(void)t;
	if (c->ns < 16) {
		c->samp[c->ns] = mpfr_get_d(y, MPFR_RNDN);
		c->dsamp[c->ns] = mpfr_get_d(f, MPFR_RNDN);
	}
	c->ns++;
	return 0;
}

START_TEST(test_events_samples)
{
	const mpfr_prec_t prec = 128;
	step_ctx c = { .segs = 0, .ns = 0 };
	ema_mp_system sys = { 1, &c, st_rhs, st_segment, st_next, 0, NULL };
	double atol = 1e-30;
	ema_tol tol = { 1e-30, &atol };
	ema_mp_gbs *w;
	ema_stats st;
	mpfr_ptr y = ema_mp_vec_new(1, prec);
	mpfr_t t0, t1;

	mpfr_inits2(prec, t0, t1, c.ev, c.slope, (mpfr_ptr)0);
	mpfr_set_ui(c.ev, 3, MPFR_RNDN);
	mpfr_div_ui(c.ev, c.ev, 10, MPFR_RNDN);
	mpfr_set_ui(t0, 0, MPFR_RNDN);
	mpfr_set_ui(t1, 1, MPFR_RNDN);
	{
		ema_mp_drive_opts o = { .t0 = t0, .t1 = t1, .sample_rate = 10,
					.on_sample = st_sample, .ctx = &c };
		ck_assert_int_eq(ema_mp_gbs_create(&w, 1, prec, NULL), 0);
		ck_assert_int_eq(ema_mp_drive(&ema_mp_gbs_type, &sys, &tol, &o, y, &st), 0);
	}
	ck_assert_int_eq(c.ns, 10);
	ck_assert_int_eq(c.segs, 2);
	ck_assert_int_eq((int)st.events, 1);
	ck_assert_rel(mpfr_get_d(y, MPFR_RNDN), 1.7, 1e-15);
	for (int n = 0; n < 10; n++) {
		double tn = n / 10.0;
		double want = tn < 0.3 - 1e-12 ? tn : 0.3 + 2 * (tn - 0.3);
		ck_assert_abs(c.samp[n], want, 1e-15);
		/* the sample on the event belongs to the later segment */
		ck_assert_abs(c.dsamp[n], n < 3 ? 1.0 : 2.0, 0);
	}
	ema_mp_gbs_free(w);
	ema_mp_gbs_free(NULL);
	ema_mp_vec_free(y, 1);
	mpfr_clears(t0, t1, c.ev, c.slope, (mpfr_ptr)0);
}
END_TEST

/* Toy 3 (a C^1 kink, like a Hertz contact opening): y' = 1 + y |y| from
 * y(0) = -3/8.  Exact: y = tanh(t - t*) for t < t*, tan(t - t*) after,
 * t* = atanh(3/8) = 0.394...; f is C^1 but not C^2 at y = 0 (f'' jumps from -2 to 2).  The
 * switching function is g = y. */
static int kink_rhs(void *p, mpfr_srcptr t, mpfr_srcptr y, mpfr_ptr f)
{
	(void)p; (void)t;
	mpfr_abs(f, y, MPFR_RNDN);
	mpfr_mul(f, f, y, MPFR_RNDN);
	mpfr_add_ui(f, f, 1, MPFR_RNDN);
	return 0;
}

static int kink_switch(void *p, mpfr_srcptr t, mpfr_srcptr y, mpfr_ptr g)
{
	(void)p; (void)t;
	mpfr_set(g, y, MPFR_RNDN);
	return 0;
}

static void kink_init(mpfr_ptr y)
{
	mpfr_set_si(y, -3, MPFR_RNDN);
	mpfr_div_ui(y, y, 8, MPFR_RNDN);
}

/* t* = atanh(3/8) */
static void kink_tstar(mpfr_ptr ts)
{
	mpfr_set_ui(ts, 3, MPFR_RNDN);
	mpfr_div_ui(ts, ts, 8, MPFR_RNDN);
	mpfr_atanh(ts, ts, MPFR_RNDN);
}

/* |y - exact(t)| */
static double kink_error(mpfr_srcptr y, mpfr_srcptr t, mpfr_prec_t prec)
{
	mpfr_t e;
	double r;

	mpfr_init2(e, prec);
	kink_tstar(e);
	mpfr_sub(e, t, e, MPFR_RNDN);
	if (mpfr_sgn(e) < 0)
		mpfr_tanh(e, e, MPFR_RNDN);
	else
		mpfr_tan(e, e, MPFR_RNDN);
	mpfr_sub(e, y, e, MPFR_RNDN);
	r = fabs(mpfr_get_d(e, MPFR_RNDN));
	mpfr_clear(e);
	return r;
}

/* Fixed column k = 3 (order 6), N steps over [0, 1]: with the kink inside
 * a step the observed order collapses; with t* a step boundary (N steps
 * on [0, t*] and N on [t*, 1]) the formal order 6 is observed again. */
START_TEST(test_kink_order)
{
	const mpfr_prec_t prec = 256;
	const int k = 3, nm = 5;
	ema_mp_system sys = { 1, NULL, kink_rhs, NULL, NULL, 0, NULL };
	ema_mp_gbs *w;
	mpfr_ptr y = ema_mp_vec_new(1, prec), y1 = ema_mp_vec_new(1, prec);
	mpfr_t t, h, ts;
	double hs[5], ec[5], es[5], sc, ss;

	mpfr_inits2(prec, t, h, ts, (mpfr_ptr)0);
	kink_tstar(ts);
	ck_assert_int_eq(ema_mp_gbs_create(&w, 1, prec, NULL), 0);
	for (int m = 0; m < nm; m++) {
		/* 5 * 2^m steps of 1/(5 2^m): t* (irrational) is never a grid point */
		int n = 5 << m;
		kink_init(y);
		mpfr_set_ui(t, 0, MPFR_RNDN);
		mpfr_set_ui(h, 1, MPFR_RNDN);
		mpfr_div_ui(h, h, (unsigned long)n, MPFR_RNDN);
		for (int i = 0; i < n; i++) {
			ck_assert_int_eq(ema_mp_gbs_fixed_step(w, &sys, t, h, k, y, y1, NULL), 0);
			mpfr_set(y, y1, MPFR_RNDN);
			mpfr_add(t, t, h, MPFR_RNDN);
		}
		mpfr_set_ui(t, 1, MPFR_RNDN);
		hs[m] = 1.0 / n;
		ec[m] = kink_error(y, t, prec);
		/* split at t*: n steps on each side */
		kink_init(y);
		mpfr_set_ui(t, 0, MPFR_RNDN);
		for (int side = 0; side < 2; side++) {
			if (side == 0)
				mpfr_div_ui(h, ts, (unsigned long)n, MPFR_RNDN);
			else {
				mpfr_ui_sub(h, 1, ts, MPFR_RNDN);
				mpfr_div_ui(h, h, (unsigned long)n, MPFR_RNDN);
			}
			for (int i = 0; i < n; i++) {
				ck_assert_int_eq(ema_mp_gbs_fixed_step(w, &sys, t, h, k, y, y1,
								      NULL), 0);
				mpfr_set(y, y1, MPFR_RNDN);
				mpfr_add(t, t, h, MPFR_RNDN);
			}
		}
		mpfr_set_ui(t, 1, MPFR_RNDN);
		es[m] = kink_error(y, t, prec);
	}
	sc = ema_test_order(hs, ec, nm);
	ss = ema_test_order(hs, es, nm);
	fprintf(stderr, "gbs column %d on a C^1 kink: observed order %.3f straddling it, "
		"%.3f with the kink a step boundary (formal %d)\n", k, sc, ss, 2 * k);
	ck_assert_msg(fabs(ss - 2 * k) <= 0.3, "split at t*: order %.17g, formal %d", ss, 2 * k);
	ck_assert_msg(sc < 2 * k - 1.5, "straddling the kink: order %.17g should collapse", sc);
	ema_mp_gbs_free(w);
	ema_mp_vec_free(y, 1);
	ema_mp_vec_free(y1, 1);
	mpfr_clears(t, h, ts, (mpfr_ptr)0);
}
END_TEST

typedef struct { mpfr_t tc; int n, dir, which; } kink_ctx;

static int kink_crossing(void *ctx, mpfr_srcptr t, int i, int dir)
{
	kink_ctx *c = ctx;

	mpfr_set(c->tc, t, MPFR_RNDN);
	c->n++;
	c->dir = dir;
	c->which = i;
	return 0;
}

/* The adaptive driver with the switching function: it lands on t* to the
 * accuracy of the solution and the error follows the tolerance down to
 * 1e-40; without it the error stalls far above. */
START_TEST(test_kink_adaptive)
{
	const mpfr_prec_t prec = 192;
	const double rtols[] = { 1e-12, 1e-20, 1e-30, 1e-40 };
	ema_mp_system sys = { 1, NULL, kink_rhs, NULL, NULL, 1, kink_switch };
	mpfr_ptr y = ema_mp_vec_new(1, prec);
	mpfr_t t0, t1, d;
	kink_ctx c;
	double e_off = 0, e_on = 0;

	mpfr_inits2(prec, t0, t1, d, c.tc, (mpfr_ptr)0);
	mpfr_set_ui(t0, 0, MPFR_RNDN);
	mpfr_set_ui(t1, 1, MPFR_RNDN);
	for (int r = 0; r < 4; r++) {
		for (int off = 0; off <= (r == 3); off++) {
			double atol = rtols[r];
			ema_tol tol = { rtols[r], &atol };
			ema_mp_drive_opts o = { .t0 = t0, .t1 = t1, .on_crossing = kink_crossing,
						.ctx = &c, .no_switches = off };
			ema_stats st;
			ema_mp_gbs *w;
			double e, et = 0;
			c.n = 0;
			ck_assert_int_eq(ema_mp_gbs_create(&w, 1, prec, NULL), 0);
			kink_init(y);
			ck_assert_msg(ema_mp_drive(&ema_mp_gbs_type, &sys, &tol, &o, y, &st) == 0, "%s",
				      ema_error_message());
			e = kink_error(y, t1, prec);
			if (!off) {
				kink_tstar(d);
				mpfr_sub(d, c.tc, d, MPFR_RNDN);
				et = fabs(mpfr_get_d(d, MPFR_RNDN));
				ck_assert_int_eq(c.n, 1);
				ck_assert_int_eq((int)st.crossings, 1);
				ck_assert_int_eq(c.dir, 1);
				ck_assert_int_eq(c.which, 0);
				ck_assert_msg(et <= 10 * rtols[r], "rtol %.3g: crossing time error %.17g",
					      rtols[r], et);
				ck_assert_msg(e <= 1e2 * rtols[r], "rtol %.3g: error %.17g", rtols[r], e);
				e_on = e;
			} else {
				e_off = e;
			}
			fprintf(stderr, "gbs kink rtol %.0e %s: error %.3e, crossing time error "
				"%.3e, %lu steps, %lu rejected, %lu f + %lu f in %lu re-steps "
				"(max %d iterations), mean column %.2f\n", rtols[r],
				off ? "no switches" : "switches", e, off ? NAN : et, st.steps,
				st.rejected, st.rhs_evals, st.root_rhs_evals, st.root_steps,
				st.root_iter_max, st.column_mean);
			ema_mp_gbs_free(w);
		}
	}
	ck_assert_msg(e_off > 1e3 * e_on, "without switches the error %.17g should stall "
		      "far above %.17g", e_off, e_on);
	ema_mp_vec_free(y, 1);
	mpfr_clears(t0, t1, d, c.tc, (mpfr_ptr)0);
}
END_TEST

Suite *make_suite(void)
{
	Suite *s = suite_create("mp_gbs");
	TCase *tc;

	tc = ema_tcase(s, "fixed_order", 0, 120);
	tcase_add_test(tc, test_fixed_order);
	tc = ema_tcase(s, "adaptive", 0, 120);
	tcase_add_test(tc, test_adaptive);
	tc = ema_tcase(s, "events_samples", 1, 60);
	tcase_add_test(tc, test_events_samples);
	tc = ema_tcase(s, "kink_order", 0, 120);
	tcase_add_test(tc, test_kink_order);
	tc = ema_tcase(s, "kink_adaptive", 1, 120);
	tcase_add_test(tc, test_kink_adaptive);
	return s;
}

EMA_TEST_MAIN()
