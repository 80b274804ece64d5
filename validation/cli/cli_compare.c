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
#include <string.h>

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

typedef struct cmp_args {
	const char *ref, *cand, *json_out;
	ema_cmp_opts o;
} cmp_args;

static int option(void *ctx, int id, const cli_value *v)
{
	cmp_args *c = ctx;
	double x = v->num;

	switch (id) {
	case CMP_REFERENCE: c->ref = v->text; return 0;
	case CMP_SUBSET: c->o.subset = 1; return 0;
	case CMP_CANDIDATE: c->cand = v->text; return 0;
	case CMP_JSON: c->json_out = v->text; return 0;
	case CMP_CASE:
		if (strcmp(v->text, "normal") && strcmp(v->text, "faulty"))
			return cli_bad_value(v, "normal or faulty");
		c->o.ref_case = v->text;
		return 0;
	case CMP_QUANTITY:
		if (ema_cmp_quantity_parse(v->text, &c->o.quantity))
			return cli_usage_error("compare", "%s", ema_error_message());
		return 0;
	}
	if (!(x >= 0))	/* the tolerances */
		return cli_bad_value(v, "a number >= 0");
	if (id == CMP_WINDOW)
		c->o.window = x;
	else if (id == CMP_TOL)
		c->o.tol_rel = c->o.tol_rms = x;
	else if (id == CMP_TOL_REL)
		c->o.tol_rel = x;
	else if (id == CMP_TOL_ABS)
		c->o.tol_abs = x;
	else if (id == CMP_TOL_RMS)
		c->o.tol_rms = x;
	else	/* CMP_DIGITS */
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
	if ((rc = cli_parse("compare", option, &c, argc, argv, &a)))
		return rc == CLI_HELP ? 0 : rc;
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
