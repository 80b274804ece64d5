/* test_sweep.c - `emaref sweep` (validation/sweep/, validation/cli/cli_sweep.c):
 * under mpirun on 3 ranks a 4-point grid gives sweep.csv identical bit for
 * bit to the serial run (wall times aside); a sweep killed after two points
 * and resumed gives the same sweep.csv and runs no finished point again; a
 * diverging point is recorded while the others finish; every class of bad
 * design exits 2 before anything runs; in-process: the design, the
 * journal's exact round trip and its torn-line handling, and the
 * work-distribution engine switch (serial by default, an installed engine
 * receives every call, NULL restores the serial one). */
#include "ema_test.h"
#include "ema_error.h"
#include "ema_sweep.h"
#include "ema_sweep_exec.h"

#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static char *tmp;
static char out[65536];

static void setup(void) { tmp = ema_test_tmpdir(); ck_assert_ptr_nonnull(tmp); }
static void teardown(void) { ema_test_rmdir(tmp); }

static const char grid[] =
	"--grid operation.speed_rpm=150,180 --grid spall.width=0.0008,0.001";

static int sweep(const char *prefix, const char *args, const char *dir)
{
	char cmd[8192];

	snprintf(cmd, sizeof cmd, "cd '%s' && %s '%s' sweep %s --out '%s' 2>&1",
		 tmp, prefix, ema_test_bin(), args, dir);
	return ema_test_run(cmd, out, sizeof out);
}

static char *file(const char *dir, const char *name)
{
	char path[4096];

	snprintf(path, sizeof path, "%s/%s/%s", tmp, dir, name);
	return ema_test_slurp(path);
}

/* the CSV without the columns whose names end in wall_s, one string */
static char *strip_wall(const char *csv)
{
	size_t n = strlen(csv);
	char *o = malloc(n + 1), *w = o;
	int drop[1024] = { 0 }, col = 0, row = 0, q = 0;
	const char *f = csv;

	ck_assert_ptr_nonnull(o);
	for (const char *s = csv; ; s++) {
		int end = *s == '\0' || (!q && (*s == ',' || *s == '\n'));
		if (*s == '"')
			q = !q;
		if (!end)
			continue;
		if (row == 0 && col < 1024)
			drop[col] = s - f >= 6 && !strncmp(s - 6, "wall_s", 6);
		if (col >= 1024 || !drop[col]) {
			memcpy(w, f, (size_t)(s - f));
			w += s - f;
			*w++ = *s == '\n' ? '\n' : ',';
		}
		if (*s == '\0')
			break;
		col = *s == '\n' ? 0 : col + 1;
		row += *s == '\n';
		f = s + 1;
	}
	*w = '\0';
	return o;
}

static void same_csv(const char *a, const char *b)
{
	char *x = file(a, "sweep.csv"), *y = file(b, "sweep.csv"), *sx, *sy;

	ck_assert_msg(x && y, "sweep.csv missing in %s or %s", a, b);
	sx = strip_wall(x);
	sy = strip_wall(y);
	ck_assert_msg(strcmp(sx, sy) == 0, "%s/sweep.csv and %s/sweep.csv differ:\n%s\n---\n%s",
		      a, b, sx, sy);
	free(x);
	free(y);
	free(sx);
	free(sy);
}

START_TEST(mpi_identical)
{
	char *csv;

	ck_assert_msg(sweep("", grid, "serial") == 0, "%s", out);
	ck_assert_msg(sweep("mpirun --allow-run-as-root --oversubscribe -np 3", grid, "mpi") == 0,
		      "%s", out);
	ck_assert_msg(strstr(out, "on 3 ranks") != NULL, "%s", out);
	same_csv("serial", "mpi");
	csv = file("serial", "sweep.csv");
	ck_assert_msg(!strncmp(csv, "point,operation.speed_rpm,spall.width,f_b,"
			       "normal_P1_x_s,", 47), "%.200s", csv);
	ck_assert(strstr(csv, ",faulty_P3_theta_m,fc_x_s,") != NULL);
	ck_assert(strstr(csv, ",fc_theta_m,status,message,normal_t_settle_s,") != NULL);
	ck_assert(strstr(csv, ",faulty_wall_s,wall_s\n") != NULL);
	ck_assert(strstr(csv, "failed") == NULL);
	free(csv);
	csv = file("serial", "figures/fc_map_y_n.svg");
	ck_assert_msg(csv && strstr(csv, "</svg>"), "no heat map");
	free(csv);
	/* the integrator chosen by measurement (EMA_SWEEP_METHOD) unless given */
	csv = file("serial", "sweep.json");
	ck_assert_msg(csv && strstr(csv, "\"method\": \"" EMA_SWEEP_METHOD "\""), "%.400s", csv);
	free(csv);
	ck_assert_msg(sweep("", "--grid operation.speed_rpm=200:300:2 --set solver.method=rk45",
			    "given") == 0, "%s", out);
	csv = file("given", "sweep.json");
	ck_assert_msg(csv && strstr(csv, "\"method\": \"rk45\""), "%.400s", csv);
	free(csv);
}
END_TEST

static int count_lines(const char *s)
{
	int n = 0;

	for (; *s; s++)
		n += *s == '\n';
	return n;
}

START_TEST(resume_after_kill)
{
	char path[4096], *j1, *j2, *js;
	FILE *f;
	int rc;

	ck_assert_msg(sweep("", grid, "whole") == 0, "%s", out);
	rc = sweep("EMAREF_SWEEP_KILL_AFTER=2", grid, "killed");
	ck_assert_msg(rc == 128 + 9, "the killed run exited %d: %s", rc, out);
	ck_assert(file("killed", "sweep.csv") == NULL);
	j1 = file("killed", "sweep.journal");
	ck_assert_ptr_nonnull(j1);
	ck_assert_int_eq(count_lines(j1), 3);	/* header + 2 points */
	/* a kill while writing: a torn last line */
	snprintf(path, sizeof path, "%s/killed/sweep.journal", tmp);
	f = fopen(path, "a");
	ck_assert_ptr_nonnull(f);
	fputs("{\"point\": 3, \"status\": 0, \"mess", f);
	fclose(f);
	ck_assert_msg(sweep("", "--resume --grid operation.speed_rpm=150,180 "
			    "--grid spall.width=0.0008,0.001", "killed") == 0, "%s", out);
	ck_assert_msg(strstr(out, "2 of 4 points are in the journal, 2 to run"), "%s", out);
	same_csv("whole", "killed");
	j2 = file("killed", "sweep.journal");
	ck_assert_int_eq(count_lines(j2), 5);	/* header + 4 points, each once */
	ck_assert_msg(strncmp(j1, j2, strlen(j1)) == 0, "the finished points were rewritten");
	for (int p = 0; p < 4; p++) {
		char key[32];
		snprintf(key, sizeof key, "{\"point\":%d,", p);
		ck_assert_msg(strstr(j2, key) && strstr(strstr(j2, key) + 1, key) == NULL,
			      "point %d not exactly once in the journal", p);
	}
	js = file("killed", "sweep.json");
	ck_assert(js && strstr(js, "\"resumed\": 2"));
	/* a resume of a finished sweep runs nothing */
	ck_assert_msg(sweep("", "--resume --grid operation.speed_rpm=150,180 "
			    "--grid spall.width=0.0008,0.001", "killed") == 0, "%s", out);
	ck_assert_msg(strstr(out, "4 of 4 points are in the journal, 0 to run"), "%s", out);
	same_csv("whole", "killed");
	/* another design does not resume this journal */
	ck_assert_int_eq(sweep("", "--resume --grid operation.speed_rpm=150,181 "
			       "--grid spall.width=0.0008,0.001", "killed"), 2);
	ck_assert_msg(strstr(out, "written by another sweep"), "%s", out);
	free(j1);
	free(j2);
	free(js);
}
END_TEST

START_TEST(diverging_point)
{
	char *csv, *row1;

	ck_assert_msg(sweep("", "--grid model.profile=paper,literal", "div") == 0, "%s", out);
	ck_assert_msg(strstr(out, "2 points (1 failed)"), "%s", out);
	csv = file("div", "sweep.csv");
	ck_assert_ptr_nonnull(csv);
	row1 = strstr(csv, "\n1,literal,");
	ck_assert_msg(row1 != NULL, "%s", csv);
	ck_assert_msg(strstr(csv, "\n0,paper,") && strstr(strstr(csv, "\n0,paper,"), ",ok,"),
		      "%s", csv);
	ck_assert(strstr(row1, ",failed,\"normal: at t = "));
	ck_assert(strstr(row1, "physical range"));
	free(csv);
}
END_TEST

START_TEST(bad_designs)
{
	static const struct { const char *args, *want; } bad[] = {
		{ "--grid operation.foo=1,2", "unknown key foo in [operation]" },
		{ "--grid operation.speed_rpm=abc", "speed_rpm = abc: not a number" },
		{ "--grid operation.speed_rpm=60:x:3", "speed_rpm = x: not a number" },
		{ "--grid operation.speed_rpm=100:100:3", "empty range" },
		{ "--grid operation.speed_rpm=", "empty value list" },
		{ "--grid operation.speed_rpm=600:60:5", "reversed range" },
		{ "--grid operation.speed_rpm=60,120 --grid operation.speed_rpm=180",
		  "operation.speed_rpm is given twice" },
		{ "--design missing.csv", "missing.csv:3: column spall.width has no value" },
		{ "--design short.csv", "short.csv:2: 1 value for 2 keys" },
		{ "--grid operation.speed_rpm=-5,180", "speed_rpm = -5 rpm: must be in (0, inf) rpm" },
		{ "--design range.csv", "range.csv:3: [operation] speed_rpm = 0 rpm: must be in" },
		{ "--grid spall.width=0.001,0.01", "spall.width=0.01" },
		/* the options of the command-line table, in its one wording */
		{ "--grid operation.sped_rpm=90", "did you mean 'speed_rpm'?" },
		{ "--grid operation.speed_rpm=90 --resme", "emaref sweep: unknown option '--resme'; "
		  "did you mean '--resume'?" },
		{ "--grid operation.speed_rpm=90 --max-periods 1",
		  "option '--max-periods' needs an integer in [2, 1000000], got '1'" },
		{ "--grid operation.speed_rpm=90 --cases both",
		  "option '--cases' needs normal, faulty or normal,faulty, got 'both'" },
		{ "--grid operation.speed_rpm=90 --steady-tol 0x1p-20",
		  "option '--steady-tol' needs a number, got '0x1p-20'" },
		{ "--grid operation.speed_rpm=90 --rtol 1e-9x", "option '--rtol' needs a number" },
		{ "--grid operation.speed_rpm=90 --solver rk45-fixed",
		  "solver.method = rk45-fixed: the sweep needs an adaptive" },
		{ "--grid operation.speed_rpm=90 --solver euler", "--solver: [solver] method = euler" },
	};
	FILE *f;
	char path[4096];

	snprintf(path, sizeof path, "%s/missing.csv", tmp);
	f = fopen(path, "w");
	fputs("operation.speed_rpm,spall.width\n180,0.001\n200,\n", f);
	fclose(f);
	snprintf(path, sizeof path, "%s/short.csv", tmp);
	f = fopen(path, "w");
	fputs("operation.speed_rpm,spall.width\n180\n", f);
	fclose(f);
	snprintf(path, sizeof path, "%s/range.csv", tmp);
	f = fopen(path, "w");
	fputs("# a comment\noperation.speed_rpm\n0\n", f);
	fclose(f);
	for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
		struct stat sb;
		int rc = sweep("", bad[i].args, "bad");
		ck_assert_msg(rc == 2, "%s: exit %d: %s", bad[i].args, rc, out);
		ck_assert_msg(strstr(out, bad[i].want) != NULL, "%s: want '%s' in: %s",
			      bad[i].args, bad[i].want, out);
		snprintf(path, sizeof path, "%s/bad", tmp);
		ck_assert_msg(stat(path, &sb) != 0, "%s: wrote %s", bad[i].args, path);
	}
}
END_TEST

/* in process: designs, and the journal's exact round trip */
START_TEST(design_and_journal)
{
	ema_sweep_design d;
	ema_sweep_settings s = { .cases = 3 };
	ema_sweep_journal j;
	ema_sweep_result r[6], back[6];
	unsigned char done[6] = { 0 };
	ema_params base;
	char sig[17], dir[4096], path[4200];
	size_t nd;
	FILE *f;

	memset(&d, 0, sizeof d);
	ema_params_default(&base);
	ck_assert_int_eq(ema_sweep_design_add_grid(&d, "operation.preload=10:200:3:log"), 0);
	ck_assert_int_eq(ema_sweep_design_add_grid(&d, "model.profile=paper,consistent"), 0);
	ck_assert_int_eq(ema_sweep_design_finish(&d, &base), 0);
	ck_assert_uint_eq(d.npoints, 6);
	ck_assert_str_eq(d.text[0], "10");
	ck_assert_str_eq(d.text[1], "paper");
	ck_assert_str_eq(d.text[4 * 2], "200");
	ck_assert_double_eq_tol(d.num[2 * 2], sqrt(2000.0), 1e-12);
	ck_assert(isnan(d.num[1]));
	{
		ema_params p;
		ck_assert_int_eq(ema_sweep_point_params(&d, &base, 5, &p), 0);
		ck_assert(p.F_p == 200 && p.profile == EMA_PROFILE_CONSISTENT);
	}
	ema_sweep_signature(&d, &base, &s, sig);
	ck_assert_uint_eq(strlen(sig), 16);
	for (int i = 0; i < 6; i++) {
		memset(&r[i], 0, sizeof r[i]);
		r[i].point = i;
		r[i].f_b = 40.0 + 1.0 / 3.0 + i;
		r[i].wall_s = 0.1 * i;
		r[i].status = i == 4 ? EMA_EDIVERGE : 0;
		snprintf(r[i].message, sizeof r[i].message, "%s", i == 4 ? "normal: \"x\", y" : "");
		for (int c = 0; c < 2; c++) {
			r[i].cs[c].t_settle = 0.0123456789012345678 * (i + 1);
			r[i].cs[c].periods = 3 + c;
			r[i].cs[c].steps = 1000UL + (unsigned long)i;
			for (int ch = 0; ch < EMA_NDOF; ch++)
				for (int h = 0; h < EMA_NHARM; h++)
					r[i].cs[c].P[ch][h] = i == 4 ? NAN :
						exp(-0.7 * ch - h) / 3.0 * (1 + 1e-15 * i);
		}
		for (int ch = 0; ch < EMA_NDOF; ch++)
			r[i].fc[ch] = i == 4 ? NAN : 1.0 / (ch + 7.0);
	}
	snprintf(dir, sizeof dir, "%s/j", tmp);
	ck_assert_int_eq(ema_sweep_journal_open(&j, dir, sig, 0, 6, done, back, &nd), 0);
	ck_assert_uint_eq(nd, 0);
	for (int i = 0; i < 3; i++)
		ck_assert_int_eq(ema_sweep_journal_append(&j, &r[i * 2]), 0);
	ema_sweep_journal_close(&j);
	snprintf(path, sizeof path, "%s/sweep.journal", dir);
	f = fopen(path, "a");
	fputs("{\"point\": 1, \"st", f);
	fclose(f);
	ck_assert_int_eq(ema_sweep_journal_open(&j, dir, sig, 1, 6, done, back, &nd), 0);
	ck_assert_uint_eq(nd, 3);
	ck_assert(done[0] && !done[1] && done[2] && done[4] && !done[5]);
	for (int i = 0; i < 6; i += 2) {
		ck_assert(back[i].f_b == r[i].f_b && back[i].status == r[i].status);
		ck_assert_str_eq(back[i].message, r[i].message);
		ck_assert(back[i].cs[1].t_settle == r[i].cs[1].t_settle);
		ck_assert(back[i].cs[1].steps == r[i].cs[1].steps);
		for (int ch = 0; ch < EMA_NDOF; ch++) {
			ck_assert(back[i].cs[0].P[ch][2] == r[i].cs[0].P[ch][2] ||
				  (isnan(back[i].cs[0].P[ch][2]) && isnan(r[i].cs[0].P[ch][2])));
			ck_assert(back[i].fc[ch] == r[i].fc[ch] ||
				  (isnan(back[i].fc[ch]) && isnan(r[i].fc[ch])));
		}
	}
	ema_sweep_journal_close(&j);
	memset(done, 0, sizeof done);
	ck_assert_int_eq(ema_sweep_journal_open(&j, dir, "0123456789abcdef", 1, 6, done,
						back, &nd), EMA_ECONFIG);
	ck_assert_ptr_null(j.f);
	ema_sweep_design_free(&d);

	/* error classes in process (the loader's messages) */
	memset(&d, 0, sizeof d);
	ck_assert_int_eq(ema_sweep_design_add_grid(&d, "operation.speed_rpm=60:600:0"), EMA_ECONFIG);
	ck_assert(strstr(ema_error_message(), "empty range"));
	ema_sweep_design_free(&d);
	memset(&d, 0, sizeof d);
	ck_assert_int_eq(ema_sweep_design_add_grid(&d, "operation.speed_rpm=-1:600:3:log"),
			 EMA_ECONFIG);
	ema_sweep_design_free(&d);
	memset(&d, 0, sizeof d);
	ck_assert_int_eq(ema_sweep_design_finish(&d, &base), EMA_ECONFIG);
	ema_sweep_design_free(&d);
}
END_TEST

/* ---- the engine switch (ema_sweep_exec.h) ------------------------------ */

typedef struct exec_log {
	long ran[8], recorded[8];
	int nran, nrec, rank[8];
} exec_log;

static void log_run(void *ctx, long point, ema_sweep_result *r)
{
	exec_log *l = ctx;
	memset(r, 0, sizeof *r);
	r->point = point;
	r->rank = -1;			/* the engine must set it */
	l->ran[l->nran++] = point;
}

static void log_record(void *ctx, const ema_sweep_result *r)
{
	exec_log *l = ctx;
	l->rank[l->nrec] = r->rank;
	l->recorded[l->nrec++] = r->point;
}

/* a test engine: the list backwards, as "rank 3 of 4"; counts its calls */
static int fake_calls[5];
static int fake_rank(void) { fake_calls[0]++; return 3; }
static int fake_size(void) { fake_calls[1]++; return 4; }
static int fake_exec(const long *todo, long ntodo, ema_exec_run_fn run, void *run_ctx,
		     ema_exec_record_fn record, void *rec_ctx)
{
	fake_calls[2]++;
	for (long k = ntodo - 1; k >= 0; k--) {
		ema_sweep_result r;
		run(run_ctx, todo[k], &r);
		r.rank = 3;
		record(rec_ctx, &r);
	}
	return 0;
}
static void fake_poll(void) { fake_calls[3]++; }
static int fake_bcast(void *buf, size_t bytes)
{
	fake_calls[4]++;
	memset(buf, 0x5a, bytes);
	return EMA_EIO;
}
static const ema_exec_engine fake = {
	"fake", fake_rank, fake_size, fake_exec, fake_poll, fake_bcast
};

START_TEST(exec_engine)
{
	const long todo[3] = { 4, 1, 6 };
	exec_log l;
	double buf = 1.5;

	memset(&l, 0, sizeof l);
	/* the default: serial, in list order, every result recorded once */
	ck_assert_str_eq(ema_exec_get_engine()->name, "serial");
	ck_assert_int_eq(ema_exec_rank(), 0);
	ck_assert_int_eq(ema_exec_size(), 1);
	ck_assert_int_eq(ema_sweep_exec(todo, 3, log_run, &l, log_record, &l), 0);
	ck_assert_int_eq(l.nran, 3);
	ck_assert_int_eq(l.nrec, 3);
	for (int i = 0; i < 3; i++) {
		ck_assert_int_eq(l.ran[i], todo[i]);
		ck_assert_int_eq(l.recorded[i], todo[i]);
		ck_assert_int_eq(l.rank[i], 0);
	}
	ema_sweep_exec_poll();
	ck_assert_int_eq(ema_exec_bcast(&buf, sizeof buf), 0);
	ck_assert_msg(buf == 1.5, "the serial bcast changed the buffer: %.17g", buf);

	/* an installed engine receives every call */
	memset(&l, 0, sizeof l);
	ema_exec_set_engine(&fake);
	ck_assert_ptr_eq(ema_exec_get_engine(), &fake);
	ck_assert_int_eq(ema_exec_rank(), 3);
	ck_assert_int_eq(ema_exec_size(), 4);
	ck_assert_int_eq(ema_sweep_exec(todo, 3, log_run, &l, log_record, &l), 0);
	ema_sweep_exec_poll();
	ck_assert_int_eq(ema_exec_bcast(&buf, sizeof buf), EMA_EIO);
	for (int i = 0; i < 5; i++)
		ck_assert_int_eq(fake_calls[i], 1);
	ck_assert_int_eq(l.nrec, 3);
	for (int i = 0; i < 3; i++) {
		ck_assert_int_eq(l.recorded[i], todo[2 - i]);
		ck_assert_int_eq(l.rank[i], 3);
	}
	ck_assert_msg(buf != 1.5, "the installed bcast was not called");

	/* NULL restores the serial engine */
	ema_exec_set_engine(NULL);
	ck_assert_str_eq(ema_exec_get_engine()->name, "serial");
	ck_assert_int_eq(ema_exec_size(), 1);
}
END_TEST

Suite *make_suite(void)
{
	Suite *s = suite_create("sweep");
	TCase *tc = ema_tcase(s, "cli", 0, 240);
	TCase *tm = ema_tcase(s, "inprocess", 1, 60);

	tcase_add_checked_fixture(tc, setup, teardown);
	tcase_add_checked_fixture(tm, setup, teardown);
	tcase_add_test(tc, mpi_identical);
	tcase_add_test(tc, resume_after_kill);
	tcase_add_test(tc, diverging_point);
	tcase_add_test(tc, bad_designs);
	tcase_add_test(tm, design_and_journal);
	tcase_add_test(tm, exec_engine);
	return s;
}

EMA_TEST_MAIN()
