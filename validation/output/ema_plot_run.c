/* ema_plot_run.c - ema_plot_write() and the gnuplot child process (see
 * ema_plot.h): checks the figure name, writes the .dat and .gp
 * (ema_plot_gp.c), then runs gnuplot with fork/execvp, its working
 * directory set with chdir(), stdin and stdout on /dev/null and stderr on a
 * pipe whose first lines go into the error message; the SVG goes to a
 * temporary renamed onto <name>.svg only when it is complete.
 */
#include "ema_plot_priv.h"
#include "ema_error.h"
#include "ema_io.h"

#include <errno.h>
#include <signal.h>
#include <stdarg.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#define DEFAULT_W 800
#define DEFAULT_H1 300		/* one panel */
#define DEFAULT_HPANEL 200	/* each further panel */
#define MAX_NAME 200
#define ERRBUF 1024

static const char *program_of(const ema_plot *fig)
{
	const char *e;

	if (fig->program)
		return fig->program;
	e = getenv("EMAREF_GNUPLOT");
	return e && *e ? e : "gnuplot";
}

static int check_name(const char *name)
{
	size_t n = name ? strlen(name) : 0;

	if (n == 0 || n > MAX_NAME || name[0] == '.')
		goto bad;
	for (size_t i = 0; i < n; i++) {
		char c = name[i];
		if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
		      (c >= '0' && c <= '9') || c == '_' || c == '-' ||
		      c == '.'))
			goto bad;
	}
	return EMA_OK;
bad:
	return EMA_ERROR(EMA_ECONFIG, "figure name '%s' must be 1 to %d "
			 "letters, digits, '_', '-' or '.', not starting with "
			 "'.'", name ? name : "(null)", MAX_NAME);
}

int ema_plot_have_gnuplot(const ema_plot *fig)
{
	const char *prog = program_of(fig);
	const char *path;
	char buf[4096];

	if (strchr(prog, '/'))
		return access(prog, X_OK) == 0;
	path = getenv("PATH");
	if (!path || !*path)
		path = "/usr/bin:/bin";
	while (*path) {
		const char *end = strchr(path, ':');
		size_t n = end ? (size_t)(end - path) : strlen(path);
		struct stat st;

		if (n == 0)	/* an empty PATH element is the working dir */
			snprintf(buf, sizeof buf, "./%s", prog);
		else
			snprintf(buf, sizeof buf, "%.*s/%s", (int)n, path, prog);
		if (stat(buf, &st) == 0 && S_ISREG(st.st_mode) &&
		    access(buf, X_OK) == 0)
			return 1;
		path += n;
		if (*path == ':')
			path++;
	}
	return 0;
}

/* Run prog -e "emaref_output='tmpname'" script in dir.  Returns the
 * child's exit status (127: could not exec), or -1 if it could not be
 * started; err receives the start of its stderr. */
static int run_gnuplot(const char *prog, const char *dir, const char *expr,
		       const char *script, char *err, size_t nerr)
{
	int fd[2];
	pid_t pid;
	size_t len = 0;
	int st;
	sigset_t block, old;

	err[0] = '\0';
	if (pipe(fd) != 0)
		return -1;
	fflush(NULL);
	/* the fatal signals blocked until the child is registered, so that a
	 * SIGTERM at any moment kills it with us (ema_io.h) */
	sigemptyset(&block);
	sigaddset(&block, SIGINT);
	sigaddset(&block, SIGTERM);
	sigaddset(&block, SIGHUP);
	sigprocmask(SIG_BLOCK, &block, &old);
	pid = fork();
	if (pid < 0) {
		sigprocmask(SIG_SETMASK, &old, NULL);
		close(fd[0]);
		close(fd[1]);
		return -1;
	}
	if (pid == 0) {
		int null = open("/dev/null", O_RDWR);
		char *argv[5];

		sigprocmask(SIG_SETMASK, &old, NULL);

		if (null >= 0) {
			dup2(null, 0);
			dup2(null, 1);
		}
		dup2(fd[1], 2);
		close(fd[0]);
		close(fd[1]);
		if (chdir(dir) != 0)
			_exit(126);
		argv[0] = (char *)prog;
		argv[1] = (char *)"-e";
		argv[2] = (char *)expr;
		argv[3] = (char *)script;
		argv[4] = NULL;
		execvp(prog, argv);
		_exit(127);
	}
	close(fd[1]);
	ema_out_child((long)pid);	/* a fatal signal kills and reaps it */
	sigprocmask(SIG_SETMASK, &old, NULL);
	for (;;) {
		char sink[512];
		ssize_t r;

		if (len + 1 < nerr)
			r = read(fd[0], err + len, nerr - 1 - len);
		else
			r = read(fd[0], sink, sizeof sink);
		if (r < 0 && errno == EINTR)
			continue;
		if (r <= 0)
			break;
		if (len + 1 < nerr)
			len += (size_t)r;
	}
	err[len] = '\0';
	close(fd[0]);
	while (waitpid(pid, &st, 0) < 0)
		if (errno != EINTR) {
			ema_out_child(0);
			return -1;
		}
	ema_out_child(0);
	if (!WIFEXITED(st))
		return -1;
	return WEXITSTATUS(st);
}

/* 1 if the file at path begins like an SVG document and is closed. */
static int svg_complete(const char *path)
{
	FILE *f = fopen(path, "rb");
	char head[8], tail[4096];
	long n;
	size_t r;
	int ok = 0;

	if (!f)
		return 0;
	r = fread(head, 1, 5, f);
	head[r] = '\0';
	if (strncmp(head, "<?xml", 5) == 0 || strncmp(head, "<svg", 4) == 0) {
		fseek(f, 0, SEEK_END);
		n = ftell(f);
		fseek(f, n > (long)sizeof tail - 1 ?
		      n - (long)sizeof tail + 1 : 0, SEEK_SET);
		r = fread(tail, 1, sizeof tail - 1, f);
		tail[r] = '\0';
		ok = strstr(tail, "</svg>") != NULL;
	}
	fclose(f);
	return ok;
}

/* Collapse gnuplot's stderr into one line for the message. */
static void one_line(char *s)
{
	for (char *p = s; *p; p++)
		if (*p == '\n' || *p == '\r' || *p == '\t')
			*p = ' ';
}

/* dir + "/" + name + ext */
static int join_ext(char *buf, size_t n, const char *dir, const char *name,
		    const char *ext)
{
	char base[MAX_NAME + 16];

	snprintf(base, sizeof base, "%s%s", name, ext);
	return ema_path_join(buf, n, dir, base);
}

/* The figure's .svg could not be drawn: an error, or inside an output unit
 * a warning of the unit with the old .svg removed in its commit (ema_io.h:
 * figures are part of the unit, a failing gnuplot is a warning). */
static int not_drawn(const char *svg, const char *fmt, ...)
	__attribute__((format(printf, 2, 3)));
static int not_drawn(const char *svg, const char *fmt, ...)
{
	char msg[3 * ERRBUF + 8192];
	va_list ap;
	int rc;

	va_start(ap, fmt);
	vsnprintf(msg, sizeof msg, fmt, ap);
	va_end(ap);
	if (!ema_out_deferred(svg)) {
		remove(svg);
		return EMA_ERROR(EMA_EIO, "%s", msg);
	}
	if ((rc = ema_out_unit_drop(svg)))
		return rc;
	return ema_out_unit_warn("figure %s not drawn: %s", svg, msg);
}

int ema_plot_drawn(const char *dir, const char *name)
{
	char svg[4096];
	struct stat st;

	if (join_ext(svg, sizeof svg, dir, name, ".svg"))
		return 0;
	if (ema_out_deferred(svg))
		return ema_out_pending(svg) != NULL;
	return stat(svg, &st) == 0;
}

/* the name of the pending temporary of dir/file (ema_io.h), or file */
static const char *pending_base(const char *path, const char *file)
{
	const char *t = ema_out_pending(path), *sl;

	if (!t)
		return file;
	sl = strrchr(t, '/');
	return sl ? sl + 1 : t;
}

int ema_plot_draw(const char *program, const char *dir, const char *name)
{
	char dat[4096], gp[4096], svg[4096], tmp[4096], tmpname[MAX_NAME + 40];
	char expr[1200], script[MAX_NAME + 40], datname[MAX_NAME + 40], err[ERRBUF];
	char gpname[MAX_NAME + 40];
	const char *prog = program;
	int rc, st, fd;

	if (!prog) {
		const char *e = getenv("EMAREF_GNUPLOT");
		prog = e && *e ? e : "gnuplot";
	}
	if ((rc = check_name(name)))
		return rc;
	snprintf(tmpname, sizeof tmpname, "%s.svg.tmp.%ld", name, (long)getpid());
	if ((rc = join_ext(dat, sizeof dat, dir, name, ".dat")) ||
	    (rc = join_ext(gp, sizeof gp, dir, name, ".gp")) ||
	    (rc = join_ext(svg, sizeof svg, dir, name, ".svg")) ||
	    (rc = ema_path_join(tmp, sizeof tmp, dir, tmpname)))
		return rc;
	snprintf(gpname, sizeof gpname, "%s.gp", name);
	snprintf(datname, sizeof datname, "%s.dat", name);
	snprintf(expr, sizeof expr, "emaref_output='%s'; emaref_data='%s'", tmpname,
		 pending_base(dat, datname));
	snprintf(script, sizeof script, "%s", pending_base(gp, gpname));
	{
		ema_plot probe;
		memset(&probe, 0, sizeof probe);
		probe.program = (char *)prog;
		if (!ema_plot_have_gnuplot(&probe))
			return not_drawn(svg, "gnuplot is not installed ('%s' not found in "
					 "PATH): %s and %s were written but not %s; install "
					 "gnuplot (e.g. apt-get install gnuplot-nox) and run `cd "
					 "%s && gnuplot %s.gp`", prog, dat, gp, svg, dir, name);
	}
	/* the SVG's temporary created here, never through a planted link
	 * (gnuplot then opens the regular file it finds) */
	if ((fd = ema_out_create_excl(tmp)) < 0)
		return EMA_ERROR(EMA_EIO, "cannot write %s: %s", svg, strerror(errno));
	close(fd);
	ema_out_track(tmp);
	st = run_gnuplot(prog, dir, expr, script, err, sizeof err);
	one_line(err);
	if (st != 0 || !svg_complete(tmp)) {
		int e = errno;
		ema_out_untrack(tmp);
		remove(tmp);
		if (st == 127)
			return not_drawn(svg, "gnuplot is not installed (cannot run '%s'): %s "
					 "and %s were written but not %s", prog, dat, gp, svg);
		if (st == 126)
			return not_drawn(svg, "cannot enter %s to run gnuplot", dir);
		if (st < 0)
			return not_drawn(svg, "cannot run %s: %s", prog, strerror(e));
		return not_drawn(svg, "gnuplot failed on %s (exit status %d%s): %s", gp, st,
				 st == 0 ? ", output is not a complete SVG file" : "",
				 err[0] ? err : "(no message)");
	}
	if (!ema_out_deferred(svg))
		ema_out_untrack(tmp);
	return ema_out_unit_add(tmp, svg);	/* renamed now, or with the unit */
}

int ema_plot_write(const ema_plot *fig, const char *dir, const char *name)
{
	char dat[4096], gp[4096], svg[4096];
	int w, h, rc;
	size_t nseries = 0;

	if ((rc = check_name(name)))
		return rc;
	for (size_t i = 0; i < fig->np; i++)
		nseries += fig->p[i].ns + fig->p[i].ncat;
	if (nseries == 0)
		return EMA_ERROR(EMA_ECONFIG, "figure '%s' has no data (add a "
				 "series or bars)", name);
	w = fig->width ? fig->width : DEFAULT_W;
	h = fig->height ? fig->height :
		DEFAULT_H1 + DEFAULT_HPANEL * (int)(fig->np - 1);
	if ((rc = ema_mkdir_p(dir)))
		return rc;
	if ((rc = join_ext(dat, sizeof dat, dir, name, ".dat")) ||
	    (rc = join_ext(gp, sizeof gp, dir, name, ".gp")) ||
	    (rc = join_ext(svg, sizeof svg, dir, name, ".svg")))
		return rc;
	if ((rc = ema_plot_write_dat(fig, dat, name)) ||
	    (rc = ema_plot_write_gp(fig, gp, name, w, h))) {
		if (!ema_out_deferred(svg))
			remove(svg);
		return rc;
	}
	return ema_plot_draw(program_of(fig), dir, name);
}
