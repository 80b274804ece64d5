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
 *                       integrator) and Fs = 3.  u_num = GCI + R, R the
 *                       rounding floor measured by jittered reruns
 *                       (validation/run/ema_jitter.h, issue 10).
 *                       FFT-peak quantities: u = GCI + |P_fft - P_exact|
 *                       (the spectral method's bias: window, resolution,
 *                       leakage), stated separately.
 */
#include "verify_internal.h"

#include "ema_io.h"
#include "ema_runinfo.h"
#include "ema_results.h"

#include <stdio.h>
#include <string.h>

int ema_verify_run(const ema_verify_opts *o, ema_verify_summary *s)
{
	vctx v;
	json_t *sec;
	char path[4200];
	double t0 = ema_vf_now();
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
	{	/* command, revision, date, machine (issue 11) */
		ema_runinfo ri;
		ema_runinfo_get(&ri, NULL);
		ema_runinfo_json(&ri, v.j);
		ema_runinfo_doc(&ri, v.doc);
	}

	const unsigned want = o->sections ? o->sections : 7u;
	if (o->sections)
		ema_doc_p(v.doc, "SUBSET: only the sections%s%s%s were run (a library check, not a "
			  "verification report).", want & EMA_VERIFY_ORDER ? " order" : "",
			  want & EMA_VERIFY_TOLERANCE ? " tolerance" : "",
			  want & EMA_VERIFY_PUBLISHED ? " published" : "");
	sec = json_array();
	json_object_set_new(v.j, "order", sec);
	if ((want & EMA_VERIFY_ORDER) && (rc = ema_vf_section_order(&v, sec)))
		goto out;
	sec = json_array();
	json_object_set_new(v.j, "tolerance_proportionality", sec);
	if (want & EMA_VERIFY_TOLERANCE) {
		json_t *wp = json_array();
		json_object_set_new(v.j, "work_precision", wp);
		if ((rc = ema_vf_section_tolerance(&v, sec, wp)))
			goto out;
	}
	{
		json_t *a = json_array(), *b = json_array(), *c = json_array(), *d = json_array();
		json_t *e = json_array();
		json_object_set_new(v.j, "solution_verification", a);
		json_object_set_new(v.j, "paper_setup", b);
		json_object_set_new(v.j, "agreement", c);
		json_object_set_new(v.j, "coverage", e);
		json_object_set_new(v.j, "summary", d);
		if ((want & EMA_VERIFY_PUBLISHED) &&
		    (rc = ema_vf_section_published(&v, a, b, c, e, d)))
			goto out;
	}
	s->wall_s = ema_vf_now() - t0;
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

