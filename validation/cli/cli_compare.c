/* cli_compare.c - `emaref compare`: another implementation's samples,
 * harmonics or FC against an emaref reference (ema_compare.h).
 * Exit 0: every quantity within tolerance; 1: one is not; 2: usage or
 * unreadable / mismatched input. */
#include "cli.h"
#include "ema_compare.h"
#include "ema_error.h"
#include "ema_results.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char usage_text[] =
	"usage: emaref compare --reference REF --candidate FILE\n"
	"                      [--quantity samples|harmonics|fc|auto] [--case normal|faulty]\n"
	"                      [--tol X] [--tol-rel X] [--tol-abs X] [--tol-rms X]\n"
	"                      [--digits-ratio X] [--subset] [--window S] [--json OUT] [--quiet]\n\n"
	"Compares a candidate (another implementation of the model, or another\n"
	"emaref run) with a reference:\n"
	"  REF   a shipped reference solution (reference/solutions/reference-*.json,\n"
	"        its samples CSV beside it), an emaref run (directory with run.json\n"
	"        and samples.csv, or the run.json), or a report's results.json\n"
	"        (--case picks its case for harmonics; default normal).\n"
	"  FILE  samples: CSV with t and any columns of `emaref simulate` (absolute\n"
	"        positions) at the reference's sample times; harmonics: JSON\n"
	"        (harmonics.exact.<channel> = [P1,P2,P3], or a bare {channel: [..]})\n"
	"        or CSV channel,P1,P2,P3; fc: JSON (fc.exact.<channel>, or a bare\n"
	"        {channel: x}) or CSV channel,fc; or a run directory.\n"
	"--quantity auto (default) infers it from FILE.\n"
	"Per quantity: max |d|, relative error (samples: to the column's peak),\n"
	"error / RMS, and significant correct digits -log10 max|d|/(atol/rtol+|ref|)\n"
	"(IVP Test Set) with atol/rtol = the quantity's RMS (1 for fc) unless\n"
	"--digits-ratio is given.  Pass when every |d| <= max(tol-abs, tol-rel |ref|,\n"
	"tol-rms RMS); defaults tol-rel 1e-6, tol-abs 0, tol-rms 1e-5 (not for fc);\n"
	"--tol X sets tol-rel and tol-rms.  Every reference sample (row) and, unless\n"
	"--subset, every reference column or channel is required (--window S: only\n"
	"the reference samples with t < S, every one of them).  A candidate\n"
	"with parameters (run directory, run.json, results.json) must be of the\n"
	"reference's case and parameters (exit 2 otherwise).\n"
	"Exit: 0 all within tolerance, 1 one is not, 2 usage or input error.\n";

static int num_arg(const char *opt, const char *s, double *v)
{
	char *e;

	*v = strtod(s, &e);
	if (e == s || *e || !isfinite(*v) || *v < 0)
		return cli_usage_error("compare", "%s %s: must be a finite number >= 0", opt, s);
	return 0;
}

static void print_table(const ema_cmp_result *r)
{
	const ema_cmp_item *w = NULL;

	printf("emaref compare: %s of %s\n  against %s (%s)\n", ema_cmp_quantity_name(r->quantity),
	       r->cand_file, r->ref_file, r->ref_kind);
	printf("  case: %s; candidate: %s\n", r->ref_case[0] ? r->ref_case : "not stated",
	       r->params_checked ? "same case and parameters (checked)"
	       : r->cand_case[0] ? r->cand_case
	       : "carries no parameters (its case and parameters are not checked)");
	if (r->quantity == EMA_CMP_SAMPLES)
		printf("  %zu samples compared%s", r->n_rows, r->n_ignored ? "" : "\n");
	if (r->quantity == EMA_CMP_SAMPLES && r->n_ignored)
		printf(", %zu candidate rows after the reference window ignored\n", r->n_ignored);
	printf("  tolerance: |d| <= max(%g, %g |ref|%s); digits: atol/rtol = %s\n\n",
	       r->opts.tol_abs, r->opts.tol_rel,
	       r->quantity == EMA_CMP_FC ? "" : (r->opts.tol_rms > 0 ? ", tol-rms RMS" : ""),
	       r->opts.scd_ratio > 0 ? "--digits-ratio" : r->quantity == EMA_CMP_FC ? "1" : "RMS");
	if (r->quantity == EMA_CMP_SAMPLES && r->opts.tol_rms > 0)
		printf("  (tol-rms = %g)\n", r->opts.tol_rms);
	printf("  %-12s %24s %24s %10s %10s %10s %7s %-4s %9s  %s\n", "quantity", "reference",
	       "candidate", "max|d|", "rel", "|d|/RMS", "digits", "by", "|d|/lim", "");
	for (size_t i = 0; i < r->n; i++) {
		const ema_cmp_item *it = &r->items[i];
		printf("  %-12s %24.17g %24.17g %10.3e %10.3e %10.3e %7.2f %-4s %9.2e  %s", it->name,
		       it->ref, it->cand, it->abs_err, it->rel_err, it->rms_err, it->digits,
		       it->decided_by, it->margin, it->pass ? "ok" : "FAIL");
		if (isfinite(it->t_worst))
			printf("  at t = %.9g s", it->t_worst);
		printf("\n");
		if (it->comoving)
			printf("    hint: %s matches the reference once the nominal motion is added "
			       "(MODEL_SPEC §1): the candidate's positions look co-moving; write "
			       "absolute ones\n", it->name);
		if (!w || it->margin > w->margin)
			w = it;
	}
	printf("\n  %s: %zu of %zu quantities out of tolerance; fewest correct digits %.2f\n",
	       r->all_pass ? "PASS" : "FAIL", r->n_fail, r->n, r->min_digits);
	if (w && isfinite(w->t_worst))
		printf("  worst: %s at t = %.17g s, |d| = %.3e, %.3g of its limit (%s)\n", w->name,
		       w->t_worst, w->abs_err, w->margin, w->decided_by);
	else if (w)
		printf("  worst: %s, |d| = %.3e, %.3g of its limit (%s)\n", w->name, w->abs_err,
		       w->margin, w->decided_by);
	printf("  by: the tolerance that decided (abs, rel: tol-rel |ref|, rms: tol-rms RMS), at "
	       "the value nearest its limit\n");
	if (r->quantity == EMA_CMP_SAMPLES)
		printf("  (reference and candidate columns are at the sample of the largest |d|)\n");
}

enum { OPT_REFERENCE = CLI_OPT_OWN, OPT_CANDIDATE, OPT_JSON, OPT_QUANTITY, OPT_CASE,
       OPT_TOL, OPT_TOL_REL, OPT_TOL_ABS, OPT_TOL_RMS, OPT_DIGITS_RATIO, OPT_SUBSET, OPT_WINDOW };

static const cli_option options[] = {
	{ "reference", OPT_REFERENCE, "a value" },
	{ "candidate", OPT_CANDIDATE, "a value" },
	{ "json", OPT_JSON, "a value" },
	{ "quantity", OPT_QUANTITY, "a value" },
	{ "case", OPT_CASE, "a value" },
	{ "tol", OPT_TOL, "a value" },
	{ "tol-rel", OPT_TOL_REL, "a value" },
	{ "tol-abs", OPT_TOL_ABS, "a value" },
	{ "tol-rms", OPT_TOL_RMS, "a value" },
	{ "digits-ratio", OPT_DIGITS_RATIO, "a value" },
	{ "subset", OPT_SUBSET, NULL },
	{ "window", OPT_WINDOW, "a value" },
	{ NULL, 0, NULL }
};

typedef struct cmp_args {
	const char *ref, *cand, *json_out;
	ema_cmp_opts o;
} cmp_args;

static int option(void *ctx, int id, const char *v)
{
	cmp_args *c = ctx;
	double x = 0;

	switch (id) {
	case OPT_REFERENCE: c->ref = v; return 0;
	case OPT_SUBSET: c->o.subset = 1; return 0;
	case OPT_CANDIDATE: c->cand = v; return 0;
	case OPT_JSON: c->json_out = v; return 0;
	case OPT_CASE:
		if (strcmp(v, "normal") && strcmp(v, "faulty"))
			return cli_usage_error("compare", "--case %s: must be normal or faulty", v);
		c->o.ref_case = v;
		return 0;
	case OPT_QUANTITY:
		if (ema_cmp_quantity_parse(v, &c->o.quantity))
			return cli_usage_error("compare", "%s", ema_error_message());
		return 0;
	}
	{	/* the tolerances */
		char opt[32];
		snprintf(opt, sizeof opt, "--%s", options[id - OPT_REFERENCE].name);
		if (num_arg(opt, v, &x))
			return 2;
	}
	if (id == OPT_WINDOW)
		c->o.window = x;
	else if (id == OPT_TOL)
		c->o.tol_rel = c->o.tol_rms = x;
	else if (id == OPT_TOL_REL)
		c->o.tol_rel = x;
	else if (id == OPT_TOL_ABS)
		c->o.tol_abs = x;
	else if (id == OPT_TOL_RMS)
		c->o.tol_rms = x;
	else
		c->o.scd_ratio = x;
	return 0;
}

int cli_compare(int argc, char **argv)
{
	cmp_args c = { 0 };
	const char *ref, *cand, *json_out;
	cli_args a;
	ema_cmp_result *r;
	int quiet, rc;

	ema_cmp_opts_default(&c.o);
	if ((rc = cli_parse("compare", usage_text, CLI_USE_QUIET, options, option, &c,
			    argc, argv, &a)))
		return rc == 1 ? 0 : 2;
	ref = c.ref;
	cand = c.cand;
	json_out = c.json_out;
	quiet = a.quiet;
	if (!ref || !cand)
		return cli_usage_error("compare", "--reference and --candidate are required");
	if ((rc = ema_cmp_run(ref, cand, &c.o, &r)))
	{
		cli_fail("compare", rc);
		return 2;	/* every failure here is unreadable or mismatched input */
	}
	if (!quiet)
		print_table(r);
	if (json_out) {
		json_t *j = ema_cmp_json(r);
		rc = ema_json_write(j, json_out);
		json_decref(j);
		if (rc) {
			ema_cmp_free(r);
			return cli_fail("compare", rc);
		}
	}
	rc = r->all_pass ? 0 : 1;
	if (quiet && !r->all_pass)
		fprintf(stderr, "emaref compare: %zu of %zu quantities out of tolerance\n",
			r->n_fail, r->n);
	ema_cmp_free(r);
	return rc;
}
