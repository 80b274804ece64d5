/* ema_uq_journal.h - the uncertainty study's journal of evaluated points
 * (ema_uq_journal.c states the format and the resume rule); private to
 * validation/uq/. */
#ifndef EMA_UQ_JOURNAL_H
#define EMA_UQ_JOURNAL_H

#include "ema_params.h"
#include "ema_sweep.h"
#include "ema_uq_model.h"

#include <stdint.h>
#include <stdio.h>

typedef struct uq_journal_entry {
	uint64_t key;		/* 0: empty slot */
	int status;
	double q[EMA_UQ_NQ];
	unsigned long rhs;
	double wall_s;
	char message[512];
} uq_journal_entry;

typedef struct uq_journal {
	FILE *f;		/* rank 0: appended to */
	char path[4200];
	uq_journal_entry *e;	/* open-addressing table */
	size_t n, cap;
	size_t resumed;		/* entries read */
	size_t reused;		/* points taken from it */
} uq_journal;

/* The key of one evaluation: every parameter's value and the settings. */
uint64_t ema_uq_point_key(const ema_params *p, const ema_sweep_settings *set);

/* Open dir/uq.journal: with resume read it (every rank) and append (rank
 * 0), else start it afresh.  0, EMA_EIO or EMA_ENOMEM. */
int ema_uq_journal_open(uq_journal *J, const char *dir, int resume);
const uq_journal_entry *ema_uq_journal_find(const uq_journal *J, uint64_t key);
void ema_uq_journal_append(uq_journal *J, uint64_t key, int status, const double *q,
			   unsigned long rhs, double wall_s, const char *message);
void ema_uq_journal_flush(uq_journal *J);
void ema_uq_journal_close(uq_journal *J);

#endif
