/* test_common.c - the pieces that are written once and used everywhere
 * (issue 9): the direct parameter setters, the tolerance rule, the
 * derive-once and equilibrium-once model creation, the channel and column
 * table, the CSV reader, the finite-or-null JSON number, and the results
 * of a case computed before they are written. */
#include "ema_test.h"
#include "ema_case_results.h"
#include "ema_columns.h"
#include "ema_csv.h"
#include "ema_error.h"
#include "ema_file.h"
#include "ema_json.h"
#include "ema_model.h"
#include "ema_params.h"
#include "ema_results.h"
#include "ema_run.h"
#include "ema_tolerance.h"

#include <string.h>

static size_t idx(const char *name)
{
	int i = ema_param_index(name);

	ck_assert_msg(i >= 0, "no parameter %s", name);
	return (size_t)i;
}

START_TEST(set_number_checks_range_and_keeps_p)
{
	ema_params p, q;

	ema_params_default(&p);
	q = p;
	ck_assert_int_eq(ema_params_set_number(&p, "solver.rtol", 2.0, "--rtol"), EMA_ECONFIG);
	ck_assert_str_eq(ema_error_message(), "--rtol: [solver] rtol = 2: must be in (0, 1)");
	ck_assert_msg(memcmp(&p, &q, sizeof p) == 0, "p changed by a failed set");
	ck_assert_int_eq(ema_params_set_number(&p, "solver.rtol", NAN, "--rtol"), EMA_ECONFIG);
	ck_assert_ptr_nonnull(strstr(ema_error_message(), "NaN is not allowed"));
	ck_assert_int_eq(ema_params_set_number(&p, "solver.rtl", 1e-9, "--rtol"), EMA_ECONFIG);
	ck_assert_ptr_nonnull(strstr(ema_error_message(), "'solver.rtl': unknown parameter"));
	ck_assert_int_eq(ema_params_set_number(&p, "model.fault", 1, "x"), EMA_ECONFIG);
	ck_assert_ptr_nonnull(strstr(ema_error_message(), "not a numeric parameter"));

	ck_assert_int_eq(ema_params_set_number(&p, "solver.rtol", 1e-9, "--rtol"), EMA_OK);
	ck_assert_msg(p.rtol == 1e-9, "rtol = %.17g", p.rtol);
	ck_assert_int_eq(ema_param_provenance(&p, idx("solver.rtol")), EMA_PROV_USER);
	{
		char where[64];
		ema_param_where(&p, idx("solver.rtol"), where, sizeof where);
		ck_assert_str_eq(where, "--rtol: ");
	}
	/* the default value keeps its provenance, as from an INI line */
	ck_assert_int_eq(ema_params_set_number(&p, "solver.rtol", 1e-8, "--rtol"), EMA_OK);
	ck_assert_int_eq(ema_param_provenance(&p, idx("solver.rtol")), EMA_PROV_ASSUMED);
	/* an auto entry set to a number is no longer auto */
	ck_assert_int_eq(ema_params_set_number(&p, "solver.fixed_step", 1e-5, "t"), EMA_OK);
	ck_assert_int_eq(p.is_auto[idx("solver.fixed_step")], 0);
}
END_TEST

START_TEST(set_key_equals_set_text)
{
	ema_params a, b;

	ema_params_default(&a);
	ema_params_default(&b);
	ck_assert_int_eq(ema_params_set_key(&a, "solver.rtol", "1e-9", "--set"), EMA_OK);
	ck_assert_int_eq(ema_params_set_key(&a, "model.fault", "spall", "--set"), EMA_OK);
	ck_assert_int_eq(ema_params_set(&b, "solver.rtol=1e-9", "--set"), EMA_OK);
	ck_assert_int_eq(ema_params_set(&b, "model.fault=spall", "--set"), EMA_OK);
	ck_assert_msg(memcmp(&a, &b, sizeof a) == 0, "set_key and set differ");
	ck_assert_int_eq(ema_params_set_key(&a, "solver.rtol", "1e-9x", "--rtol"), EMA_ECONFIG);
	ck_assert_str_eq(ema_error_message(),
			 "--rtol: [solver] rtol = 1e-9x: not a number (a decimal one); must be in (0, 1)");
	ck_assert_int_eq(ema_params_set_key(&a, "nosuch.key", "1", "--x"), EMA_ECONFIG);
}
END_TEST

START_TEST(tolerance_rule)
{
	const double scale[3] = { 3e-7, 6.6e-10, 4e-6 };
	double atol[3];

	ema_tolerance_atol(2.0, 1e-8, scale, 3, atol);
	for (int i = 0; i < 3; i++)
		ck_assert_msg(atol[i] == 2.0 * 1e-8 * scale[i], "atol[%d] = %.17g", i, atol[i]);
}
END_TEST

/* ema_model_create_derived() on a derived set is ema_model_create(); the
 * equilibrium is solved at create time only: ema_model_initial() evaluates
 * no ball force and gives the same state every time. */
START_TEST(model_derived_once_equilibrium_once)
{
	ema_params p, q;
	ema_derived d;
	ema_model *a = NULL, *b = NULL;
	double ya[EMA_NSTATE], yb[EMA_NSTATE], sa[EMA_NSTATE], sb[EMA_NSTATE], rf, rt, rf2, rt2;
	unsigned long n0;

	ema_params_default(&p);
	ck_assert_int_eq(ema_params_set(&p, "model.fault=spall", "t"), 0);
	q = p;
	ck_assert_int_eq(ema_params_derive(&q, &d), 0);
	ck_assert_int_eq(ema_model_create(&a, &p), 0);
	ck_assert_int_eq(ema_model_create_derived(&b, &q, &d), 0);
	ck_assert_msg(memcmp(ema_model_derived(a), &d, sizeof d) == 0, "derived sets differ");
	ema_model_scales(a, sa);
	ema_model_scales(b, sb);
	ck_assert_msg(memcmp(sa, sb, sizeof sa) == 0, "tolerance scales differ");

	n0 = ema_model_ball_evals(a);
	ck_assert_int_eq(ema_model_initial(a, ya), 0);
	ck_assert_msg(ema_model_ball_evals(a) == n0, "ema_model_initial solved again: "
		      "%lu ball evaluations", ema_model_ball_evals(a) - n0);
	ema_model_residual(a, &rf, &rt);
	ck_assert_msg(rf > 0 && rf <= 1e-9 * p.F_p, "force residual %.17g", rf);
	ck_assert_int_eq(ema_model_initial(b, yb), 0);
	ema_model_residual(b, &rf2, &rt2);
	ck_assert_msg(memcmp(ya, yb, sizeof ya) == 0 && rf == rf2 && rt == rt2,
		      "equilibria differ");
	ck_assert_msg(ya[EMA_ZN] != 0.0, "no preload deflection");
	/* again, after the model was used: the same state */
	{
		double f[EMA_NSTATE];
		ck_assert_int_eq(ema_model_rhs(a, 0.3 * d.T_b, ya, f), 0);
	}
	ck_assert_int_eq(ema_model_initial(a, yb), 0);
	ck_assert_msg(memcmp(ya, yb, sizeof ya) == 0, "second initial state differs");
	ema_model_free(a);
	ema_model_free(b);
}
END_TEST

START_TEST(columns_one_table)
{
	ck_assert_int_eq(EMA_NCOLUMNS, 24);
	for (int i = 0; i < EMA_NDOF; i++) {
		char v[32], a[32];
		ck_assert_str_eq(ema_column_name(i), ema_channel_names[i]);
		snprintf(v, sizeof v, "v_%s", ema_channel_names[i]);
		snprintf(a, sizeof a, "a_%s", ema_channel_names[i]);
		ck_assert_str_eq(ema_column_name(EMA_NDOF + i), v);
		ck_assert_str_eq(ema_column_name(2 * EMA_NDOF + i), a);
		ck_assert_int_eq(ema_channel_index(ema_channel_names[i]), i);
	}
	for (int i = 0; i < EMA_NCOLUMNS; i++)
		ck_assert_int_eq(ema_column_index(ema_column_name(i)), i);
	ck_assert_str_eq(ema_column_name(EMA_THM), "theta_m");
	ck_assert_ptr_null(ema_column_name(-1));
	ck_assert_ptr_null(ema_column_name(EMA_NCOLUMNS));
	ck_assert_int_eq(ema_channel_index("v_x_s"), -1);
	ck_assert_int_eq(ema_channel_index(NULL), -1);
	ck_assert_int_eq(ema_column_index("t"), -1);
}
END_TEST

typedef struct rows {
	int n, stop_at;
	size_t line[8];
	int nf[8];
	char f[8][4][16];
} rows;

static int row(void *ctx, size_t line, int nf, char **f)
{
	rows *r = ctx;

	if (r->n == r->stop_at)
		return EMA_ERROR(EMA_EINPUT, "stop at line %zu", line);
	r->line[r->n] = line;
	r->nf[r->n] = nf;
	for (int k = 0; k < nf && k < 4; k++)
		snprintf(r->f[r->n][k], sizeof r->f[0][0], "%s", f[k]);
	r->n++;
	return 0;
}

START_TEST(csv_reader)
{
	char *dir = ema_test_tmpdir(), path[512];
	rows r = { .stop_at = -1 };
	FILE *f;

	snprintf(path, sizeof path, "%s/a.csv", dir);
	f = fopen(path, "w");
	ck_assert_ptr_nonnull(f);
	fputs("# comment\nt, \"x_s\" ,a_y_n\r\n\n  \n0,1.5,\t-2 \n  # indented comment\n1,,3", f);
	fclose(f);
	ck_assert_int_eq(ema_csv_each(path, row, &r), 0);
	ck_assert_int_eq(r.n, 3);
	ck_assert_int_eq((int)r.line[0], 2);
	ck_assert_int_eq((int)r.line[1], 5);
	ck_assert_int_eq((int)r.line[2], 7);
	ck_assert_int_eq(r.nf[0], 3);
	ck_assert_str_eq(r.f[0][1], "x_s");
	ck_assert_str_eq(r.f[0][2], "a_y_n");
	ck_assert_str_eq(r.f[1][2], "-2");
	ck_assert_str_eq(r.f[2][1], "");
	ck_assert_str_eq(r.f[2][2], "3");

	r = (rows){ .stop_at = 1 };
	ck_assert_int_eq(ema_csv_each(path, row, &r), EMA_EINPUT);
	ck_assert_str_eq(ema_error_message(), "stop at line 5");

	snprintf(path, sizeof path, "%s/missing.csv", dir);
	ck_assert_int_eq(ema_csv_each(path, row, &r), EMA_EIO);
	ck_assert_ptr_nonnull(strstr(ema_error_message(), "missing.csv: cannot open"));
	ema_test_rmdir(dir);
}
END_TEST

/* the bounded whole-file reader behind every input: a directory is not an
 * empty file, /dev/zero stops at its first NUL, a limit is a limit, a NUL
 * is named with its line; JSON through it */
START_TEST(file_reader_bounds)
{
	char *dir = ema_test_tmpdir(), path[512], *b = NULL;
	size_t n = 7;
	json_t *j;
	FILE *f;

	ck_assert_int_eq(ema_file_read(dir, 100, "CSV", NULL, &b, &n), EMA_EIO);
	ck_assert(b == NULL && n == 0);
	ck_assert_int_eq(ema_file_read("/dev/zero", 1 << 20, "CSV", NULL, &b, &n), EMA_EINPUT);
	ck_assert_ptr_nonnull(strstr(ema_error_message(), "/dev/zero:1: a NUL byte (byte 0"));
	snprintf(path, sizeof path, "%s/a.json", dir);
	f = fopen(path, "w");
	ck_assert_ptr_nonnull(f);
	fputs("{\"a\": 1,\n \"b\": [2, 3]}\n", f);
	fclose(f);
	ck_assert_int_eq(ema_file_read(path, 10, "JSON", "raise it with --x", &b, &n), EMA_EINPUT);
	ck_assert_ptr_nonnull(strstr(ema_error_message(), "larger than the input limit of 10 bytes (raise it with --x)"));
	ck_assert_int_eq(ema_file_read(path, 100, "JSON", NULL, &b, &n), 0);
	ck_assert(n == 23 && b[n] == '\0' && b[0] == '{');
	free(b);
	ck_assert_ptr_nonnull(j = ema_json_load(path, JSON_REJECT_DUPLICATES, 0));
	ck_assert_int_eq(json_integer_value(json_object_get(j, "a")), 1);
	json_decref(j);
	ck_assert_ptr_null(ema_json_load_buffer("{\"a\": 1, \"a\": 2}", 16, "dup", JSON_REJECT_DUPLICATES));
	ck_assert_ptr_nonnull(strstr(ema_error_message(), "dup:1:"));
	ck_assert_ptr_null(ema_json_load_buffer("{\n\"a\": \0}", 10, "nul", 0));
	ck_assert_ptr_nonnull(strstr(ema_error_message(), "nul:2: a NUL byte (byte 7 of the file): not a text JSON file"));
	ck_assert_ptr_null(ema_json_load(dir, 0, 0));
	ck_assert_int_eq(ema_error_status(), EMA_EIO);
	ema_test_rmdir(dir);
}
END_TEST

START_TEST(json_finite_or_null)
{
	json_t *a = ema_json_finite(1.5), *b = ema_json_finite(NAN),
	       *c = ema_json_finite(-INFINITY);

	ck_assert(json_is_real(a) && json_real_value(a) == 1.5);
	ck_assert(json_is_null(b));
	ck_assert(json_is_null(c));
	json_decref(a);
	json_decref(b);
	json_decref(c);
}
END_TEST

/* The results written with a case are those of ema_case_fft() and
 * ema_case_rms(), computed before the writer sees them. */
START_TEST(case_results_before_writing)
{
	ema_params p;
	ema_derived d;
	ema_case c;
	ema_case_opts o = { .keep_samples = 1, .harmonics = 1 };
	ema_fft_opts fo = { EMA_SPEC_RECT, 2.0, 0.0 };
	ema_case_results r;
	double P[EMA_NDOF][EMA_NHARM], rms[EMA_NDOF];
	json_t *j, *h;

	ema_params_default(&p);
	ck_assert_int_eq(ema_params_set_number(&p, "simulation.t_settle", 0.0, "t"), 0);
	ck_assert_int_eq(ema_params_derive(&p, &d), 0);
	o.t_end = 2.2 * d.T_b;
	ck_assert_msg(ema_case_run_derived(&p, &d, &o, &c) == 0, "%s", c.message);
	ck_assert(c.harm_ok);
	ema_case_results_compute(&c, &fo, &r);
	ck_assert_int_eq(ema_case_fft(&c, &fo, P, NULL), 0);
	ema_case_rms(&c, fo.t_start, rms);
	ck_assert(r.fft_ok);
	ck_assert_msg(memcmp(P, r.fft_P, sizeof P) == 0, "FFT peaks differ");
	ck_assert_msg(memcmp(rms, r.rms, sizeof rms) == 0, "RMS differ");
	ck_assert_msg(r.delta_used == ema_fft_delta(&c, &fo), "delta %.17g", r.delta_used);
	j = ema_case_json(&c, &r);
	h = json_object_get(json_object_get(j, "harmonics"), "fft_rect");
	ck_assert_ptr_nonnull(h);
	ck_assert_msg(json_real_value(json_array_get(json_object_get(h, "y_n"), 0)) ==
		      P[EMA_YN][0], "run.json P1 y_n");
	ck_assert_msg(json_real_value(json_object_get(json_object_get(j, "acceleration_rms"),
						      "theta_m")) == rms[EMA_THM], "run.json RMS");
	json_decref(j);
	ema_case_free(&c);
}
END_TEST

Suite *make_suite(void)
{
	Suite *s = suite_create("common");
	TCase *tc;

	tc = ema_tcase(s, "once", 1, 0);
	tcase_add_test(tc, set_number_checks_range_and_keeps_p);
	tcase_add_test(tc, set_key_equals_set_text);
	tcase_add_test(tc, tolerance_rule);
	tcase_add_test(tc, model_derived_once_equilibrium_once);
	tcase_add_test(tc, columns_one_table);
	tcase_add_test(tc, csv_reader);
	tcase_add_test(tc, file_reader_bounds);
	tcase_add_test(tc, json_finite_or_null);
	tc = ema_tcase(s, "results", 0, 0);
	tcase_add_test(tc, case_results_before_writing);
	return s;
}

EMA_TEST_MAIN()
