/* fuzz_compare.c - libFuzzer harness: compare's candidate readers
 * (validation/compare/ema_compare.h, ema_cmp_run_ref()).
 *
 * Once per process: a reference run directory (a 5 ms emaref run written
 * by ema_case_write(): run.json + samples.csv) and a results.json with
 * the exact harmonics and FC of every channel, each opened once as an
 * ema_cmp_ref (the candidate readers are under test, so every input
 * reads only its candidate; both are removed at exit).  Input: the first byte
 * chooses the quantity (bits 0-1: auto, samples, harmonics, fc), the
 * candidate's extension (bit 2: .json, else .csv) and the reference (bit
 * 3: the results.json, else the run directory); the rest is the candidate
 * file.  Invariants: a failure leaves a message and exit code 1 or 2; a
 * result has finite counts and items no more than the quantities.
 * Seeds: tests/fuzz/corpus/compare (heads of simulate's samples.csv, the
 * run.json and results.json harmonics and FC forms, the CSV forms).
 */
#include "fuzz_common.h"
#include "ema_compare.h"
#include "ema_io.h"
#include "ema_params.h"
#include "ema_results.h"
#include "ema_run.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static char run_dir[512], results[600];
static ema_cmp_ref *ref_run, *ref_results;	/* read once */

static void remove_files(void)
{
	char p[700];

	ema_cmp_ref_close(ref_run);
	ema_cmp_ref_close(ref_results);
	unlink(results);
	snprintf(p, sizeof p, "%s/run.json", run_dir);
	unlink(p);
	snprintf(p, sizeof p, "%s/samples.csv", run_dir);
	unlink(p);
	rmdir(run_dir);
}

static void setup(void)
{
	static const char *const ch[] = { "x_s", "y_s", "z_s", "x_n", "y_n", "z_n",
					  "theta_s", "theta_m" };
	ema_params p;
	ema_case c;
	ema_case_opts o = { 0 };
	ema_fft_opts fo = { EMA_SPEC_RECT, 2.0, 0.0 };
	FILE *f;

	fuzz_path(run_dir, sizeof run_dir, "ref-run");
	ema_params_default(&p);
	o.t_end = 0.005;
	o.keep_samples = 1;
	if (ema_case_run(&p, &o, &c) || ema_case_write(&c, &fo, run_dir)) {
		fprintf(stderr, "fuzz_compare: cannot make the reference: %s\n",
			ema_error_message());
		abort();
	}
	ema_case_free(&c);
	snprintf(results, sizeof results, "%s/results.json", run_dir);
	f = fopen(results, "w");
	if (!f)
		abort();
	fprintf(f, "{\"schema\": \"emaref-report/1\", \"cases\": {\"normal\": "
		"{\"harmonics\": {\"exact\": {");
	for (int i = 0; i < 8; i++)
		fprintf(f, "%s\"%s\": [%g, %g, %g]", i ? ", " : "", ch[i],
			1.5 + i, 0.25 * i, 1e-3 + i);
	fprintf(f, "}}}}, \"fc\": {\"exact\": {");
	for (int i = 0; i < 8; i++)
		fprintf(f, "%s\"%s\": %g", i ? ", " : "", ch[i], 0.5 - 0.1 * i);
	fprintf(f, "}}}\n");
	fclose(f);
	if (ema_cmp_ref_open(run_dir, NULL, &ref_run) ||
	    ema_cmp_ref_open(results, NULL, &ref_results)) {
		fprintf(stderr, "fuzz_compare: cannot read the reference: %s\n",
			ema_error_message());
		abort();
	}
	atexit(remove_files);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	static int ready;
	char path[512];
	ema_cmp_opts o;
	ema_cmp_result *r = NULL;
	int rc;

	if (!ready) {
		setup();
		ready = 1;
	}
	if (size < 1)
		return 0;
	ema_cmp_opts_default(&o);
	o.quantity = (enum ema_cmp_quantity)(data[0] & 3);
	fuzz_path(path, sizeof path, data[0] & 4 ? "cand.json" : "cand.csv");
	if (fuzz_write(path, data + 1, size - 1))
		return 0;
	ema_error_clear();
	rc = ema_cmp_run_ref(data[0] & 8 ? ref_results : ref_run, path, &o, &r);
	unlink(path);
	if (rc) {
		FUZZ_CHECK_ERROR(rc);
		FUZZ_CHECK(r == NULL);
		return 0;
	}
	FUZZ_CHECK(r != NULL && r->n > 0);
	json_decref(ema_cmp_json(r));
	ema_cmp_free(r);
	return 0;
}
