/* ema_io.c - atomic output files (write to a temporary, then rename), and
 * groups of them committed as one unit; the output unit of a whole
 * command (ema_io.h).
 *
 * Temporaries are created with O_CREAT|O_EXCL|O_NOFOLLOW, so that a link
 * planted under a temporary's name is never followed (the planted name is
 * removed, which never touches its target, and the creation retried once);
 * renames replace a link at the final name instead of writing through it. */
#define _DEFAULT_SOURCE		/* O_NOFOLLOW, O_CLOEXEC, linkat with glibc */
#include "ema_io.h"
#include "ema_error.h"

#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

/* ---- temporaries removed on a fatal signal ------------------------------ */

#define LIVE_MAX 4096
/* malloc'd copies of the temporary names of the open outputs (a copy, so
 * that an ema_out that goes out of scope leaves no dangling pointer here);
 * a slot is marked used only after its name is complete, and unmarked
 * before the name is freed, so the handler reads only whole names */
static char *live_name[LIVE_MAX];
static volatile sig_atomic_t live_used[LIVE_MAX];
static volatile sig_atomic_t live_child;	/* a gnuplot child to kill, or 0 */

static void live_add(const char *tmp)
{
	for (int i = 0; i < LIVE_MAX; i++)
		if (!live_used[i]) {
			size_t n = strlen(tmp) + 1;
			free(live_name[i]);
			live_name[i] = malloc(n);
			if (!live_name[i])
				return;	/* not removed on a signal; still removed on error */
			memcpy(live_name[i], tmp, n);
			live_used[i] = 1;
			return;
		}
}

static void live_remove(const char *tmp)
{
	for (int i = 0; i < LIVE_MAX; i++)
		if (live_used[i] && strcmp(live_name[i], tmp) == 0) {
			live_used[i] = 0;
			free(live_name[i]);
			live_name[i] = NULL;
			return;
		}
}

void ema_out_track(const char *tmp)
{
	live_add(tmp);
}

void ema_out_untrack(const char *tmp)
{
	live_remove(tmp);
}

void ema_out_child(long pid)
{
	live_child = (sig_atomic_t)pid;
}

static void on_fatal_signal(int sig)
{
	pid_t child = (pid_t)live_child;

	if (child > 0) {	/* no orphan gnuplot writing after us */
		kill(child, SIGKILL);
		waitpid(child, NULL, 0);
	}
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

int ema_out_create_excl(const char *tmp)
{
	int fd = open(tmp, O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);

	if (fd < 0 && errno == EEXIST) {
		/* a leftover or a planted link under our own temporary name:
		 * unlink removes the name only, never what a link points to */
		if (unlink(tmp) == 0)
			fd = open(tmp, O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC,
				  0666);
		else
			errno = EEXIST;
	}
	return fd;
}

/* ---- the output unit of a command ------------------------------------- */

struct unit_file {
	char *tmp;	/* NULL: the final name is only to be removed */
	char *path;
};

static struct {
	int active;
	char dir[4096];
	char manifest[4200];
	struct unit_file *f;
	size_t n, cap;
	char **warn;
	size_t nwarn;
} unit;

int ema_out_unit_active(void)
{
	return unit.active;
}

/* path relative to unit.dir, or NULL when it is not inside it */
static const char *unit_rel(const char *path)
{
	size_t n = strlen(unit.dir);

	if (strncmp(path, unit.dir, n) != 0 || path[n] != '/')
		return NULL;
	return path + n + 1;
}

/* 1 when the commit of path waits for the unit: a unit is active and path
 * lies in its directory, but not in a hidden subdirectory of it (a
 * command's scratch space, verify's .work/, read back during the run) */
int ema_out_deferred(const char *path)
{
	const char *r, *sl;

	if (!unit.active || !(r = unit_rel(path)))
		return 0;
	for (; (sl = strchr(r, '/')); r = sl + 1)
		if (r[0] == '.')
			return 0;
	return 1;
}

static int unit_push(const char *tmp, const char *path)
{
	char *t = NULL, *p;

	for (size_t i = 0; i < unit.n; i++)
		if (!strcmp(unit.f[i].path, path)) {	/* written twice: the last wins */
			if (unit.f[i].tmp) {
				live_remove(unit.f[i].tmp);
				unlink(unit.f[i].tmp);
				free(unit.f[i].tmp);
			}
			unit.f[i].tmp = NULL;
			if (tmp && !(unit.f[i].tmp = strdup(tmp)))
				return EMA_ERROR(EMA_ENOMEM, "no memory for the output unit");
			return EMA_OK;
		}
	if (unit.n == unit.cap) {
		size_t c = unit.cap ? 2 * unit.cap : 32;
		struct unit_file *nf = realloc(unit.f, c * sizeof *nf);
		if (!nf)
			return EMA_ERROR(EMA_ENOMEM, "no memory for the output unit");
		unit.f = nf;
		unit.cap = c;
	}
	p = strdup(path);
	if (tmp)
		t = strdup(tmp);
	if (!p || (tmp && !t)) {
		free(p);
		free(t);
		return EMA_ERROR(EMA_ENOMEM, "no memory for the output unit");
	}
	unit.f[unit.n].tmp = t;
	unit.f[unit.n++].path = p;
	return EMA_OK;
}

int ema_out_unit_begin(const char *dir, const char *command)
{
	char name[64];

	ema_out_unit_abort();
	if (strlen(dir) >= sizeof unit.dir)
		return EMA_ERROR(EMA_EIO, "output directory name too long: %s", dir);
	snprintf(name, sizeof name, ".emaref-%s.files", command);
	if (ema_path_join(unit.manifest, sizeof unit.manifest, dir, name))
		return EMA_EIO;
	strcpy(unit.dir, dir);
	unit.active = 1;
	return EMA_OK;
}

int ema_out_unit_add(const char *tmp, const char *path)
{
	if (!ema_out_deferred(path)) {
		if (rename(tmp, path) != 0) {
			int e = errno;
			unlink(tmp);
			return EMA_ERROR(EMA_EWRITE, "cannot rename %s to %s: %s", tmp, path,
					 strerror(e));
		}
		return EMA_OK;
	}
	return unit_push(tmp, path);
}

int ema_out_unit_drop(const char *path)
{
	if (!ema_out_deferred(path))
		return remove(path) == 0 || errno == ENOENT ? EMA_OK :
		       EMA_ERROR(EMA_EIO, "cannot remove %s: %s", path, strerror(errno));
	return unit_push(NULL, path);
}

const char *ema_out_pending(const char *path)
{
	for (size_t i = 0; ema_out_deferred(path) && i < unit.n; i++)
		if (!strcmp(unit.f[i].path, path))
			return unit.f[i].tmp;
	return NULL;
}

int ema_out_unit_warn(const char *fmt, ...)
{
	char buf[2048], **nw;
	va_list ap;

	va_start(ap, fmt);
	vsnprintf(buf, sizeof buf, fmt, ap);
	va_end(ap);
	nw = realloc(unit.warn, (unit.nwarn + 1) * sizeof *nw);
	if (!nw)
		return EMA_ERROR(EMA_ENOMEM, "no memory for a warning");
	unit.warn = nw;
	if (!(nw[unit.nwarn] = strdup(buf)))
		return EMA_ERROR(EMA_ENOMEM, "no memory for a warning");
	unit.nwarn++;
	return EMA_OK;
}

size_t ema_out_unit_nwarn(void)
{
	return unit.nwarn;
}

const char *ema_out_unit_warning(size_t i)
{
	return i < unit.nwarn ? unit.warn[i] : "";
}

static void unit_clear(void)
{
	for (size_t i = 0; i < unit.n; i++) {
		free(unit.f[i].tmp);
		free(unit.f[i].path);
	}
	free(unit.f);
	unit.f = NULL;
	unit.n = unit.cap = 0;
	unit.active = 0;
}

void ema_out_unit_abort(void)
{
	for (size_t i = 0; i < unit.n; i++)
		if (unit.f[i].tmp) {
			live_remove(unit.f[i].tmp);
			unlink(unit.f[i].tmp);
		}
	unit_clear();
}

void ema_out_unit_warnings_clear(void)
{
	for (size_t i = 0; i < unit.nwarn; i++)
		free(unit.warn[i]);
	free(unit.warn);
	unit.warn = NULL;
	unit.nwarn = 0;
}

/* A manifest line names a file to remove: relative, no "..", no control
 * bytes, not a hidden emaref file (so a planted manifest cannot reach
 * outside the directory, and unlink never follows a link anyway). */
static int safe_rel(const char *r)
{
	if (!*r || r[0] == '/' || !strncmp(r, "../", 3) || strstr(r, "/../") ||
	    !strcmp(r, "..") || (strlen(r) >= 3 && !strcmp(r + strlen(r) - 3, "/..")))
		return 0;
	for (const char *c = r; *c; c++)
		if ((unsigned char)*c < 0x20 || *c == 0x7f)
			return 0;
	return r[0] != '.';
}

/* The files the previous run of this command committed, not in this unit:
 * appended as drops (removed in the same commit). */
static int unit_drop_stale(void)
{
	FILE *f = fopen(unit.manifest, "r");
	char line[4200], path[8400];
	int rc = EMA_OK;

	if (!f)
		return EMA_OK;
	while (!rc && fgets(line, sizeof line, f)) {
		line[strcspn(line, "\n")] = '\0';
		if (!safe_rel(line))
			continue;
		if (snprintf(path, sizeof path, "%s/%s", unit.dir, line) >= (int)sizeof path)
			continue;
		int known = 0;
		for (size_t i = 0; i < unit.n && !known; i++)
			known = !strcmp(unit.f[i].path, path);
		if (!known && access(path, F_OK) == 0)
			rc = unit_push(NULL, path);
	}
	fclose(f);
	return rc;
}

static int unit_write_manifest(void)
{
	ema_out o;
	int rc, any = 0;

	if ((rc = ema_out_open(&o, unit.manifest)))
		return rc;
	for (size_t i = 0; i < unit.n; i++) {
		const char *r = unit_rel(unit.f[i].path);
		if (unit.f[i].tmp && r && safe_rel(r)) {
			fprintf(o.f, "%s\n", r);
			any = 1;
		}
	}
	(void)any;
	return ema_out_commit(&o);	/* pushed into the unit */
}

int ema_out_unit_commit(void)
{
	char **bak;
	int *had, rc = EMA_OK;
	size_t i, done = 0, n;
	sigset_t block, old;

	if (!unit.active)
		return EMA_OK;
	if ((rc = unit_drop_stale()) || (rc = unit_write_manifest())) {
		ema_out_unit_abort();
		return rc;
	}
	n = unit.n;
	bak = calloc(n ? n : 1, sizeof *bak);
	had = calloc(n ? n : 1, sizeof *had);
	if (!bak || !had) {
		free(bak);
		free(had);
		ema_out_unit_abort();
		return EMA_ERROR(EMA_ENOMEM, "no memory to commit the outputs");
	}
	sigemptyset(&block);
	sigaddset(&block, SIGINT);
	sigaddset(&block, SIGTERM);
	sigaddset(&block, SIGHUP);
	sigprocmask(SIG_BLOCK, &block, &old);
	/* 1. keep the old files under backup names (hard links of the name:
	 * linkat without AT_SYMLINK_FOLLOW links a symbolic link itself) */
	for (i = 0; i < n && rc == EMA_OK; i++) {
		struct stat st;
		size_t len = strlen(unit.f[i].path) + 32;
		if (lstat(unit.f[i].path, &st) != 0)
			continue;		/* no old file */
		if (S_ISDIR(st.st_mode)) {
			rc = EMA_ERROR(EMA_EWRITE, "cannot replace %s: it is a directory; no "
				       "file of the run was replaced", unit.f[i].path);
			break;
		}
		if (!(bak[i] = malloc(len))) {
			rc = EMA_ERROR(EMA_ENOMEM, "no memory to commit the outputs");
			break;
		}
		snprintf(bak[i], len, "%s.old.%ld", unit.f[i].path, (long)getpid());
		unlink(bak[i]);
		if (linkat(AT_FDCWD, unit.f[i].path, AT_FDCWD, bak[i], 0) != 0)
			rc = EMA_ERROR(EMA_EIO, "cannot replace %s (%s); no file of the run "
				       "was replaced", unit.f[i].path, strerror(errno));
		else
			had[i] = 1;
	}
	/* 2. rename all (or remove the dropped ones); on a failure put the
	 * old ones back */
	for (i = 0; i < n && rc == EMA_OK; i++, done++) {
		struct unit_file *u = &unit.f[i];
		if (u->tmp ? rename(u->tmp, u->path) != 0 :
		    unlink(u->path) != 0 && errno != ENOENT)
			rc = EMA_ERROR(EMA_EWRITE, "cannot %s %s%s%s: %s; no file of the run "
				       "was replaced", u->tmp ? "rename" : "remove",
				       u->tmp ? u->tmp : u->path, u->tmp ? " to " : "",
				       u->tmp ? u->path : "", strerror(errno));
	}
	if (rc)
		for (i = 0; i < done; i++) {
			if (had[i])
				rename(bak[i], unit.f[i].path);
			else if (unit.f[i].tmp)
				unlink(unit.f[i].path);
		}
	for (i = 0; i < n; i++) {
		if (had[i])
			unlink(bak[i]);
		free(bak[i]);
	}
	free(bak);
	free(had);
	if (rc)
		ema_out_unit_abort();	/* the temporaries not renamed */
	else {
		for (i = 0; i < n; i++)
			if (unit.f[i].tmp)
				live_remove(unit.f[i].tmp);
		unit_clear();
	}
	sigprocmask(SIG_SETMASK, &old, NULL);
	return rc;
}

/* ---- single files ------------------------------------------------------ */

int ema_out_open(ema_out *o, const char *path)
{
	int fd;

	memset(o, 0, sizeof *o);
	if (strlen(path) >= sizeof o->path)
		return EMA_ERROR(EMA_EIO, "output path too long: %s", path);
	strcpy(o->path, path);
	snprintf(o->tmp, sizeof o->tmp, "%s.tmp.%ld", path, (long)getpid());
	fd = ema_out_create_excl(o->tmp);
	if (fd < 0 || !(o->f = fdopen(fd, "w"))) {
		int e = errno;
		if (fd >= 0) {
			close(fd);
			unlink(o->tmp);
		}
		o->tmp[0] = '\0';
		return EMA_ERROR(e == ENOSPC || e == EDQUOT ? EMA_EWRITE : EMA_EIO,
				 "cannot write %s: %s", path, strerror(e));
	}
	live_add(o->tmp);
	return EMA_OK;
}

/* Flush, sync and close f: 0, or the errno of the first failure (EIO
 * when the stream's error flag was set without one). */
static int finish_stream(FILE *f)
{
	int e = 0;

	errno = 0;
	if (fflush(f) != 0 || ferror(f))
		e = errno ? errno : EIO;
	else if (fsync(fileno(f)) != 0)
		e = errno;
	if (fclose(f) != 0 && !e)
		e = errno ? errno : EIO;
	return e;
}

int ema_out_commit(ema_out *o)
{
	int e;

	if (!o->f)
		return EMA_ERROR(EMA_EIO, "%s was not open", o->path);
	e = finish_stream(o->f);
	o->f = NULL;
	if (e) {
		live_remove(o->tmp);
		remove(o->tmp);
		return EMA_ERROR(EMA_EWRITE, "writing %s failed: %s", o->path,
				 strerror(e));
	}
	if (ema_out_deferred(o->path)) {	/* renamed with the rest of the unit */
		int rc = unit_push(o->tmp, o->path);
		if (rc) {
			live_remove(o->tmp);
			remove(o->tmp);
		}
		o->tmp[0] = '\0';
		return rc;
	}
	live_remove(o->tmp);
	if (rename(o->tmp, o->path) != 0) {
		e = errno;
		remove(o->tmp);
		return EMA_ERROR(EMA_EWRITE, "cannot rename %s to %s: %s", o->tmp,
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

int ema_out_write_string_now(const char *path, const char *text)
{
	int active = unit.active, rc;

	unit.active = 0;
	rc = ema_out_write_string(path, text);
	unit.active = active;
	return rc;
}

FILE *ema_out_append(const char *path)
{
	int fd = open(path, O_WRONLY | O_APPEND | O_NOFOLLOW | O_CLOEXEC);
	FILE *f = fd >= 0 ? fdopen(fd, "a") : NULL;

	if (fd >= 0 && !f)
		close(fd);
	return f;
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
		int e = finish_stream(o->f);
		o->f = NULL;
		if (e && rc == EMA_OK)
			rc = EMA_ERROR(EMA_EWRITE, "writing %s failed: %s; none of %s and "
				       "the %d other file(s) of the run was replaced",
				       o->path, strerror(e), o->path, g->n - 1);
	}
	if (rc)
		goto fail;
	if (g->n > 0 && ema_out_deferred(g->o[0].path)) {	/* renamed with the unit */
		for (i = 0; i < g->n && rc == EMA_OK; i++)
			rc = unit_push(g->o[i].tmp, g->o[i].path);
		if (rc)
			goto fail;
		g->n = 0;
		return EMA_OK;
	}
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
		/* a link at the final name is replaced, never written
		 * through: linkat without AT_SYMLINK_FOLLOW links the link */
		if (S_ISDIR(st.st_mode) ||
		    linkat(AT_FDCWD, g->o[i].path, AT_FDCWD, bak[i], 0) != 0)
			rc = EMA_ERROR(EMA_EWRITE, "cannot replace %s (%s); no file of the "
				       "run was replaced", g->o[i].path,
				       S_ISDIR(st.st_mode) ? "a directory" : strerror(errno));
		else
			had[i] = 1;
	}
	/* 3. rename all; on a failure put the old ones back */
	for (i = 0; i < g->n && rc == EMA_OK; i++, done++)
		if (rename(g->o[i].tmp, g->o[i].path) != 0)
			rc = EMA_ERROR(EMA_EWRITE, "cannot rename %s to %s: %s; no file of "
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
