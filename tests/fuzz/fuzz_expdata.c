/* fuzz_expdata.c - libFuzzer harness: the experimental-data loader
 * (validation/expdata/ema_expdata.h, ema_expdata_load_trees(), the
 * parser and checks behind ema_expdata_load()).
 *
 * Once per process the three files of experimental_data/ are read
 * ($EMAREF_SRC/experimental_data, default ./experimental_data).  Input:
 * the first byte chooses which of table2.json, rig.json, simulated.json
 * the rest of the input replaces, given as text; the other two are the
 * real files, parsed once and given as trees (ema_expdata_load_trees();
 * the file reading itself, ema_file_read(), is the record harness's).  On
 * success every accessor is called for every channel and harmonic.
 * Invariants: a failure leaves a message and exit code 1 or 2; what loads
 * gives finite numbers with non-empty provenance.
 * Seeds: tests/fuzz/corpus/expdata (the three real files, tagged).
 */
#include "fuzz_common.h"
#include "ema_expdata.h"

#include <math.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static const char *const files[3] = { "table2.json", "rig.json", "simulated.json" };
static char *real[3];
static size_t real_n[3];
static json_t *tree[3];	/* the real files, parsed once */

static void setup(void)
{
	const char *src = getenv("EMAREF_SRC");

	for (int i = 0; i < 3; i++) {
		char p[1024];
		FILE *f;
		snprintf(p, sizeof p, "%s/experimental_data/%s", src && *src ? src : ".",
			 files[i]);
		f = fopen(p, "rb");
		if (!f) {
			fprintf(stderr, "fuzz_expdata: cannot read %s (set EMAREF_SRC)\n", p);
			abort();
		}
		real[i] = malloc(1 << 20);
		real_n[i] = fread(real[i], 1, 1 << 20, f);
		fclose(f);
		if (!(tree[i] = json_loadb(real[i], real_n[i], JSON_REJECT_DUPLICATES, NULL))) {
			fprintf(stderr, "fuzz_expdata: %s is not JSON\n", p);
			abort();
		}
	}
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	static int ready;
	static const char *const ch[] = { "x_s", "y_s", "z_s", "x_n", "y_n", "z_n",
					  "theta_s", "theta_m", "bogus" };
	ema_expdata *d = NULL;
	int which, rc;

	if (!ready) {
		setup();
		ready = 1;
	}
	if (size < 1)
		return 0;
	which = data[0] % 3;
	{
		const char *text[3] = { NULL, NULL, NULL };
		size_t len[3] = { 0, 0, 0 };
		json_t *root[3];
		for (int i = 0; i < 3; i++)
			root[i] = i == which ? NULL : tree[i];
		text[which] = (const char *)data + 1;
		len[which] = size - 1;
		ema_error_clear();
		rc = ema_expdata_load_trees("fuzz", text, len, root, &d);
	}
	if (rc) {
		FUZZ_CHECK_ERROR(rc);
		FUZZ_CHECK(d == NULL);
		return 0;
	}
	FUZZ_CHECK(d != NULL);
	for (size_t k = 0; k < sizeof ch / sizeof ch[0]; k++) {
		double rate[3], fc, f;
		ema_expdata_prov prov[3];
		if (ema_expdata_table2_row(d, ch[k], rate, prov) == 0)
			for (int h = 0; h < 3; h++)
				FUZZ_CHECK(isfinite(rate[h]) && prov[h].file && *prov[h].file);
		for (int r = 0; r < EMA_EXPDATA_NREADINGS; r++)
			if (ema_expdata_table2_fc(d, ch[k], (enum ema_expdata_reading)r, &fc) == 0)
				FUZZ_CHECK(isfinite(fc));
		for (int h = 0; h <= 4; h++)
			if (ema_expdata_rig_peak(d, ch[k], h, &f, prov) == 0)
				FUZZ_CHECK(isfinite(f));
		if (ema_expdata_sim_has_fc(d, ch[k]) &&
		    ema_expdata_sim_fc(d, ch[k], &fc, prov) == 0)
			FUZZ_CHECK(isfinite(fc));
	}
	{
		double a, b;
		const double *lines;
		size_t n;
		int sign[3];
		ema_expdata_prov p1, p2;
		if (ema_expdata_rig_sampling(d, &a, &b, &p1, &p2) == 0)
			FUZZ_CHECK(isfinite(a) && isfinite(b));
		if (ema_expdata_rig_fb(d, &a, &p1) == 0)
			FUZZ_CHECK(isfinite(a));
		if (ema_expdata_sim_fb(d, &a, &p1) == 0)
			FUZZ_CHECK(isfinite(a));
		if (ema_expdata_rig_interference(d, &lines, &n, &p1) == 0)
			for (size_t i = 0; i < n; i++)
				FUZZ_CHECK(isfinite(lines[i]));
		ema_expdata_harmonic_change(d, EMA_EXPDATA_SIMULATED, sign, &p1);
		ema_expdata_harmonic_change(d, EMA_EXPDATA_RIG, sign, &p1);
		for (size_t i = 0; i < ema_expdata_table2_nrows(d); i++)
			FUZZ_CHECK(ema_expdata_table2_row_name(d, i) != NULL);
	}
	ema_expdata_free(d);
	return 0;
}
