/* ema_data.c - the data root of ema_data.h: $EMAREF_DATADIR, the
 * installed share/emaref or the build tree beside the program or the
 * library, the working directory. */
#define _GNU_SOURCE	/* dladdr */
#include "ema_data.h"

#include <dlfcn.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* a file every data root holds (the source tree and the installed copy) */
#define MARKER "reference/paper.ini"

enum origin { ENV, INSTALLED, TREE, CWD };

static int holds_data(const char *dir)
{
	char p[PATH_MAX + sizeof MARKER + 1];

	if (snprintf(p, sizeof p, "%s/" MARKER, dir) >= (int)sizeof p)
		return 0;
	return access(p, R_OK) == 0;
}

/* The candidates beside file (an absolute path): the first that holds the
 * data, normalised by realpath, into buf; its origin, or -1 for none. */
static int beside(const char *file, char *buf, size_t n)
{
	static const struct { const char *rel; enum origin o; } cand[] = {
		{ "/../share/emaref", INSTALLED }, { "/..", TREE }, { "/../..", TREE },
		{ "/../../..", TREE },
	};
	char dir[PATH_MAX], c[PATH_MAX + 32], real[PATH_MAX];
	char *slash;

	if (!file || file[0] != '/' || snprintf(dir, sizeof dir, "%s", file) >= (int)sizeof dir)
		return -1;
	slash = strrchr(dir, '/');
	*slash = '\0';
	for (size_t i = 0; i < sizeof cand / sizeof *cand; i++) {
		snprintf(c, sizeof c, "%s%s", dir, cand[i].rel);
		if (holds_data(c) && realpath(c, real) && strlen(real) < n) {
			strcpy(buf, real);
			return (int)cand[i].o;
		}
	}
	return -1;
}

static int find_root(char *buf, size_t n)
{
	const char *e = getenv("EMAREF_DATADIR");
	char exe[PATH_MAX] = "", obj[PATH_MAX];
	Dl_info info;
	int o;

	if (e && *e) {
		snprintf(buf, n, "%s", e);
		return ENV;
	}
	if (realpath("/proc/self/exe", exe) && (o = beside(exe, buf, n)) >= 0)
		return o;
	/* the shared library, when the program is not emaref (a C, C++ or
	 * Python program using libemaref.so) */
	if (dladdr((void *)find_root, &info) && info.dli_fname &&
	    realpath(info.dli_fname, obj) && strcmp(obj, exe) != 0 &&
	    (o = beside(obj, buf, n)) >= 0)
		return o;
	snprintf(buf, n, ".");
	return CWD;
}

const char *ema_data_root(char *buf, size_t n)
{
	find_root(buf, n);
	return buf;
}

const char *ema_data_path(const char *rel, char *buf, size_t n)
{
	char root[PATH_MAX], cwd[PATH_MAX];

	/* relative when the root is where the user stands: the names in
	 * outputs written from the source tree stay as they were */
	if (find_root(root, sizeof root) == CWD ||
	    (realpath(".", cwd) && !strcmp(cwd, root)))
		snprintf(buf, n, "%s", rel);
	else
		snprintf(buf, n, "%s/%s", root, rel);
	return buf;
}

const char *ema_data_origin(void)
{
	static const char *const name[] = { "EMAREF_DATADIR", "installed", "build tree",
					    "working directory" };
	char root[PATH_MAX];

	return name[find_root(root, sizeof root)];
}
