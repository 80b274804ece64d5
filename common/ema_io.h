/* ema_io.h - output files that never look complete when they are not.
 *
 * Every output is written to "<path>.tmp.<pid>" and renamed onto <path> by
 * ema_out_commit() after a successful fflush/fsync, so an interrupted run
 * leaves no half-written result under the final name.  ema_out_abort()
 * removes the temporary.  Errors are EMA_EIO with the path in the message.
 * A temporary is created with O_CREAT|O_EXCL|O_NOFOLLOW: a link planted
 * under its name is removed (never followed) and the creation retried; a
 * final name that is a link is replaced by the rename, never written
 * through.
 *
 * Output unit of a command (ema_out_unit_begin ... _commit): while a unit
 * is active, ema_out_commit() and ema_out_group_commit() only flush, sync
 * and close their temporaries; ema_out_unit_commit() renames every one of
 * them onto its final name at the end of the command, as one unit (the
 * old files kept under backup names until all renames succeeded, put back
 * if one fails, SIGINT/SIGTERM/SIGHUP blocked meanwhile), and removes in
 * the same commit the files that the previous run of the same command
 * committed in that directory and this one did not (the list is the
 * hidden manifest DIR/.emaref-<command>.files).  ema_out_unit_abort(),
 * a failure or a signal removes every temporary: the directory then holds
 * exactly the previous run's files.  Figures are part of the unit: their
 * .dat and .gp always, their .svg when gnuplot drew it; a gnuplot that is
 * missing or fails is a warning of the unit (ema_out_unit_warn), the old
 * .svg of that figure removed, never left beside the new data.
 * One unit per process, used from one thread.
 */
#ifndef EMA_IO_H
#define EMA_IO_H

#include <stdio.h>

typedef struct ema_out {
	FILE *f;
	char path[4096];
	char tmp[4160];
} ema_out;

/* Open a temporary beside path; o->f is the stream to write. */
int ema_out_open(ema_out *o, const char *path);
/* Flush, close and rename onto the final path. */
int ema_out_commit(ema_out *o);
/* Close and remove the temporary (safe after a failed open or commit). */
void ema_out_abort(ema_out *o);
/* Write a whole string to path atomically. */
int ema_out_write_string(const char *path, const char *text);
/* The same, renamed at once even inside an output unit (a journal). */
int ema_out_write_string_now(const char *path, const char *text);
/* path opened for appending, never through a link (O_NOFOLLOW); NULL
 * with errno set. */
FILE *ema_out_append(const char *path);

/* Several outputs committed as one unit (a run's samples.csv and
 * run.json): each is written to its temporary; ema_out_group_commit()
 * flushes and syncs all of them, and only when every one was written
 * renames them onto their final names, the old files kept under backup
 * names (hard links) until all renames succeeded and put back if one
 * fails, with SIGINT, SIGTERM and SIGHUP blocked meanwhile.  So the
 * directory holds either all the new files or all the old ones.  On any
 * error every temporary is removed (EMA_EIO naming the file). */
#define EMA_OUT_GROUP_MAX 8
typedef struct ema_out_group {
	ema_out o[EMA_OUT_GROUP_MAX];
	int n;
} ema_out_group;
void ema_out_group_init(ema_out_group *g);
/* Open the temporary of path; *f is the stream to write. */
int ema_out_group_open(ema_out_group *g, const char *path, FILE **f);
int ema_out_group_commit(ema_out_group *g);
/* Close and remove every temporary (safe after a failed commit). */
void ema_out_group_abort(ema_out_group *g);

/* Remove the temporaries of every output still open when the process
 * gets SIGINT, SIGTERM or SIGHUP, then die of that signal as before, so
 * an interrupted run leaves neither a complete-looking file nor litter.
 * Called once by the program (not by library code); outputs must be
 * opened from one thread. */
void ema_out_cleanup_on_signal(void);

/* Start the unit of command ("simulate") writing into dir; any unit still
 * open is aborted first.  EMA_EIO when dir is too long. */
int ema_out_unit_begin(const char *dir, const char *command);
/* Commit the unit (see the top) and end it; on failure every temporary is
 * removed and the old files are in place (EMA_EIO naming the file). */
int ema_out_unit_commit(void);
/* Remove every temporary of the unit and end it (no unit: nothing). */
void ema_out_unit_abort(void);
int ema_out_unit_active(void);
/* 1 when the commit of path waits for the unit: a unit is active and path
 * lies in its directory but not in a hidden subdirectory of it (scratch
 * files a command reads back, verify's .work/, are renamed at once). */
int ema_out_deferred(const char *path);
/* Add the finished temporary tmp as the new content of path (without a
 * unit: rename it now).  EMA_EIO / EMA_ENOMEM. */
int ema_out_unit_add(const char *tmp, const char *path);
/* Remove path in the commit (without a unit: now). */
int ema_out_unit_drop(const char *path);
/* The temporary that holds the pending new content of path, or NULL. */
const char *ema_out_pending(const char *path);
/* A warning of the run (a figure not drawn), kept for the front end to
 * print; the list survives the unit's end until _warnings_clear(). */
int ema_out_unit_warn(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
size_t ema_out_unit_nwarn(void);
const char *ema_out_unit_warning(size_t i);
void ema_out_unit_warnings_clear(void);

/* Create tmp for writing with O_CREAT|O_EXCL|O_NOFOLLOW (an existing name,
 * a planted link among them, is unlinked and the creation retried once);
 * the descriptor, or -1 with errno set. */
int ema_out_create_excl(const char *tmp);
/* Register / unregister a temporary created outside ema_out_open (the
 * SVG a gnuplot child writes) for removal on a fatal signal. */
void ema_out_track(const char *tmp);
void ema_out_untrack(const char *tmp);
/* The pid of a child process (gnuplot) that a fatal signal kills and
 * reaps before the process dies, or 0 for none. */
void ema_out_child(long pid);

/* Create dir (mkdir -p) and check that a file can be created in it, so
 * that a read-only or missing --out is reported before any computation;
 * EMA_EIO naming the directory. */
int ema_out_dir_check(const char *dir);

/* mkdir -p; EMA_EIO on failure. */
int ema_mkdir_p(const char *dir);
/* dir + "/" + name into buf (EMA_EIO if it does not fit). */
int ema_path_join(char *buf, size_t n, const char *dir, const char *name);

#endif
