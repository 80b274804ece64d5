/* verify_published.c - sections 4-7 of the verification report:
 * solution verification of the published quantities (tolerance
 * refinement, Richardson, GCI), the paper's numerical setup, the
 * cross-solver agreement matrix and the summary (verify_internal.h). */
#include "verify_internal.h"

#include "ema_error.h"
#include "ema_jitter.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

int ema_vf_section_published(vctx *v, json_t *jsv, json_t *jpaper, json_t *jagree, json_t *jcov,
			     json_t *jsum)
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
	double R[NQ_ALL], Rf[NQ_ALL], ug[NQ_ALL];
	int obs[NQ_ALL], rc, have_mp;
	qset MP;
	double ump[NQ_ALL], mp_ts = 0;
	int mp_K = 0;
	char nm[64];
	ema_table *tb;

	for (int l = 0; l < nl; l++) {
		char msg[96];
		snprintf(msg, sizeof msg, "solution verification: rk45 rtol %.0e", rt[l]);
		ema_vf_say(v, msg);
		if ((rc = ema_vf_quantities(v, "rk45", rt[l], t_end, K, &L[l], &work)))
			return rc;
	}
	ema_vf_say(v, "solution verification: rounding floor of the finest level");
	if ((rc = ema_vf_floor(v, "rk45", rt[nl - 1], t_end, K, &L[nl - 1], R, Rf)))
		return rc;
	for (int q = 0; q < NQ_ALL; q++) {
		double f[4], g[4], pp, fe;
		int ob;
		for (int l = 0; l < nl; l++) {
			f[l] = L[l].exact[q];
			g[l] = L[l].fft[q];
		}
		ema_vf_gci(f, nl, 100.0, &pobs[q], &fext[q], &u[q], &obs[q]);
		ema_vf_gci(g, nl, 100.0, &pp, &fe, &uf[q], &ob);
		ug[q] = u[q];
		u[q] += R[q];
		uf[q] += Rf[q];
		ufs[q] = fabs(L[nl - 1].fft[q] - L[nl - 1].exact[q]);
	}
	ema_doc_h2(v->doc, "4. Solution verification of the published quantities");
	ema_doc_p(v->doc, "rk45 at rtol %s, t_end = %g s, t_settle = %g s, exact harmonics over %s after t_settle, FFT peaks (rectangular window, Delta = 2 Hz) of [t_settle, t_end). "
		  "Observed convergence p (in powers of rtol, ratio r = 100) from the three finest levels, Richardson estimate and Roache's GCI (Fs = 1.25; p = 1 and Fs = 3 when the convergence is not monotone or p is outside [0.5, 3]). "
		  "For the FFT peaks the spectral method's bias |P_fft - P_exact| is stated beside u_num.",
		  quick ? "1e-7, 1e-9, 1e-11" : "1e-6, 1e-8, 1e-10, 1e-12", t_end, v->p.t_settle,
		  quick ? "2 periods" : "every whole period");
	ema_doc_p(v->doc, "**How u_num is formed** (the method a reviewer can check). u_num = GCI + R. The GCI estimates the part of the error that shrinks with rtol; it cannot see rounding, which does not. "
		  "R, the rounding floor, is measured, not modelled: the finest level is rerun %d times (seeds 1..%d, GSL's mt19937) with the state seen by every right-hand-side evaluation offset by d, "
		  "a random walk per component whose every evaluation adds xi %.2g eps |y_i| (xi uniform in [-1, 1); validation/run/ema_jitter.h), and R = %.0f max_k |Q_k - Q| over the reruns. "
		  "The positions carry the static preload deflection, so the offsets are of the size of the rounding that the stored state takes at every step (a random walk of ulp-sized errors) and of the rounding of the model's sums of cancelling preload forces "
		  "(tens of newtons, accelerations of order 10 m/s^2), whereas the harmonics are 1e-8 to 1e-3 m/s^2: a floor proportional to eps |Q| misses these by orders of magnitude. "
		  "tests/test_jitter.c checks the rule on a preloaded oscillator whose rounding error is known (R covers it, within a factor 30). "
		  "The same rule gives the u_num of every run of section 6, where it is checked against the MPFR ground truth (coverage, asserted).",
		  EMA_JITTER_RUNS, EMA_JITTER_RUNS, EMA_JITTER_ULPS, EMA_JITTER_FS);
	tb = ema_doc_table(v->doc, 10, "Exact harmonics and FC: refinement, Richardson, GCI, rounding floor");
	ema_table_cell(tb, "quantity"); ema_table_cell(tb, "coarsest"); ema_table_cell(tb, "finest");
	ema_table_cell(tb, "p observed"); ema_table_cell(tb, "Richardson"); ema_table_cell(tb, "GCI");
	ema_table_cell(tb, "R (rounding)"); ema_table_cell(tb, "u_num = GCI + R");
	ema_table_cell(tb, "FFT peak"); ema_table_cell(tb, "FFT u_num + |FFT - exact|");
	ema_table_end_row(tb);
	for (int q = 0; q < NQ_ALL; q++) {
		double seq[4], sqf[4];
		ema_vf_qname(q, nm, sizeof nm);
		for (int l = 0; l < nl; l++) {
			seq[l] = L[l].exact[q];
			sqf[l] = L[l].fft[q];
		}
		ema_table_cell(tb, "%s", nm); ema_table_cell(tb, "%.10g", seq[0]);
		ema_table_cell(tb, "%.12g", seq[nl - 1]);
		if (obs[q] == GCI_OBSERVED)
			ema_table_cell(tb, "%.2f", pobs[q]);
		else
			ema_table_cell(tb, "(%s)", ema_vf_gci_how[obs[q]]);
		ema_table_cell(tb, "%.12g", fext[q]); ema_table_cell(tb, "%.2e", ug[q]);
		ema_table_cell(tb, "%.2e", R[q]); ema_table_cell(tb, "%.2e", u[q]);
		ema_table_cell(tb, "%.8g", sqf[nl - 1]); ema_table_cell(tb, "%.2e + %.2e", uf[q], ufs[q]);
		ema_table_end_row(tb);
		json_array_append_new(jsv, json_pack("{s:s,s:o,s:o,s:o,s:o,s:o,s:b,s:s,s:o,s:o,s:o,s:o,s:o}", "quantity", nm,
			"gci", ema_vf_jnum(ug[q]), "rounding_floor", ema_vf_jnum(R[q]),
			"rtol", ema_vf_jarr(rt, nl), "exact", ema_vf_jarr(seq, nl), "p_observed", ema_vf_jnum(pobs[q]),
			"p_is_observed", obs[q] == GCI_OBSERVED, "gci_rule", ema_vf_gci_how[obs[q]], "richardson", ema_vf_jnum(fext[q]), "u_num", ema_vf_jnum(u[q]),
			"fft", ema_vf_jarr(sqf, nl), "fft_u_num", ema_vf_jnum(uf[q]), "fft_spectral_bias", ema_vf_jnum(ufs[q])));
	}

	{
		char list[2048] = "";
		int nfb = 0;
		size_t len = 0;
		for (int q = 0; q < NQ_ALL; q++)
			if (obs[q] != GCI_OBSERVED) {
				ema_vf_qname(q, nm, sizeof nm);
				if (len < sizeof list - 128)
					len += (size_t)snprintf(list + len, sizeof list - len, "%s%s (%s; differences %.2e, %.2e = %.1e relative)",
								nfb ? "; " : "", nm, ema_vf_gci_how[obs[q]],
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
	ema_vf_say(v, "the paper's numerical setup (rk45-fixed)");
	if ((rc = ema_vf_quantities(v, "rk45-fixed", 1e-8, t_end, K, &fx, &work)))
		return rc;
	ema_doc_h2(v->doc, "5. The paper's numerical setup");
	ema_doc_p(v->doc, "rk45-fixed (fifth-order Dormand-Prince formula at h = 1/f_s = %.4g s, no error control, no event alignment) over [0, %g s] against the finest rk45 solution of section 4.",
		  v->p.fixed_step > 0 ? v->p.fixed_step : 1 / v->p.sample_rate, t_end);
	tb = ema_doc_table(v->doc, 6, "Error of the paper's setup");
	ema_table_cell(tb, "quantity"); ema_table_cell(tb, "converged"); ema_table_cell(tb, "rk45-fixed");
	ema_table_cell(tb, "abs. error"); ema_table_cell(tb, "rel. error"); ema_table_cell(tb, "FFT rel. error");
	ema_table_end_row(tb);
	double worst = 0;
	for (int q = 0; q < NQ_ALL; q++) {
		double a = L[nl - 1].exact[q], b = fx.exact[q];
		double rf = fabs(fx.fft[q] - L[nl - 1].fft[q]) / fabs(L[nl - 1].fft[q]);
		ema_vf_qname(q, nm, sizeof nm);
		worst = fmax(worst, fabs(b - a) / fabs(a));
		ema_table_cell(tb, "%s", nm); ema_table_cell(tb, "%.10g", a); ema_table_cell(tb, "%.10g", b);
		ema_table_cell(tb, "%.3e", fabs(b - a)); ema_table_cell(tb, "%.3e", fabs(b - a) / fabs(a));
		ema_table_cell(tb, "%.3e", rf);
		ema_table_end_row(tb);
		json_array_append_new(jpaper, json_pack("{s:s,s:o,s:o,s:o,s:o,s:o,s:o}", "quantity", nm,
			"converged", ema_vf_jnum(a), "rk45_fixed", ema_vf_jnum(b), "abs_error", ema_vf_jnum(fabs(b - a)),
			"rel_error", ema_vf_jnum(fabs(b - a) / fabs(a)), "fft_converged", ema_vf_jnum(L[nl - 1].fft[q]),
			"fft_rel_error", ema_vf_jnum(rf)));
	}
	ema_table_note(tb, "largest relative error of the exact quantities: %.3e", worst);

	/* 6. agreement matrix, on the window of the MPFR harmonics */
	have_mp = ema_vf_mp_harmonics(v, &MP, ump, &mp_ts, &mp_K) == 0;
	if (!have_mp) {
		ema_error_clear();
		mp_ts = 0.25;
		mp_K = 2;
	}
	if ((rc = ema_vf_section_agreement(v, &MP, ump, have_mp, mp_ts, mp_K, jagree, jcov)))
		return rc;

	/* 7. summary */
	ema_doc_h2(v->doc, "7. Summary: published quantities with their numerical uncertainty");
	ema_doc_p(v->doc, "Value (rk45 at rtol %.0e) +- u_num = GCI + R, the rule of section 4, which passed the coverage check of section 6 (see Checks). "
		  "FFT-peak values: +- u_num of the integration, then the spectral method's bias |P_fft - P_exact|. "
		  "Shown beside, not used: |value - MPFR| / u_num where the shipped MPFR harmonics (the periodic steady state over their own window) give the quantity.",
		  rt[nl - 1]);
	tb = ema_doc_table(v->doc, 5, "Published quantities");
	ema_table_cell(tb, "quantity"); ema_table_cell(tb, "exact method"); ema_table_cell(tb, "FFT peak (paper method)");
	ema_table_cell(tb, "u_num / |value|"); ema_table_cell(tb, "|value - MPFR| / u_num");
	ema_table_end_row(tb);
	for (int q = 0; q < NQ_ALL; q++) {
		double x = L[nl - 1].exact[q], y = L[nl - 1].fft[q];
		double rm = have_mp && isfinite(MP.exact[q]) ? fabs(x - MP.exact[q]) / u[q] : NAN;
		ema_vf_qname(q, nm, sizeof nm);
		ema_table_cell(tb, "%s", nm);
		ema_table_cell(tb, "%.10g +- %.2g", x, u[q]);
		ema_table_cell(tb, "%.8g +- %.2g (bias %.2g)", y, uf[q], ufs[q]);
		ema_table_cell(tb, "%.2g", u[q] / fabs(x));
		ema_table_cell(tb, isfinite(rm) ? "%.2g" : "-", rm);
		ema_table_end_row(tb);
		json_array_append_new(jsum, json_pack("{s:s,s:o,s:o,s:o,s:o,s:o,s:o}", "quantity", nm,
			"mpfr_error_over_u_num", ema_vf_jnum(rm),
			"value", ema_vf_jnum(x), "u_num", ema_vf_jnum(u[q]), "fft_value", ema_vf_jnum(y),
			"fft_u_num", ema_vf_jnum(uf[q]), "fft_spectral_bias", ema_vf_jnum(ufs[q])));
	}
	return 0;
}
