/* test_outputs.c - outputs nobody can corrupt (issue 21): one writer per
 * output directory, no planted link followed, every command's outputs
 * committed as one unit (common/ema_io.h, common/ema_outdir.h), the
 * sweep journal's resume traps (layer 7: one named regression test per
 * defect).
 *
 * The lock and the link cases use two real processes: this test holds
 * the lock (or plants the link) and runs build/emaref.  The unit cases
 * inject a failure: a final name that cannot be replaced (a directory
 * where a file goes), or a fake gnuplot ($EMAREF_GNUPLOT) that fails or
 * waits to be killed; each then compares every file with the previous
 * run's, so a mixture of old and new files fails.
 */
#define _DEFAULT_SOURCE		/* symlink, gethostname, kill */
#include "ema_test.h"
#include "ema_error.h"
#include "ema_io.h"
#include "ema_outdir.h"
#include "ema_params.h"
#include "ema_plot.h"
#include "ema_run.h"
#include "ema_sweep.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

static int run_sh(const char *cmd, char *out, size_t n)
{
	return ema_test_run(cmd, out, n);
}

static void write_file(const char *path, const char *text)
{
	FILE *f = fopen(path, "w");

	ck_assert_msg(f != NULL, "cannot write %s", path);
	fputs(text, f);
	fclose(f);
}

static int is_regular(const char *path)
{
	struct stat st;

	return lstat(path, &st) == 0 && S_ISREG(st.st_mode);
}

/* the number of names containing ".tmp." or ".old." in dir and dir/figures */
static int leftovers(const char *dir)
{
	const char *sub[2] = { "", "/figures" };
	int n = 0;

	for (int k = 0; k < 2; k++) {
		char d[4096];
		DIR *dp;
		struct dirent *e;
		snprintf(d, sizeof d, "%s%s", dir, sub[k]);
		if (!(dp = opendir(d)))
			continue;
		while ((e = readdir(dp)))
			n += strstr(e->d_name, ".tmp.") != NULL || strstr(e->d_name, ".old.") != NULL;
		closedir(dp);
	}
	return n;
}

/* ---- 1. the lock ---------------------------------------------------- */

START_TEST(lock_refuses_second_writer)
{
	char *dir = ema_test_tmpdir(), cmd[8192], out[8192], host[256], want[512];
	char d[4096];

	snprintf(d, sizeof d, "%s/out", dir);	/* ema_test_path's buffers rotate */
	ema_outlock lk;

	gethostname(host, sizeof host);
	host[sizeof host - 1] = '\0';
	ck_assert_msg(ema_outdir_lock(d, "test", &lk) == 0, "%s", ema_error_message());
	/* every writing command, as a second process, is refused with exit 2 */
	snprintf(cmd, sizeof cmd, "%s simulate --quiet --t-end 0.01 --out %s 2>&1",
		 ema_test_bin(), d);
	ck_assert_int_eq(run_sh(cmd, out, sizeof out), 2);
	snprintf(want, sizeof want, "pid %ld on host %s", (long)getpid(), host);
	ck_assert_msg(strstr(out, want) && strstr(out, "in use by another emaref run"),
		      "'%s' not in: %s", want, out);
	ck_assert_msg(!is_regular(ema_test_path(d, "run.json")), "the refused run wrote");
	snprintf(cmd, sizeof cmd, "%s sweep --quiet --grid operation.speed_rpm=120,240 --out %s "
		 "2>&1", ema_test_bin(), d);
	ck_assert_int_eq(run_sh(cmd, out, sizeof out), 2);
	ck_assert_msg(strstr(out, want) != NULL, "sweep: %s", out);
	ck_assert_msg(!is_regular(ema_test_path(d, "sweep.journal")), "the refused sweep "
		      "started a journal");
	/* a lock of this process is exclusive against itself as well */
	{
		ema_outlock lk2;
		ck_assert_int_eq(ema_outdir_lock(d, "test", &lk2), EMA_ECONFIG);
	}
	ema_outdir_unlock(&lk);
	snprintf(cmd, sizeof cmd, "%s simulate --quiet --t-end 0.01 --out %s 2>&1",
		 ema_test_bin(), d);
	ck_assert_msg(run_sh(cmd, out, sizeof out) == 0, "after unlock: %s", out);
	ck_assert_msg(strstr(out, "stale") == NULL, "a clean unlock looked stale: %s", out);
	ema_test_rmdir(dir);
}
END_TEST

START_TEST(lock_stale_same_host_only)
{
	char *dir = ema_test_tmpdir(), cmd[8192], out[8192], host[256], text[8192];
	char d[4096];

	snprintf(d, sizeof d, "%s/out", dir);	/* ema_test_path's buffers rotate */
	pid_t dead = fork();

	ck_assert_int_ge(dead, 0);
	if (dead == 0)
		_exit(0);
	waitpid(dead, NULL, 0);	/* a pid that is no longer running */
	gethostname(host, sizeof host);
	host[sizeof host - 1] = '\0';
	mkdir(d, 0777);
	snprintf(text, sizeof text, "%ld %s sweep\n", (long)dead, host);
	write_file(ema_test_path(d, ".emaref.lock"), text);
	/* and the temporaries that a SIGKILLed run left */
	write_file(ema_test_path(d, "run.json.tmp.99999999"), "half");
	mkdir(ema_test_path(d, "figures"), 0777);
	write_file(ema_test_path(d, "figures/fc.svg.tmp.99999998"), "<svg");
	snprintf(cmd, sizeof cmd, "%s simulate --quiet --t-end 0.01 --out %s 2>&1",
		 ema_test_bin(), d);
	ck_assert_msg(run_sh(cmd, out, sizeof out) == 0, "%s", out);
	snprintf(text, sizeof text, "took over the stale lock of %s/.emaref.lock (emaref sweep, "
		 "pid %ld on this host, no longer running)", d, (long)dead);
	ck_assert_msg(strstr(out, text) != NULL, "'%s' not in: %s", text, out);
	ck_assert_msg(strstr(out, "removed 2 temporary file(s) of an interrupted run"), "%s", out);
	ck_assert_int_eq(leftovers(d), 0);
	/* a lock that names another host is not taken over */
	write_file(ema_test_path(d, ".emaref.lock"), "4242 other-host.example simulate\n");
	ck_assert_int_eq(run_sh(cmd, out, sizeof out), 2);
	ck_assert_msg(strstr(out, "locked by pid 4242 on host other-host.example") &&
		      strstr(out, "remove ") && strstr(out, ".emaref.lock"), "%s", out);
	ema_test_rmdir(dir);
}
END_TEST

/* ---- 2. links ------------------------------------------------------- */

START_TEST(planted_links_not_followed)
{
	char *dir = ema_test_tmpdir(), cmd[16384], out[8192], *v;
	char d[4096];

	snprintf(d, sizeof d, "%s/out", dir);	/* ema_test_path's buffers rotate */
	char victim[4200], victim2[4200];

	snprintf(victim, sizeof victim, "%s/victim", dir);
	snprintf(victim2, sizeof victim2, "%s/victim2", dir);
	mkdir(d, 0777);
	write_file(victim, "precious\n");
	write_file(victim2, "precious too\n");
	/* the final name a link: replaced, never written through */
	ck_assert_int_eq(symlink(victim2, ema_test_path(d, "run.json")), 0);
	/* the temporary's name planted by a second process before exec: the
	 * shell's pid is emaref's */
	snprintf(cmd, sizeof cmd, "sh -c 'ln -s %s %s/samples.csv.tmp.$$ && exec %s simulate "
		 "--quiet --t-end 0.01 --out %s' 2>&1", victim, d, ema_test_bin(), d);
	ck_assert_msg(run_sh(cmd, out, sizeof out) == 0, "%s", out);
	v = ema_test_slurp(victim);
	ck_assert_str_eq(v, "precious\n");
	free(v);
	v = ema_test_slurp(victim2);
	ck_assert_str_eq(v, "precious too\n");
	free(v);
	ck_assert_msg(is_regular(ema_test_path(d, "samples.csv")), "samples.csv not a file");
	ck_assert_msg(is_regular(ema_test_path(d, "run.json")), "run.json still a link");
	ck_assert_int_eq(leftovers(d), 0);
	ema_test_rmdir(dir);
}
END_TEST

START_TEST(planted_link_single_output)
{
	char *dir = ema_test_tmpdir(), tmp[4300], *v, victim[4200], path[4200];
	ema_out o;

	snprintf(victim, sizeof victim, "%s/victim", dir);
	snprintf(path, sizeof path, "%s/spectrum.json", dir);
	write_file(victim, "precious\n");
	snprintf(tmp, sizeof tmp, "%s.tmp.%ld", path, (long)getpid());
	ck_assert_int_eq(symlink(victim, tmp), 0);
	ck_assert_int_eq(ema_out_open(&o, path), 0);
	fputs("{}\n", o.f);
	ck_assert_int_eq(ema_out_commit(&o), 0);
	v = ema_test_slurp(victim);
	ck_assert_str_eq(v, "precious\n");
	free(v);
	ck_assert(is_regular(path));
	/* the SVG temporary that gnuplot writes */
	{
		ema_plot *p = NULL;
		double x[2] = { 0, 1 }, y[2] = { 1, 2 };
		char svgtmp[4200];
		snprintf(svgtmp, sizeof svgtmp, "%s/fig.svg.tmp.%ld", dir, (long)getpid());
		ck_assert_int_eq(symlink(victim, svgtmp), 0);
		ck_assert_int_eq(ema_plot_create(&p, "t", "x", "y", 0, 0), 0);
		ck_assert_int_eq(ema_plot_add_series(p, 0, "s", x, y, 2, EMA_PLOT_LINES), 0);
		if (ema_plot_have_gnuplot(p))
			ck_assert_msg(ema_plot_write(p, dir, "fig") == 0, "%s", ema_error_message());
		ema_plot_free(p);
		v = ema_test_slurp(victim);
		ck_assert_str_eq(v, "precious\n");
		free(v);
	}
	ema_test_rmdir(dir);
}
END_TEST

/* ---- 3. one unit ---------------------------------------------------- */

/* sweep.csv, sweep.json and summary.md of dir, concatenated */
static char *sweep_state(const char *dir)
{
	static const char *f[] = { "sweep.csv", "sweep.json", "summary.md",
				   "figures/fc.dat", "figures/fc.svg" };
	size_t cap = 1, len = 0;
	char *all = calloc(1, 1);

	for (size_t i = 0; i < sizeof f / sizeof f[0]; i++) {
		char *t = ema_test_slurp(ema_test_path(dir, f[i]));
		size_t n = t ? strlen(t) : 7;
		char *na = realloc(all, cap + n + 64);
		ck_assert_ptr_nonnull(na);
		all = na;
		cap += n + 64;
		len += (size_t)snprintf(all + len, cap - len, "== %s\n%s", f[i], t ? t : "(none)");
		free(t);
	}
	return all;
}

START_TEST(unit_failure_keeps_old_files)
{
	char *dir = ema_test_tmpdir(), cmd[8192], out[8192], *before, *after;
	char d[4096];

	snprintf(d, sizeof d, "%s/out", dir);	/* ema_test_path's buffers rotate */
	int st;

	snprintf(cmd, sizeof cmd, "%s sweep --quiet --grid operation.speed_rpm=120,240 --out %s "
		 "2>&1", ema_test_bin(), d);
	ck_assert_msg(run_sh(cmd, out, sizeof out) == 0, "%s", out);
	before = sweep_state(d);
	ck_assert_msg(strstr(before, "(none)") == NULL, "first sweep incomplete: %s", before);
	/* injected failure: summary.md cannot be replaced (a directory); the
	 * other rpm values would change every file */
	ck_assert_int_eq(unlink(ema_test_path(d, "summary.md")), 0);
	ck_assert_int_eq(mkdir(ema_test_path(d, "summary.md"), 0777), 0);
	free(before);
	before = sweep_state(d);
	snprintf(cmd, sizeof cmd, "%s sweep --quiet --force --grid operation.speed_rpm=150,200 "
		 "--out %s 2>&1", ema_test_bin(), d);
	st = run_sh(cmd, out, sizeof out);
	ck_assert_msg(st == 1, "exit %d (want 1: could not complete): %s", st, out);
	ck_assert_msg(strstr(out, "summary.md") && strstr(out, "no file of the run was replaced"),
		      "%s", out);
	after = sweep_state(d);
	ck_assert_msg(strcmp(before, after) == 0, "old and new files mixed:\n%s\n---\n%s",
		      before, after);
	ck_assert_int_eq(leftovers(d), 0);
	free(before);
	free(after);
	ema_test_rmdir(dir);
}
END_TEST

START_TEST(unit_stale_files_removed)
{
	char *dir = ema_test_tmpdir(), cmd[8192], out[8192];
	char d[4096];

	snprintf(d, sizeof d, "%s/out", dir);	/* ema_test_path's buffers rotate */

	snprintf(cmd, sizeof cmd, "%s sweep --quiet --grid operation.speed_rpm=120,240 "
		 "--grid spall.width=0.0005,0.0015 --out %s 2>&1", ema_test_bin(), d);
	ck_assert_msg(run_sh(cmd, out, sizeof out) == 0, "%s", out);
	ck_assert(is_regular(ema_test_path(d, "figures/fc_map_x_s.dat")));
	snprintf(cmd, sizeof cmd, "%s sweep --quiet --force --grid operation.speed_rpm=120,240 "
		 "--out %s 2>&1", ema_test_bin(), d);
	ck_assert_msg(run_sh(cmd, out, sizeof out) == 0, "%s", out);
	/* the 1-key sweep's figures, none of the 2-key sweep's maps */
	ck_assert(is_regular(ema_test_path(d, "figures/fc.dat")));
	ck_assert_msg(!is_regular(ema_test_path(d, "figures/fc_map_x_s.dat")) &&
		      !is_regular(ema_test_path(d, "figures/fc_map_x_s.gp")),
		      "a stale heat map of the earlier sweep was kept");
	ema_test_rmdir(dir);
}
END_TEST

/* a fake gnuplot: "fail" exits 1; "wait" writes its pid and sleeps */
static const char *fake_gnuplot(const char *dir, const char *kind)
{
	static char path[4200];
	char text[1024];

	snprintf(path, sizeof path, "%s/%s", dir, kind);
	if (!strcmp(kind, "fail"))
		snprintf(text, sizeof text, "#!/bin/sh\necho 'fake gnuplot: no' >&2\nexit 1\n");
	else
		snprintf(text, sizeof text, "#!/bin/sh\necho $$ > %s/gnuplot.pid\nexec sleep 60\n",
			 dir);
	write_file(path, text);
	chmod(path, 0755);
	return path;
}

START_TEST(gnuplot_failure_is_a_warning)
{
	char *dir = ema_test_tmpdir(), cmd[8192], out[8192];
	char d[4096];

	snprintf(d, sizeof d, "%s/out", dir);	/* ema_test_path's buffers rotate */
	const char *gp = fake_gnuplot(dir, "fail");

	snprintf(cmd, sizeof cmd, "%s sweep --quiet --grid operation.speed_rpm=120,240 --out %s "
		 "2>&1", ema_test_bin(), d);
	ck_assert_msg(run_sh(cmd, out, sizeof out) == 0, "%s", out);
	ck_assert(is_regular(ema_test_path(d, "figures/fc.svg")));
	/* gnuplot fails: the data and scripts are the new ones, the old svg
	 * is gone (not left beside new data), exit 0 with a warning */
	snprintf(cmd, sizeof cmd, "EMAREF_GNUPLOT=%s %s sweep --quiet --force "
		 "--grid operation.speed_rpm=150,200 --out %s 2>&1", gp, ema_test_bin(), d);
	ck_assert_msg(run_sh(cmd, out, sizeof out) == 0, "%s", out);
	ck_assert_msg(strstr(out, "warning: figure ") && strstr(out, "fc.svg not drawn") &&
		      strstr(out, "fake gnuplot: no"), "%s", out);
	ck_assert_msg(!is_regular(ema_test_path(d, "figures/fc.svg")), "an old svg beside new data");
	{
		char *csv = ema_test_slurp(ema_test_path(d, "sweep.csv"));
		char *dat = ema_test_slurp(ema_test_path(d, "figures/fc.dat"));
		ck_assert_ptr_nonnull(csv);
		ck_assert_ptr_nonnull(dat);
		ck_assert_msg(strstr(csv, "150") && strstr(dat, "150"), "not the new run");
		free(csv);
		free(dat);
	}
	ck_assert_int_eq(leftovers(d), 0);
	ema_test_rmdir(dir);
}
END_TEST

START_TEST(sigterm_during_figures)
{
	char *dir = ema_test_tmpdir(), cmd[8192], out[8192], *before, *after, *pidtext;
	char d[4096];

	snprintf(d, sizeof d, "%s/out", dir);	/* ema_test_path's buffers rotate */
	const char *gp = fake_gnuplot(dir, "wait");
	pid_t pid;
	long gpid = 0;
	int st;

	snprintf(cmd, sizeof cmd, "%s sweep --quiet --grid operation.speed_rpm=120,240 --out %s "
		 "2>&1", ema_test_bin(), d);
	ck_assert_msg(run_sh(cmd, out, sizeof out) == 0, "%s", out);
	before = sweep_state(d);
	pid = fork();
	ck_assert_int_ge(pid, 0);
	if (pid == 0) {
		int null = open("/dev/null", 1);
		dup2(null, 1);
		dup2(null, 2);
		setenv("EMAREF_GNUPLOT", gp, 1);
		execl(ema_test_bin(), "emaref", "sweep", "--quiet", "--force", "--grid",
		      "operation.speed_rpm=150,200", "--out", d, (char *)NULL);
		_exit(127);
	}
	/* the figure phase has begun when the fake gnuplot wrote its pid */
	for (int i = 0; i < 6000 && !(pidtext = ema_test_slurp(ema_test_path(dir,
										"gnuplot.pid"))); i++)
		usleep(10000);
	ck_assert_msg(pidtext != NULL, "the fake gnuplot never started");
	gpid = strtol(pidtext, NULL, 10);
	free(pidtext);
	ck_assert_int_gt(gpid, 0);
	kill(pid, SIGTERM);
	waitpid(pid, &st, 0);
	ck_assert_msg(WIFSIGNALED(st) && WTERMSIG(st) == SIGTERM, "status %d", st);
	ck_assert_msg(kill((pid_t)gpid, 0) != 0, "gnuplot %ld outlived emaref", gpid);
	ck_assert_int_eq(leftovers(d), 0);
	after = sweep_state(d);
	ck_assert_msg(strcmp(before, after) == 0, "a killed run changed the outputs");
	free(before);
	free(after);
	ema_test_rmdir(dir);
}
END_TEST

/* ---- resume traps (issue 21 item 7) ----------------------------------- */

START_TEST(journal_not_discarded)
{
	char *dir = ema_test_tmpdir(), cmd[8192], out[8192];
	char d[4096];

	snprintf(d, sizeof d, "%s/out", dir);	/* ema_test_path's buffers rotate */

	snprintf(cmd, sizeof cmd, "EMAREF_SWEEP_KILL_AFTER=1 %s sweep --quiet "
		 "--grid operation.speed_rpm=120,180,240 --out %s 2>&1", ema_test_bin(), d);
	run_sh(cmd, out, sizeof out);	/* killed after one point */
	snprintf(cmd, sizeof cmd, "%s sweep --quiet --grid operation.speed_rpm=120,180,240 "
		 "--out %s 2>&1", ema_test_bin(), d);
	ck_assert_int_eq(run_sh(cmd, out, sizeof out), 2);
	ck_assert_msg(strstr(out, "sweep.journal holds 1 finished point(s) of an earlier sweep: "
			     "--resume continues it, --force discards it"), "%s", out);
	/* resumed with paper.ini: the defaults, the same sweep */
	snprintf(cmd, sizeof cmd, "%s sweep --resume --config %s/reference/paper.ini "
		 "--grid operation.speed_rpm=120,180,240 --out %s 2>&1", ema_test_bin(),
		 ema_test_src(), d);
	ck_assert_msg(run_sh(cmd, out, sizeof out) == 0, "%s", out);
	ck_assert_msg(strstr(out, "resuming: 1 of 3 points are in the journal"), "%s", out);
	snprintf(cmd, sizeof cmd, "%s sweep --quiet --force --grid operation.speed_rpm=120,180,240 "
		 "--out %s 2>&1", ema_test_bin(), d);
	ck_assert_msg(run_sh(cmd, out, sizeof out) == 0, "%s", out);
	ema_test_rmdir(dir);
}
END_TEST

START_TEST(signature_of_settings)
{
	char path[4096], a[17], b[17];
	ema_params p, q;
	ema_sweep_design d;
	ema_sweep_settings s = { .cases = 3 };

	memset(&d, 0, sizeof d);
	ck_assert_int_eq(ema_sweep_design_add_grid(&d, "operation.speed_rpm=120,240"), 0);
	ema_params_default(&p);
	ema_params_default(&q);
	snprintf(path, sizeof path, "%s/reference/paper.ini", ema_test_src());
	ck_assert_msg(ema_params_load(&q, path) == 0, "%s", ema_error_message());
	ema_sweep_method_default(&p);
	ema_sweep_method_default(&q);
	ck_assert_str_eq(p.method, EMA_SWEEP_METHOD);
	ck_assert_str_eq(q.method, EMA_SWEEP_METHOD);
	ema_sweep_signature(&d, &p, &s, a);
	ema_sweep_signature(&d, &q, &s, b);
	ck_assert_str_eq(a, b);
	/* a method chosen on purpose is kept and changes the signature */
	ck_assert_int_eq(ema_params_set(&q, "solver.method=rk45", "--set"), 0);
	ema_sweep_method_default(&q);
	ck_assert_str_eq(q.method, "rk45");
	ema_sweep_signature(&d, &q, &s, b);
	ck_assert_str_ne(a, b);
	/* another emaref version: another sweep */
	ema_sweep_signature(&d, &p, &s, b);
	s.version = "0.0.0-other";
	ema_sweep_signature(&d, &p, &s, a);
	ck_assert_str_ne(a, b);
	ema_sweep_design_free(&d);
}
END_TEST

START_TEST(paper_ini_lists_methods)
{
	char path[4096], *t, *line;

	snprintf(path, sizeof path, "%s/reference/paper.ini", ema_test_src());
	t = ema_test_slurp(path);
	ck_assert_ptr_nonnull(t);
	line = strstr(t, "\nmethod = ");
	ck_assert_ptr_nonnull(line);
	*strchr(line + 1, '\n') = '\0';
	for (const char *m = "rk45\0rk45-fixed\0radau5\0dop853\0mpfr\0"; *m; m += strlen(m) + 1)
		ck_assert_msg(strstr(line, m) != NULL, "paper.ini's method line lacks %s", m);
	free(t);
}
END_TEST

/* ---- refusals and words (issue 21 items 5 and 6) --------------------- */

static void expect(const char *cmd_args, int want_rc, const char *want, const char *not)
{
	char cmd[20000], out[16384];
	int rc;

	snprintf(cmd, sizeof cmd, "%s %s 2>&1", ema_test_bin(), cmd_args);
	rc = run_sh(cmd, out, sizeof out);
	ck_assert_msg(rc == want_rc, "%s: exit %d, want %d: %s", cmd_args, rc, want_rc, out);
	ck_assert_msg(!want || strstr(out, want), "%s: '%s' not in: %s", cmd_args, want, out);
	ck_assert_msg(!not || !strstr(out, not), "%s: '%s' in: %s", cmd_args, not, out);
}

START_TEST(refusals_and_words)
{
	char *dir = ema_test_tmpdir(), args[16384], *j;
	char d[4096], csv[4200];

	snprintf(d, sizeof d, "%s/out", dir);
	/* sweep keys that do not change a point */
	snprintf(args, sizeof args, "sweep --grid simulation.t_end=1,2 --out %s", d);
	expect(args, 2, "simulation.t_end does not change a sweep point", NULL);
	snprintf(args, sizeof args, "sweep --cases normal --grid spall.width=0.001,0.0012 "
		 "--out %s", d);
	expect(args, 2, "spall.width does not change a sweep point when only the normal case",
	       NULL);
	snprintf(csv, sizeof csv, "%s/fault.csv", dir);
	write_file(csv, "model.fault\nnone\nspall\n");
	snprintf(args, sizeof args, "sweep --design %s --out %s", csv, d);
	expect(args, 2, "fault.csv: model.fault does not change a sweep point", NULL);
	ck_assert_msg(!is_regular(ema_test_path(d, "sweep.journal")), "a refused sweep ran");
	/* a NUL byte in a short design: named, with its line */
	{
		FILE *f = fopen(csv, "wb");
		fwrite("operation.speed_rpm\n120\0x\n", 1, 26, f);
		fclose(f);
	}
	expect(args, 2, "fault.csv:2: a NUL byte", "longer than");
	/* control bytes of a design value or --set value are escaped */
	write_file(csv, "operation.speed_rpm\n1\033]0;pwn\007\n");
	expect(args, 2, "speed_rpm = 1\\x1b]0;pwn\\x07: not a number", "\033");
	snprintf(args, sizeof args, "simulate --set 'operation.speed_rpm=\033[31m' --out %s", d);
	expect(args, 2, "\\x1b[31m", "\033");
	/* the option is blamed, not --set; the unit only after a number */
	snprintf(args, sizeof args, "sweep --rtol 1 --grid operation.speed_rpm=120,240 --out %s", d);
	expect(args, 2, "--rtol: [solver] rtol = 1: must be in", "--set");
	snprintf(args, sizeof args, "simulate --set spall.width=4mm --out %s", d);
	expect(args, 2, "[spall] width = 4mm: not a number", "4mm m");
	snprintf(args, sizeof args, "simulate --set operation.=5 --out %s", d);
	expect(args, 2, "(no key after 'operation.')", "has no section");
	/* the RMS window said and stored is the one used; the normal case */
	snprintf(args, sizeof args, "simulate --t-end 0.01 --out %s", d);
	expect(args, 0, "acceleration RMS over [0, 0.01) s", "[0.5");
	expect(args, 0, "normal case, ", "none case");
	j = ema_test_slurp(ema_test_path(d, "run.json"));
	ck_assert_ptr_nonnull(j);
	ck_assert_msg(strstr(j, "\"acceleration_rms_window\": {\n    \"t_start\": 0.0,"),
		      "run.json stores another window");
	free(j);
	ema_test_rmdir(dir);
}
END_TEST

Suite *make_suite(void)
{
	Suite *s = suite_create("outputs");

	tcase_add_test(ema_tcase(s, "lock", 0, 60), lock_refuses_second_writer);
	tcase_add_test(ema_tcase(s, "lock_stale", 0, 60), lock_stale_same_host_only);
	tcase_add_test(ema_tcase(s, "links", 0, 60), planted_links_not_followed);
	tcase_add_test(ema_tcase(s, "link_single", 1, 30), planted_link_single_output);
	tcase_add_test(ema_tcase(s, "unit_failure", 0, 60), unit_failure_keeps_old_files);
	tcase_add_test(ema_tcase(s, "unit_stale", 0, 60), unit_stale_files_removed);
	tcase_add_test(ema_tcase(s, "gnuplot_fails", 0, 60), gnuplot_failure_is_a_warning);
	tcase_add_test(ema_tcase(s, "sigterm", 0, 90), sigterm_during_figures);
	tcase_add_test(ema_tcase(s, "journal", 0, 60), journal_not_discarded);
	tcase_add_test(ema_tcase(s, "signature", 1, 30), signature_of_settings);
	tcase_add_test(ema_tcase(s, "paper_ini", 1, 10), paper_ini_lists_methods);
	tcase_add_test(ema_tcase(s, "words", 0, 60), refusals_and_words);
	return s;
}

EMA_TEST_MAIN()
