/* fuzz_replay_case.c - tests/fuzz/fuzz_case.c built into the Check suites
 * with its entry point renamed, so test_fuzz_replay can replay the corpus
 * and every crash input without libFuzzer (ema_fuzz_replay.h). */
#include "ema_fuzz_replay.h"
#define LLVMFuzzerTestOneInput ema_fuzz_one_case
#include "fuzz/fuzz_case.c"
