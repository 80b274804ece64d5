/* ema_io.h - output files that never look complete when they are not.
 *
 * Every output is written to "<path>.tmp.<pid>" and renamed onto <path> by
 * ema_out_commit() after a successful fflush/fsync, so an interrupted run
 * leaves no half-written result under the final name.  ema_out_abort()
 * removes the temporary.  Errors are EMA_EIO with the path in the message.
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

/* Create dir (mkdir -p) and check that a file can be created in it, so
 * that a read-only or missing --out is reported before any computation;
 * EMA_EIO naming the directory. */
int ema_out_dir_check(const char *dir);

/* mkdir -p; EMA_EIO on failure. */
int ema_mkdir_p(const char *dir);
/* dir + "/" + name into buf (EMA_EIO if it does not fit). */
int ema_path_join(char *buf, size_t n, const char *dir, const char *name);

#endif
