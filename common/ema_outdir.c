/* ema_outdir.c - the lock of an output directory and the removal of an
 * interrupted run's leftovers (ema_outdir.h). */
#define _DEFAULT_SOURCE		/* flock, O_NOFOLLOW, d_type */
#include "ema_outdir.h"
#include "ema_error.h"
#include "ema_io.h"

#include <ctype.h>
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

/* the holder written in the lock file: "pid host command" */
typedef struct holder {
	long pid;
	char host[256];
	char command[64];
} holder;

static void this_host(char *h, size_t n)
{
	if (gethostname(h, n) != 0)
		snprintf(h, n, "unknown");
	h[n - 1] = '\0';
}

/* 1 when the file held a holder */
static int read_holder(int fd, holder *h)
{
	char buf[512];
	ssize_t r = pread(fd, buf, sizeof buf - 1, 0);

	memset(h, 0, sizeof *h);
	if (r <= 0)
		return 0;
	buf[r] = '\0';
	if (sscanf(buf, "%ld %255s %63s", &h->pid, h->host, h->command) < 2 || h->pid <= 0)
		return 0;
	for (char *c = h->host; *c; c++)	/* a planted file prints no control bytes */
		if (!isgraph((unsigned char)*c))
			*c = '?';
	for (char *c = h->command; *c; c++)
		if (!isgraph((unsigned char)*c))
			*c = '?';
	return 1;
}

static int write_holder(int fd, const char *host, const char *command)
{
	char buf[512];
	int n = snprintf(buf, sizeof buf, "%ld %s %s\n", (long)getpid(), host, command);

	if (ftruncate(fd, 0) != 0 || pwrite(fd, buf, (size_t)n, 0) != n)
		return -1;
	return 0;
}

int ema_outdir_lock(const char *dir, const char *command, ema_outlock *lk)
{
	char host[256];
	holder h;
	struct stat st;
	int rc, had, locked;
	size_t removed;

	lk->fd = -1;
	lk->note[0] = '\0';
	if ((rc = ema_mkdir_p(dir)) ||
	    (rc = ema_path_join(lk->path, sizeof lk->path, dir, ".emaref.lock")))
		return rc;
	this_host(host, sizeof host);
	lk->fd = open(lk->path, O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644);
	if (lk->fd < 0)
		return EMA_ERROR(EMA_EIO, "cannot create the lock %s of the output directory: "
				 "%s", lk->path, strerror(errno));
	if (fstat(lk->fd, &st) != 0 || !S_ISREG(st.st_mode)) {
		ema_outdir_unlock(lk);
		return EMA_ERROR(EMA_EIO, "%s is not a regular file: the output directory "
				 "cannot be locked", lk->path);
	}
	locked = flock(lk->fd, LOCK_EX | LOCK_NB) == 0;
	if (!locked && errno != EWOULDBLOCK) {
		/* no flock on this file system: the holder's pid decides */
		locked = !(read_holder(lk->fd, &h) && !strcmp(h.host, host) &&
			   h.pid != (long)getpid() && (kill((pid_t)h.pid, 0) == 0 || errno == EPERM));
	}
	had = read_holder(lk->fd, &h);
	if (!locked) {
		int e = EMA_ERROR(EMA_ECONFIG, "output directory %s is in use by another emaref "
				  "run (%s%s pid %ld on host %s); wait for it to end or choose "
				  "another --out", dir, had ? "emaref " : "",
				  had ? h.command : "", had ? h.pid : 0L, had ? h.host : "?");
		close(lk->fd);
		lk->fd = -1;
		return e;
	}
	if (had && strcmp(h.host, host) != 0) {
		int e = EMA_ERROR(EMA_ECONFIG, "output directory %s is locked by pid %ld on host "
				  "%s (emaref %s), not this host (%s), whose process emaref cannot "
				  "check; if no emaref runs there, remove %s", dir, h.pid, h.host,
				  h.command, host, lk->path);
		ema_outdir_unlock(lk);
		return e;
	}
	if (had && h.pid != (long)getpid())
		snprintf(lk->note, sizeof lk->note, "took over the stale lock of %s (emaref %s, "
			 "pid %ld on this host, no longer running)", lk->path, h.command, h.pid);
	if (write_holder(lk->fd, host, command) != 0) {
		int e = EMA_ERROR(EMA_EIO, "cannot write the lock %s: %s", lk->path,
				  strerror(errno));
		ema_outdir_unlock(lk);
		return e;
	}
	removed = ema_outdir_clean(dir);
	if (removed) {
		size_t len = strlen(lk->note);
		snprintf(lk->note + len, sizeof lk->note - len, "%sremoved %zu temporary file(s) "
			 "of an interrupted run in %s", len ? "; " : "", removed, dir);
	}
	return EMA_OK;
}

void ema_outdir_unlock(ema_outlock *lk)
{
	if (!lk || lk->fd < 0)
		return;
	if (ftruncate(lk->fd, 0) != 0) {
		/* the kernel releases the flock anyway: the next run sees a
		 * stale holder of this host and takes it over */
	}
	close(lk->fd);
	lk->fd = -1;
}

/* 1 if name ends in ".tmp.<digits>" or ".old.<digits>" or is a probe
 * ".emaref-write-check.<digits>", of a pid other than ours */
static int leftover(const char *name)
{
	const char *d = strrchr(name, '.');
	size_t n;
	long pid;

	if (!d || !d[1] || strspn(d + 1, "0123456789") != strlen(d + 1))
		return 0;
	pid = strtol(d + 1, NULL, 10);
	if (pid == (long)getpid())
		return 0;
	n = (size_t)(d - name);
	if (n >= 4 && (!strncmp(d - 4, ".tmp", 4) || !strncmp(d - 4, ".old", 4)))
		return 1;
	return n == strlen(".emaref-write-check") && !strncmp(name, ".emaref-write-check", n);
}

static size_t clean_level(const char *dir, int depth)
{
	DIR *dp = opendir(dir);
	struct dirent *e;
	size_t removed = 0;
	char path[4400];

	if (!dp)
		return 0;
	while ((e = readdir(dp))) {
		struct stat st;
		if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, ".."))
			continue;
		if (snprintf(path, sizeof path, "%s/%s", dir, e->d_name) >= (int)sizeof path)
			continue;
		if (lstat(path, &st) != 0)
			continue;
		if (S_ISDIR(st.st_mode)) {
			if (depth == 0)
				removed += clean_level(path, 1);
			continue;
		}
		if (leftover(e->d_name) && unlink(path) == 0)	/* never follows a link */
			removed++;
	}
	closedir(dp);
	return removed;
}

size_t ema_outdir_clean(const char *dir)
{
	return clean_level(dir, 0);
}
