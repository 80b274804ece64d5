/* ema_file.h - reading a whole input file into memory, bounded.
 *
 * Every reader of emaref's inputs (records, CSV tables, JSON files) takes
 * its file through here, so that none reads without limit (/dev/zero, a
 * runaway log), none mistakes a directory for an empty file, and a NUL
 * byte (which would silently end a C string early) is an error naming
 * its line. */
#ifndef EMA_FILE_H
#define EMA_FILE_H

#include <stddef.h>

/* The default bound of the readers that take no option for it. */
#define EMA_FILE_MAX_BYTES ((size_t)1 << 30)	/* 1 GiB */

/* The whole of path, NUL-terminated, into a malloc'd *buf of *len bytes.
 * At most max bytes; a larger file is EMA_EINPUT with hint (e.g. "raise
 * it with --max-input-mb") in the message, or none when hint is NULL.
 * what names the format in the NUL-byte message ("CSV", "JSON").  A NUL
 * byte stops the read at once (so /dev/zero fails on the first block).
 * EMA_EIO when path cannot be opened or read (a directory among them),
 * EMA_ENOMEM. */
int ema_file_read(const char *path, size_t max, const char *what, const char *hint,
		  char **buf, size_t *len);

/* The error of a NUL byte at offset off of b (len >= off), named with its
 * line: "name:LINE: a NUL byte (byte OFF of the file): not a text WHAT
 * file".  Returns EMA_EINPUT. */
int ema_file_nul_error(const char *name, const char *b, size_t off, const char *what);

/* 1-based line number of byte offset off in b. */
size_t ema_file_line_of(const char *b, size_t off);

#endif
