/* cli_conformance.c - `emaref conformance`: score another implementation
 * on the conformance suite (validation/conformance/ema_conformance.h), or
 * make cases, their references and the suite's manifest.
 * Exit 0: every attempted case passes and one was attempted; 1: a case
 * fails or none was attempted (or a computation failed); 2: usage, an
 * unusable candidate or input. */
#include "cli.h"
#include "ema_conformance.h"
#include "ema_error.h"
#include "ema_io.h"
#include "ema_results.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char usage_text[] =
	"usage: emaref conformance --candidate-cmd 'CMD {case} {out}' | --candidate-dir DIR\n"
	"                          [--suite DIR] [--out DIR] [--junit FILE] [--timeout S]\n"
	"                          [--require] [--only ID[,ID...]] [--quiet]\n"
	"       emaref conformance --make-case --id ID --description TEXT [--companion ID]\n"
	"                          [--diverges] [--method-required] [--config F]\n"
	"                          [--set S.K=V]... [--no-reference] --out DIR\n"
	"       emaref conformance --make-reference [--suite DIR] [--only ID] [--revision R]\n"
	"                          [--relax-tolerances]\n"
	"       emaref conformance --manifest [--suite DIR] [--revision R]\n\n"
	"Scores a candidate implementation on every case of the suite (default\n"
	"reference/suite; protocol and formats: reference/suite/README.md).  With\n"
	"--candidate-cmd the command runs once per case through sh, {case} replaced\n"
	"by the case file and {out} by the folder it writes its outputs into\n"
	"(OUT/candidate/<id>/, with its stdout and stderr kept in candidate.log),\n"
	"killed after --timeout S (600); with --candidate-dir the outputs computed\n"
	"elsewhere are read from DIR/<id>/.  Outputs: OUT/conformance.json (schema\n"
	"emaref-conformance/1), conformance.md, conformance.html (default OUT:\n"
	"reports/conformance), --junit FILE (JUnit XML).  A file the candidate does\n"
	"not write is 'not attempted' and fails only with --require.\n"
	"--make-case writes DIR/cases/<ID>.json for the parameters given (--config,\n"
	"--set) and, unless --no-reference, its references DIR/refs/<ID>/ and the\n"
	"manifest DIR/manifest.json; a faulty case needs --companion (a normal case\n"
	"of DIR).  --make-reference regenerates the references (companions first)\n"
	"and the manifest; --manifest only the manifest.  A case tolerance finer than\n"
	"twice the reference's u_ref is refused, or with --relax-tolerances raised to\n"
	"the next decade that the reference resolves (stated in the case's\n"
	"tolerance_notes).\n"
	"Exit: 0 all attempted cases pass (one at least), 1 a case fails or none\n"
	"was attempted, 2 usage, an unusable candidate or input.\n";

enum { OPT_CMD = CLI_OPT_OWN, OPT_DIR, OPT_SUITE, OPT_JUNIT, OPT_TIMEOUT, OPT_REQUIRE,
       OPT_ONLY, OPT_MAKE_CASE, OPT_ID, OPT_DESC, OPT_COMPANION, OPT_DIVERGES,
       OPT_METHOD_REQUIRED, OPT_NO_REFERENCE, OPT_MAKE_REFERENCE, OPT_MANIFEST, OPT_REVISION,
       OPT_RELAX };

static const cli_option options[] = {
	{ "candidate-cmd", OPT_CMD, "a command" },
	{ "candidate-dir", OPT_DIR, "a directory" },
	{ "suite", OPT_SUITE, "a directory" },
	{ "junit", OPT_JUNIT, "a file" },
	{ "timeout", OPT_TIMEOUT, "a number of seconds" },
	{ "require", OPT_REQUIRE, NULL },
	{ "only", OPT_ONLY, "a case id" },
	{ "make-case", OPT_MAKE_CASE, NULL },
	{ "id", OPT_ID, "a case id" },
	{ "description", OPT_DESC, "a line of text" },
	{ "companion", OPT_COMPANION, "a case id" },
	{ "diverges", OPT_DIVERGES, NULL },
	{ "method-required", OPT_METHOD_REQUIRED, NULL },
	{ "no-reference", OPT_NO_REFERENCE, NULL },
	{ "make-reference", OPT_MAKE_REFERENCE, NULL },
	{ "manifest", OPT_MANIFEST, NULL },
	{ "revision", OPT_REVISION, "a text" },
	{ "relax-tolerances", OPT_RELAX, NULL },
	{ NULL, 0, NULL }
};

typedef struct conf_args {
	ema_conf_opts o;
	const char *junit, *id, *desc, *companion, *revision;
	int make_case, diverges, method_required, no_reference, make_reference, manifest, relax;
} conf_args;

static int option(void *ctx, int id, const char *v)
{
	conf_args *c = ctx;

	switch (id) {
	case OPT_CMD: c->o.cmd = v; return 0;
	case OPT_DIR: c->o.cand_dir = v; return 0;
	case OPT_SUITE: c->o.suite = v; return 0;
	case OPT_JUNIT: c->junit = v; return 0;
	case OPT_TIMEOUT:
		if (cli_number("conformance", "--timeout", v, &c->o.timeout_s))
			return 2;
		if (!(c->o.timeout_s > 0))
			return cli_usage_error("conformance", "--timeout %s: must be > 0 s", v);
		return 0;
	case OPT_REQUIRE: c->o.require = 1; return 0;
	case OPT_ONLY: c->o.only = v; return 0;
	case OPT_MAKE_CASE: c->make_case = 1; return 0;
	case OPT_ID: c->id = v; return 0;
	case OPT_DESC: c->desc = v; return 0;
	case OPT_COMPANION: c->companion = v; return 0;
	case OPT_DIVERGES: c->diverges = 1; return 0;
	case OPT_METHOD_REQUIRED: c->method_required = 1; return 0;
	case OPT_NO_REFERENCE: c->no_reference = 1; return 0;
	case OPT_MAKE_REFERENCE: c->make_reference = 1; return 0;
	case OPT_MANIFEST: c->manifest = 1; return 0;
	case OPT_REVISION: c->revision = v; return 0;
	case OPT_RELAX: c->relax = 1; return 0;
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
	}
	printf("  outputs: %s/conformance.json, .md, .html\n", out);
}

int cli_conformance(int argc, char **argv)
{
	conf_args c = { .o = { .suite = "reference/suite", .timeout_s = 600 } };
	cli_args a;
	ema_conf_result *r = NULL;
	char work[4200];
	const char *out;
	int rc, made = 0;

	if ((rc = cli_parse("conformance", usage_text, CLI_USE_CONFIG | CLI_USE_OUT | CLI_USE_QUIET,
			    options, option, &c, argc, argv, &a)))
		return rc == 1 ? 0 : 2;
	if (c.make_case + c.make_reference + c.manifest > 1)
		return cli_usage_error("conformance", "give one of --make-case, --make-reference, "
				       "--manifest");
	if (c.make_case)
		return make_case(&c, &a);
	if ((a.cfg.nsets || a.cfg.config))
		return cli_usage_error("conformance", "--config and --set only with --make-case");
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
	snprintf(work, sizeof work, "%s/candidate", out);
	c.o.work = work;
	if ((rc = ema_conf_run(&c.o, &r)))
		return cli_fail("conformance", rc) == 1 ? 1 : 2;
	if ((rc = ema_conf_write(r, out, c.junit))) {
		ema_conf_result_free(r);
		return cli_fail("conformance", rc);
	}
	if (!a.quiet)
		print_summary(r, out);
	rc = ema_conf_exit_code(r);
	ema_conf_result_free(r);
	return rc;
}
