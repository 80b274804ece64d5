/* test_expdata.c - experimental_data/ and its loader (validation/expdata/ema_expdata).
 *
 * Layer 1 of STYLE.md (unit values against the specification): the files
 * hold Table 2, the rig facts and the simulated values exactly as
 * MODEL_SPEC.md §11 quotes them (exact comparison: the same decimal literal
 * parses to the same double), and both readings of Table 2 give the FC
 * values printed in §11.  Layer 6 (error paths): broken copies of the files
 * in a temporary directory give EMA_EINPUT naming the file and the key.
 *
 * Tolerances: FC against the 4-decimal values of spec §11: 5e-5 (half a
 * unit in the last printed place).  See test_table2_fc for the three spec
 * values of the increase_rate reading that are off by one in that place.
 */
#include "ema_test.h"
#include "ema_expdata.h"
#include "ema_file.h"
#include "ema_error.h"
#include "ema_io.h"

#include <jansson.h>
#include <string.h>

static const char *const rows[4] = { "y_s", "z_s", "y_n", "z_n" };

static ema_expdata *load_repo(void)
{
	char dir[4096];
	ema_expdata *d = NULL;
	int rc;

	snprintf(dir, sizeof dir, "%s/experimental_data", ema_test_src());
	rc = ema_expdata_load(dir, &d);
	ck_assert_msg(rc == EMA_OK, "load %s: %s", dir, ema_error_message());
	ck_assert_ptr_nonnull(d);
	return d;
}

/* Table 2 as printed, spec §11 */
START_TEST(test_table2_cells)
{
	static const double want[4][3] = {
		{ 46.9832, -11.2515, 111.486 },
		{ 59.3389, -15.1929, 88.1544 },
		{ 10.7598, -58.4076, 58.8222 },
		{ 22.3039, -40.7564, 71.6203 },
	};
	ema_expdata *d = load_repo();
	ema_expdata_prov p[3];
	double r[3];

	ck_assert_str_eq(ema_expdata_table2_title(d),
			 "Amplitude Increase Rate (%)");
	ck_assert_uint_eq(ema_expdata_table2_nrows(d), 4);
	ck_assert_str_eq(ema_expdata_table2_column(d, 1), "f_b");
	ck_assert_str_eq(ema_expdata_table2_column(d, 2), "2f_b");
	ck_assert_str_eq(ema_expdata_table2_column(d, 3), "3f_b");
	ck_assert_ptr_null(ema_expdata_table2_column(d, 4));
	for (int i = 0; i < 4; i++) {
		ck_assert_str_eq(ema_expdata_table2_row_name(d, (size_t)i),
				 rows[i]);
		ck_assert_int_eq(ema_expdata_table2_row(d, rows[i], r, p),
				 EMA_OK);
		for (int h = 0; h < 3; h++) {
			ck_assert_msg(r[h] == want[i][h],
				      "%s h=%d: %.17g, want %.17g", rows[i],
				      h + 1, r[h], want[i][h]);
			ck_assert_str_eq(p[h].file, "table2.json");
			ck_assert_str_eq(p[h].unit, "%");
			ck_assert_ptr_nonnull(strstr(p[h].location, "Table 2"));
			ck_assert_ptr_nonnull(p[h].printed);
			ck_assert_msg(strtod(p[h].printed, NULL) == r[h],
				      "printed '%s' vs value %.17g",
				      p[h].printed, r[h]);
		}
	}
	ck_assert_int_eq(ema_expdata_table2_row(d, "x_s", r, NULL),
			 EMA_ECONFIG);
	ema_expdata_free(d);
}
END_TEST

/* Both readings of spec §11, computed by the loader from the cells. */
START_TEST(test_table2_fc)
{
	/* spec §11, 4 decimals */
	static const double spec_rate[4] = { 0.7576, 0.4400, 1.0647, 0.9008 };
	static const double spec_terms[4] = { 1.4722, 1.3230, 0.1117, 0.5317 };
	/* Exact decimal sums of the printed cells, e.g. y_s:
	 * (-46.9832 + 11.2515 + 111.486)/100 = 0.757543. */
	static const double exact_rate[4] = { 0.757543, 0.440084, 1.0647,
					      0.900728 };
	static const double exact_terms[4] = { 1.472177, 1.323004, 0.111744,
					       0.531678 };
	const double tol = 5e-5;	/* half a unit in the 4th decimal */
	ema_expdata *d = load_repo();
	double fc;

	ck_assert_int_eq(ema_expdata_table2_default(d),
			 EMA_EXPDATA_INCREASE_RATE);
	ck_assert_str_eq(ema_expdata_reading_name(EMA_EXPDATA_INCREASE_RATE),
			 "increase_rate");
	ck_assert_str_eq(ema_expdata_reading_name(EMA_EXPDATA_FC_TERMS),
			 "fc_terms");
	for (int i = 0; i < 4; i++) {
		/* the arithmetic of Eq. (34), to rounding */
		ck_assert_int_eq(ema_expdata_table2_fc(d, rows[i],
				 EMA_EXPDATA_INCREASE_RATE, &fc), EMA_OK);
		ck_assert_abs(fc, exact_rate[i], 1e-14);
		/* Spec §11 prints 0.7576, 0.4400, 0.9008 for y_s, z_s, z_n;
		 * the printed cells give 0.757543, 0.440084, 0.900728, which
		 * round to 0.7575, 0.4401, 0.9007: the spec is one unit off in
		 * the last place for three of the four rows (|diff| <= 8.4e-5).
		 * We assert the correctly rounded values at 5e-5 and the spec's
		 * printed values at one unit of the last place (1e-4). */
		ck_assert_abs(fc, round(exact_rate[i] * 1e4) / 1e4, tol);
		ck_assert_abs(fc, spec_rate[i], 1e-4);

		ck_assert_int_eq(ema_expdata_table2_fc(d, rows[i],
				 EMA_EXPDATA_FC_TERMS, &fc), EMA_OK);
		ck_assert_abs(fc, exact_terms[i], 1e-14);
		ck_assert_abs(fc, spec_terms[i], tol);
	}
	/* the prose of Section 6: FC in y higher than in z, true only in
	 * the default reading */
	{
		double ys, zs, yn, zn;
		ema_expdata_table2_fc(d, "y_s", EMA_EXPDATA_INCREASE_RATE, &ys);
		ema_expdata_table2_fc(d, "z_s", EMA_EXPDATA_INCREASE_RATE, &zs);
		ema_expdata_table2_fc(d, "y_n", EMA_EXPDATA_INCREASE_RATE, &yn);
		ema_expdata_table2_fc(d, "z_n", EMA_EXPDATA_INCREASE_RATE, &zn);
		ck_assert(ys > zs && yn > zn);
		ema_expdata_table2_fc(d, "y_n", EMA_EXPDATA_FC_TERMS, &yn);
		ema_expdata_table2_fc(d, "z_n", EMA_EXPDATA_FC_TERMS, &zn);
		ck_assert(yn < zn);
	}
	ck_assert_int_eq(ema_expdata_table2_fc(d, "theta_m",
			 EMA_EXPDATA_INCREASE_RATE, &fc), EMA_ECONFIG);
	ck_assert_ptr_nonnull(ema_expdata_reading_formula(d,
			      EMA_EXPDATA_INCREASE_RATE));
	ck_assert_ptr_nonnull(ema_expdata_reading_description(d,
			      EMA_EXPDATA_FC_TERMS));
	ema_expdata_free(d);
}
END_TEST

/* rig.json: spec §11 test-rig bullet */
START_TEST(test_rig)
{
	ema_expdata *d = load_repo();
	ema_expdata_prov p;
	const double *f;
	const char *s;
	size_t n;
	double v, len;
	int sign[3];

	ck_assert_int_eq(ema_expdata_rig_sampling(d, &v, &len, &p, NULL), 0);
	ck_assert(v == 25600 && len == 5);
	ck_assert_ptr_nonnull(strstr(p.quote, "25.6 kHz"));
	ck_assert_int_eq(ema_expdata_rig_fb(d, &v, &p), 0);
	ck_assert(v == 42.9);
	ck_assert_ptr_nonnull(strstr(p.quote, "42.9 Hz"));
	ck_assert_ptr_nonnull(strstr(p.location, "Section 6"));
	ck_assert_int_eq(ema_expdata_rig_peak(d, NULL, 2, &v, NULL), 0);
	ck_assert(v == 85.9);
	ck_assert_int_eq(ema_expdata_rig_peak(d, "y_s", 3, &v, NULL), 0);
	ck_assert(v == 128.8);
	ck_assert_int_eq(ema_expdata_rig_peak(d, "y_n", 3, &v, &p), 0);
	ck_assert(v == 130);
	ck_assert_str_eq(p.key, "peak_3f_b.y_n");
	ck_assert_int_eq(ema_expdata_rig_peak(d, "y_n", 2, &v, NULL), 0);
	ck_assert(v == 85.9);
	ck_assert_int_eq(ema_expdata_rig_peak(d, "y_n", 1, &v, NULL), 0);
	ck_assert(v == 42.9);
	ck_assert_int_eq(ema_expdata_rig_peak(d, "y_n", 4, &v, NULL),
			 EMA_ECONFIG);
	ck_assert_int_eq(ema_expdata_rig_peak(d, "q", 2, &v, NULL),
			 EMA_ECONFIG);
	ck_assert_int_eq(ema_expdata_rig_interference(d, &f, &n, NULL), 0);
	ck_assert(n == 2 && f[0] == 100.2 && f[1] == 114.5);
	ck_assert_int_eq(ema_expdata_number(d, EMA_EXPDATA_RIG, "slot_width",
					    &v, &p), 0);
	ck_assert(v == 0.001);
	ck_assert_str_eq(p.unit, "m");
	ck_assert_int_eq(ema_expdata_text(d, EMA_EXPDATA_RIG, "slot_direction",
					  &s, NULL), 0);
	ck_assert_str_eq(s, "y");
	ck_assert_int_eq(ema_expdata_text(d, EMA_EXPDATA_RIG, "motor", &s,
					  NULL), 0);
	ck_assert_str_eq(s, "Siemens 1FL6042");
	ck_assert_int_eq(ema_expdata_text(d, EMA_EXPDATA_RIG, "sensor_screw",
					  &s, NULL), 0);
	ck_assert_ptr_nonnull(strstr(s, "bearing #2"));
	ck_assert_int_eq(ema_expdata_harmonic_change(d, EMA_EXPDATA_RIG, sign,
						     NULL), 0);
	ck_assert(sign[0] == -1 && sign[1] == -1 && sign[2] == 1);
	/* wrong type through the generic accessor */
	ck_assert_int_eq(ema_expdata_number(d, EMA_EXPDATA_RIG, "motor", &v,
					    NULL), EMA_ECONFIG);
	ema_expdata_free(d);
}
END_TEST

/* simulated.json: spec §11 simulated bullet */
START_TEST(test_simulated)
{
	ema_expdata *d = load_repo();
	ema_expdata_prov p;
	double v;
	int sign[3];

	ck_assert_int_eq(ema_expdata_sim_fb(d, &v, &p), 0);
	ck_assert(v == 40.29);
	ck_assert_ptr_nonnull(strstr(p.quote, "40.29 Hz"));
	ck_assert_int_eq(ema_expdata_sim_fc(d, "y_n", &v, &p), 0);
	ck_assert(v == 1.4072);
	ck_assert_ptr_nonnull(strstr(p.location, "Figure 14"));
	ck_assert_int_eq(ema_expdata_sim_fc(d, "y_s", &v, NULL), 0);
	ck_assert(v == 0.9949);
	ck_assert_int_eq(ema_expdata_sim_fc(d, "theta_m", &v, &p), 0);
	ck_assert(v == -0.6752);
	ck_assert_ptr_nonnull(strstr(p.quote, "-0.6752"));
	ck_assert_int_eq(ema_expdata_sim_has_fc(d, "x_s"), 0);
	ck_assert_int_eq(ema_expdata_sim_fc(d, "x_s", &v, NULL), EMA_ECONFIG);
	ck_assert_ptr_nonnull(strstr(ema_error_message(), "Figure 14"));
	ck_assert_int_eq(ema_expdata_sim_fc(d, "bogus", &v, NULL), EMA_ECONFIG);
	ck_assert_int_eq(ema_expdata_harmonic_change(d, EMA_EXPDATA_SIMULATED,
						     sign, &p), 0);
	ck_assert(sign[0] == -1 && sign[1] == -1 && sign[2] == 1);
	ck_assert_int_eq(ema_expdata_number(d, EMA_EXPDATA_SIMULATED, "step",
					    &v, NULL), 0);
	ck_assert(v == 3.90625e-5 && v == 1.0 / 25600);	/* exact in binary */
	ck_assert_int_eq(ema_expdata_number(d, EMA_EXPDATA_SIMULATED,
					    "duration", &v, NULL), 0);
	ck_assert(v == 10);
	ck_assert_int_eq(ema_expdata_number(d, EMA_EXPDATA_SIMULATED,
					    "method_order", &v, NULL), 0);
	ck_assert(v == 5);
	ema_expdata_free(d);
}
END_TEST

/* every number has its provenance */
START_TEST(test_provenance)
{
	ema_expdata *d = load_repo();
	ema_expdata_prov p;

	for (int f = 0; f < EMA_EXPDATA_NFILES; f++) {
		size_t n = ema_expdata_count(d, (enum ema_expdata_file)f);
		ck_assert_uint_gt(n, 0);
		for (size_t i = 0; i < n; i++) {
			const char *k = ema_expdata_key(d,
					(enum ema_expdata_file)f, i);
			ck_assert_ptr_nonnull(k);
			ck_assert_int_eq(ema_expdata_prov_get(d,
					 (enum ema_expdata_file)f, k, &p), 0);
			ck_assert_str_eq(p.file, ema_expdata_file_name(
					 (enum ema_expdata_file)f));
			ck_assert_str_eq(p.key, k);
			ck_assert_msg(p.location && *p.location && p.quote &&
				      *p.quote && p.unit && p.citation &&
				      strstr(p.citation, "Actuators 2022"),
				      "%s: %s: incomplete provenance",
				      p.file, k);
		}
		ck_assert_ptr_null(ema_expdata_key(d, (enum ema_expdata_file)f,
						   n));
	}
	ck_assert_int_eq(ema_expdata_prov_get(d, EMA_EXPDATA_TABLE2, "table",
					      &p), 0);
	ck_assert_ptr_nonnull(strstr(p.quote, "Table 2"));
	ck_assert_int_eq(ema_expdata_prov_get(d, EMA_EXPDATA_TABLE2,
			 "readings.increase_rate", &p), 0);
	ck_assert_ptr_nonnull(strstr(p.location, "MODEL_SPEC"));
	ck_assert_int_eq(ema_expdata_prov_get(d, EMA_EXPDATA_RIG, "nothing",
					      &p), EMA_ECONFIG);
	ema_expdata_free(d);
}
END_TEST

/* the default directory follows $EMAREF_EXPDATA */
START_TEST(test_default_dir)
{
	char dir[4096], buf[4096];
	ema_expdata *d = NULL;

	snprintf(dir, sizeof dir, "%s/experimental_data", ema_test_src());
	setenv("EMAREF_EXPDATA", dir, 1);
	ck_assert_str_eq(ema_expdata_default_dir(buf, sizeof buf), dir);
	ck_assert_int_eq(ema_expdata_load(NULL, &d), EMA_OK);
	ck_assert_str_eq(ema_expdata_dir(d), dir);
	ema_expdata_free(d);
	unsetenv("EMAREF_EXPDATA");
}
END_TEST

/* ---- broken copies ------------------------------------------------------ */

enum edit { DELETE, SET_STRING, SET_NUMBER, RAW };

/* Copy the three files into a fresh directory, apply one edit to file
 * `file` at the dotted path (each component an object key), load, and
 * check status and that the message names the file and want_key. */
static void broken(const char *file, const char *path, enum edit ed,
		   const char *raw, int want_status, const char *want_key)
{
	static const char *const files[3] = { "table2.json", "rig.json",
					      "simulated.json" };
	char *tmp = ema_test_tmpdir();
	char src[4096], dst[4096];
	ema_expdata *d = (ema_expdata *)1;
	int rc;

	ck_assert_ptr_nonnull(tmp);
	for (int i = 0; i < 3; i++) {
		json_error_t err;
		json_t *root, *obj;
		char *text, comp[256];
		const char *p = path;

		snprintf(src, sizeof src, "%s/experimental_data/%s",
			 ema_test_src(), files[i]);
		snprintf(dst, sizeof dst, "%s/%s", tmp, files[i]);
		if (strcmp(files[i], file) == 0 && ed == RAW) {
			if (raw)
				ck_assert_int_eq(ema_out_write_string(dst, raw),
						 0);
			continue;	/* raw == NULL: file missing */
		}
		root = json_load_file(src, 0, &err);
		ck_assert_msg(root != NULL, "%s: %s", src, err.text);
		if (strcmp(files[i], file) == 0) {
			obj = root;
			for (;;) {
				const char *dot = strchr(p, '.');
				size_t n = dot ? (size_t)(dot - p) : strlen(p);
				/* a component may itself contain a dot
				 * ("y_n.3f_b"): write it as '/' */
				memcpy(comp, p, n);
				comp[n] = '\0';
				for (char *c = comp; *c; c++)
					if (*c == '/')
						*c = '.';
				if (!dot)
					break;
				obj = json_object_get(obj, comp);
				ck_assert_msg(obj != NULL, "no %s in %s",
					      comp, path);
				p = dot + 1;
			}
			if (ed == DELETE)
				ck_assert_int_eq(json_object_del(obj, comp), 0);
			else if (ed == SET_STRING)
				json_object_set_new(obj, comp,
						    json_string("oops"));
			else
				json_object_set_new(obj, comp, json_real(1.5));
		}
		text = json_dumps(root, JSON_INDENT(1));
		ck_assert_ptr_nonnull(text);
		ck_assert_int_eq(ema_out_write_string(dst, text), 0);
		free(text);
		json_decref(root);
	}
	rc = ema_expdata_load(tmp, &d);
	ck_assert_msg(rc == want_status, "%s %s: status %d (%s), want %d",
		      file, path, rc, ema_error_message(), want_status);
	ck_assert_ptr_null(d);
	ck_assert_msg(strstr(ema_error_message(), file) != NULL,
		      "message does not name %s: %s", file,
		      ema_error_message());
	if (want_key)
		ck_assert_msg(strstr(ema_error_message(), want_key) != NULL,
			      "message does not name %s: %s", want_key,
			      ema_error_message());
	ema_test_rmdir(tmp);
}

START_TEST(test_schema_errors)
{
	/* missing keys */
	broken("rig.json", "entries.f_b", DELETE, NULL, EMA_EINPUT,
	       "entries.f_b");
	broken("table2.json", "table.title", DELETE, NULL, EMA_EINPUT,
	       "table.title");
	broken("table2.json", "entries.z_n/2f_b", DELETE, NULL, EMA_EINPUT,
	       "entries.z_n.2f_b");
	broken("simulated.json", "entries.step.provenance.quote", DELETE,
	       NULL, EMA_EINPUT, "entries.step.provenance.quote");
	broken("simulated.json", "entries.fc/y_n.value", DELETE, NULL,
	       EMA_EINPUT, "entries.fc.y_n");
	broken("rig.json", "source", DELETE, NULL, EMA_EINPUT, "source");
	broken("table2.json", "readings.fc_terms", DELETE, NULL, EMA_EINPUT,
	       "readings.fc_terms");
	/* wrong types */
	broken("rig.json", "entries.f_b.value", SET_STRING, NULL, EMA_EINPUT,
	       "entries.f_b");
	broken("table2.json", "entries.y_n/3f_b.value", SET_STRING, NULL,
	       EMA_EINPUT, "entries.y_n.3f_b");
	broken("simulated.json", "entries.method.value", SET_NUMBER, NULL,
	       EMA_EINPUT, "entries.method");
	broken("rig.json", "entries.motor.unit", SET_NUMBER, NULL, EMA_EINPUT,
	       "entries.motor.unit");
	broken("table2.json", "table.rows", SET_STRING, NULL, EMA_EINPUT,
	       "table.rows");
	broken("simulated.json", "schema", SET_STRING, NULL, EMA_EINPUT,
	       "schema");
	broken("rig.json", "kind", SET_STRING, NULL, EMA_EINPUT, "kind");
	broken("table2.json", "readings.default", SET_STRING, NULL, EMA_EINPUT,
	       "readings.default");
	/* not JSON, not there */
	broken("rig.json", "", RAW, "{ \"schema\": ", EMA_EINPUT, NULL);
	broken("simulated.json", "", RAW, "[1, 2]", EMA_EINPUT, "top level");
	broken("table2.json", "", RAW, NULL, EMA_EIO, NULL);
}
END_TEST

/* the loader from memory: texts and parsed trees give the object that
 * the files give; a broken text is named with the label */
START_TEST(test_from_memory)
{
	static const char *const names[3] = { "table2.json", "rig.json", "simulated.json" };
	char *text[3];
	size_t len[3];
	json_t *root[3] = { NULL, NULL, NULL };
	ema_expdata *d = NULL, *ref = load_repo();
	double a, b;
	ema_expdata_prov p1;

	for (int i = 0; i < 3; i++) {
		char path[4096];
		snprintf(path, sizeof path, "%s/experimental_data/%s", ema_test_src(), names[i]);
		ck_assert_int_eq(ema_file_read(path, 1 << 20, "JSON", NULL, &text[i], &len[i]), 0);
	}
	root[1] = json_loadb(text[1], len[1], 0, NULL);
	ck_assert_ptr_nonnull(root[1]);
	ck_assert_int_eq(ema_expdata_load_trees("mem", (const char *const *)text, len, root, &d),
			 EMA_OK);
	ck_assert_str_eq(ema_expdata_dir(d), "mem");
	ck_assert_int_eq(ema_expdata_rig_fb(d, &a, &p1), 0);
	ck_assert_int_eq(ema_expdata_rig_fb(ref, &b, &p1), 0);
	ck_assert(a == b);
	ck_assert_uint_eq(ema_expdata_table2_nrows(d), ema_expdata_table2_nrows(ref));
	ema_expdata_free(d);
	ck_assert_int_eq(json_object_get(root[1], "kind") != NULL, 1);	/* still ours */
	len[2] = 5;	/* simulated.json cut short */
	ck_assert_int_eq(ema_expdata_load_trees(NULL, (const char *const *)text, len, NULL, &d),
			 EMA_EINPUT);
	ck_assert_ptr_null(d);
	ck_assert_ptr_nonnull(strstr(ema_error_message(), "(memory)/simulated.json:"));
	json_decref(root[1]);
	for (int i = 0; i < 3; i++)
		free(text[i]);
	ema_expdata_free(ref);
}
END_TEST

Suite *make_suite(void)
{
	Suite *s = suite_create("expdata");
	TCase *tc;

	tc = ema_tcase(s, "values", 1, 30);
	tcase_add_test(tc, test_table2_cells);
	tcase_add_test(tc, test_table2_fc);
	tcase_add_test(tc, test_rig);
	tcase_add_test(tc, test_simulated);
	tcase_add_test(tc, test_provenance);
	tcase_add_test(tc, test_default_dir);
	tc = ema_tcase(s, "errors", 1, 60);
	tcase_add_test(tc, test_schema_errors);
	tcase_add_test(tc, test_from_memory);
	return s;
}

EMA_TEST_MAIN()
