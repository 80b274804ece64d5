/* ema_uq_sobol.c - the Sobol indices of the uncertainty study on the
 * ranges that Morris does not screen out, at a sample size that grows
 * until the indices resolve (issue 22 item 5).
 *
 * Screening (when Morris ran before): a range is retained when, on some
 * published FC (the paper's simulated FC and Table 2's channels), its
 * Morris mu* is at least UQ_SCREEN_FRAC of the largest mu* on that FC or
 * its sigma at least UQ_SCREEN_FRAC of the largest sigma there
 * (ema_gsa_morris_screen); the others are held at their nominal values in
 * every Sobol row.  Without Morris every range is a Sobol input.
 * Growth: N starts at --samples and doubles (the Sobol sequence continued,
 * each Saltelli block extended, the earlier rows kept: ema_gsa_sobol_grow)
 * until every FC meets the rule of ema_gsa_sobol_resolved, or the next N
 * would pass the cap (--sobol-max), when the FC that fail are reported
 * unresolved with the N reached and the index that failed.  Every point
 * goes through the study's batches, so it is journalled (--resume) and its
 * numbers do not depend on the number of ranks.
 */
#include "ema_uq_out_gsa.h"

#include "ema_error.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define UQ_SCREEN_FRAC 0.01

void ema_uq_published_fc(const uq_study *s, int pub[EMA_NDOF])
{
	for (int ch = 0; ch < EMA_NDOF; ch++) {
		double v;
		pub[ch] = ema_expdata_sim_has_fc(s->ed, ema_channel_names[ch]) &&
			  !ema_expdata_sim_fc(s->ed, ema_channel_names[ch], &v, NULL);
	}
	for (size_t i = 0; i < ema_expdata_table2_nrows(s->ed); i++) {
		int ch = ema_expdata_channel_index(ema_expdata_table2_row_name(s->ed, i));
		if (ch >= 0)
			pub[ch] = 1;
	}
}

static int sobol_eval(void *ctx, const double *U, size_t n, double *Y)
{
	uq_study *s = ctx;
	ema_uq_say(s, "Sobol: %zu points added to the design", n);
	return ema_uq_eval_units(s, "Sobol", s->sob_in, s->sob_k, U, n, Y);
}

static int screen(uq_study *s)
{
	int pub[EMA_NDOF];
	size_t out[EMA_NDOF], nout = 0;
	ema_uq_published_fc(s, pub);
	for (int ch = 0; ch < EMA_NDOF; ch++)
		if (pub[ch])
			out[nout++] = (size_t)EMA_UQ_Q_FC(ch);
	int n = ema_gsa_morris_screen(s->k, UQ_NQ, s->mor, out, nout, UQ_SCREEN_FRAC,
				      s->scr_keep, s->scr_ratio);
	if (n < 0)
		return n;
	s->screened = 1;
	s->scr_frac = UQ_SCREEN_FRAC;
	s->sob_k = 0;
	for (size_t i = 0; i < s->k; i++)
		if (s->scr_keep[i])
			s->sob_in[s->sob_k++] = s->idx[i];
	return 0;
}

int ema_uq_sobol(uq_study *s)
{
	int rc;
	s->sob_k = 0;
	if (s->mor) {
		if ((rc = screen(s)))
			return rc;
	} else {
		for (size_t i = 0; i < s->k; i++)
			s->sob_in[s->sob_k++] = s->idx[i];
	}
	size_t k = s->sob_k;
	if (k == 0)
		return EMA_ERROR(EMA_ECONFIG, "Sobol indices: the Morris screening retained no range "
				 "(every mu* and sigma on the published FC below %g of the largest)",
				 UQ_SCREEN_FRAC);
	if (s->screened)
		ema_uq_say(s, "Sobol on the %zu ranges Morris retains (of %zu), the others at nominal",
			   k, s->k);
	s->sob = malloc(UQ_NQ * k * sizeof *s->sob);
	s->sob_var = malloc(UQ_NQ * sizeof *s->sob_var);
	if (!s->sob || !s->sob_var)
		return EMA_ERROR(EMA_ENOMEM, "Sobol indices of %zu inputs", k);
	const char *names[EMA_RANGES_MAX];
	size_t judged[EMA_NDOF];
	for (size_t i = 0; i < k; i++)
		names[i] = ema_uq_pkey(s, s->sob_in[i]);
	for (int ch = 0; ch < EMA_NDOF; ch++)
		judged[ch] = (size_t)EMA_UQ_Q_FC(ch);
	s->sob_N0 = s->N;
	s->sob_cap = s->o->sobol_max > s->N ? s->o->sobol_max : s->N;
	ema_sobol_growth g = { .N0 = s->N, .Nmax = s->sob_cap,
			       .nboot = s->o->quick ? 200 : 1000, .seed = s->o->seed,
			       .judged = judged, .njudged = EMA_NDOF, .names = names };
	ema_sobol_run run;
	rc = ema_gsa_sobol_grow(k, UQ_NQ, &g, sobol_eval, s, &run, s->sob, s->sob_var,
				s->sob_sum, s->sob_resolved, s->sob_why);
	s->sob_U = run.U;
	s->sob_Q = run.Y;
	s->N = run.N;
	s->sob_capped = run.capped;
	if (!rc && run.capped)
		ema_uq_say(s, "Sobol: unresolved at N = %zu (the cap %zu)", run.N, s->sob_cap);
	return rc;
}

static json_t *num(double v)
{
	return isfinite(v) ? json_real(v) : json_null();
}

json_t *ema_uq_screening_json(const uq_study *s)
{
	if (!s->screened)
		return json_pack("{s:b,s:s}", "applied", 0, "rule",
				 "Morris was not run: Sobol runs on every range");
	int pub[EMA_NDOF];
	ema_uq_published_fc(s, pub);
	json_t *o = json_pack("{s:b,s:f,s:s}", "applied", 1, "fraction", s->scr_frac, "rule",
			      "a range is retained when, on some published FC, its Morris mu* >= "
			      "fraction x the largest mu* on that FC, or its sigma >= fraction x the "
			      "largest sigma there; the ranges screened out are held at their nominal "
			      "values in every Sobol row (the propagation has its own design over every "
			      "range)");
	json_t *fcs = json_array(), *thr = json_object();
	for (int ch = 0; ch < EMA_NDOF; ch++) {
		if (!pub[ch])
			continue;
		int q = EMA_UQ_Q_FC(ch);
		double mu = 0, sg = 0;
		for (size_t i = 0; i < s->k; i++) {
			const ema_morris_index *m = &s->mor[(size_t)q * s->k + i];
			if (isfinite(m->mu_star))
				mu = fmax(mu, m->mu_star);
			if (isfinite(m->sigma))
				sg = fmax(sg, m->sigma);
		}
		json_array_append_new(fcs, json_string(ema_uq_qname((size_t)q)));
		json_object_set_new(thr, ema_uq_qname((size_t)q),
				    json_pack("{s:o,s:o}", "mu_star", num(s->scr_frac * mu),
					      "sigma", num(s->scr_frac * sg)));
	}
	json_object_set_new(o, "published_fc", fcs);
	json_object_set_new(o, "thresholds", thr);
	json_t *ps = json_array();
	for (size_t i = 0; i < s->k; i++) {
		json_t *p = json_pack("{s:s,s:b,s:o}", "parameter", ema_uq_pkey(s, s->idx[i]),
				      "retained", s->scr_keep[i], "ratio", num(s->scr_ratio[i]));
		json_t *q = json_object();
		for (int ch = 0; ch < EMA_NDOF; ch++) {
			if (!pub[ch])
				continue;
			const ema_morris_index *m = &s->mor[(size_t)EMA_UQ_Q_FC(ch) * s->k + i];
			json_object_set_new(q, ema_uq_qname((size_t)EMA_UQ_Q_FC(ch)),
					    json_pack("{s:o,s:o}", "mu_star", num(m->mu_star),
						      "sigma", num(m->sigma)));
		}
		json_object_set_new(p, "morris", q);
		if (!s->scr_keep[i])
			json_object_set_new(p, "held_at", num(s->R.r[s->idx[i]].nominal));
		json_array_append_new(ps, p);
	}
	json_object_set_new(o, "parameters", ps);
	return o;
}

void ema_uq_screening_doc(const uq_study *s, ema_doc *d)
{
	if (!s->screened) {
		ema_doc_p(d, "Morris was not run: the Sobol indices are over every range.");
		return;
	}
	ema_doc_p(d, "Screening: a range is a Sobol input when, on some published FC, its Morris mu* "
		  "is at least %g of the largest mu* on that FC or its sigma at least %g of the largest "
		  "sigma there; the %zu ranges screened out are held at their nominal values in every "
		  "Sobol row (the propagation then has its own design over every range). The ratio is the largest of "
		  "mu*/max mu* and sigma/max sigma over the published FC.", s->scr_frac, s->scr_frac,
		  s->k - s->sob_k);
	ema_table *t = ema_doc_table(d, 3, "Morris screening of the Sobol inputs");
	ema_table_cell(t, "parameter");
	ema_table_cell(t, "ratio");
	ema_table_cell(t, "retained");
	ema_table_end_row(t);
	for (size_t i = 0; i < s->k; i++) {
		ema_table_cell(t, "`%s`", ema_uq_pkey(s, s->idx[i]));
		if (isfinite(s->scr_ratio[i]))
			ema_table_cell(t, "%.3g", s->scr_ratio[i]);
		else
			ema_table_cell(t, "-");
		ema_table_cell(t, "%s", s->scr_keep[i] ? "yes" : "no (at nominal)");
		ema_table_end_row(t);
	}
}
