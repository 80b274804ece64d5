/* verify_quantities.c - the published quantities of the verification
 * report (verify_internal.h): exact and FFT-peak harmonics P1..P3 of the
 * eight channels, normal and faulty, and FC, of one run; Roache's GCI;
 * the shipped MPFR per-period harmonics. */
#include "verify_internal.h"

#include "ema_error.h"
#include "ema_jitter.h"
#include "ema_results.h"
#include "ema_spec.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

void ema_vf_qname(int q, char *buf, size_t n)
{
	if (q < NQ_H)
		snprintf(buf, n, "%s %s P%d", q < NQ_H / 2 ? "normal" : "faulty",
			 ema_channel_names[(q % (NQ_H / 2)) / EMA_NHARM], q % EMA_NHARM + 1);
	else
		snprintf(buf, n, "FC %s", ema_channel_names[q - NQ_H]);
}

int ema_vf_quantities(vctx *v, const char *method, double rtol, double t_end, int K, qset *Q,
		      double *work)
{
	return ema_vf_quantities_jit(v, method, rtol, t_end, K, 0, 0, Q, work);
}

int ema_vf_floor(vctx *v, const char *method, double rtol, double t_end, int K, const qset *Q0,
		 double *R, double *Rf)
{
	double x[EMA_JITTER_RUNS][NQ_ALL], y[EMA_JITTER_RUNS][NQ_ALL], work;
	qset Q;
	int rc;

	for (int k = 0; k < EMA_JITTER_RUNS; k++) {
		if ((rc = ema_vf_quantities_jit(v, method, rtol, t_end, K, EMA_JITTER_ULPS,
						(unsigned long)k + 1, &Q, &work)))
			return rc;
		memcpy(x[k], Q.exact, sizeof x[k]);
		memcpy(y[k], Q.fft, sizeof y[k]);
	}
	for (int q = 0; q < NQ_ALL; q++) {
		double a[EMA_JITTER_RUNS], b[EMA_JITTER_RUNS];
		for (int k = 0; k < EMA_JITTER_RUNS; k++) {
			a[k] = x[k][q];
			b[k] = y[k][q];
		}
		R[q] = ema_jitter_floor(Q0->exact[q], a, EMA_JITTER_RUNS);
		Rf[q] = ema_jitter_floor(Q0->fft[q], b, EMA_JITTER_RUNS);
	}
	return 0;
}

int ema_vf_quantities_jit(vctx *v, const char *method, double rtol, double t_end, int K,
			  double ulps, unsigned long seed, qset *Q, double *work)
{
	ema_case c[2];
	int rc;

	*work = 0;
	for (int f = 0; f < 2; f++) {
		double P[EMA_NDOF][EMA_NHARM];
		ema_fft_opts fo = { EMA_SPEC_RECT, 2.0, v->p.t_settle };
		if ((rc = ema_vf_run_case(&v->p, method, rtol, f, t_end, K, 1, ulps, seed, &c[f])) ||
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

/* How u_num was formed (ema_vf_gci()). */
const char *const ema_vf_gci_how[] = {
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
void ema_vf_gci(const double *f, int n, double r, double *p, double *fext, double *u, int *how)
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
 * u (|P| 10^-agreeing digits, at least the rounding to double), FC from
 * them; the window's t_settle and K.  Returns 0, or EMA_EIO when a file
 * is missing (the caller leaves the ground truth out). */
int ema_vf_mp_harmonics(vctx *v, qset *Q, double *u, double *ts, int *K)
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
			json_t *ad = json_object_get(h, "agreeing_digits");
			json_t *dg = json_object_get(ad ? ad : json_object_get(h, "certified_digits"),
						     ema_channel_names[ch]);	/* the old key */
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
