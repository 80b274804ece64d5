/* ema_uq_journal.c - the uncertainty study's journal, so that
 * `emaref uq --resume` continues a killed study (as `emaref sweep
 * --resume` does).
 *
 * Every evaluated point is appended (rank 0) to OUT/uq.journal as one JSON
 * line {"k": key, "st": status, "q": [quantities], "rhs": n, "w": s,
 * "m": message}, flushed after each line.  The key is a hash
 * (FNV-1a, 64 bits) of every parameter's formatted value and the
 * evaluation settings (cases, steady-state tolerance and limits), so a
 * point is recognised whatever phase asks for it.  With --resume every
 * rank reads the journal first and a batch takes its known points from
 * it; since the study is deterministic and %.17g round-trips doubles, a
 * resumed study takes the same decisions and writes the same uq.json
 * (wall times aside).  A torn last line (a kill while writing) is
 * skipped.  Without --resume the journal is started afresh.
 */
#include "ema_uq_journal.h"

#include "ema_error.h"
#include "ema_sweep_exec.h"

#include <jansson.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void fnv(uint64_t *h, const char *s)
{
	for (; *s; s++) {
		*h ^= (unsigned char)*s;
		*h *= 1099511628211ULL;
	}
	*h ^= 0xff;
	*h *= 1099511628211ULL;
}

uint64_t ema_uq_point_key(const ema_params *p, const ema_sweep_settings *set)
{
	uint64_t h = 14695981039346656037ULL;
	char buf[256];
	fnv(&h, "emaref-uq-point/1");
	for (size_t i = 0; i < ema_param_count(); i++)
		if (ema_param_format(p, i, buf, sizeof buf) == 0)
			fnv(&h, buf);
	snprintf(buf, sizeof buf, "cases %d tol %.17g max %d min %d", set->cases,
		 set->steady.tol, set->steady.max_periods, set->steady.min_periods);
	fnv(&h, buf);
	return h ? h : 1;	/* 0 marks an empty slot */
}

static size_t slot(const uq_journal *J, uint64_t key)
{
	size_t i = (size_t)(key % J->cap);
	while (J->e[i].key && J->e[i].key != key)
		i = (i + 1) % J->cap;
	return i;
}

static int put(uq_journal *J, const uq_journal_entry *e)
{
	if (2 * (J->n + 1) > J->cap) {
		size_t cap = J->cap ? 2 * J->cap : 1024;
		uq_journal_entry *old = J->e;
		size_t oc = J->cap;
		J->e = calloc(cap, sizeof *J->e);
		if (!J->e) {
			J->e = old;
			return EMA_ERROR(EMA_ENOMEM, "uq journal of %zu points", cap);
		}
		J->cap = cap;
		J->n = 0;
		for (size_t i = 0; i < oc; i++)
			if (old[i].key) {
				J->e[slot(J, old[i].key)] = old[i];
				J->n++;
			}
		free(old);
	}
	size_t i = slot(J, e->key);
	if (!J->e[i].key)
		J->n++;
	J->e[i] = *e;
	return 0;
}

const uq_journal_entry *ema_uq_journal_find(const uq_journal *J, uint64_t key)
{
	if (!J->cap)
		return NULL;
	size_t i = slot(J, key);
	return J->e[i].key ? &J->e[i] : NULL;
}

int ema_uq_journal_open(uq_journal *J, const char *dir, int resume)
{
	memset(J, 0, sizeof *J);
	snprintf(J->path, sizeof J->path, "%s/uq.journal", dir);
	if (resume) {
		FILE *f = fopen(J->path, "r");
		if (f) {
			char line[8192];
			while (fgets(line, sizeof line, f)) {
				json_error_t err;
				json_t *j = json_loads(line, 0, &err);
				json_t *q = j ? json_object_get(j, "q") : NULL;
				const char *k = j ? json_string_value(json_object_get(j, "k")) : NULL;
				uq_journal_entry e = { 0 };
				if (k && json_array_size(q) == EMA_UQ_NQ &&
				    sscanf(k, "%16llx", (unsigned long long *)&e.key) == 1 && e.key) {
					e.status = (int)json_integer_value(json_object_get(j, "st"));
					e.rhs = (unsigned long)json_integer_value(json_object_get(j, "rhs"));
					e.wall_s = json_number_value(json_object_get(j, "w"));
					for (size_t i = 0; i < EMA_UQ_NQ; i++) {
						json_t *v = json_array_get(q, i);
						e.q[i] = json_is_number(v) ? json_number_value(v) : NAN;
					}
					const char *m = json_string_value(json_object_get(j, "m"));
					snprintf(e.message, sizeof e.message, "%s", m ? m : "");
					int rc = put(J, &e);
					if (rc) {
						json_decref(j);
						fclose(f);
						return rc;
					}
					J->resumed++;
				}
				json_decref(j);
			}
			fclose(f);
		}
	}
	if (ema_exec_rank() == 0) {
		J->f = fopen(J->path, resume ? "a" : "w");
		if (!J->f)
			return EMA_ERROR(EMA_EIO, "%s: cannot open the uq journal", J->path);
	}
	return 0;
}

void ema_uq_journal_append(uq_journal *J, uint64_t key, int status, const double *q,
			   unsigned long rhs, double wall_s, const char *message)
{
	if (!J->f || !key)
		return;
	json_t *a = json_array();
	for (size_t i = 0; i < EMA_UQ_NQ; i++)
		json_array_append_new(a, isfinite(q[i]) ? json_real(q[i]) : json_null());
	char k[17];
	snprintf(k, sizeof k, "%016llx", (unsigned long long)key);
	json_t *j = json_pack("{s:s,s:i,s:o,s:I,s:f,s:s}", "k", k, "st", status, "q", a,
			      "rhs", (json_int_t)rhs, "w", wall_s, "m", message ? message : "");
	char *text = j ? json_dumps(j, JSON_COMPACT | JSON_REAL_PRECISION(17)) : NULL;
	if (text) {
		fputs(text, J->f);
		fputc('\n', J->f);
		fflush(J->f);	/* a kill loses at most the point being written */
	}
	free(text);
	json_decref(j);
}

void ema_uq_journal_flush(uq_journal *J)
{
	if (J->f)
		fflush(J->f);
}

void ema_uq_journal_close(uq_journal *J)
{
	if (J->f)
		fclose(J->f);
	free(J->e);
	memset(J, 0, sizeof *J);
}
