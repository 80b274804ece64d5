/* ema_suggest.c - the nearest candidate of ema_suggest.h (optimal string
 * alignment distance, Damerau's restricted edit distance). */
#include "ema_suggest.h"

#include <stdio.h>
#include <string.h>

/* The distance between a and b, both shorter than EMA_SUGGEST_LEN
 * (longer words are not compared: SIZE_MAX). */
static size_t distance(const char *a, const char *b)
{
	size_t na = strlen(a), nb = strlen(b), i, j;
	static const size_t none = (size_t)-1;
	size_t d[3][EMA_SUGGEST_LEN + 1];	/* rows i-2, i-1, i (mod 3) */

	if (na >= EMA_SUGGEST_LEN || nb >= EMA_SUGGEST_LEN)
		return none;
	for (j = 0; j <= nb; j++)
		d[0][j] = j;
	for (i = 1; i <= na; i++) {
		size_t *r = d[i % 3], *p = d[(i - 1) % 3], *pp = d[(i + 1) % 3];
		r[0] = i;
		for (j = 1; j <= nb; j++) {
			size_t c = p[j - 1] + (a[i - 1] != b[j - 1]);
			if (p[j] + 1 < c)
				c = p[j] + 1;
			if (r[j - 1] + 1 < c)
				c = r[j - 1] + 1;
			if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] &&
			    pp[j - 2] + 1 < c)
				c = pp[j - 2] + 1;
			r[j] = c;
		}
	}
	return d[na % 3][nb];
}

void ema_suggest_init(ema_suggest *s, const char *word)
{
	s->word = word ? word : "";
	s->best[0] = '\0';
	s->dist = (size_t)-1;
}

void ema_suggest_add(ema_suggest *s, const char *candidate)
{
	size_t d = distance(s->word, candidate);

	if (d < s->dist) {
		s->dist = d;
		snprintf(s->best, sizeof s->best, "%s", candidate);
	}
}

const char *ema_suggest_best(const ema_suggest *s)
{
	size_t n = strlen(s->word), max = n <= 3 ? 1 : n <= 6 ? 2 : 3;

	if (!s->best[0] || s->dist > max || s->dist >= n)
		return NULL;
	return s->best;
}
