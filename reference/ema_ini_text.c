/* ema_ini_text.c - the text of a configuration file, checked line by line
 * before inih sees it (ema_params_table.h, ema_ini_text_read()).
 *
 * Debian's inih is compiled with INI_MAX_LINE = 200 and no way to change
 * it: a longer line is split and its tail parsed as a line of its own, so
 * "; <190 characters> ball_diameter = 0.004" would set a key from inside
 * a comment, and every later line number would be off.  inih also skips
 * a UTF-8 BOM and trailing CRs, reads a NUL byte as the end of the line,
 * takes an indented line as the continuation of the previous value,
 * ignores text after the ']' of a section header and lets a section
 * appear twice.  Each of these is refused here with the file and line, so
 * that what inih parses is exactly what the user wrote, one physical line
 * per reader call (ema_params_ini.c counts them).
 */
#include "ema_params_table.h"
#include "ema_error.h"
#include "ema_ini.h"

#include <errno.h>
#include <ini.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

/* The section names seen, for "repeated section" (at most this many). */
#define MAX_SECTIONS 64

static int is_blank(char ch) { return ch == ' ' || ch == '\t'; }

/* The first n characters of s, printable, for messages. */
static void excerpt(char *buf, size_t nbuf, const char *s, size_t n)
{
	size_t k, m = n < nbuf - 4 ? n : nbuf - 4;

	for (k = 0; k < m; k++)
		buf[k] = (s[k] >= 0x20 && s[k] < 0x7f) ? s[k] : '?';
	if (m < n)
		memcpy(buf + m, "...", 4);
	else
		buf[m] = '\0';
}

/* "key = value" (key and the start of the value) of an over-long line. */
static int long_line(const char *path, int line, const char *s, size_t n)
{
	const char *eq = memchr(s, '=', n);
	char key[64], val[64];

	if (eq && *s != ';' && *s != '#') {
		const char *v = eq + 1;
		size_t kl = (size_t)(eq - s);
		while (kl > 0 && is_blank(s[kl - 1]))
			kl--;
		while (v < s + n && is_blank(*v))
			v++;
		excerpt(key, sizeof key, s, kl);
		excerpt(val, sizeof val, v, (size_t)(s + n - v));
		return EMA_ERROR(EMA_ECONFIG,
				 "%s:%d: %s = %s: the line is %zu characters long, "
				 "over the limit of %d of the INI reader (inih); a "
				 "longer line would be split and its tail read as a "
				 "line of its own", path, line, key, val, n,
				 EMA_INI_MAX_LINE);
	}
	excerpt(val, sizeof val, s, n);
	return EMA_ERROR(EMA_ECONFIG,
			 "%s:%d: '%s': the line is %zu characters long, over the "
			 "limit of %d of the INI reader (inih); a longer line (even "
			 "a comment) would be split and its tail read as a line of "
			 "its own", path, line, val, n, EMA_INI_MAX_LINE);
}

/* Check one line s[0..n) (without its '\n'). */
static int check_line(const char *path, int line, const char *s, size_t n,
		      char sections[][64], int *line_of, int *nsec)
{
	const char *t = s, *e = s + n;
	char ex[64];

	if (line == 1 && n >= 3 && memcmp(s, "\xef\xbb\xbf", 3) == 0)
		return EMA_ERROR(EMA_ECONFIG,
				 "%s:1: the file starts with a UTF-8 byte-order mark "
				 "(EF BB BF); save it as UTF-8 without BOM", path);
	if (memchr(s, '\0', n)) {
		size_t col = (size_t)((const char *)memchr(s, '\0', n) - s) + 1;
		excerpt(ex, sizeof ex, s, n);
		return EMA_ERROR(EMA_ECONFIG,
				 "%s:%d: '%s': a NUL byte at column %zu (the INI "
				 "reader would end the line there)", path, line, ex, col);
	}
	if (memchr(s, '\r', n)) {
		excerpt(ex, sizeof ex, s, n);
		return EMA_ERROR(EMA_ECONFIG,
				 "%s:%d: '%s': a carriage return (CRLF line ends are "
				 "Windows text; convert the file, e.g. with dos2unix)",
				 path, line, ex);
	}
	if (n > EMA_INI_MAX_LINE)
		return long_line(path, line, s, n);
	while (t < e && is_blank(*t))
		t++;
	if (t == e || *t == ';' || *t == '#')
		return EMA_OK;			/* blank or comment */
	if (t > s) {
		excerpt(ex, sizeof ex, s, n);
		return EMA_ERROR(EMA_ECONFIG,
				 "%s:%d: '%s': an indented line continues the previous "
				 "value in the INI reader (inih); remove the indentation",
				 path, line, ex);
	}
	if (*t == '[') {
		const char *close = memchr(t, ']', (size_t)(e - t));
		const char *rest;
		char name[64];
		int k;

		excerpt(ex, sizeof ex, s, n);
		if (!close)
			return EMA_ERROR(EMA_ECONFIG,
					 "%s:%d: '%s': section header without ']'",
					 path, line, ex);
		for (rest = close + 1; rest < e && is_blank(*rest); rest++)
			;
		if (rest < e && *rest != ';')
			return EMA_ERROR(EMA_ECONFIG,
					 "%s:%d: '%s': text after the ']' of a section "
					 "header (only a '; comment' may follow)",
					 path, line, ex);
		{	/* the name as inih sees it: blanks stripped */
			const char *a = t + 1, *b = close;
			while (a < b && is_blank(*a))
				a++;
			while (b > a && is_blank(b[-1]))
				b--;
			if ((size_t)(b - a) >= sizeof name)
				return EMA_ERROR(EMA_ECONFIG,
						 "%s:%d: '%s': section name too long",
						 path, line, ex);
			memcpy(name, a, (size_t)(b - a));
			name[b - a] = '\0';
		}
		for (k = 0; k < *nsec; k++)
			if (strcmp(sections[k], name) == 0)
				return EMA_ERROR(EMA_ECONFIG,
						 "%s:%d: [%s]: repeated section (first on "
						 "line %d); give each section once",
						 path, line, name, line_of[k]);
		if (*nsec < MAX_SECTIONS) {
			strcpy(sections[*nsec], name);
			line_of[(*nsec)++] = line;
		}
	}
	return EMA_OK;
}

int ema_ini_text_read(const char *path, char **text, size_t *len)
{
	FILE *f;
	struct stat st;
	char *buf;
	size_t n;
	char (*sections)[64];
	int line_of[MAX_SECTIONS], nsec = 0, line, rc = EMA_OK;
	const char *s, *end;

	*text = NULL;
	*len = 0;
	if (strlen(path) >= EMA_ORIGIN_LEN)
		return EMA_ERROR(EMA_ECONFIG,
				 "configuration file name of %zu characters is over the "
				 "limit of %d (messages could not name it): %.80s...",
				 strlen(path), EMA_ORIGIN_LEN - 1, path);
	f = fopen(path, "r");
	if (!f)
		return EMA_ERROR(EMA_EIO, "cannot read configuration file %s: %s",
				 path, strerror(errno));
	if (fstat(fileno(f), &st) != 0 || !S_ISREG(st.st_mode)) {
		fclose(f);
		return EMA_ERROR(EMA_ECONFIG, "configuration file %s is %s, not a "
				 "regular file", path,
				 S_ISDIR(st.st_mode) ? "a directory" : "a device or pipe");
	}
	if (st.st_size > EMA_CONFIG_MAX_BYTES) {
		fclose(f);
		return EMA_ERROR(EMA_ECONFIG, "configuration file %s is over the "
				 "limit of %d bytes", path, EMA_CONFIG_MAX_BYTES);
	}
	/* the size from fstat, one byte more to notice a file that grew */
	buf = malloc((size_t)st.st_size + 2);
	if (!buf) {
		fclose(f);
		return EMA_ERROR(EMA_ENOMEM, "reading %s: out of memory", path);
	}
	n = fread(buf, 1, (size_t)st.st_size + 1, f);
	if (ferror(f)) {
		int e = errno;
		fclose(f);
		free(buf);
		return EMA_ERROR(EMA_EIO, "cannot read configuration file %s: %s",
				 path, strerror(e));
	}
	fclose(f);
	if (n > (size_t)st.st_size) {
		free(buf);
		return EMA_ERROR(EMA_EIO, "configuration file %s changed while it "
				 "was read", path);
	}
	buf[n] = '\0';
	sections = malloc(MAX_SECTIONS * sizeof *sections);
	if (!sections) {
		free(buf);
		return EMA_ERROR(EMA_ENOMEM, "reading %s: out of memory", path);
	}
	for (s = buf, end = buf + n, line = 1; s < end && rc == EMA_OK; line++) {
		const char *nl = memchr(s, '\n', (size_t)(end - s));
		size_t ll = nl ? (size_t)(nl - s) : (size_t)(end - s);
		rc = check_line(path, line, s, ll, sections, line_of, &nsec);
		s += ll + (nl != NULL);
	}
	free(sections);
	if (rc != EMA_OK) {
		free(buf);
		return rc;
	}
	*text = buf;
	*len = n;
	return EMA_OK;
}

/* ---- any INI file with the configuration's rules (ema_ini.h) ---------- */

typedef struct ini_walk {
	const char *text, *end;
	int line, sec_line;
	const char *path;
	ema_ini_fn fn;
	void *ctx;
	int failed;
	/* the keys seen, "section\n key" and line, for duplicates */
	char **seen;
	int *seen_line;
	size_t nseen, cap;
} ini_walk;

static char *walk_reader(char *str, int num, void *stream)
{
	ini_walk *w = stream;
	const char *nl;
	size_t n;

	if (w->text >= w->end || num < 2)
		return NULL;
	nl = memchr(w->text, '\n', (size_t)(w->end - w->text));
	n = nl ? (size_t)(nl - w->text) + 1 : (size_t)(w->end - w->text);
	if (n > (size_t)num - 1)
		n = (size_t)num - 1;	/* not reached: lines are checked */
	memcpy(str, w->text, n);
	str[n] = '\0';
	w->text += n;
	w->line++;
	if (str[0] == '[')	/* headers are not indented (checked) */
		w->sec_line = w->line;
	return str;
}

static int walk_handler(void *user, const char *section, const char *name,
			const char *value)
{
	ini_walk *w = user;
	size_t ls = strlen(section), ln = strlen(name), i;
	char *k;

	if (w->failed)
		return 1;
	k = malloc(ls + ln + 2);
	if (!k) {
		EMA_ERROR(EMA_ENOMEM, "reading %s: out of memory", w->path);
		w->failed = 1;
		return 0;
	}
	memcpy(k, section, ls);
	k[ls] = '\n';
	memcpy(k + ls + 1, name, ln + 1);
	for (i = 0; i < w->nseen; i++)
		if (!strcmp(w->seen[i], k)) {
			EMA_ERROR(EMA_ECONFIG, "%s:%d: [%s] %s = %s: duplicate key (already "
				  "set on line %d)", w->path, w->line, section, name, value,
				  w->seen_line[i]);
			free(k);
			w->failed = 1;
			return 0;
		}
	if (w->nseen == w->cap) {
		size_t c = w->cap ? 2 * w->cap : 32;
		char **s = realloc(w->seen, c * sizeof *s);
		int *l = s ? realloc(w->seen_line, c * sizeof *l) : NULL;
		if (s)
			w->seen = s;
		if (!s || !l) {
			EMA_ERROR(EMA_ENOMEM, "reading %s: out of memory", w->path);
			free(k);
			w->failed = 1;
			return 0;
		}
		w->seen_line = l;
		w->cap = c;
	}
	w->seen[w->nseen] = k;
	w->seen_line[w->nseen++] = w->line;
	if (w->fn(w->ctx, section, name, value, w->line, w->sec_line) != EMA_OK) {
		w->failed = 1;
		return 0;
	}
	return 1;
}

int ema_ini_read(const char *path, ema_ini_fn fn, void *ctx)
{
	ini_walk w;
	char *text;
	size_t len;
	int rc;

	memset(&w, 0, sizeof w);
	w.path = path;
	w.fn = fn;
	w.ctx = ctx;
	if ((rc = ema_ini_text_read(path, &text, &len)) != EMA_OK)
		return rc;
	w.text = text;
	w.end = text + len;
	rc = ini_parse_stream(walk_reader, &w, walk_handler, &w);
	free(text);
	for (size_t i = 0; i < w.nseen; i++)
		free(w.seen[i]);
	free(w.seen);
	free(w.seen_line);
	if (w.failed)
		return ema_error_status() ? ema_error_status() : EMA_ECONFIG;
	if (rc > 0)
		return EMA_ERROR(EMA_ECONFIG, "%s:%d: syntax error: expected [section] or "
				 "key = value", path, rc);
	if (rc != 0)
		return EMA_ERROR(rc == -2 ? EMA_ENOMEM : EMA_EIO,
				 "%s: inih could not parse the file (%d)", path, rc);
	return EMA_OK;
}

int ema_ini_number(const char *s, double *v)
{
	const char *t = s;
	char *end;

	if (*t == '+' || *t == '-')
		t++;
	/* decimal digits, point and exponent only: no hexadecimal float, no
	 * inf or nan (a range or a design value is finite) */
	if (!*t || t[strspn(t, "0123456789.eE+-")] != '\0' || !strpbrk(t, "0123456789"))
		return -1;
	errno = 0;
	*v = strtod(s, &end);
	if (end == s || *end != '\0' || errno == ERANGE || !isfinite(*v))
		return -1;
	return 0;
}
