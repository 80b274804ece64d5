/* ema_fuzz_replay.h - the harnesses of tests/fuzz/ as plain functions
 * (tests/fuzz_replay_<name>.c), for test_fuzz_replay.c. */
#ifndef EMA_FUZZ_REPLAY_H
#define EMA_FUZZ_REPLAY_H

#include <stddef.h>
#include <stdint.h>

int ema_fuzz_one_ini(const uint8_t *data, size_t size);
int ema_fuzz_one_record(const uint8_t *data, size_t size);
int ema_fuzz_one_compare(const uint8_t *data, size_t size);
int ema_fuzz_one_expdata(const uint8_t *data, size_t size);
int ema_fuzz_one_simulate(const uint8_t *data, size_t size);
int ema_fuzz_one_ranges(const uint8_t *data, size_t size);
int ema_fuzz_one_design(const uint8_t *data, size_t size);
int ema_fuzz_one_case(const uint8_t *data, size_t size);

#endif
