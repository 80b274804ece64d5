/* cli_out.c - the output directory of a writing command (cli.h): its lock
 * (ema_outdir.h) held for the whole run and its output unit (ema_io.h)
 * committed once, at the end, or not at all. */
#include "cli.h"
#include "ema_error.h"
#include "ema_io.h"
#include "ema_outdir.h"

#include <stdio.h>

static ema_outlock lock = { .fd = -1 };
static const char *lock_cmd;

int cli_out_begin(const char *cmd, const char *dir)
{
	int rc;

	if ((rc = ema_outdir_lock(dir, cmd, &lock)))
		return cli_fail(cmd, rc);
	lock_cmd = cmd;
	if (lock.note[0])
		fprintf(stderr, "emaref %s: %s\n", cmd, lock.note);
	if ((rc = ema_out_unit_begin(dir, cmd))) {
		ema_outdir_unlock(&lock);
		return cli_fail(cmd, rc);
	}
	return 0;
}

int cli_out_commit(void)
{
	int rc = ema_out_unit_commit();

	for (size_t i = 0; i < ema_out_unit_nwarn(); i++)
		fprintf(stderr, "emaref %s: warning: %s\n", lock_cmd ? lock_cmd : "",
			ema_out_unit_warning(i));
	ema_out_unit_warnings_clear();
	return rc;
}

void cli_out_end(void)
{
	ema_out_unit_abort();	/* a unit the command did not commit */
	ema_out_unit_warnings_clear();
	ema_outdir_unlock(&lock);
	lock_cmd = NULL;
}
