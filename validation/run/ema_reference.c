/* ema_reference.c - the two runs of a certified reference solution and
 * their certification (ema_reference.h).
 *
 * Structure: the model's MPFR system is wrapped with the Fourier
 * integrals of the accelerations appended (ema_mp_quad of ema_quad.h: 48
 * quadrature components whose derivative is the integrand inside the
 * window [t_a, t_b] and 0 outside, decided per segment since both ends
 * are stops), integrated by the spec's MPFR stepper through ema_mp_drive
 * (solvers/ema_mp_ode.h) in one piece, or, for harmonics only, piece by
 * piece ([0, t_a], then each period).  The tolerance of every component
 * is rtol times its scale (ema_mp_model_scales, the rule of ema_scales.h
 * shared with the double model); a Fourier integral (acceleration x
 * time) has its channel's velocity scale.
 *
 * The state change over a period is measured on the gauge-free state:
 * the free rotation (theta_s = theta_m, z_n = eta theta_s, undamped) is
 * left out, i.e. delta_z = z~_n - z_s - eta theta~_s and theta~_s -
 * theta~_m replace z~_n and theta~_s, and theta~_m is skipped.
 */
#include "ema_reference.h"
#include "ema_limits.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "ema_error.h"
#include "ema_model.h"	/* ema_channel_names */
#include "ema_mp_gbs.h"
#include "ema_quad.h"

#define NQ EMA_REF_NQ
#define NH EMA_REF_NH
/* state indices within a block of EMA_MP_NDOF (positions or velocities) */
#define I_ZS 4
#define I_ZN 5
#define I_THS 6
#define I_THM 7

void ema_reference_quantity(int q, char *buf, size_t n)
{
	snprintf(buf, n, "%s%s", q < 8 ? "" : q < 16 ? "v_" : "a_",
		 ema_channel_names[q % 8]);
}

double ema_reference_clock(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int on_sample(void *ctx, mpfr_srcptr t, mpfr_srcptr y, mpfr_srcptr f)
{
	ema_ref_run *r = ctx;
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
void ema_reference_format(char *buf, size_t n, mpfr_srcptr v, double e, int cap)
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

static void run_free(ema_ref_run *r)
{
	ema_mp_vec_free(r->samp, r->cap * NQ);
	ema_mp_vec_free(r->P, EMA_MP_NDOF * NH);
	ema_mp_vec_free(r->Pk, (size_t)r->nper * EMA_MP_NDOF * NH);
	free(r->dstate);
	r->samp = r->P = r->Pk = NULL;
	r->dstate = NULL;
}

void ema_reference_free(ema_reference *r)
{
	if (!r)
		return;
	run_free(&r->ra);
	run_free(&r->rb);
}

static int do_run(const ema_params *p, const ema_derived *d, const ema_ref_spec *rs,
		  const ema_mp_stepper_type *type, mpfr_prec_t prec, double rtol,
		  ema_ref_run *r)
{
	ema_mp_model *m = NULL;
		ema_mp_quad q;
	const ema_mp_system *sys;
	int harm;
	mpfr_ptr y = NULL;
	mpfr_t t0, t1, tw, Tb, eta, u, v, tmp;
	double scale[EMA_MP_NSTATE], atol[EMA_MP_QUAD_DIM];
	size_t dim;
	int rc;
	double t_start = ema_reference_clock();

	memset(r, 0, sizeof *r);
	r->prec = prec;
	r->rtol = rtol;
	/* bounded before the cast (ema_limits.h) */
	if (rs->window > 0 &&
	    (rc = ema_sample_count(rs->window, p->sample_rate, "reference", &r->cap)))
		return rc;
	r->samp = ema_mp_vec_new(r->cap * NQ, prec);
	r->P = ema_mp_vec_new(EMA_MP_NDOF * NH, prec);
	memset(&q, 0, sizeof q);
	harm = rs->periods > 0;
	dim = harm ? EMA_MP_QUAD_DIM : EMA_MP_NSTATE;
	mpfr_inits2(prec, t0, t1, tw, Tb, eta, u, v, tmp, (mpfr_ptr)0);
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
	/* T_b = theta / omega_bs of the chosen parameter set, in MPFR (the
	 * problem's period, not the double T_b: ema_mp_model.c) */
	ema_mp_model_value(m, "T_b", Tb);
	ema_mp_model_value(m, "eta", eta);
	sys = ema_mp_model_system(m);
	if (harm) {
		/* the Fourier integrals appended (ema_quad.h), window
		 * [t_settle, t_settle + K T_b] */
		rc = ema_mp_quad_init(&q, type, sys, prec, rs->t_settle, Tb, rs->periods);
		if (rc)
			goto out;
		sys = &q.sys;
	}
	mpfr_set_zero(t0, 1);
	mpfr_set_d(tw, rs->window, MPFR_RNDN);
	mpfr_set(t1, tw, MPFR_RNDN);
	if (harm && mpfr_less_p(t1, q.tb))
		mpfr_set(t1, q.tb, MPFR_RNDN);
	if (harm && rs->window <= rs->t_settle) {
		/* harmonics only: drive in pieces [0, t_a], then period by period,
		 * to record each period's harmonics and the state change over it
		 * (periodicity of the steady state) */
		ema_tol tol = { rtol, atol };
		ema_stats sp;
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
			mpfr_set(pb, q.ta, MPFR_RNDN);
		}
		for (int k = 0; !rc && k <= K; k++) {
			ema_mp_drive_opts o = { .t0 = pa, .t1 = pb, .h0 = 1e-6 };
			if (mpfr_less_p(pa, pb)) {
				rc = ema_mp_drive(type, sys, &tol, &o, y, &sp);
				if (rc)
					break;
				ema_stats_add(&r->st, &sp);
			}
			if (k > 0) {
				double dm = 0;
				for (int i = 0; i < EMA_MP_NSTATE; i++) {
					int b = i < EMA_MP_NDOF ? 0 : EMA_MP_NDOF, j = i - b;
					if (j == I_THM)
						continue;
					mpfr_sub(tmp, y + i, yprev + i, MPFR_RNDN);
					/* the free rotation (theta_s = theta_m, z_n = eta
					 * theta_s, undamped) is a gauge: use delta_z =
					 * z~_n - z_s - eta theta~_s and theta~_s - theta~_m */
					if (j == I_ZN) {
						mpfr_sub(u, y + b + I_ZS, yprev + b + I_ZS, MPFR_RNDN);
						mpfr_sub(tmp, tmp, u, MPFR_RNDN);
						mpfr_sub(u, y + b + I_THS, yprev + b + I_THS, MPFR_RNDN);
						mpfr_mul(u, u, eta, MPFR_RNDN);
						mpfr_sub(tmp, tmp, u, MPFR_RNDN);
					} else if (j == I_THS) {
						mpfr_sub(u, y + b + I_THM, yprev + b + I_THM, MPFR_RNDN);
						mpfr_sub(tmp, tmp, u, MPFR_RNDN);
					}
					dm = fmax(dm, fabs(mpfr_get_d(tmp, MPFR_RNDN)) / scale[i]);
				}
				r->dstate[k - 1] = dm;
				for (int ch = 0; ch < EMA_MP_NDOF; ch++)
					for (int h = 1; h <= NH; h++) {
						size_t j = EMA_MP_NSTATE + ema_quad_index(ch, h - 1);
						mpfr_ptr P = r->Pk + (size_t)(k - 1) * EMA_MP_NDOF * NH +
							     NH * ch + h - 1;
						mpfr_sub(u, y + j, cprev + j, MPFR_RNDN);
						mpfr_sub(v, y + j + 1, cprev + j + 1, MPFR_RNDN);
						mpfr_hypot(P, u, v, MPFR_RNDN);
						mpfr_mul_2ui(P, P, 1, MPFR_RNDN);
						mpfr_div(P, P, Tb, MPFR_RNDN);
					}
			}
			for (size_t i = 0; i < dim; i++) {
				mpfr_set(yprev + i, y + i, MPFR_RNDN);
				mpfr_set(cprev + i, y + i, MPFR_RNDN);
			}
			mpfr_set(pa, pb, MPFR_RNDN);
			mpfr_add(pb, pb, Tb, MPFR_RNDN);
			if (k + 1 == K)
				mpfr_set(pb, q.tb, MPFR_RNDN);
		}
		ema_mp_vec_free(yprev, dim);
		ema_mp_vec_free(cprev, dim);
		mpfr_clears(pa, pb, (mpfr_ptr)0);
		if (rc)
			goto out;
	} else {
		ema_tol tol = { rtol, atol };
		ema_mp_drive_opts o = {
			.t0 = t0, .t1 = t1,
			.h0 = 1e-6,
			.sample_rate = rs->window > 0 ? p->sample_rate : 0,
			.sample_end = tw,
			.on_sample = on_sample, .ctx = r
		};
		rc = ema_mp_drive(type, sys, &tol, &o, y, &r->st);
		if (rc)
			goto out;
	}
	if (harm) {
		/* P_h = 2 |C + i S| / (K T_b) */
		mpfr_mul_ui(tmp, Tb, (unsigned long)rs->periods, MPFR_RNDN);
		for (int ch = 0; ch < EMA_MP_NDOF; ch++)
			for (int h = 1; h <= NH; h++) {
				size_t k = EMA_MP_NSTATE + ema_quad_index(ch, h - 1);
				mpfr_ptr P = r->P + NH * ch + h - 1;
				mpfr_hypot(P, y + k, y + k + 1, MPFR_RNDN);
				mpfr_mul_2ui(P, P, 1, MPFR_RNDN);
				mpfr_div(P, P, tmp, MPFR_RNDN);
			}
	}
out:
	r->wall = ema_reference_clock() - t_start;
	ema_mp_quad_clear(&q);
	ema_mp_model_free(m);
	ema_mp_vec_free(y, dim);
	mpfr_clears(t0, t1, tw, Tb, eta, u, v, tmp, (mpfr_ptr)0);
	return rc;
}

int ema_reference_compute(const ema_params *p, const ema_derived *d,
			  const ema_ref_spec *s, ema_reference *r)
{
	const ema_mp_stepper_type *type = s->type ? s->type : &ema_mp_gbs_type;
	const int check = s->check;
	const ema_ref_run *best;
	mpfr_t tmp;
	int rc;

	memset(r, 0, sizeof *r);
	r->spec = *s;
	if (s->window < 0 || s->periods < 0 || s->t_settle < 0)
		return EMA_ERROR(EMA_ECONFIG, "reference: window %g s, periods %d and "
				 "t_settle %g s must not be negative", s->window,
				 s->periods, s->t_settle);
	if (s->window == 0 && s->periods == 0)
		return EMA_ERROR(EMA_ECONFIG, "reference: nothing to compute: window 0 "
				 "and no whole period after t_settle");
	if (check && (s->bits_check <= s->bits || s->rtol_check >= s->rtol))
		return EMA_ERROR(EMA_ECONFIG, "reference: the check run must tighten "
				 "both: bits_check %ld > bits %ld and rtol_check %g < rtol %g",
				 s->bits_check, s->bits, s->rtol_check, s->rtol);
	rc = do_run(p, d, s, type, (mpfr_prec_t)s->bits, s->rtol, &r->ra);
	if (!rc && check)
		rc = do_run(p, d, s, type, (mpfr_prec_t)s->bits_check, s->rtol_check, &r->rb);
	if (rc)
		return rc;
	if (check && r->ra.ns != r->rb.ns)
		return EMA_ERROR(EMA_ETOL, "reference: the runs gave %zu and %zu samples",
				 r->ra.ns, r->rb.ns);
	best = r->best = check ? &r->rb : &r->ra;
	r->cap = digits_cap((mpfr_prec_t)s->bits);
	mpfr_init2(tmp, best->prec + 64);
	for (int q = 0; q < NQ; q++) {
		r->err[q] = 0;
		r->smax[q] = 0;
		for (size_t n = 0; n < best->ns; n++) {
			mpfr_srcptr b = best->samp + NQ * n + q;
			r->smax[q] = fmax(r->smax[q], fabs(mpfr_get_d(b, MPFR_RNDN)));
			if (check)
				r->err[q] = fmax(r->err[q], absdiff(r->ra.samp + NQ * n + q, b, tmp));
		}
		if (!check || best->ns == 0)
			r->digits[q] = -1;
		else if (r->err[q] == 0 || r->smax[q] == 0)
			r->digits[q] = r->cap;
		else {
			r->digits[q] = (int)floor(-log10(r->err[q] / r->smax[q]));
			if (r->digits[q] > r->cap)
				r->digits[q] = r->cap;
		}
	}
	for (int k = 0; k < EMA_MP_NDOF * NH; k++) {
		double pv = s->periods > 0 ? mpfr_get_d(best->P + k, MPFR_RNDN) : 0;
		int dg = r->cap;
		r->perr[k] = check && s->periods > 0 ? absdiff(r->ra.P + k, best->P + k, tmp) : 0;
		if (check && r->perr[k] > 0 && pv != 0) {
			dg = (int)floor(-log10(r->perr[k] / fabs(pv)));
			if (dg > r->cap)
				dg = r->cap;
		}
		r->hdigits[k] = check && s->periods > 0 ? dg : -1;
	}
	mpfr_clear(tmp);
	return 0;
}
