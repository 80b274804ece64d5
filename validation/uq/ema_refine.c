/* ema_refine.c - bisection of every feature change between neighbours of
 * per-slice base grids (ema_refine.h states the method and its limits). */
#include "ema_refine.h"

#include "ema_error.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* features a and b of m differ somewhere (unknown values never differ) */
static int differ(const int *a, const int *b, size_t m)
{
	for (size_t j = 0; j < m; j++)
		if (a[j] != EMA_REFINE_UNKNOWN && b[j] != EMA_REFINE_UNKNOWN && a[j] != b[j])
			return 1;
	return 0;
}

static int slice_reserve(ema_refine_slice *s, size_t m, size_t need)
{
	if (need <= s->cap)
		return 0;
	size_t cap = s->cap ? s->cap : 16;
	while (cap < need)
		cap *= 2;
	double *x = realloc(s->x, cap * sizeof *x);
	if (!x)
		return EMA_ERROR(EMA_ENOMEM, "refinement grid of %zu points", cap);
	s->x = x;
	int *f = realloc(s->feat, cap * m * sizeof *f);
	if (!f)
		return EMA_ERROR(EMA_ENOMEM, "refinement features of %zu points", cap);
	s->feat = f;
	s->cap = cap;
	return 0;
}

/* insert point x with features f into slice s (sorted) */
static void slice_insert(ema_refine_slice *s, size_t m, double x, const int *f)
{
	size_t i = s->n;
	while (i > 0 && s->x[i - 1] > x)
		i--;
	memmove(s->x + i + 1, s->x + i, (s->n - i) * sizeof *s->x);
	memmove(s->feat + (i + 1) * m, s->feat + i * m, (s->n - i) * m * sizeof *s->feat);
	s->x[i] = x;
	memcpy(s->feat + i * m, f, m * sizeof *f);
	s->n++;
}

static int collect_changes(ema_refine *R)
{
	size_t m = R->m, n = 0;
	for (int pass = 0; pass < 2; pass++) {
		n = 0;
		for (size_t s = 0; s < R->nslice; s++) {
			const ema_refine_slice *sl = &R->sl[s];
			for (size_t i = 0; i + 1 < sl->n; i++)
				for (size_t j = 0; j < m; j++) {
					int a = sl->feat[i * m + j], b = sl->feat[(i + 1) * m + j];
					if (a == EMA_REFINE_UNKNOWN || b == EMA_REFINE_UNKNOWN || a == b)
						continue;
					if (pass) {
						ema_refine_change *c = &R->ch[n];
						c->slice = s;
						c->feature = j;
						c->lo = sl->x[i];
						c->hi = sl->x[i + 1];
						c->from = a;
						c->to = b;
						c->resolved = c->hi - c->lo <= R->step;
						R->complete &= c->resolved;
					}
					n++;
				}
		}
		if (!pass) {
			R->ch = malloc((n ? n : 1) * sizeof *R->ch);
			if (!R->ch)
				return EMA_ERROR(EMA_ENOMEM, "%zu feature changes", n);
		}
	}
	R->nch = n;
	return 0;
}

int ema_refine_run(size_t nslice, const size_t *off, const double *x0,
		   size_t m, double step, size_t max_rounds, ema_refine_fn f,
		   void *ctx, ema_refine *R)
{
	memset(R, 0, sizeof *R);
	if (nslice < 1 || m < 1 || !(step > 0))
		return EMA_ERROR(EMA_ECONFIG, "refinement of %zu slices, %zu features, step %g",
				 nslice, m, step);
	for (size_t s = 0; s < nslice; s++) {
		if (off[s + 1] < off[s] + 2)
			return EMA_ERROR(EMA_ECONFIG, "refinement slice %zu has %zu base points (>= 2)",
					 s, off[s + 1] - off[s]);
		for (size_t i = off[s] + 1; i < off[s + 1]; i++)
			if (!(x0[i] > x0[i - 1]))
				return EMA_ERROR(EMA_ECONFIG, "refinement slice %zu: base grid not increasing "
						 "at point %zu (%.17g after %.17g)", s, i - off[s], x0[i], x0[i - 1]);
	}
	R->m = m;
	R->nslice = nslice;
	R->step = step;
	R->complete = 1;
	R->finest = INFINITY;
	R->sl = calloc(nslice, sizeof *R->sl);
	size_t nb = off[nslice] - off[0];
	size_t *bs = malloc(nb * sizeof *bs);
	double *bx = malloc(nb * sizeof *bx);
	int *bf = malloc(nb * m * sizeof *bf), rc = 0;
	if (!R->sl || !bs || !bx || !bf) {
		rc = EMA_ERROR(EMA_ENOMEM, "refinement of %zu base points", nb);
		goto out;
	}
	for (size_t s = 0; s < nslice; s++)
		for (size_t i = off[s]; i < off[s + 1]; i++) {
			bs[i - off[0]] = s;
			bx[i - off[0]] = x0[i];
		}
	R->base_points = nb;
	if ((rc = f(ctx, bs, bx, nb, bf)))
		goto out;
	for (size_t i = 0; i < nb; i++) {
		ema_refine_slice *sl = &R->sl[bs[i]];
		if ((rc = slice_reserve(sl, m, sl->n + 1)))
			goto out;
		sl->x[sl->n] = bx[i];
		memcpy(sl->feat + sl->n * m, bf + i * m, m * sizeof *bf);
		sl->n++;
	}
	for (size_t round = 0; round < max_rounds; round++) {
		size_t n = 0;
		for (int pass = 0; pass < 2; pass++) {
			n = 0;
			for (size_t s = 0; s < nslice; s++) {
				const ema_refine_slice *sl = &R->sl[s];
				for (size_t i = 0; i + 1 < sl->n; i++) {
					if (sl->x[i + 1] - sl->x[i] <= step ||
					    !differ(sl->feat + i * m, sl->feat + (i + 1) * m, m))
						continue;
					if (pass) {
						bs[n] = s;
						bx[n] = 0.5 * (sl->x[i] + sl->x[i + 1]);
					}
					n++;
				}
			}
			if (!pass && n > nb) {
				free(bs);
				free(bx);
				free(bf);
				nb = n;
				bs = malloc(nb * sizeof *bs);
				bx = malloc(nb * sizeof *bx);
				bf = malloc(nb * m * sizeof *bf);
				if (!bs || !bx || !bf) {
					rc = EMA_ERROR(EMA_ENOMEM, "refinement round of %zu points", nb);
					goto out;
				}
			}
			if (!n)
				break;
		}
		if (!n)
			break;
		R->rounds++;
		if ((rc = f(ctx, bs, bx, n, bf)))
			goto out;
		for (size_t i = 0; i < n; i++) {
			ema_refine_slice *sl = &R->sl[bs[i]];
			if ((rc = slice_reserve(sl, m, sl->n + 1)))
				goto out;
			slice_insert(sl, m, bx[i], bf + i * m);
		}
		R->added += n;
	}
	for (size_t s = 0; s < nslice; s++)
		for (size_t i = 0; i + 1 < R->sl[s].n; i++)
			R->finest = fmin(R->finest, R->sl[s].x[i + 1] - R->sl[s].x[i]);
	rc = collect_changes(R);
out:
	free(bs);
	free(bx);
	free(bf);
	if (rc)
		ema_refine_free(R);
	return rc;
}

void ema_refine_free(ema_refine *R)
{
	if (!R)
		return;
	for (size_t s = 0; R->sl && s < R->nslice; s++) {
		free(R->sl[s].x);
		free(R->sl[s].feat);
	}
	free(R->sl);
	free(R->ch);
	R->sl = NULL;
	R->ch = NULL;
	R->nslice = R->nch = 0;
}
