/* verify_agreement.c - section 6 of the verification report: on the
 * window of the shipped MPFR per-period harmonics, the coverage of the
 * stated u_num (asserted) and the cross-solver agreement matrix
 * (asserted), over a list of integrators (verify_internal.h).
 *
 * u_num of a run (the rule of section 4): the GCI of three levels in rtol
 * (ratio 100) plus the measured rounding floor R (ema_vf_floor: reruns
 * with the right-hand side's state jittered by a few ulps, 3 times the
 * largest spread).  Finest level: u = GCI + R; middle level: u = |f_mid -
 * f_fine| + u_fine. */
#include "verify_internal.h"

#include "ema_error.h"
#include "ema_jitter.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

/* The integrators of the matrix and their three levels in rtol (full,
 * quick): one more integrator is one more entry (and two more rows of
 * the matrix).  radau5 runs a decade looser: at the same rtol it is more
 * accurate than rk45 (section 2) and its finest level costs three times
 * rk45's. */
static const struct ag_line {
	const char *name;
	double full[3], quick[3];
} methods[] = {
	{ "rk45", { 1e-8, 1e-10, 1e-12 }, { 1e-7, 1e-9, 1e-11 } },
	{ "radau5", { 1e-7, 1e-9, 1e-11 }, { 1e-6, 1e-8, 1e-10 } },
	/* dop853 at tighter levels than rk45: from 1e-7 to 1e-11 its
	 * faulty-case errors do not yet fall at a steady rate (theta_s P3
	 * against the MPFR harmonics: -1.7e-8 at 1e-9, -2.1e-9 at 1e-11,
	 * -1.1e-11 at 1e-13, relative; `emaref simulate --fault spall
	 * --solver dop853` on this window), so the GCI of the levels 1e-7,
	 * 1e-9, 1e-11 under-stated the finest one's error (44 of 56 covered,
	 * worst 2.97 u_num); from 1e-9 down all 56 are */
	{ "dop853", { 1e-9, 1e-11, 1e-13 }, { 1e-9, 1e-11, 1e-13 } },
};
enum { NM = sizeof methods / sizeof methods[0], NA = 1 + 2 * NM };

#define COVER_FRACTION 0.95	/* asserted: this fraction within u_num */
#define COVER_MAX 3.0		/* asserted: none beyond this many u_num */

int ema_vf_section_agreement(vctx *v, const qset *MP, const double *ump, int have_mp, double mp_ts,
			     int mp_K, json_t *jagree, json_t *jcov)
{
	const int quick = v->o->quick;
	qset A[NA], S[3];
	double U[NA][NQ_ALL], R[NQ_ALL], Rf[NQ_ALL], wt = mp_ts + mp_K * v->d.T_b + 1e-3, work;
	char names[NA][40], nm[64];
	int na = 0, allpass = 1, nfail = 0, ncells = 0, rc;
	ema_params pm = v->p;
	vctx vm = *v;
	ema_table *tb;

	pm.t_settle = mp_ts;
	vm.p = pm;
	if (have_mp) {
		A[na] = *MP;
		memcpy(U[na], ump, sizeof U[na]);
		snprintf(names[na++], sizeof names[0], "MPFR reference");
	}
	char levels[256] = "";
	for (int m = 0; m < NM; m++) {
		const double *lv = quick ? methods[m].quick : methods[m].full;
		size_t len = strlen(levels);
		char msg[96];
		snprintf(levels + len, sizeof levels - len, "%s%s at rtol %.0e, %.0e, %.0e", m ? "; " : "",
			 methods[m].name, lv[0], lv[1], lv[2]);
		for (int l = 0; l < 3; l++) {
			snprintf(msg, sizeof msg, "agreement: %s rtol %.0e", methods[m].name, lv[l]);
			ema_vf_say(v, msg);
			if ((rc = ema_vf_quantities(&vm, methods[m].name, lv[l], wt, mp_K, &S[l], &work)))
				return rc;
		}
		snprintf(msg, sizeof msg, "agreement: %s rtol %.0e, rounding floor (%d jittered reruns)",
			 methods[m].name, lv[2], EMA_JITTER_RUNS);
		ema_vf_say(v, msg);
		if ((rc = ema_vf_floor(&vm, methods[m].name, lv[2], wt, mp_K, &S[2], R, Rf)))
			return rc;
		for (int q = 0; q < NQ_ALL; q++) {
			double f[3] = { S[0].exact[q], S[1].exact[q], S[2].exact[q] }, pp, fe, ug;
			int how;
			ema_vf_gci(f, 3, 100.0, &pp, &fe, &ug, &how);
			U[na + 1][q] = ug + R[q];
			U[na][q] = fabs(f[1] - f[2]) + U[na + 1][q];
		}
		A[na] = S[1];
		snprintf(names[na++], sizeof names[0], "%s %.0e", methods[m].name, lv[1]);
		A[na] = S[2];
		snprintf(names[na++], sizeof names[0], "%s %.0e", methods[m].name, lv[2]);
	}

	/* coverage: every double run against the MPFR values */
	ema_doc_h2(v->doc, "6. Coverage of u_num and cross-solver agreement");
	ema_doc_p(v->doc, "Every run on the window of the MPFR per-period harmonics (`harmonics-normal.json`, `harmonics-faulty.json`: t_settle = %g s, K = %d periods), "
		  "so that the MPFR reference is the ground truth%s. Each double run (%s) carries its own u_num by the rule of section 4: "
		  "the finest level's u_num is its GCI plus its measured rounding floor R (%d reruns with the right-hand side's state jittered, a random walk of steps of up to %.2g ulp, R = %.0f times the largest distance of a rerun from the plain run), "
		  "the middle level's u_num is its distance to the finest plus the finest's u_num. "
		  "**Coverage** (asserted): over the %d published quantities (P1..P3 of the eight channels, normal and faulty, and FC) of each double run, "
		  "the fraction with |Q - Q_MPFR| <= u_num is at least %.0f %% and no |Q - Q_MPFR| exceeds %.0f u_num.",
		  mp_ts, mp_K, have_mp ? "" : " (not found beside the reference: the checks fail)",
		  levels, EMA_JITTER_RUNS, EMA_JITTER_ULPS, EMA_JITTER_FS,
		  NQ_ALL, 100 * COVER_FRACTION, COVER_MAX);
	tb = ema_doc_table(v->doc, 5, "Coverage: |Q - Q_MPFR| against the stated u_num");
	ema_table_cell(tb, "run"); ema_table_cell(tb, "quantities"); ema_table_cell(tb, "within u_num");
	ema_table_cell(tb, "largest |Q - Q_MPFR| / u_num"); ema_table_cell(tb, "check");
	ema_table_end_row(tb);
	for (int a = have_mp ? 1 : 0; a < na; a++) {
		int n = 0, in = 0, wq = 0;
		double worst = 0;
		for (int q = 0; have_mp && q < NQ_ALL; q++) {
			double d, r;
			if (!isfinite(MP->exact[q]))
				continue;
			n++;
			d = fabs(A[a].exact[q] - MP->exact[q]);
			r = d == 0 ? 0 : isfinite(d) && U[a][q] > 0 ? d / U[a][q] : INFINITY;
			in += r <= 1;
			if (r > worst) {
				worst = r;
				wq = q;
			}
		}
		const double frac = n ? (double)in / n : 0;
		const int pass = have_mp && n > 0 && frac >= COVER_FRACTION && worst <= COVER_MAX;
		char cn[96];
		ema_vf_qname(wq, nm, sizeof nm);
		ema_table_cell(tb, "%s", names[a]); ema_table_cell(tb, "%d", n);
		ema_table_cell(tb, "%d (%.1f %%)", in, 100 * frac);
		ema_table_cell(tb, "%.3g (%s)", worst, nm);
		ema_table_cell(tb, "%s", pass ? "pass" : "FAIL");
		ema_table_end_row(tb);
		snprintf(cn, sizeof cn, "coverage of u_num: %s", names[a]);
		ema_vf_check(v, cn, pass, "%d of %d within u_num (%.1f %%, >= %.0f %% asserted); largest |Q - Q_MPFR| / u_num %.3g (%s; <= %.0f asserted)",
			     in, n, 100 * frac, 100 * COVER_FRACTION, worst, nm, COVER_MAX);
		json_array_append_new(jcov, json_pack("{s:s,s:i,s:i,s:o,s:o,s:s,s:b}", "run", names[a],
			"quantities", n, "covered", in, "fraction", ema_vf_jnum(frac),
			"worst_ratio", ema_vf_jnum(worst), "worst", nm, "pass", pass));
	}
	if (!have_mp)
		ema_vf_check(v, "coverage of u_num", 0, "the MPFR harmonics beside %s are missing",
			     v->o->reference);

	ema_doc_p(v->doc, "**Agreement matrix** (asserted: every pair passes): a cell (a, b) compares every exact harmonic and every FC and shows max_q |Q_a - Q_b| / (u_a + u_b + %.0f eps RMS3) "
		  "(each run lies within its u of the truth, so two runs differ by at most the sum; the last term is the double rounding floor of the comparison, RMS3 = sqrt((P1^2+P2^2+P3^2)/2) of the channel, |FC| for FC); pass when <= 1. "
		  "The MPFR values' u is |P| 10^-(agreeing digits), at least the rounding to double. "
		  "Cells of one integrator at two tolerances pass by construction (their u is built from their difference) and are shown for completeness; "
		  "the cross-integrator cells and the MPFR column test whether the stated u are honest.", AGREE_FLOOR);
	tb = ema_doc_table(v->doc, na + 1, "Agreement matrix (largest |d| / (u_a + u_b + floor)), worst quantity");
	ema_table_cell(tb, " ");
	for (int b = 0; b < na; b++)
		ema_table_cell(tb, "%s", names[b]);
	ema_table_end_row(tb);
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
				double r = d == 0 ? 0 : isfinite(d) && lim > 0 ? d / lim : INFINITY;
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
		ema_table_end_row(tb);
	}
	ema_table_note(tb, "%d of %d pairs pass; %s", ncells - nfail, ncells,
		       allpass ? "every pair agrees within its stated uncertainty" : "a FAIL means a stated u is too small for that pair (see the worst quantity)");
	ema_vf_check(v, "agreement matrix", allpass && ncells > 0, "%d of %d pairs pass (max |Q_a - Q_b| / (u_a + u_b + floor) <= 1)",
		     ncells - nfail, ncells);
	json_object_set_new(v->j, "agreement_rule", json_string(
		"cell (a,b) = max over exact harmonics and FC of |Q_a - Q_b| / (u_a + u_b + floor); u: finest level GCI + measured rounding floor, middle level |f_mid - f_fine| + u_fine, MPFR |P| 10^-agreeing digits; floor = AGREE_FLOOR eps RMS3 (|FC|); pass <= 1"));
	json_object_set_new(v->j, "agreement_floor_eps", json_real(AGREE_FLOOR));
	json_object_set_new(v->j, "agreement_window", json_pack("{s:f,s:i,s:b}", "t_settle_s", mp_ts, "periods", mp_K, "mpfr", have_mp));
	json_object_set_new(v->j, "coverage_rule", json_pack("{s:s,s:f,s:f}", "rule",
		"per double run of the matrix: fraction of quantities with |Q - Q_MPFR| <= u_num >= fraction_min, and max |Q - Q_MPFR| / u_num <= ratio_max",
		"fraction_min", COVER_FRACTION, "ratio_max", COVER_MAX));
	return 0;
}
