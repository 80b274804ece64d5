/* ema_outdir.h - one writer per output directory.
 *
 * Every command that writes into an output directory holds its lock for
 * the whole run: flock(LOCK_EX|LOCK_NB) on DIR/.emaref.lock, a regular
 * file opened with O_NOFOLLOW, whose content names the holder ("pid host
 * command").  A second writer is refused (EMA_ECONFIG: exit 2) with the
 * holder's pid, host and command.  The kernel releases the flock of a
 * process that dies, so a lock file that still names a holder but is not
 * locked is the stale lock of a dead run: taken over (with a note), but
 * only when it names this host; one that names another host is refused
 * with the way out (remove the file), because on a file system shared by
 * several hosts a lock may not be seen from every host.  The file is
 * emptied, not removed, at the end (removing a locked file lets two
 * writers lock two different files).
 *
 * Once the lock is held, the leftovers of an interrupted run in DIR and
 * its subdirectories one level down (figures/) are removed: temporaries
 * "*.tmp.<pid>" and backups "*.old.<pid>" of ema_io.h and the probes
 * ".emaref-write-check.<pid>".  Under mpirun only rank 0 locks. */
#ifndef EMA_OUTDIR_H
#define EMA_OUTDIR_H

#include <stddef.h>

typedef struct ema_outdir_lock {
	int fd;			/* -1 when not held */
	char path[4200];	/* DIR/.emaref.lock */
	char note[9000];	/* what the lock did besides locking ("took over
				   the stale lock of ...", "removed N
				   temporaries ..."), "" if nothing: for the
				   front end to print */
} ema_outlock;

/* Create dir (mkdir -p) and lock it for command ("sweep").  EMA_OK with
 * lk held; EMA_ECONFIG when another run holds it (message: its pid, host,
 * command and the directory) or when a stale lock names another host;
 * EMA_EIO when the lock file cannot be created or is not a regular file
 * (a planted link). */
int ema_outdir_lock(const char *dir, const char *command, ema_outlock *lk);
/* Release (safe on a lock never taken or already released). */
void ema_outdir_unlock(ema_outlock *lk);

/* Remove the leftovers of an interrupted run in dir and its immediate
 * subdirectories (see the top); the number removed.  Call with the lock
 * held. */
size_t ema_outdir_clean(const char *dir);

#endif
