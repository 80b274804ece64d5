/* cli_conformance.c - `emaref conformance`: score another implementation
 * on the conformance suite (validation/conformance/ema_conformance.h), or
 * make cases, their references and the suite's manifest.
 * Exit 0: every attempted case passes and one was attempted; 1: a case
 * fails or none was attempted (or a computation failed); 2: usage, an
 * unusable candidate or input. */
#include "cli.h"
#include "ema_conformance.h"
#include "ema_data.h"
#include "ema_error.h"
#include "ema_io.h"
#include "ema_results.h"

#include <math.h>
#include <mpi.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct conf_args {
	ema_conf_opts o;
	const char *junit, *id, *desc, *companion, *revision;
	int make_case, diverges, method_required, no_reference, make_reference, manifest, relax,
	    mpfr_samples;
} conf_args;

static int option(void *ctx, int id, const cli_value *v)
{
	conf_args *c = ctx;

	switch (id) {
	case CONF_CMD: c->o.cmd = v->text; return 0;
	case CONF_DIR: c->o.cand_dir = v->text; return 0;
	case CONF_SUITE: c->o.suite = v->text; return 0;
	case CONF_JUNIT: c->junit = v->text; return 0;
	case CONF_TIMEOUT:
		if (!(v->num > 0))
			return cli_bad_value(v, "a number of seconds > 0");
		c->o.timeout_s = v->num;
		return 0;
	case CONF_REQUIRE: c->o.require = 1; return 0;
	case CONF_ONLY: c->o.only = v->text; return 0;
	case CONF_MAKE_CASE: c->make_case = 1; return 0;
	case CONF_ID: c->id = v->text; return 0;
	case CONF_DESC: c->desc = v->text; return 0;
	case CONF_COMPANION: c->companion = v->text; return 0;
	case CONF_DIVERGES: c->diverges = 1; return 0;
	case CONF_METHOD_REQUIRED: c->method_required = 1; return 0;
	case CONF_NO_REFERENCE: c->no_reference = 1; return 0;
	case CONF_MAKE_REFERENCE: c->make_reference = 1; return 0;
	case CONF_MPFR_SAMPLES: c->mpfr_samples = 1; return 0;
	case CONF_MANIFEST: c->manifest = 1; return 0;
	case CONF_REVISION: c->revision = v->text; return 0;
	case CONF_RELAX: c->relax = 1; return 0;
	}
	return 0;
}

static int make_case(conf_args *c, cli_args *a)
{
	ema_params p;
	ema_derived d;
	json_t *j;
	char path[4200];
	int rc, made;

	if (!a->out || !c->id || !c->desc)
		return cli_usage_error("conformance", "--make-case needs --id, --description and --out");
	if ((rc = cli_config_load(&a->cfg, &p, &d)))
		return cli_fail("conformance", rc);
	/* the run covers the samples (2 T_b) and one whole period after t_settle */
	p.t_end = fmax(2 * d.T_b, p.t_settle + d.T_b * (1 + EMA_CONF_PERIOD_MARGIN));
	if ((rc = ema_params_derive(&p, &d)))
		return cli_fail("conformance", rc);
	if (!(j = ema_conf_case_new(&p, &d, c->id, c->desc, c->companion, c->diverges,
				    c->method_required)))
		return cli_fail("conformance", ema_error_status());
	snprintf(path, sizeof path, "%s/cases", a->out);
	if ((rc = ema_mkdir_p(path)) == 0) {
		snprintf(path, sizeof path, "%s/cases/%s.json", a->out, c->id);
		rc = ema_json_write(j, path);
	}
	json_decref(j);
	if (rc)
		return cli_fail("conformance", rc);
	if (!a->quiet)
		printf("emaref conformance: wrote %s\n", path);
	if (c->no_reference)
		return 0;
	if ((rc = ema_conf_make_references(a->out, c->id, NULL, c->relax, &made)) ||
	    (rc = ema_conf_manifest(a->out, c->revision)))
		return cli_fail("conformance", rc);
	if (!a->quiet)
		printf("  its references: %s/refs/%s/; manifest %s/manifest.json\n", a->out, c->id,
		       a->out);
	return 0;
}

/* --mpfr-samples: this rank's share of the cases (MPI a singleton when
 * started alone), then, once every rank is done, the manifest by rank 0.
 * The exit code is the same on every rank. */
static int mpfr_samples(const conf_args *c, const cli_args *a)
{
	ema_conf_mp_opts mo;
	int rank = 0, nranks = 1, made = 0, failed = 0, rc, ex, worst;
	double t0;

	if (a->cfg.nsets || a->cfg.config)
		return cli_usage_error("conformance", "--config and --set only with --make-case");
	if (MPI_Init(NULL, NULL) != MPI_SUCCESS) {
		fprintf(stderr, "emaref conformance: MPI_Init failed\n");
		return 1;
	}
	MPI_Comm_rank(MPI_COMM_WORLD, &rank);
	MPI_Comm_size(MPI_COMM_WORLD, &nranks);
	t0 = MPI_Wtime();
	ema_conf_mp_opts_default(&mo);
	mo.revision = c->revision;
	rc = ema_conf_mp_references(c->o.suite, c->o.only, &mo, rank, nranks, &made, &failed);
	ex = rc ? cli_fail("conformance", rc) : 0;
	if (!a->quiet)
		printf("emaref conformance: rank %d of %d: %d case%s with MPFR samples, %d failed, "
		       "%.1f s wall\n", rank, nranks, made, made == 1 ? "" : "s", failed,
		       MPI_Wtime() - t0);
	fflush(stdout);
	MPI_Allreduce(&ex, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
	if (rank == 0 && (rc = ema_conf_manifest(c->o.suite, c->revision)))
		worst = worst > 0 ? worst : cli_fail("conformance", rc);
	MPI_Bcast(&worst, 1, MPI_INT, 0, MPI_COMM_WORLD);
	if (rank == 0 && !a->quiet)
		printf("emaref conformance: MPFR samples on %d rank%s: %.1f s wall; %s/manifest.json\n",
		       nranks, nranks == 1 ? "" : "s", MPI_Wtime() - t0, c->o.suite);
	MPI_Finalize();
	return worst;
}

static void print_summary(const ema_conf_result *r, const char *out)
{
	size_t att = r->n - r->not_attempted;

	if (att == 0)
		printf("emaref conformance: not attempted: no output for any of the %zu cases\n", r->n);
	else
		printf("emaref conformance: conforms on %zu of %zu cases, at least %.1f digits "
		       "(%zu failed, %zu not attempted, %zu unusable)\n", r->passed, r->n,
		       r->min_digits, r->failed, r->not_attempted, r->errors);
	for (size_t i = 0; i < r->n; i++) {
		const ema_conf_case_res *c = &r->cases[i];
		if (c->status != EMA_CONF_FAIL && c->status != EMA_CONF_ERROR)
			continue;
		for (int q = 0; q < EMA_CONF_NQ; q++)
			if (c->q[q].status == EMA_CONF_FAIL || c->q[q].status == EMA_CONF_ERROR)
				printf("  %s %s %s: %s\n", c->id, ema_conf_q_name(q),
				       ema_conf_status_name(c->q[q].status), c->q[q].message);
		if (!c->sens_known) {
			printf("  %s sensitive to: %s\n", c->id, c->sens_note);
			continue;
		}
		printf("  %s sensitive to:%s", c->id, c->n_sens ? "" : " none of the study's mutants");
		for (size_t k = 0; k < c->n_sens; k++)
			printf("%s %s (%s)", k ? "," : "", c->sens[k].mutant,
			       ema_conf_q_name(c->sens[k].q));
		printf("\n");
	}
	printf("  outputs: %s/conformance.json, .md, .html\n", out);
}

int cli_conformance(int argc, char **argv)
{
	conf_args c = { .o = { .timeout_s = 600 } };
	cli_args a;
	char suite[4200];
	ema_conf_result *r = NULL;
	char work[4200];
	const char *out;
	int rc, made = 0;

	if ((rc = cli_parse("conformance", option, &c, argc, argv, &a)))
		return rc == CLI_HELP ? 0 : rc;
	if (c.make_case + c.make_reference + c.mpfr_samples + c.manifest > 1)
		return cli_usage_error("conformance", "give one of --make-case, --make-reference, "
				       "--mpfr-samples, --manifest");
	if (c.make_case)
		return make_case(&c, &a);
	if ((a.cfg.nsets || a.cfg.config))
		return cli_usage_error("conformance", "--config and --set only with --make-case");
	if (!c.o.suite && (c.make_reference || c.manifest || c.mpfr_samples))
		c.o.suite = "reference/suite";	/* written: where the user stands */
	else if (!c.o.suite)	/* read: the repository's suite, or the installed one */
		c.o.suite = ema_data_path("reference/suite", suite, sizeof suite);
	if (c.mpfr_samples)
		return mpfr_samples(&c, &a);
	if (c.make_reference || c.manifest) {
		if (c.make_reference &&
		    (rc = ema_conf_make_references(c.o.suite, c.o.only, NULL, c.relax, &made)))
			return cli_fail("conformance", rc);
		if ((rc = ema_conf_manifest(c.o.suite, c.revision)))
			return cli_fail("conformance", rc);
		if (!a.quiet)
			printf("emaref conformance: %d reference%s made; %s/manifest.json\n", made,
			       made == 1 ? "" : "s", c.o.suite);
		return 0;
	}
	if (!c.o.cmd == !c.o.cand_dir)
		return cli_usage_error("conformance", "give one of --candidate-cmd and --candidate-dir");
	out = a.out ? a.out : "reports/conformance";
	if ((rc = ema_out_dir_check(out)))
		return cli_fail("conformance", rc);
	if ((rc = cli_out_begin("conformance", out)))	/* one writer per directory */
		return rc;
	snprintf(work, sizeof work, "%s/candidate", out);
	c.o.work = work;
	if ((rc = ema_conf_run(&c.o, &r)))
		return cli_fail("conformance", rc) == 1 ? 1 : 2;
	if ((rc = ema_conf_write(r, out, c.junit)) || (rc = cli_out_commit())) {
		ema_conf_result_free(r);
		return cli_fail("conformance", rc);
	}
	if (!a.quiet)
		print_summary(r, out);
	rc = ema_conf_exit_code(r);
	ema_conf_result_free(r);
	return rc;
}
