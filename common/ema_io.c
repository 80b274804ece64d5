/* ema_io.c - atomic output files (write to a temporary, then rename). */
#include "ema_io.h"
#include "ema_error.h"

#include <errno.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

int ema_out_open(ema_out *o, const char *path)
{
	memset(o, 0, sizeof *o);
	if (strlen(path) >= sizeof o->path)
		return EMA_ERROR(EMA_EIO, "output path too long: %s", path);
	strcpy(o->path, path);
	snprintf(o->tmp, sizeof o->tmp, "%s.tmp.%ld", path, (long)getpid());
	o->f = fopen(o->tmp, "w");
	if (!o->f)
		return EMA_ERROR(EMA_EIO, "cannot write %s: %s", o->tmp,
				 strerror(errno));
	return EMA_OK;
}

int ema_out_commit(ema_out *o)
{
	int bad;

	if (!o->f)
		return EMA_ERROR(EMA_EIO, "%s was not open", o->path);
	bad = ferror(o->f) || fflush(o->f) != 0 || fsync(fileno(o->f)) != 0;
	if (fclose(o->f) != 0)
		bad = 1;
	o->f = NULL;
	if (bad) {
		int e = errno;
		remove(o->tmp);
		return EMA_ERROR(EMA_EIO, "writing %s failed: %s", o->path,
				 strerror(e));
	}
	if (rename(o->tmp, o->path) != 0) {
		int e = errno;
		remove(o->tmp);
		return EMA_ERROR(EMA_EIO, "cannot rename %s to %s: %s", o->tmp,
				 o->path, strerror(e));
	}
	return EMA_OK;
}

void ema_out_abort(ema_out *o)
{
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
