/* ema_io.c - atomic output files (write to a temporary, then rename), and
 * groups of them committed as one unit. */
#include "ema_io.h"
#include "ema_error.h"

#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* ---- temporaries removed on a fatal signal ------------------------------ */

#define LIVE_MAX 64
/* copies of the temporary names of the open outputs (a copy, so that an
 * ema_out that goes out of scope leaves no dangling pointer here) */
static char live_name[LIVE_MAX][sizeof ((ema_out *)0)->tmp];
static volatile sig_atomic_t live_used[LIVE_MAX];

static void live_add(const char *tmp)
{
	for (int i = 0; i < LIVE_MAX; i++)
		if (!live_used[i]) {
			snprintf(live_name[i], sizeof live_name[i], "%s", tmp);
			live_used[i] = 1;
			return;
		}
}

static void live_remove(const char *tmp)
{
	for (int i = 0; i < LIVE_MAX; i++)
		if (live_used[i] && strcmp(live_name[i], tmp) == 0) {
			live_used[i] = 0;
			return;
		}
}

static void on_fatal_signal(int sig)
{
	for (int i = 0; i < LIVE_MAX; i++)
		if (live_used[i])
			unlink(live_name[i]);	/* async-signal-safe */
	signal(sig, SIG_DFL);
	raise(sig);
}

void ema_out_cleanup_on_signal(void)
{
	static const int sigs[] = { SIGINT, SIGTERM, SIGHUP };
	struct sigaction sa;

	memset(&sa, 0, sizeof sa);
	sa.sa_handler = on_fatal_signal;
	sigemptyset(&sa.sa_mask);
	for (size_t i = 0; i < sizeof sigs / sizeof sigs[0]; i++)
		sigaction(sigs[i], &sa, NULL);
}

int ema_out_open(ema_out *o, const char *path)
{
	memset(o, 0, sizeof *o);
	if (strlen(path) >= sizeof o->path)
		return EMA_ERROR(EMA_EIO, "output path too long: %s", path);
	strcpy(o->path, path);
	snprintf(o->tmp, sizeof o->tmp, "%s.tmp.%ld", path, (long)getpid());
	o->f = fopen(o->tmp, "w");
	if (!o->f)
		return EMA_ERROR(EMA_EIO, "cannot write %s: %s", o->tmp,
				 strerror(errno));
	live_add(o->tmp);
	return EMA_OK;
}

int ema_out_commit(ema_out *o)
{
	int bad;

	if (!o->f)
		return EMA_ERROR(EMA_EIO, "%s was not open", o->path);
	bad = ferror(o->f) || fflush(o->f) != 0 || fsync(fileno(o->f)) != 0;
	if (fclose(o->f) != 0)
		bad = 1;
	o->f = NULL;
	live_remove(o->tmp);
	if (bad) {
		int e = errno;
		remove(o->tmp);
		return EMA_ERROR(EMA_EIO, "writing %s failed: %s", o->path,
				 strerror(e));
	}
	if (rename(o->tmp, o->path) != 0) {
		int e = errno;
		remove(o->tmp);
		return EMA_ERROR(EMA_EIO, "cannot rename %s to %s: %s", o->tmp,
				 o->path, strerror(e));
	}
	return EMA_OK;
}

void ema_out_abort(ema_out *o)
{
	live_remove(o->tmp);
	if (o->f) {
		fclose(o->f);
		o->f = NULL;
	}
	if (o->tmp[0])
		remove(o->tmp);
}

int ema_out_write_string(const char *path, const char *text)
{
	ema_out o;
	int rc = ema_out_open(&o, path);

	if (rc)
		return rc;
	fputs(text, o.f);
	return ema_out_commit(&o);
}

int ema_mkdir_p(const char *dir)
{
	char buf[4096];
	size_t n = strlen(dir);

	if (n == 0 || n >= sizeof buf)
		return EMA_ERROR(EMA_EIO, "bad directory name '%s'", dir);
	memcpy(buf, dir, n + 1);
	for (char *p = buf + 1; *p; p++) {
		if (*p != '/')
			continue;
		*p = '\0';
		if (mkdir(buf, 0777) != 0 && errno != EEXIST)
			return EMA_ERROR(EMA_EIO, "cannot create %s: %s", buf,
					 strerror(errno));
		*p = '/';
	}
	if (mkdir(buf, 0777) != 0 && errno != EEXIST)
		return EMA_ERROR(EMA_EIO, "cannot create %s: %s", buf,
				 strerror(errno));
	return EMA_OK;
}

int ema_path_join(char *buf, size_t n, const char *dir, const char *name)
{
	int len = snprintf(buf, n, "%s/%s", dir, name);

	if (len < 0 || (size_t)len >= n)
		return EMA_ERROR(EMA_EIO, "path too long: %s/%s", dir, name);
	return EMA_OK;
}

/* ---- groups ----------------------------------------------------------- */

void ema_out_group_init(ema_out_group *g)
{
	memset(g, 0, sizeof *g);
}

int ema_out_group_open(ema_out_group *g, const char *path, FILE **f)
{
	int rc;

	*f = NULL;
	if (g->n >= EMA_OUT_GROUP_MAX)
		return EMA_ERROR(EMA_EIO, "%s: more than %d files in one output unit",
				 path, EMA_OUT_GROUP_MAX);
	if ((rc = ema_out_open(&g->o[g->n], path)))
		return rc;
	*f = g->o[g->n++].f;
	return EMA_OK;
}

void ema_out_group_abort(ema_out_group *g)
{
	for (int i = 0; i < g->n; i++) {
		live_remove(g->o[i].tmp);
		ema_out_abort(&g->o[i]);
	}
	g->n = 0;
}

/* "<path>.old.<pid>" */
static void backup_name(char *buf, size_t n, const char *path)
{
	snprintf(buf, n, "%s.old.%ld", path, (long)getpid());
}

int ema_out_group_commit(ema_out_group *g)
{
	char bak[EMA_OUT_GROUP_MAX][4200];
	int had[EMA_OUT_GROUP_MAX] = { 0 }, done = 0, rc = EMA_OK, i;
	sigset_t block, old;

	/* 1. every file written, flushed and synced, or none is renamed */
	for (i = 0; i < g->n; i++) {
		ema_out *o = &g->o[i];
		int bad = ferror(o->f) || fflush(o->f) != 0 || fsync(fileno(o->f)) != 0;
		int e = errno;
		if (fclose(o->f) != 0 && !bad) {
			bad = 1;
			e = errno;
		}
		o->f = NULL;
		if (bad && rc == EMA_OK)
			rc = EMA_ERROR(EMA_EIO, "writing %s failed: %s; none of %s and "
				       "the %d other file(s) of the run was replaced",
				       o->path, strerror(e), o->path, g->n - 1);
	}
	if (rc)
		goto fail;
	sigemptyset(&block);
	sigaddset(&block, SIGINT);
	sigaddset(&block, SIGTERM);
	sigaddset(&block, SIGHUP);
	sigprocmask(SIG_BLOCK, &block, &old);
	/* 2. keep the old files under backup names (hard links) */
	for (i = 0; i < g->n && rc == EMA_OK; i++) {
		struct stat st;
		backup_name(bak[i], sizeof bak[i], g->o[i].path);
		if (lstat(g->o[i].path, &st) != 0)
			continue;		/* no old file */
		if (!S_ISREG(st.st_mode) || link(g->o[i].path, bak[i]) != 0)
			rc = EMA_ERROR(EMA_EIO, "cannot replace %s (%s); no file of the "
				       "run was replaced", g->o[i].path,
				       S_ISREG(st.st_mode) ? strerror(errno)
							   : "not a regular file");
		else
			had[i] = 1;
	}
	/* 3. rename all; on a failure put the old ones back */
	for (i = 0; i < g->n && rc == EMA_OK; i++, done++)
		if (rename(g->o[i].tmp, g->o[i].path) != 0)
			rc = EMA_ERROR(EMA_EIO, "cannot rename %s to %s: %s; no file of "
				       "the run was replaced", g->o[i].tmp,
				       g->o[i].path, strerror(errno));
	if (rc)
		for (i = 0; i < done; i++) {
			if (had[i])
				rename(bak[i], g->o[i].path);
			else
				unlink(g->o[i].path);
		}
	for (i = 0; i < g->n; i++)
		if (had[i])
			unlink(bak[i]);
	for (i = 0; i < g->n; i++)
		live_remove(g->o[i].tmp);
	sigprocmask(SIG_SETMASK, &old, NULL);
	if (rc == EMA_OK) {
		g->n = 0;
		return EMA_OK;
	}
fail:
	for (i = 0; i < g->n; i++) {
		live_remove(g->o[i].tmp);
		remove(g->o[i].tmp);
	}
	g->n = 0;
	return rc;
}

int ema_out_dir_check(const char *dir)
{
	char probe[4200];
	int rc, fd;

	if ((rc = ema_mkdir_p(dir)))
		return rc;
	snprintf(probe, sizeof probe, "%s/.emaref-write-check.%ld", dir, (long)getpid());
	fd = open(probe, O_WRONLY | O_CREAT | O_EXCL, 0600);
	if (fd < 0)
		return EMA_ERROR(EMA_EIO, "output directory %s is not writable: %s "
				 "(checked before the computation)", dir, strerror(errno));
	close(fd);
	unlink(probe);
	return EMA_OK;
}
