/* cli_options.c - the parser of the command-line table (cli_table.h):
 * getopt_long over the rows a subcommand takes, each value parsed by its
 * kind (numbers by ema_number_parse, the configuration reader's rule),
 * and every error in one wording, naming the option:
 *   emaref simulate: unknown option '--t-edn'; did you mean '--t-end'?
 *   emaref simulate: option '--t-end' needs a number, got '4mm'
 *   emaref simulate: option '--out' needs a directory
 *   emaref simulate: option '--quiet' takes no value
 *   emaref simulate: option '--out' given twice ('a', then 'b')
 *   emaref simulate: unexpected argument 'extra'
 * each followed by "Try 'emaref simulate --help'." (exit 2). */
#include "cli.h"

#include "ema_number.h"
#include "ema_suggest.h"

#include <errno.h>
#include <getopt.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define MAX_OPTS 64

/* What an argument of row r is, for "needs ...". */
static const char *noun(const cli_opt *r, char *buf, size_t n)
{
	switch (r->kind) {
	case CLI_NUMBER: return "a number";
	case CLI_INT: return "an integer";
	case CLI_RANGE: return "LO:HI (two finite numbers)";
	case CLI_PATH: return r->metavar && !strcmp(r->metavar, "DIR") ? "a directory" :
			      "a file name";
	case CLI_KEYVAL:
		snprintf(buf, n, "%s", r->metavar);
		return buf;
	default:
		snprintf(buf, n, "a value (%s)", r->metavar ? r->metavar : "text");
		return buf;
	}
}

int cli_bad_value(const cli_value *v, const char *what)
{
	return cli_usage_error(v->cmd, "option '--%s' needs %s, got '%s'", v->opt, what,
			       v->text ? v->text : "");
}

/* A number of kind NUMBER: finite, within the doubles' normal range. */
static int number(const cli_value *v, const char *s, double *x)
{
	switch (ema_number_parse(s, x)) {
	case EMA_NUMBER_OK:
		return 0;
	case EMA_NUMBER_UNDERFLOW:
		return cli_bad_value(v, "a number not below the smallest normal double");
	case EMA_NUMBER_SYNTAX:
		return cli_bad_value(v, "a number");
	default:
		return cli_bad_value(v, "a finite number");
	}
}

/* Fill v from text by the kind of row r; 0 or 2 after the message. */
static int parse_value(const cli_opt *r, const char *text, cli_value *v)
{
	char buf[160];

	v->text = text;
	switch (r->kind) {
	case CLI_FLAG:
	case CLI_STRING:
		return 0;
	case CLI_PATH:
		return *text ? 0 : cli_bad_value(v, noun(r, buf, sizeof buf));
	case CLI_KEYVAL: {
		const char *eq = strchr(text, '=');
		return eq && eq > text ? 0 : cli_bad_value(v, noun(r, buf, sizeof buf));
	}
	case CLI_NUMBER:
		return number(v, text, &v->num);
	case CLI_RANGE: {
		const char *c = strchr(text, ':');
		size_t n = c ? (size_t)(c - text) : 0;
		if (!c || n >= sizeof buf)
			return cli_bad_value(v, noun(r, buf, sizeof buf));
		memcpy(buf, text, n);
		buf[n] = '\0';
		if (ema_number_parse(buf, &v->num) || ema_number_parse(c + 1, &v->hi))
			return cli_bad_value(v, noun(r, buf, sizeof buf));
		return 0;
	}
	default: {	/* CLI_INT: digits exactly, or an integral decimal < 2^53 */
		const char *d = text + (*text == '+' || *text == '-');
		char *end;
		if (*d && d[strspn(d, "0123456789")] == '\0') {
			errno = 0;
			v->neg = *text == '-';
			if (v->neg) {
				v->i = strtoll(text, &end, 10);
				v->u = 0;
			} else {
				v->u = strtoull(d, &end, 10);
				v->i = v->u > (unsigned long long)LLONG_MAX ? LLONG_MAX :
				       (long long)v->u;
			}
			if (errno == ERANGE)
				return cli_bad_value(v, "an integer within 64 bits");
			v->num = v->neg ? (double)v->i : (double)v->u;
			return 0;
		}
		if (ema_number_parse(text, &v->num) || v->num != floor(v->num) ||
		    fabs(v->num) > 9007199254740992.0)
			return cli_bad_value(v, "an integer");
		v->i = (long long)v->num;
		v->neg = v->num < 0;
		v->u = v->neg ? 0 : (unsigned long long)v->i;
		return 0;
	}
	}
}

static int common_option(const char *cmd, int id, const cli_value *v, cli_args *a)
{
	switch (id) {
	case CLI_OPT_CONFIG:
		a->cfg.config = v->text;
		return 0;
	case CLI_OPT_SET:
		return cli_config_add(&a->cfg, cmd, NULL, v->text, "--set");
	case CLI_OPT_OUT:
		a->out = v->text;
		return 0;
	default:	/* CLI_OPT_QUIET */
		a->quiet = 1;
		return 0;
	}
}

/* The error for an argument getopt_long did not take (arg as given). */
static int unknown(const char *cmd, const cli_opt *const *rows, int n, const char *arg)
{
	char name[EMA_SUGGEST_LEN], list[512] = "";
	size_t len = strspn(arg, "-"), k;
	const char *best;
	ema_suggest sg;
	int matches = 0;

	snprintf(name, sizeof name, "%s", arg + len);
	name[strcspn(name, "=")] = '\0';
	k = strlen(name);
	for (int i = 0; i < n && len == 2 && k; i++) {
		if (!strcmp(rows[i]->name, name) && rows[i]->kind == CLI_FLAG)
			return cli_usage_error(cmd, "option '--%s' takes no value", name);
		if (!strncmp(rows[i]->name, name, k)) {
			size_t l = strlen(list);
			snprintf(list + l, sizeof list - l, "%s'--%s'", matches++ ? ", " : "",
				 rows[i]->name);
		}
	}
	if (matches > 1)
		return cli_usage_error(cmd, "option '%s' is ambiguous: %s", arg, list);
	ema_suggest_init(&sg, name);
	for (int i = 0; i < n; i++)
		ema_suggest_add(&sg, rows[i]->name);
	if (len >= 1 && k && (best = ema_suggest_best(&sg)))
		return cli_usage_error(cmd, "unknown option '%s'; did you mean '--%s'?", arg, best);
	return cli_usage_error(cmd, "unknown option '%s'", arg);
}

int cli_parse(const char *cmd, cli_handler fn, void *ctx, int argc, char **argv,
	      cli_args *a)
{
	static const cli_opt help = { "help", CLI_OPT_HELP, CLI_FLAG, 0, NULL, NULL };
	const cli_command *c = cli_command_find(cmd);
	const cli_opt *rows[MAX_OPTS], *common;
	const char *seen[MAX_OPTS];
	struct option lo[MAX_OPTS + 1];
	size_t ncommon;
	int n = 0, id;

	memset(a, 0, sizeof *a);
	if (!c)
		return cli_usage_error(cmd, "internal: no table for this command");
	a->out = c->out_default;	/* the table's default; --out replaces it */
	common = cli_common_opts(&ncommon);
	rows[n++] = &help;
	for (size_t k = 0; k < ncommon; k++)
		if (cli_takes(c, &common[k]))
			rows[n++] = &common[k];
	for (const cli_opt *o = c->opts; o->name; o++) {
		if (n == MAX_OPTS)
			return cli_usage_error(cmd, "internal: more than %d options", MAX_OPTS);
		rows[n++] = o;
	}
	for (int k = 0; k < n; k++) {
		lo[k] = (struct option){ rows[k]->name,
			rows[k]->kind == CLI_FLAG ? no_argument : required_argument, NULL,
			rows[k]->id };
		seen[k] = NULL;
	}
	lo[n] = (struct option){ 0, 0, 0, 0 };

	/* '+': stop at the first operand (none is accepted); ':': report a
	 * missing value as ':'; errors are printed here, not by getopt */
	opterr = 0;
	optind = 0;
	while ((id = getopt_long(argc, argv, "+:h", lo, NULL)) != -1) {
		cli_value v = { .cmd = cmd };
		char buf[160];
		int k, rc;

		if (id == '?' || id == ':')
			for (k = 0; k < n && rows[k]->id != optopt; k++)
				;
		else
			for (k = 0; k < n && rows[k]->id != id; k++)
				;
		if (id == ':' && k < n)
			return cli_usage_error(cmd, "option '--%s' needs %s", rows[k]->name,
					       noun(rows[k], buf, sizeof buf));
		if (id == '?' || id == ':' || k == n)
			return unknown(cmd, rows, n, argv[optind - 1]);
		if (id == CLI_OPT_HELP) {
			if (!cli_is_silent())
				cli_print_help(c, stdout);
			return CLI_HELP;
		}
		v.opt = rows[k]->name;
		if (seen[k] && !(rows[k]->flags & CLI_REPEAT) && !optarg)
			return cli_usage_error(cmd, "option '--%s' given twice", v.opt);
		if (seen[k] && !(rows[k]->flags & CLI_REPEAT))
			return cli_usage_error(cmd, "option '--%s' given twice ('%s', then '%s')",
					       v.opt, seen[k], optarg);
		seen[k] = optarg ? optarg : "";
		if ((rc = parse_value(rows[k], optarg, &v)))
			return rc;
		if (id < CLI_OPT_OWN)
			rc = common_option(cmd, id, &v, a);
		else
			rc = fn(ctx, id, &v);
		if (rc)
			return rc;
	}
	if (optind < argc)
		return cli_usage_error(cmd, "unexpected argument '%s'", argv[optind]);
	return 0;
}
