/* test_fuzz_replay.c - every crash the fuzzers found, and their seed
 * corpora, replayed through the harnesses of tests/fuzz/ (layer 7).
 *
 * tests/fuzz/crashes/<name>/ holds each input that crashed a harness or
 * broke its invariants before the fix (a regression test per crash);
 * tests/fuzz/corpus/<name>/ the seeds.  Each file is given once to the
 * harness function (built without libFuzzer, tests/fuzz_replay_<name>.c);
 * a crash, sanitizer report (make sanitize) or failed invariant fails the
 * test.  `make fuzz-replay` replays the crashes with the ASan/UBSan
 * libFuzzer build as well.
 */
#include "ema_test.h"
#include "ema_fuzz_replay.h"

#include <dirent.h>
#include <string.h>

typedef int (*fuzz_fn)(const uint8_t *, size_t);

static const struct {
	const char *name;
	fuzz_fn fn;
} harness[] = {
	{ "ini", ema_fuzz_one_ini },
	{ "record", ema_fuzz_one_record },
	{ "compare", ema_fuzz_one_compare },
	{ "expdata", ema_fuzz_one_expdata },
	{ "simulate", ema_fuzz_one_simulate },
	{ "ranges", ema_fuzz_one_ranges },
	{ "design", ema_fuzz_one_design },
	{ "case", ema_fuzz_one_case },
};
#define NHARNESS (sizeof harness / sizeof harness[0])

/* Replay every file of tests/fuzz/<kind>/<name>; the count replayed. */
static int replay(const char *kind, size_t h)
{
	char dir[4096];
	DIR *d;
	struct dirent *e;
	int n = 0;

	snprintf(dir, sizeof dir, "%s/tests/fuzz/%s/%s", ema_test_src(), kind,
		 harness[h].name);
	d = opendir(dir);
	if (!d)
		return 0;
	while ((e = readdir(d))) {
		char path[8192];
		char *data;
		FILE *f;
		long len;

		if (e->d_name[0] == '.')
			continue;
		snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
		f = fopen(path, "rb");
		ck_assert_msg(f != NULL, "cannot read %s", path);
		fseek(f, 0, SEEK_END);
		len = ftell(f);
		rewind(f);
		data = malloc((size_t)len + 1);
		ck_assert_ptr_nonnull(data);
		ck_assert_uint_eq(fread(data, 1, (size_t)len, f), (size_t)len);
		fclose(f);
		harness[h].fn((const uint8_t *)data, (size_t)len);
		free(data);
		n++;
	}
	closedir(d);
	return n;
}

START_TEST(test_crashes)
{
	replay("crashes", (size_t)_i);
}
END_TEST

START_TEST(test_corpus)
{
	ck_assert_int_gt(replay("corpus", (size_t)_i), 0);
}
END_TEST

Suite *make_suite(void)
{
	Suite *s = suite_create("fuzz_replay");
	TCase *tc;

	tc = ema_tcase(s, "crashes", 1, 120);
	tcase_add_loop_test(tc, test_crashes, 0, NHARNESS);
	tc = ema_tcase(s, "corpus", 0, 300);
	tcase_add_loop_test(tc, test_corpus, 0, NHARNESS);
	return s;
}

EMA_TEST_MAIN()
