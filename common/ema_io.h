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

/* mkdir -p; EMA_EIO on failure. */
int ema_mkdir_p(const char *dir);
/* dir + "/" + name into buf (EMA_EIO if it does not fit). */
int ema_path_join(char *buf, size_t n, const char *dir, const char *name);

#endif
