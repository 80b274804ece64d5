/* cli_reference.c - `emaref reference`: certified extended-precision
 * reference solutions (issue 5).
 *
 * The model of reference/ema_mp_model.h is integrated by the MPFR
 * Gragg-Bulirsch-Stoer integrator (solvers/ema_mp_gbs.h) twice: the
 * reference run at (--bits, --rtol) and a check run with both tightened
 * (--bits-check, default bits + 64; --rtol-check, default rtol / 1e4).
 * Every output value is printed from the check run with only the digits
 * on which the two runs agree: for a sampled quantity the largest
 * difference over the window fixes the last certified decimal place of
 * every sample of that quantity; for a harmonic amplitude its own
 * relative difference fixes its significant digits.
 *
 * Samples: t = n / f_s in [0, window), every state (co-moving frame of
 * MODEL_SPEC §1) and acceleration, at step end points (the driver stops on
 * every sample time, so no interpolation error enters).
 *
 * Exact harmonics (MODEL_SPEC §10): the Fourier integrals
 *     C_hc = int a_c cos(2 pi h (t - t_a)/T_b) dt,  S_hc = ... sin ...
 * over [t_a, t_a + K T_b] are 48 extra ODE components integrated with the
 * state under the same error control (rather than quadrature on the steps:
 * the extrapolation method has no dense output); t_a and t_a + K T_b are
 * stops, T_b = theta/omega_bs in MPFR (the exact period of the chosen
 * problem: --params binary64, the default, or decimal; ema_mp_model.h),
 * and P_h = 2 |C + i S| / (K T_b).
 *
 * Outputs (atomic, ema_io.h): DIR/reference-<case>.json (schema
 * "emaref-reference/1", documented in README.md) and, when the window is
 * not empty, DIR/reference-<case>-samples.csv.
 */
#include "cli.h"

#include <jansson.h>
#include <math.h>
#include <mpfr.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "ema_error.h"
#include "ema_io.h"
#include "ema_limits.h"
#include "ema_mp_gbs.h"
#include "ema_mp_model.h"
#include "ema_params.h"

#define CMD "reference"
#define NQ 24			/* 16 states + 8 accelerations per sample */
#define NH 3			/* harmonics 1..3 */
#define NFOUR (EMA_MP_NDOF * NH * 2)
#define DIM_AUG (EMA_MP_NSTATE + NFOUR)
#define SCHEMA "emaref-reference/1"

static const char *const chan[EMA_MP_NDOF] = {
	"x_s", "x_n", "y_s", "y_n", "z_s", "z_n", "theta_s", "theta_m"
};

static void quantity_name(int q, char *buf, size_t n)
{
	snprintf(buf, n, "%s%s", q < 8 ? "" : q < 16 ? "v_" : "a_", chan[q % 8]);
}

/* The model with the Fourier integrals appended (dimension 64, or 16). */
typedef struct aug {
	ema_mp_model *m;
	const ema_mp_system *ms;
	ema_mp_system sys;
	int harm;		/* Fourier components present */
	int active;		/* current segment lies in [t_a, t_b] */
	mpfr_t ta, tb, Tb, w1, ang, c[NH + 1], s[NH + 1], tmp, ev;
} aug;

static int aug_rhs(void *p, mpfr_srcptr t, mpfr_srcptr y, mpfr_ptr f)
{
	aug *a = p;
	int rc = a->ms->rhs(a->ms->params, t, y, f);

	if (rc || !a->harm)
		return rc;
	if (!a->active) {
		for (int i = EMA_MP_NSTATE; i < DIM_AUG; i++)
			mpfr_set_zero(f + i, 1);
		return 0;
	}
	/* angle 2 pi (t - t_a)/T_b; harmonics 2, 3 by the addition theorem */
	mpfr_sub(a->ang, t, a->ta, MPFR_RNDN);
	mpfr_mul(a->ang, a->ang, a->w1, MPFR_RNDN);
	mpfr_sin_cos(a->s[1], a->c[1], a->ang, MPFR_RNDN);
	for (int h = 2; h <= NH; h++) {
		mpfr_fmms(a->c[h], a->c[h - 1], a->c[1], a->s[h - 1], a->s[1], MPFR_RNDN);
		mpfr_fmma(a->s[h], a->s[h - 1], a->c[1], a->c[h - 1], a->s[1], MPFR_RNDN);
	}
	for (int ch = 0; ch < EMA_MP_NDOF; ch++) {
		mpfr_srcptr acc = f + EMA_MP_NDOF + ch;
		for (int h = 1; h <= NH; h++) {
			int k = EMA_MP_NSTATE + 2 * (NH * ch + h - 1);
			mpfr_mul(f + k, acc, a->c[h], MPFR_RNDN);
			mpfr_mul(f + k + 1, acc, a->s[h], MPFR_RNDN);
		}
	}
	return 0;
}

static int aug_segment(void *p, mpfr_srcptr t0, mpfr_srcptr t1)
{
	aug *a = p;

	if (a->harm) {
		/* t_a, t_b are stops: a segment lies wholly inside or outside */
		a->active = !mpfr_less_p(t0, a->ta) && mpfr_less_p(t0, a->tb);
	}
	return a->ms->segment(a->ms->params, t0, t1);
}

static int aug_next(void *p, mpfr_srcptr t, mpfr_ptr tn)
{
	aug *a = p;
	int rc = a->ms->next_event(a->ms->params, t, tn);

	if (rc || !a->harm)
		return rc;
	if (mpfr_less_p(t, a->ta) && mpfr_less_p(a->ta, tn))
		mpfr_set(tn, a->ta, MPFR_RNDN);
	if (mpfr_less_p(t, a->tb) && mpfr_less_p(a->tb, tn))
		mpfr_set(tn, a->tb, MPFR_RNDN);
	return 0;
}

/* The model's switching functions (contact crossings, MODEL_SPEC §7) on
 * the state part of the augmented vector. */
static int aug_switches(void *p, mpfr_srcptr t, mpfr_srcptr y, mpfr_ptr g)
{
	aug *a = p;

	return a->ms->switches(a->ms->params, t, y, g);
}

/* One run's results, all at the run's precision. */
typedef struct run_out {
	mpfr_prec_t prec;
	double rtol;
	size_t ns, cap;
	mpfr_ptr samp;		/* ns x NQ */
	mpfr_ptr P;		/* NDOF x NH amplitudes */
	mpfr_ptr Pk;		/* per period: periods x NDOF x NH (split runs) */
	double *dstate;		/* per period: max scaled state change */
	int nper;		/* periods recorded in Pk, dstate (0: not split) */
	ema_mp_stats st;
	double wall, res_force, res_torque;
	int newton;
} run_out;

static int on_sample(void *ctx, mpfr_srcptr t, mpfr_srcptr y, mpfr_srcptr f)
{
	run_out *r = ctx;
	mpfr_ptr row;

	if (r->ns >= r->cap)
		return EMA_ERROR(EMA_ECONFIG, "reference: more samples than expected at t = %.17g s",
				 mpfr_get_d(t, MPFR_RNDN));
	row = r->samp + NQ * r->ns;
	for (int i = 0; i < EMA_MP_NSTATE; i++)
		mpfr_set(row + i, y + i, MPFR_RNDN);
	for (int i = 0; i < EMA_MP_NDOF; i++)
		mpfr_set(row + EMA_MP_NSTATE + i, f + EMA_MP_NDOF + i, MPFR_RNDN);
	r->ns++;
	return 0;
}

static double now(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

typedef struct run_spec {
	double window;		/* samples in [0, window) */
	int periods;		/* K >= 1: harmonics over [t_a, t_a + K T_b] */
	double t_settle;
	enum ema_mp_paramset set;	/* --params */
} run_spec;

/* Accumulate the statistics of a piece of a run. */
static void stats_add(ema_mp_stats *s, const ema_mp_stats *p)
{
	double ks = s->k_mean * (double)s->steps + p->k_mean * (double)p->steps;

	if (s->steps == 0) {
		s->k_min_used = p->k_min_used;
		s->h_min_used = p->h_min_used;
	} else if (p->steps) {
		s->k_min_used = p->k_min_used < s->k_min_used ? p->k_min_used : s->k_min_used;
		s->h_min_used = fmin(s->h_min_used, p->h_min_used);
	}
	s->steps += p->steps;
	s->rejected += p->rejected;
	s->rhs_evals += p->rhs_evals;
	s->sample_evals += p->sample_evals;
	s->events += p->events;
	s->crossings += p->crossings;
	s->root_steps += p->root_steps;
	s->root_rhs_evals += p->root_rhs_evals;
	if (p->root_iter_max > s->root_iter_max)
		s->root_iter_max = p->root_iter_max;
	if (p->k_max_used > s->k_max_used)
		s->k_max_used = p->k_max_used;
	s->h_max_used = fmax(s->h_max_used, p->h_max_used);
	s->k_mean = s->steps ? ks / (double)s->steps : 0;
}

static void run_out_free(run_out *r)
{
	ema_mp_vec_free(r->samp, r->cap * NQ);
	ema_mp_vec_free(r->P, EMA_MP_NDOF * NH);
	ema_mp_vec_free(r->Pk, (size_t)r->nper * EMA_MP_NDOF * NH);
	free(r->dstate);
	r->samp = r->P = r->Pk = NULL;
	r->dstate = NULL;
}

static int do_run(const ema_params *p, const ema_derived *d, const run_spec *rs,
		  mpfr_prec_t prec, double rtol, run_out *r)
{
	ema_mp_model *m = NULL;
	ema_mp_gbs *w = NULL;
	aug a;
	mpfr_ptr y = NULL;
	mpfr_t t0, t1, tw;
	double scale[EMA_MP_NSTATE], atol[DIM_AUG];
	size_t dim;
	int rc;
	double t_start = now();

	memset(r, 0, sizeof *r);
	r->prec = prec;
	r->rtol = rtol;
	/* bounded before the cast (ema_limits.h) */
	if (rs->window > 0 &&
	    (rc = ema_sample_count(rs->window, p->sample_rate, "reference", &r->cap)))
		return rc;
	r->samp = ema_mp_vec_new(r->cap * NQ, prec);
	r->P = ema_mp_vec_new(EMA_MP_NDOF * NH, prec);
	memset(&a, 0, sizeof a);
	a.harm = rs->periods > 0;
	dim = a.harm ? DIM_AUG : EMA_MP_NSTATE;
	mpfr_inits2(prec, t0, t1, tw, a.ta, a.tb, a.Tb, a.w1, a.ang, a.tmp, a.ev,
		    (mpfr_ptr)0);
	for (int h = 0; h <= NH; h++)
		mpfr_inits2(prec, a.c[h], a.s[h], (mpfr_ptr)0);
	y = ema_mp_vec_new(dim, prec);
	if (!r->samp || !r->P || !y) {
		rc = EMA_ERROR(EMA_ENOMEM, "reference: out of memory");
		goto out;
	}
	rc = ema_mp_model_create(&m, p, d, prec, rs->set);
	if (rc)
		goto out;
	rc = ema_mp_model_initial(m, y);
	if (rc)
		goto out;
	ema_mp_model_residual(m, &r->res_force, &r->res_torque, &r->newton);
	ema_mp_model_scales(m, scale);
	for (size_t i = 0; i < dim; i++) {
		/* Fourier integrals: acceleration x time ~ the velocity scale */
		double s = i < EMA_MP_NSTATE ? scale[i]
			: scale[EMA_MP_NDOF + (i - EMA_MP_NSTATE) / (2 * NH)];
		atol[i] = rtol * s;
	}
	a.m = m;
	a.ms = ema_mp_model_system(m);
	a.sys = (ema_mp_system){ dim, &a, aug_rhs, aug_segment, aug_next,
				  a.ms->nswitch, a.ms->switches ? aug_switches : NULL };
	/* T_b = theta / omega_bs of the chosen parameter set, in MPFR */
	ema_mp_model_value(m, "T_b", a.Tb);
	mpfr_const_pi(a.w1, MPFR_RNDN);
	mpfr_mul_2ui(a.w1, a.w1, 1, MPFR_RNDN);
	mpfr_div(a.w1, a.w1, a.Tb, MPFR_RNDN);
	mpfr_set_d(a.ta, rs->t_settle, MPFR_RNDN);
	mpfr_mul_ui(a.tb, a.Tb, (unsigned long)(rs->periods > 0 ? rs->periods : 0), MPFR_RNDN);
	mpfr_add(a.tb, a.tb, a.ta, MPFR_RNDN);
	mpfr_set_zero(t0, 1);
	mpfr_set_d(tw, rs->window, MPFR_RNDN);
	mpfr_set(t1, tw, MPFR_RNDN);
	if (a.harm && mpfr_less_p(t1, a.tb))
		mpfr_set(t1, a.tb, MPFR_RNDN);
	rc = ema_mp_gbs_create(&w, dim, prec, NULL);
	if (rc)
		goto out;
	if (a.harm && rs->window <= rs->t_settle) {
		/* harmonics only: drive in pieces [0, t_a], then period by period,
		 * to record each period's harmonics and the state change over it
		 * (periodicity of the steady state) */
		ema_mp_tol tol = { rtol, atol };
		ema_mp_stats sp;
		mpfr_ptr yprev = ema_mp_vec_new(dim, prec), cprev = ema_mp_vec_new(dim, prec);
		mpfr_t pa, pb;
		int K = rs->periods;
		r->Pk = ema_mp_vec_new((size_t)K * EMA_MP_NDOF * NH, prec);
		r->dstate = calloc((size_t)K, sizeof *r->dstate);
		mpfr_inits2(prec, pa, pb, (mpfr_ptr)0);
		if (!yprev || !cprev || !r->Pk || !r->dstate) {
			rc = EMA_ERROR(EMA_ENOMEM, "reference: out of memory");
		} else {
			r->nper = K;
			mpfr_set_zero(pa, 1);
			mpfr_set(pb, a.ta, MPFR_RNDN);
		}
		for (int k = 0; !rc && k <= K; k++) {
			ema_mp_drive_opts o = { .t0 = pa, .t1 = pb, .h0 = 1e-6 };
			if (mpfr_less_p(pa, pb)) {
				rc = ema_mp_gbs_drive(w, &a.sys, &tol, &o, y, &sp);
				if (rc)
					break;
				stats_add(&r->st, &sp);
			}
			if (k > 0) {
				double dm = 0;
				for (int i = 0; i < EMA_MP_NSTATE; i++) {
					int b = i < EMA_MP_NDOF ? 0 : EMA_MP_NDOF, j = i - b;
					if (j == 7)
						continue;
					mpfr_sub(a.tmp, y + i, yprev + i, MPFR_RNDN);
					/* the free rotation (theta_s = theta_m, z_n = eta
					 * theta_s, undamped) is a gauge: use delta_z =
					 * z~_n - z_s - eta theta~_s and theta~_s - theta~_m */
					if (j == 5) {
						mpfr_sub(a.ang, y + b + 4, yprev + b + 4, MPFR_RNDN);
						mpfr_sub(a.tmp, a.tmp, a.ang, MPFR_RNDN);
						mpfr_sub(a.ang, y + b + 6, yprev + b + 6, MPFR_RNDN);
						mpfr_mul_d(a.ang, a.ang, d->eta, MPFR_RNDN);
						mpfr_sub(a.tmp, a.tmp, a.ang, MPFR_RNDN);
					} else if (j == 6) {
						mpfr_sub(a.ang, y + b + 7, yprev + b + 7, MPFR_RNDN);
						mpfr_sub(a.tmp, a.tmp, a.ang, MPFR_RNDN);
					}
					dm = fmax(dm, fabs(mpfr_get_d(a.tmp, MPFR_RNDN)) / scale[i]);
				}
				r->dstate[k - 1] = dm;
				for (int ch = 0; ch < EMA_MP_NDOF; ch++)
					for (int h = 1; h <= NH; h++) {
						int j = EMA_MP_NSTATE + 2 * (NH * ch + h - 1);
						mpfr_ptr P = r->Pk + (size_t)(k - 1) * EMA_MP_NDOF * NH +
							     NH * ch + h - 1;
						mpfr_sub(a.ang, y + j, cprev + j, MPFR_RNDN);
						mpfr_sub(a.ev, y + j + 1, cprev + j + 1, MPFR_RNDN);
						mpfr_hypot(P, a.ang, a.ev, MPFR_RNDN);
						mpfr_mul_2ui(P, P, 1, MPFR_RNDN);
						mpfr_div(P, P, a.Tb, MPFR_RNDN);
					}
			}
			for (size_t i = 0; i < dim; i++) {
				mpfr_set(yprev + i, y + i, MPFR_RNDN);
				mpfr_set(cprev + i, y + i, MPFR_RNDN);
			}
			mpfr_set(pa, pb, MPFR_RNDN);
			mpfr_add(pb, pb, a.Tb, MPFR_RNDN);
			if (k + 1 == K)
				mpfr_set(pb, a.tb, MPFR_RNDN);
		}
		ema_mp_vec_free(yprev, dim);
		ema_mp_vec_free(cprev, dim);
		mpfr_clears(pa, pb, (mpfr_ptr)0);
		if (rc)
			goto out;
	} else {
		ema_mp_tol tol = { rtol, atol };
		ema_mp_drive_opts o = {
			.t0 = t0, .t1 = t1,
			.h0 = 1e-6,
			.sample_rate = rs->window > 0 ? p->sample_rate : 0,
			.sample_end = tw,
			.on_sample = on_sample, .ctx = r
		};
		rc = ema_mp_gbs_drive(w, &a.sys, &tol, &o, y, &r->st);
		if (rc)
			goto out;
	}
	if (a.harm) {
		/* P_h = 2 |C + i S| / (K T_b) */
		mpfr_mul_ui(a.tmp, a.Tb, (unsigned long)rs->periods, MPFR_RNDN);
		for (int ch = 0; ch < EMA_MP_NDOF; ch++)
			for (int h = 1; h <= NH; h++) {
				int k = EMA_MP_NSTATE + 2 * (NH * ch + h - 1);
				mpfr_ptr P = r->P + NH * ch + h - 1;
				mpfr_hypot(P, y + k, y + k + 1, MPFR_RNDN);
				mpfr_mul_2ui(P, P, 1, MPFR_RNDN);
				mpfr_div(P, P, a.tmp, MPFR_RNDN);
			}
	}
out:
	r->wall = now() - t_start;
	ema_mp_gbs_free(w);
	ema_mp_model_free(m);
	ema_mp_vec_free(y, dim);
	mpfr_clears(t0, t1, tw, a.ta, a.tb, a.Tb, a.w1, a.ang, a.tmp, a.ev,
		    (mpfr_ptr)0);
	for (int h = 0; h <= NH; h++)
		mpfr_clears(a.c[h], a.s[h], (mpfr_ptr)0);
	return rc;
}

/* Decimal digits a precision can hold, less one guard digit. */
static int digits_cap(mpfr_prec_t prec)
{
	return (int)floor((double)prec * 0.30102999566398120) - 1;
}

/* |a - b| as a double (exponent range suffices for any difference here). */
static double absdiff(mpfr_srcptr a, mpfr_srcptr b, mpfr_ptr tmp)
{
	mpfr_sub(tmp, a, b, MPFR_RNDN);
	return fabs(mpfr_get_d(tmp, MPFR_RNDN));
}

/* v with its digits above the decimal place of the error bound e (> 0),
 * at most cap significant digits; "0" when no digit is certified. */
static void fmt_cert(char *buf, size_t n, mpfr_srcptr v, double e, int cap)
{
	long lv, pe, nd;

	if (mpfr_zero_p(v)) {
		snprintf(buf, n, "0");
		return;
	}
	lv = (long)floor(log10(fabs(mpfr_get_d(v, MPFR_RNDN))));
	nd = cap;
	if (e > 0) {
		pe = (long)floor(log10(e)) + 1;	/* first decimal place e can touch */
		nd = lv - pe + 1;
		if (nd > cap)
			nd = cap;
	}
	if (nd < 1) {
		snprintf(buf, n, "0");
		return;
	}
	mpfr_snprintf(buf, n, "%.*Re", (int)(nd - 1), v);
}

static json_t *stats_json(const run_out *r, const char *role)
{
	json_t *o = json_object();

	json_object_set_new(o, "role", json_string(role));
	json_object_set_new(o, "bits", json_integer((json_int_t)r->prec));
	json_object_set_new(o, "rtol", json_real(r->rtol));
	json_object_set_new(o, "steps", json_integer((json_int_t)r->st.steps));
	json_object_set_new(o, "rejected", json_integer((json_int_t)r->st.rejected));
	json_object_set_new(o, "rhs_evals", json_integer((json_int_t)r->st.rhs_evals));
	json_object_set_new(o, "sample_evals", json_integer((json_int_t)r->st.sample_evals));
	json_object_set_new(o, "events", json_integer((json_int_t)r->st.events));
	json_object_set_new(o, "contact_crossings", json_integer((json_int_t)r->st.crossings));
	json_object_set_new(o, "root_steps", json_integer((json_int_t)r->st.root_steps));
	json_object_set_new(o, "root_rhs_evals", json_integer((json_int_t)r->st.root_rhs_evals));
	json_object_set_new(o, "root_iter_max", json_integer(r->st.root_iter_max));
	json_object_set_new(o, "column_min", json_integer(r->st.k_min_used));
	json_object_set_new(o, "column_max", json_integer(r->st.k_max_used));
	json_object_set_new(o, "column_mean", json_real(r->st.k_mean));
	json_object_set_new(o, "h_min", json_real(r->st.h_min_used));
	json_object_set_new(o, "h_max", json_real(r->st.h_max_used));
	json_object_set_new(o, "equilibrium_residual_force_N", json_real(r->res_force));
	json_object_set_new(o, "equilibrium_residual_torque_Nm", json_real(r->res_torque));
	json_object_set_new(o, "equilibrium_newton_iterations", json_integer(r->newton));
	json_object_set_new(o, "wall_time_s", json_real(r->wall));
	return o;
}

static void usage(void)
{
	printf("usage: emaref reference [--config F] [--set section.key=value]...\n"
	       "         [--case normal|faulty] [--window S] [--periods K] [--settle S]\n"
	       "         [--bits B] [--rtol X] [--bits-check B2] [--rtol-check X2]\n"
	       "         [--params binary64|decimal] [--no-check] [--out DIR] [--name BASE]\n\n"
	       "Certified extended-precision reference solution (MPFR, Gragg-Bulirsch-Stoer).\n"
	       "  --case       normal (default) or faulty (model.fault=spall)\n"
	       "  --window S   samples t = n/f_s in [0, S) (default 2 T_b; 0 = none)\n"
	       "  --periods K  exact harmonics over [t_settle, t_settle + K T_b] (default:\n"
	       "               the whole periods after t_settle inside the window, if any)\n"
	       "  --settle S   t_settle (default simulation.t_settle)\n"
	       "  --bits B     working precision of the reference run (192)\n"
	       "  --rtol X     its tolerance (1e-30)\n"
	       "  --bits-check, --rtol-check  the check run (B + 64, X / 1e4)\n"
	       "  --params P   parameter set: binary64 (default; the double code's values,\n"
	       "               exactly) or decimal (decimal texts, derived quantities in MPFR)\n"
	       "  --no-check   one run, no certification (digit counts null)\n"
	       "  --out DIR    output directory (.)\n"
	       "  --name BASE  file names BASE.json, BASE-samples.csv (reference-<case>)\n"
	       "With --window 0 the run is driven period by period after t_settle and the\n"
	       "JSON also gives each period's harmonics and the state change per period.\n");
}

static int opt_value(int argc, char **argv, int *i, const char *name, const char **v)
{
	size_t n = strlen(name);

	if (strncmp(argv[*i], name, n) != 0)
		return 0;
	if (argv[*i][n] == '=') {
		*v = argv[*i] + n + 1;
		return 1;
	}
	if (argv[*i][n] != '\0')
		return 0;
	*v = *i + 1 < argc ? argv[++*i] : NULL;
	return 1;
}

static int parse_double(const char *s, double *x)
{
	char *end;
	if (!s || !*s)
		return -1;
	*x = strtod(s, &end);
	return *end || !isfinite(*x) ? -1 : 0;
}

int cli_reference(int argc, char **argv)
{
	cli_config cfg = { 0 };
	ema_params p;
	ema_derived d;
	const char *case_name = "normal", *out_dir = ".", *base = NULL;
	char base_buf[80];
	double window = -1, settle = -1, rtol = 1e-30, rtol2 = 0;
	long bits = 192, bits2 = 0, periods = -1;
	int check = 1, rc;
	enum ema_mp_paramset pset = EMA_MP_PARAMS_BINARY64;
	run_spec rs;
	run_out ra, rb;
	char cmdline[4096] = "emaref";
	double t_all = now();

	memset(&ra, 0, sizeof ra);
	memset(&rb, 0, sizeof rb);
	for (int i = 0; i < argc; i++) {	/* argv[0] is "reference" */
		size_t len = strlen(cmdline);
		snprintf(cmdline + len, sizeof cmdline - len, " %s", argv[i]);
	}
	for (int i = 1; i < argc; i++) {
		const char *v;
		int c;
		if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
			usage();
			return 0;
		}
		c = cli_config_option(&cfg, argc, argv, &i);
		if (c < 0)
			return 2;
		if (c > 0)
			continue;
		if (opt_value(argc, argv, &i, "--case", &v)) {
			if (!v || (strcmp(v, "normal") && strcmp(v, "faulty")))
				return cli_usage_error(CMD, "--case must be normal or faulty");
			case_name = v;
		} else if (opt_value(argc, argv, &i, "--window", &v)) {
			if (parse_double(v, &window) || window < 0)
				return cli_usage_error(CMD, "--window needs a time >= 0 s");
		} else if (opt_value(argc, argv, &i, "--settle", &v)) {
			if (parse_double(v, &settle) || settle < 0)
				return cli_usage_error(CMD, "--settle needs a time >= 0 s");
		} else if (opt_value(argc, argv, &i, "--periods", &v)) {
			double x;
			if (parse_double(v, &x) || x < 0 || x != floor(x) || x > 1e6)
				return cli_usage_error(CMD, "--periods needs a whole number >= 0");
			periods = (long)x;
		} else if (opt_value(argc, argv, &i, "--bits", &v)) {
			double x;
			if (parse_double(v, &x) || x < 64 || x > 4096 || x != floor(x))
				return cli_usage_error(CMD, "--bits must be a whole number in [64, 4096]");
			bits = (long)x;
		} else if (opt_value(argc, argv, &i, "--bits-check", &v)) {
			double x;
			if (parse_double(v, &x) || x < 64 || x > 8192 || x != floor(x))
				return cli_usage_error(CMD, "--bits-check must be a whole number in [64, 8192]");
			bits2 = (long)x;
		} else if (opt_value(argc, argv, &i, "--rtol", &v)) {
			if (parse_double(v, &rtol) || rtol <= 0 || rtol >= 1e-3)
				return cli_usage_error(CMD, "--rtol must be in (0, 1e-3)");
		} else if (opt_value(argc, argv, &i, "--rtol-check", &v)) {
			if (parse_double(v, &rtol2) || rtol2 <= 0 || rtol2 >= 1e-3)
				return cli_usage_error(CMD, "--rtol-check must be in (0, 1e-3)");
		} else if (opt_value(argc, argv, &i, "--params", &v)) {
			if (!v || ema_mp_paramset_parse(v, &pset))
				return cli_usage_error(CMD, "--params must be binary64 or decimal");
		} else if (!strcmp(argv[i], "--no-check")) {
			check = 0;
		} else if (opt_value(argc, argv, &i, "--out", &v)) {
			if (!v || !*v)
				return cli_usage_error(CMD, "--out needs a directory");
			out_dir = v;
		} else if (opt_value(argc, argv, &i, "--name", &v)) {
			if (!v || !*v || strchr(v, '/') || strlen(v) > 64)
				return cli_usage_error(CMD, "--name needs a file base name (no '/')");
			base = v;
		} else {
			return cli_usage_error(CMD, "unknown argument '%s'", argv[i]);
		}
	}
	if (!base) {
		snprintf(base_buf, sizeof base_buf, "reference-%s", case_name);
		base = base_buf;
	}
	if (!bits2)
		bits2 = bits + 64;
	if (!(rtol2 > 0))
		rtol2 = rtol * 1e-4;
	if (check && (bits2 <= bits || rtol2 >= rtol))
		return cli_usage_error(CMD, "the check run must tighten both: --bits-check %ld > "
				       "--bits %ld and --rtol-check %g < --rtol %g",
				       bits2, bits, rtol2, rtol);
	if (!strcmp(case_name, "faulty")) {
		if (cfg.nsets >= CLI_MAX_SETS)
			return cli_usage_error(CMD, "too many --set options");
		cfg.sets[cfg.nsets++] = "model.fault=spall";
	} else {
		if (cfg.nsets >= CLI_MAX_SETS)
			return cli_usage_error(CMD, "too many --set options");
		cfg.sets[cfg.nsets++] = "model.fault=none";
	}
	rc = cli_config_load(&cfg, &p, &d);
	if (rc)
		return cli_fail(CMD, rc);
	if (window < 0)
		window = 2 * d.T_b;
	if (settle < 0)
		settle = p.t_settle;
	if (periods < 0)
		periods = window > settle ? (long)floor((window - settle) / d.T_b) : 0;
	rs.window = window;
	rs.periods = (int)periods;
	rs.t_settle = settle;
	rs.set = pset;
	if (window == 0 && periods == 0)
		return cli_usage_error(CMD, "nothing to compute: --window 0 and no whole period "
				       "after t_settle (give --periods K)");

	rc = do_run(&p, &d, &rs, (mpfr_prec_t)bits, rtol, &ra);
	if (!rc && check)
		rc = do_run(&p, &d, &rs, (mpfr_prec_t)bits2, rtol2, &rb);
	if (rc) {
		run_out_free(&ra);
		run_out_free(&rb);
		return cli_fail(CMD, rc);
	}
	if (check && ra.ns != rb.ns) {
		run_out_free(&ra);
		run_out_free(&rb);
		return cli_fail(CMD, EMA_ERROR(EMA_ETOL, "reference: the runs gave %zu and %zu samples",
					       ra.ns, rb.ns));
	}

	{
		const run_out *best = check ? &rb : &ra;
		int cap = digits_cap((mpfr_prec_t)bits);
		double err[NQ], smax[NQ];
		int dig[NQ];
		double perr[EMA_MP_NDOF * NH];
		mpfr_t tmp;
		json_t *root = json_object(), *js, *jd, *jm, *jh, *je, *jx, *jc, *runs;
		char path[4200], name[96], buf[256];
		char *text;
		ema_out o;

		mpfr_init2(tmp, best->prec + 64);
		for (int q = 0; q < NQ; q++) {
			err[q] = 0;
			smax[q] = 0;
			for (size_t n = 0; n < best->ns; n++) {
				mpfr_srcptr b = best->samp + NQ * n + q;
				smax[q] = fmax(smax[q], fabs(mpfr_get_d(b, MPFR_RNDN)));
				if (check)
					err[q] = fmax(err[q], absdiff(ra.samp + NQ * n + q, b, tmp));
			}
			if (!check || best->ns == 0)
				dig[q] = -1;
			else if (err[q] == 0 || smax[q] == 0)
				dig[q] = cap;
			else {
				dig[q] = (int)floor(-log10(err[q] / smax[q]));
				if (dig[q] > cap)
					dig[q] = cap;
			}
		}
		for (int k = 0; k < EMA_MP_NDOF * NH; k++)
			perr[k] = check && periods > 0 ? absdiff(ra.P + k, best->P + k, tmp) : 0;

		/* samples CSV */
		if (best->ns > 0) {
			rc = ema_mkdir_p(out_dir);
			if (!rc) {
				snprintf(name, sizeof name, "%s-samples.csv", base);
				rc = ema_path_join(path, sizeof path, out_dir, name);
			}
			if (!rc)
				rc = ema_out_open(&o, path);
			if (rc) {
				mpfr_clear(tmp);
				json_decref(root);
				run_out_free(&ra);
				run_out_free(&rb);
				return cli_fail(CMD, rc);
			}
			fprintf(o.f, "# %s samples; co-moving frame (MODEL_SPEC §1); SI units; "
				"decimal columns carry only certified digits, *_f64 the nearest double\n",
				SCHEMA);
			fprintf(o.f, "n,t");
			for (int q = 0; q < NQ; q++) {
				quantity_name(q, name, sizeof name);
				fprintf(o.f, ",%s", name);
			}
			for (int q = 0; q < NQ; q++) {
				quantity_name(q, name, sizeof name);
				fprintf(o.f, ",%s_f64", name);
			}
			fputc('\n', o.f);
			for (size_t n = 0; n < best->ns; n++) {
				fprintf(o.f, "%zu,%.17g", n, (double)n / p.sample_rate);
				for (int q = 0; q < NQ; q++) {
					fmt_cert(buf, sizeof buf, best->samp + NQ * n + q,
						 check ? err[q] : 0, check ? cap : digits_cap((mpfr_prec_t)bits) / 2);
					fprintf(o.f, ",%s", buf);
				}
				for (int q = 0; q < NQ; q++)
					fprintf(o.f, ",%.17g", mpfr_get_d(best->samp + NQ * n + q, MPFR_RNDN));
				fputc('\n', o.f);
			}
			rc = ema_out_commit(&o);
			if (rc) {
				mpfr_clear(tmp);
				json_decref(root);
				run_out_free(&ra);
				run_out_free(&rb);
				return cli_fail(CMD, rc);
			}
		}

		json_object_set_new(root, "schema", json_string(SCHEMA));
		json_object_set_new(root, "command", json_string(cmdline));
		json_object_set_new(root, "case", json_string(case_name));
		json_object_set_new(root, "parameter_set",
				    json_string(ema_mp_paramset_name(pset)));
		json_object_set_new(root, "parameter_set_note", json_string(
			pset == EMA_MP_PARAMS_DECIMAL ?
			"decimal: every primary parameter from its decimal text (the shortest "
			"decimal that reads back to the double, as in params; the user's text "
			"when it had at most 15 significant digits) by mpfr_set_str at working "
			"precision; the defaults contact_angle = pi/4 and return_tube_angle = "
			"4 pi/5 exactly (mpfr_const_pi); every derived quantity, the preloads, "
			"T_m0 and the event phases recomputed in MPFR, k_n of MODEL_SPEC 3.1 by "
			"AGM elliptic integrals and bisection; event times, ball angles and all "
			"arithmetic in MPFR. The params object holds the double values." :
			"binary64: every parameter and derived quantity exactly as the double code "
			"holds it (ema_params_derive), converted with mpfr_set_d; event times, ball "
			"angles and all arithmetic in MPFR"));
		json_object_set_new(root, "frame", json_string(
			"co-moving (MODEL_SPEC 1): z_n, theta_s, theta_m are the tilde variables; add "
			"eta*omega_s*t, omega_s*t, omega_s*t for absolute positions"));
		json_object_set_new(root, "integrator", json_pack("{s:s, s:s, s:s}",
			"name", "mpfr-gbs", "method",
			"Gragg-Bulirsch-Stoer extrapolation, ODEX order and step control (HNW I II.9)",
			"sequence", "2,4,6,8,..."));
		{
			json_t *pj = ema_params_json(&p, &d);
			if (pj)
				json_object_set_new(root, "params", pj);
		}
		runs = json_array();
		json_array_append_new(runs, stats_json(&ra, "reference"));
		if (check)
			json_array_append_new(runs, stats_json(&rb, "check"));
		json_object_set_new(root, "runs", runs);
		json_object_set_new(root, "certification", json_string(check ?
			"values are printed from the check run with only the digits on which it agrees "
			"with the reference run: per sampled quantity the largest difference over the "
			"window fixes the last decimal place; per harmonic its own difference" :
			"not certified (--no-check)"));

		js = json_object();
		json_object_set_new(js, "file", best->ns ? json_string(
			strrchr(path, '/') ? strrchr(path, '/') + 1 : path) : json_null());
		json_object_set_new(js, "window_s", json_real(window));
		json_object_set_new(js, "sample_rate_Hz", json_real(p.sample_rate));
		json_object_set_new(js, "count", json_integer((json_int_t)best->ns));
		jd = json_object();
		jm = json_object();
		for (int q = 0; q < NQ; q++) {
			quantity_name(q, name, sizeof name);
			json_object_set_new(jd, name, dig[q] >= 0 ? json_integer(dig[q]) : json_null());
			json_object_set_new(jm, name, check ? json_real(err[q]) : json_null());
		}
		json_object_set_new(js, "certified_digits", jd);
		json_object_set_new(js, "max_abs_difference", jm);
		json_object_set_new(root, "samples", js);

		jh = json_object();
		json_object_set_new(jh, "method", json_string(
			"Fourier integrals of each acceleration as extra ODE components over "
			"[t_settle, t_settle + K T_b], T_b = theta/omega_bs; P_h = 2|C + iS|/(K T_b)"));
		json_object_set_new(jh, "t_settle_s", json_real(settle));
		json_object_set_new(jh, "periods", json_integer(periods));
		json_object_set_new(jh, "T_b_s", json_real(d.theta / d.omega_bs));
		je = json_object();
		jx = json_object();
		jc = json_object();
		if (periods > 0) {
			for (int ch = 0; ch < EMA_MP_NDOF; ch++) {
				json_t *a1 = json_array(), *a2 = json_array(), *a3 = json_array();
				for (int h = 0; h < NH; h++) {
					mpfr_srcptr P = best->P + NH * ch + h;
					double pv = mpfr_get_d(P, MPFR_RNDN);
					int dg = cap;
					if (check && perr[NH * ch + h] > 0 && pv != 0) {
						dg = (int)floor(-log10(perr[NH * ch + h] / fabs(pv)));
						if (dg > cap)
							dg = cap;
					}
					fmt_cert(buf, sizeof buf, P, check ? perr[NH * ch + h] : 0,
						 check ? cap : cap / 2);
					json_array_append_new(a1, json_real(pv));
					json_array_append_new(a2, json_string(buf));
					json_array_append_new(a3, check ? json_integer(dg) : json_null());
				}
				json_object_set_new(je, chan[ch], a1);
				json_object_set_new(jx, chan[ch], a2);
				json_object_set_new(jc, chan[ch], a3);
			}
		}
		if (periods > 0 && best->nper > 0) {
			/* each period's harmonics and the state change over it */
			json_t *pp = json_object(), *ds = json_array(), *pe = json_object(),
			       *pd = json_object();
			int K = best->nper;
			for (int k = 0; k < K; k++)
				json_array_append_new(ds, json_real(best->dstate[k]));
			for (int ch = 0; ch < EMA_MP_NDOF; ch++) {
				json_t *rows = json_array(), *dg = json_array();
				for (int k = 0; k < K; k++) {
					json_t *row = json_array();
					for (int h = 0; h < NH; h++)
						json_array_append_new(row, json_real(mpfr_get_d(
							best->Pk + (size_t)k * EMA_MP_NDOF * NH + NH * ch + h,
							MPFR_RNDN)));
					json_array_append_new(rows, row);
				}
				for (int h = 0; K >= 2 && h < NH; h++) {
					mpfr_srcptr A = best->Pk + (size_t)(K - 1) * EMA_MP_NDOF * NH + NH * ch + h;
					mpfr_srcptr B = best->Pk + (size_t)(K - 2) * EMA_MP_NDOF * NH + NH * ch + h;
					double e = absdiff(A, B, tmp), v = fabs(mpfr_get_d(A, MPFR_RNDN));
					int dd = e > 0 && v > 0 ? (int)floor(-log10(e / v)) : cap;
					json_array_append_new(dg, json_integer(dd > cap ? cap : dd));
				}
				json_object_set_new(pe, chan[ch], rows);
				json_object_set_new(pd, chan[ch], dg);
			}
			json_object_set_new(pp, "note", json_string(
				"period k covers [t_settle + (k-1) T_b, t_settle + k T_b]; state_change = "
				"max of |u(end) - u(start)| / scale (ema_mp_model_scales) over u = x_s, "
				"x_n, y_s, y_n, z_s, delta_z = z~_n - z_s - eta theta~_s, theta~_s - "
				"theta~_m and their velocities (the undamped free rotation is left out); "
				"periodicity_digits = "
				"-log10 of the relative change of P_h between the last two periods"));
			json_object_set_new(pp, "state_change", ds);
			json_object_set_new(pp, "exact", pe);
			json_object_set_new(pp, "periodicity_digits", pd);
			json_object_set_new(jh, "per_period", pp);
		}
		json_object_set_new(jh, "exact", je);
		json_object_set_new(jh, "exact_decimal", jx);
		json_object_set_new(jh, "certified_digits", jc);
		json_object_set_new(root, "harmonics", jh);
		json_object_set_new(root, "wall_time_s", json_real(now() - t_all));

		text = json_dumps(root, JSON_INDENT(2) | JSON_REAL_PRECISION(17));
		json_decref(root);
		mpfr_clear(tmp);
		rc = text ? 0 : EMA_ERROR(EMA_ENOMEM, "reference: out of memory");
		if (!rc)
			rc = ema_mkdir_p(out_dir);
		if (!rc) {
			snprintf(name, sizeof name, "%s.json", base);
			rc = ema_path_join(path, sizeof path, out_dir, name);
		}
		if (!rc) {
			size_t len = strlen(text);
			char *t2 = malloc(len + 2);
			if (t2) {
				memcpy(t2, text, len);
				t2[len] = '\n';
				t2[len + 1] = '\0';
				rc = ema_out_write_string(path, t2);
				free(t2);
			} else {
				rc = EMA_ERROR(EMA_ENOMEM, "reference: out of memory");
			}
		}
		free(text);
		if (!rc)
			printf("emaref reference: wrote %s (%zu samples, %ld periods of harmonics, "
			       "%.1f s)\n", path, best->ns, periods, now() - t_all);
	}
	run_out_free(&ra);
	run_out_free(&rb);
	return rc ? cli_fail(CMD, rc) : 0;
}
