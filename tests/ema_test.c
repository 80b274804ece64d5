/* ema_test.c - helpers of ema_test.h. */
#include "ema_test.h"
#include "ema_params.h"

#include <gsl/gsl_fit.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

TCase *ema_tcase(Suite *s, const char *name, int memcheck, double timeout)
{
	TCase *tc = tcase_create(name);

	if (memcheck)
		tcase_set_tags(tc, "memcheck");
	tcase_set_timeout(tc, timeout > 0 ? timeout : 60);
	suite_add_tcase(s, tc);
	return tc;
}

static const char *env_or(const char *name, const char *fallback)
{
	const char *v = getenv(name);
	return v && *v ? v : fallback;
}

const char *ema_test_bin(void) { return env_or("EMAREF_BIN", "build/emaref"); }
const char *ema_test_src(void) { return env_or("EMAREF_SRC", "."); }
int ema_test_valgrind(void) { return getenv("EMAREF_VALGRIND") != NULL; }

int ema_test_run(const char *cmd, char *out, size_t nout)
{
	FILE *p = popen(cmd, "r");
	size_t len = 0;
	int st;

	if (!p)
		return -1;
	if (out && nout) {
		size_t r;
		while (len + 1 < nout &&
		       (r = fread(out + len, 1, nout - 1 - len, p)) > 0)
			len += r;
		out[len] = '\0';
	}
	{	/* drain the rest */
		char sink[4096];
		while (fread(sink, 1, sizeof sink, p) > 0)
			;
	}
	st = pclose(p);
	if (st == -1 || !WIFEXITED(st))
		return -1;
	return WEXITSTATUS(st);
}

int ema_test_sub(const char *sub, const char *args, char *out, size_t nout)
{
	char cmd[8192];

	snprintf(cmd, sizeof cmd, "'%s' %s %s 2>&1", ema_test_bin(), sub, args);
	return ema_test_run(cmd, out, nout);
}

const char *ema_test_path(const char *dir, const char *name)
{
	static char p[8][4096];
	static int k;

	k = (k + 1) % 8;
	snprintf(p[k], sizeof p[k], "%s/%s", dir, name);
	return p[k];
}

char *ema_test_tmpdir(void)
{
	char *d = strdup("/tmp/emaref-test-XXXXXX");

	if (d && !mkdtemp(d)) {
		free(d);
		return NULL;
	}
	return d;
}

void ema_test_rmdir(char *dir)
{
	char cmd[512];

	if (!dir)
		return;
	snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
	if (system(cmd) != 0)
		fprintf(stderr, "could not remove %s\n", dir);
	free(dir);
}

char *ema_test_slurp(const char *path)
{
	FILE *f = fopen(path, "rb");
	char *buf;
	long n;

	if (!f)
		return NULL;
	fseek(f, 0, SEEK_END);
	n = ftell(f);
	fseek(f, 0, SEEK_SET);
	buf = malloc((size_t)n + 1);
	if (buf && fread(buf, 1, (size_t)n, f) != (size_t)n) {
		free(buf);
		buf = NULL;
	}
	if (buf)
		buf[n] = '\0';
	fclose(f);
	return buf;
}

double ema_test_order(const double *h, const double *e, int n)
{
	double x[64], y[64], c0, c1, cov00, cov01, cov11, sumsq;

	ck_assert_msg(n >= 2 && n <= 64, "ema_test_order: %d points", n);
	for (int i = 0; i < n; i++) {
		x[i] = log(h[i]);
		y[i] = log(e[i]);
	}
	gsl_fit_linear(x, 1, y, 1, (size_t)n, &c0, &c1, &cov00, &cov01, &cov11, &sumsq);
	return c1;
}

void ema_test_arc_end(ema_params *p, double theta_pr, int end, double inward)
{
	const double pi = 3.14159265358979323846;
	ema_derived d;
	double s, k, phi;
	char set[48];

	ema_params_default(p);
	ck_assert_int_eq(ema_params_set(p, "model.fault=spall", "test"), 0);
	ck_assert_int_eq(ema_params_derive(p, &d), 0);
	s = end ? d.loaded_arc - d.span_f / 2 - inward : d.span_f / 2 + inward;
	k = floor(s / (2 * pi));
	phi = (s - 2 * pi * k) - theta_pr;
	if (phi > pi)
		phi -= 2 * pi;
	snprintf(set, sizeof set, "spall.crossing=%d", (int)k);
	ck_assert_int_eq(ema_params_set(p, set, "test"), 0);
	ck_assert_int_eq(ema_params_set_number(p, "geometry.return_tube_angle", theta_pr,
					       "test"), 0);
	ck_assert_int_eq(ema_params_set_number(p, "spall.angle", phi, "test"), 0);
}
