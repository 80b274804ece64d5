/* ema_runinfo.h - where a report came from: the command line, the git
 * revision of the source, the date and the machine, recorded inside every
 * report of record (issue 11).
 *
 * The revision is $EMAREF_REVISION when set (`make reports` sets it to
 * `git rev-parse HEAD`, with "-dirty" when the source outside reports/
 * differs from it), else "unknown (EMAREF_REVISION not set)": the library
 * runs no git.  The command is the caller's, else this process's
 * /proc/self/cmdline.  The date is UTC, ISO 8601; the machine is the host
 * name, the kernel (uname) and the CPU model with the number of online
 * processors.
 */
#ifndef EMA_RUNINFO_H
#define EMA_RUNINFO_H

#include "ema_doc.h"

#include <jansson.h>

typedef struct ema_runinfo {
	char command[2048];
	char revision[128];
	char date[32];
	char machine[512];
} ema_runinfo;

/* Fill p; command may be NULL.  Never fails: what cannot be found is
 * written as "unknown". */
void ema_runinfo_get(ema_runinfo *p, const char *command);
/* Set "command", "revision", "date" and "machine" on obj. */
void ema_runinfo_json(const ema_runinfo *p, json_t *obj);
/* One paragraph stating the four. */
void ema_runinfo_doc(const ema_runinfo *p, ema_doc *d);

#endif
