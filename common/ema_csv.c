/* ema_csv.c - reading comma-separated files line by line (ema_csv.h). */
#include "ema_csv.h"
#include "ema_error.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>

static char *trim(char *s)
{
	char *e;

	while (*s == ' ' || *s == '\t')
		s++;
	e = s + strlen(s);
	while (e > s && (e[-1] == ' ' || e[-1] == '\t' || e[-1] == '\r' || e[-1] == '\n'))
		*--e = '\0';
	if (e - s >= 2 && *s == '"' && e[-1] == '"') {
		e[-1] = '\0';
		s++;
	}
	return s;
}

int ema_csv_each(const char *path, ema_csv_row_fn fn, void *ctx)
{
	FILE *f = fopen(path, "r");
	char *buf = NULL, **fl = NULL;
	size_t cap = 0, line = 0;
	int nfcap = 0, rc = 0;
	ssize_t len;

	if (!f)
		return EMA_ERROR(EMA_EIO, "%s: cannot open for reading", path);
	while ((len = getline(&buf, &cap, f)) >= 0) {
		char *s = buf, *p;
		int nf = 0;

		line++;
		if (memchr(buf, '\0', (size_t)len)) {	/* would end the row early */
			rc = EMA_ERROR(EMA_EINPUT, "%s:%zu: a NUL byte in the row (column %zu)",
				       path, line,
				       (size_t)((char *)memchr(buf, '\0', (size_t)len) - buf) + 1);
			goto out;
		}
		while (*s == ' ' || *s == '\t')
			s++;
		if (*s == '#' || *s == '\n' || *s == '\r' || *s == '\0')
			continue;
		for (p = s;; p++) {
			if (nf >= nfcap) {
				int nc = nfcap ? 2 * nfcap : 64;
				char **t = realloc(fl, (size_t)nc * sizeof *t);
				if (!t) {
					rc = EMA_ERROR(EMA_ENOMEM, "%s: out of memory", path);
					goto out;
				}
				fl = t;
				nfcap = nc;
			}
			char *c = strchr(p, ',');
			if (c)
				*c = '\0';
			fl[nf++] = trim(p);
			if (!c)
				break;
			p = c;
		}
		if ((rc = fn(ctx, line, nf, fl)))
			goto out;
	}
	if (ferror(f))
		rc = EMA_ERROR(EMA_EIO, "%s: read error", path);
out:
	free(buf);
	free(fl);
	fclose(f);
	return rc;
}

