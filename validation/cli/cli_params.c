/* cli_params.c - `emaref params`: every parameter of MODEL_SPEC §2 and
 * every derived quantity of §3 with unit and provenance, as a table or as
 * JSON (ema_params_json()). */
#include "cli.h"

#include "ema_error.h"
#include "ema_params.h"

#include <jansson.h>
#include <stdio.h>
#include <string.h>

/* Display width of a UTF-8 string (code points; the symbols are Greek). */
static int width(const char *s)
{
	int w = 0;

	for (; *s; s++)
		w += ((unsigned char)*s & 0xC0) != 0x80;
	return w;
}

static void pad(const char *s, int w)
{
	int k = width(s);

	fputs(s, stdout);
	for (; k < w; k++)
		putchar(' ');
}

static void print_table(const ema_params *p, const ema_derived *d)
{
	size_t i;

	printf("emaref parameters (profile %s; errata E2 %s, E3 %s, E4 %s)\n\n",
	       ema_profile_name(p->profile), ema_erratum_name(p->errata.E2),
	       ema_erratum_name(p->errata.E3), ema_erratum_name(p->errata.E4));
	printf("%-28s %-28s %-10s %-10s %s\n", "key", "value", "unit", "symbol",
	       "provenance");
	for (i = 0; i < ema_param_count(); i++) {
		const ema_param_desc *e = ema_param_get(i);
		char name[96], val[64];

		snprintf(name, sizeof name, "%s.%s", e->section, e->key);
		ema_param_format(p, i, val, sizeof val);
		if (strcmp(val, "auto") == 0) {
			char num[40];
			ema_fmt_number(num, sizeof num, ema_param_value(p, i));
			snprintf(val, sizeof val, "%s (auto)", num);
		}
		printf("%-28s %-28s %-10s ", name, val, *e->unit ? e->unit : "-");
		pad(e->symbol, 10);
		printf(" %s\n", ema_provenance_name(ema_param_provenance(p, i)));
	}
	printf("\nderived quantities (MODEL_SPEC §3%s)\n\n",
	       ema_derived_count() > ema_derived_spec_count() ?
	       ", then preloads §8 and event phases §7" : "");
	printf("%-28s %-28s %-10s %s\n", "key", "value", "unit", "provenance");
	for (i = 0; i < ema_derived_count(); i++) {
		char val[40];
		ema_fmt_number(val, sizeof val, ema_derived_value(d, i));
		printf("%-28s %-28s %-10s %s\n", ema_derived_key(i), val,
		       *ema_derived_unit(i) ? ema_derived_unit(i) : "-",
		       ema_provenance_name(ema_derived_provenance(p, i)));
	}
}

static int option(void *ctx, int id, const cli_value *v)
{
	(void)id;	/* PAR_JSON */
	(void)v;
	*(int *)ctx = 1;
	return 0;
}

int cli_params(int argc, char **argv)
{
	cli_args a;
	const cli_config *c = &a.cfg;
	ema_params p;
	ema_derived d;
	int json = 0, rc;

	if ((rc = cli_parse("params", option, &json, argc, argv, &a)))
		return rc == CLI_HELP ? 0 : rc;
	rc = cli_config_load(c, &p, &d);
	if (rc != EMA_OK)
		return cli_fail("params", rc);
	if (json) {
		json_t *j = ema_params_json(&p, &d);
		if (!j)
			return cli_fail("params", EMA_ENOMEM);
		rc = json_dumpf(j, stdout, JSON_INDENT(2) | JSON_REAL_PRECISION(17));
		json_decref(j);
		if (rc != 0 || fputc('\n', stdout) == EOF || fflush(stdout) != 0) {
			fprintf(stderr, "emaref params: cannot write the output\n");
			return 2;
		}
	} else {
		print_table(&p, &d);
		if (fflush(stdout) != 0) {
			fprintf(stderr, "emaref params: cannot write the output\n");
			return 2;
		}
	}
	return 0;
}
