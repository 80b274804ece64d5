/* ema_suggest.h - "did you mean ...?": the candidate nearest to a word
 * that was not recognised (an option, a configuration key), by the
 * optimal-string-alignment distance (insertions, deletions, substitutions
 * and transpositions of adjacent characters each cost 1). */
#ifndef EMA_SUGGEST_H
#define EMA_SUGGEST_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#define EMA_SUGGEST_LEN 128

typedef struct ema_suggest {
	const char *word;		/* what was given (not copied) */
	char best[EMA_SUGGEST_LEN];	/* the nearest candidate so far ("" none) */
	size_t dist;			/* its distance */
} ema_suggest;

/* Start a search for the nearest candidate to word. */
void ema_suggest_init(ema_suggest *s, const char *word);
/* Offer one candidate (copied when it is the nearest so far; the first of
 * equally near ones is kept). */
void ema_suggest_add(ema_suggest *s, const char *candidate);
/* The nearest candidate if it is close enough to be a likely typo (at
 * most 1 edit for words up to 3 characters, 2 up to 6, else 3, and fewer
 * edits than the word has characters), else NULL. */
const char *ema_suggest_best(const ema_suggest *s);

#ifdef __cplusplus
}
#endif

#endif
