/* ema_csv.c - reading comma-separated files line by line (ema_csv.h). */
#include "ema_csv.h"
#include "ema_error.h"
#include "ema_file.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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
	char *buf, *s, **fl = NULL;
	size_t len, line = 0;
	int nfcap = 0, rc;

	/* whole, bounded: a NUL byte or an endless file (/dev/zero) is an
	 * error naming its line, a directory cannot be read */
	if ((rc = ema_file_read(path, EMA_FILE_MAX_BYTES, "CSV", NULL, &buf, &len)))
		return rc;
	for (s = buf; *s && !rc; ) {
		char *eol = strchr(s, '\n'), *p;
		int nf = 0;

		if (eol)
			*eol = '\0';
		line++;
		p = s;
		s = eol ? eol + 1 : s + strlen(s);
		while (*p == ' ' || *p == '\t')
			p++;
		if (*p == '#' || *p == '\r' || *p == '\0')
			continue;
		for (;; p++) {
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
		rc = fn(ctx, line, nf, fl);
	}
out:
	free(buf);
	free(fl);
	return rc;
}
