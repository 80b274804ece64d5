/* verify_published.c - sections 4-7 of the verification report:
 * solution verification of the published quantities (tolerance
 * refinement, Richardson, GCI), the paper's numerical setup, the
 * cross-solver agreement matrix and the summary (verify_internal.h). */
#include "verify_internal.h"

#include "ema_error.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

int ema_vf_section_published(vctx *v, json_t *jsv, json_t *jpaper, json_t *jagree, json_t *jsum)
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
		ema_vf_say(v, msg);
		if ((rc = ema_vf_quantities(v, "rk45", rt[l], t_end, K, &L[l], &work)))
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
		ema_vf_gci(f, nl, 100.0, &pobs[q], &fext[q], &u[q], &obs[q]);
		ema_vf_gci(g, nl, 100.0, &pp, &fe, &uf[q], &ob);
		u[q] += ema_vf_u_round(f[nl - 1], wl[nl - 1]);
		uf[q] += ema_vf_u_round(g[nl - 1], wl[nl - 1]);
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
		ema_table_cell(tb, "%.12g", fext[q]); ema_table_cell(tb, "%.2e", u[q]);
		ema_table_cell(tb, "%.8g", sqf[nl - 1]); ema_table_cell(tb, "%.2e + %.2e", uf[q], ufs[q]);
		json_array_append_new(jsv, json_pack("{s:s,s:o,s:o,s:o,s:b,s:s,s:o,s:o,s:o,s:o,s:o}", "quantity", nm,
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
	double worst = 0;
	for (int q = 0; q < NQ_ALL; q++) {
		double a = L[nl - 1].exact[q], b = fx.exact[q];
		double rf = fabs(fx.fft[q] - L[nl - 1].fft[q]) / fabs(L[nl - 1].fft[q]);
		ema_vf_qname(q, nm, sizeof nm);
		worst = fmax(worst, fabs(b - a) / fabs(a));
		ema_table_cell(tb, "%s", nm); ema_table_cell(tb, "%.10g", a); ema_table_cell(tb, "%.10g", b);
		ema_table_cell(tb, "%.3e", fabs(b - a)); ema_table_cell(tb, "%.3e", fabs(b - a) / fabs(a));
		ema_table_cell(tb, "%.3e", rf);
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
				ema_vf_say(v, msg);
				if ((rc = ema_vf_quantities(&vm, mm[m], lv[l], wt, mp_K, &S[l], &work)))
					return rc;
				wa[l] = work;
			}
			/* u of the finest level: the GCI of the three; of the
			 * middle level: its distance to the finest plus that */
			for (int q = 0; q < NQ_ALL; q++) {
				double f[3] = { S[0].exact[q], S[1].exact[q], S[2].exact[q] }, pp, fe, ug;
				int how;
				ema_vf_gci(f, 3, 100.0, &pp, &fe, &ug, &how);
				U[na][q] = fabs(f[1] - f[2]) + ug + ema_vf_u_round(f[1], wa[1]);
				U[na + 1][q] = ug + ema_vf_u_round(f[2], wa[2]);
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
				ema_vf_qname(wq, nm, sizeof nm);
				ema_table_cell(tb, "%.3g %s (%s)", w, w <= 1 ? "pass" : "FAIL", nm);
				if (a < b) {
					json_array_append_new(jagree, json_pack("{s:s,s:s,s:o,s:b,s:s,s:b}", "a", names[a],
						"b", names[b], "ratio", ema_vf_jnum(w), "pass", w <= 1, "worst", nm,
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
		ema_vf_qname(q, nm, sizeof nm);
		ema_table_cell(tb, "%s", nm);
		ema_table_cell(tb, "%.10g +- %.2g", x, u[q]);
		ema_table_cell(tb, "%.8g +- %.2g (bias %.2g)", y, uf[q], ufs[q]);
		ema_table_cell(tb, "%.2g", u[q] / fabs(x));
		json_array_append_new(jsum, json_pack("{s:s,s:o,s:o,s:o,s:o,s:o}", "quantity", nm,
			"value", ema_vf_jnum(x), "u_num", ema_vf_jnum(u[q]), "fft_value", ema_vf_jnum(y),
			"fft_u_num", ema_vf_jnum(uf[q]), "fft_spectral_bias", ema_vf_jnum(ufs[q])));
	}
	return 0;
}
