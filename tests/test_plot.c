/* test_plot.c - the gnuplot figure writer (validation/output/ema_plot).
 *
 * Writes one figure of each kind (xy with every series style and markers,
 * stacked panels sharing x, a bar chart with a missing bar) to a temporary
 * directory and checks that <name>.dat, <name>.gp and <name>.svg exist,
 * that the svg is a complete SVG document (begins with "<?xml" or "<svg",
 * contains "</svg>"), that the .gp is the self-contained script promised
 * (terminal line, output name, relative data path) and reruns by hand, and
 * that a failed gnuplot run (a bad command, a missing program) leaves no
 * <name>.svg and no temporary.  STYLE.md layer 6 (error paths).  Needs
 * gnuplot (gnuplot-nox) on PATH.
 */
#include "ema_test.h"
#include "ema_plot.h"
#include "ema_error.h"

#include <dirent.h>
#include <string.h>
#include <sys/stat.h>

static int exists(const char *dir, const char *name, const char *ext)
{
	char p[4096];
	struct stat st;

	snprintf(p, sizeof p, "%s/%s%s", dir, name, ext);
	return stat(p, &st) == 0 && S_ISREG(st.st_mode) && st.st_size > 0;
}

static char *slurp(const char *dir, const char *name, const char *ext)
{
	char p[4096];

	snprintf(p, sizeof p, "%s/%s%s", dir, name, ext);
	return ema_test_slurp(p);
}

/* No "*.tmp.*" left behind in dir. */
static int no_temporaries(const char *dir)
{
	DIR *d = opendir(dir);
	struct dirent *e;
	int ok = 1;

	if (!d)
		return 0;
	while ((e = readdir(d)))
		if (strstr(e->d_name, ".tmp."))
			ok = 0;
	closedir(d);
	return ok;
}

static void check_figure(const char *dir, const char *name)
{
	char *svg, *gp, *dat, want[512];

	ck_assert_msg(exists(dir, name, ".dat"), "%s.dat missing", name);
	ck_assert_msg(exists(dir, name, ".gp"), "%s.gp missing", name);
	ck_assert_msg(exists(dir, name, ".svg"), "%s.svg missing", name);
	svg = slurp(dir, name, ".svg");
	ck_assert_ptr_nonnull(svg);
	ck_assert_msg(strncmp(svg, "<?xml", 5) == 0 ||
		      strncmp(svg, "<svg", 4) == 0, "%s.svg: bad start", name);
	ck_assert_msg(strstr(svg, "</svg>") != NULL, "%s.svg not closed",
		      name);
	free(svg);
	gp = slurp(dir, name, ".gp");
	ck_assert_ptr_nonnull(gp);
	ck_assert_ptr_nonnull(strstr(gp, "set terminal svg size "));
	ck_assert_ptr_nonnull(strstr(gp, " dynamic enhanced font 'sans,11'"));
	snprintf(want, sizeof want, "set output '%s.svg'", name);
	ck_assert_msg(strstr(gp, want) != NULL, "%s.gp lacks %s", name, want);
	/* the data file by default; emaref passes its pending temporary */
	snprintf(want, sizeof want, "emaref_data = '%s.dat'", name);
	ck_assert_msg(strstr(gp, want) != NULL, "%s.gp lacks %s", name, want);
	ck_assert_msg(strstr(gp, "plot emaref_data index") != NULL, "%s.gp lacks "
		      "plot emaref_data index", name);
	ck_assert_msg(strstr(gp, dir) == NULL, "%s.gp names the directory",
		      name);
	free(gp);
	dat = slurp(dir, name, ".dat");
	ck_assert_ptr_nonnull(dat);
	ck_assert_msg(dat[0] == '#', "%s.dat has no header comment", name);
	free(dat);
	ck_assert(no_temporaries(dir));
}

static void need_gnuplot(void)
{
	ema_plot *p = NULL;

	ck_assert_int_eq(ema_plot_create(&p, NULL, NULL, NULL, 0, 0), 0);
	ck_assert_msg(ema_plot_have_gnuplot(p), "gnuplot is not on PATH: "
		      "install gnuplot-nox (scripts install it)");
	ema_plot_free(p);
}

#define N 200

START_TEST(test_xy)
{
	char *dir = ema_test_tmpdir();
	ema_plot *p = NULL;
	double x[N], y1[N], y2[N];
	static const double mk[3] = { 40.36, 80.71, 121.07 };
	static const char *const ml[3] = { "f_b", "2f_b", "3f_b" };
	static const enum ema_plot_style st[] = {
		EMA_PLOT_POINTS, EMA_PLOT_LINESPOINTS, EMA_PLOT_BOXES,
		EMA_PLOT_STEPS
	};

	need_gnuplot();
	for (int i = 0; i < N; i++) {
		x[i] = i;
		y1[i] = 1e-3 * (1 + (i % 40 == 0 ? 100 : 0) + 0.1 * i);
		y2[i] = 2e-3 * (1 + (i % 13 == 0 ? 50 : 0));
	}
	y2[7] = NAN;	/* written as NaN, skipped */
	ck_assert_int_eq(ema_plot_create(&p, "Spectrum of y_n, normal vs faulty",
					 "frequency (Hz)", "amplitude (m/s^2)",
					 640, 400), 0);
	ck_assert_int_eq(ema_plot_add_series(p, 0, "normal", x, y1, N,
					     EMA_PLOT_LINES), 0);
	ck_assert_int_eq(ema_plot_add_series(p, 0, "faulty", x, y2, N,
					     EMA_PLOT_IMPULSES), 0);
	ck_assert_int_eq(ema_plot_add_vlines(p, 0, mk, ml, 3), 0);
	ck_assert_int_eq(ema_plot_set_log(p, 0, 0, 1), 0);
	ck_assert_int_eq(ema_plot_write(p, dir, "spectrum_y_n"), 0);
	check_figure(dir, "spectrum_y_n");
	ema_plot_free(p);

	/* the remaining styles, labels that try to break the script */
	ck_assert_int_eq(ema_plot_create(&p, "it's a \"test\"\nwith newline",
					 "t (s)", NULL, 0, 0), 0);
	for (size_t k = 0; k < sizeof st / sizeof st[0]; k++)
		ck_assert_int_eq(ema_plot_add_series(p, 0, k ? "P_f' {x}" : NULL,
						     x, y1, 20, st[k]), 0);
	ck_assert_int_eq(ema_plot_add_vline(p, -1, 3.5, "impact'\n"), 0);
	ck_assert_int_eq(ema_plot_add_command(p, -1, "set key top left"), 0);
	ck_assert_int_eq(ema_plot_set_xrange(p, 0, 19), 0);
	ck_assert_int_eq(ema_plot_set_yrange(p, 0, 0, 0.01), 0);
	ck_assert_msg(ema_plot_write(p, dir, "styles") == 0, "%s",
		      ema_error_message());
	check_figure(dir, "styles");
	ema_plot_free(p);
	ema_test_rmdir(dir);
}
END_TEST

START_TEST(test_panels)
{
	static const char *const ch[4] = { "y_n", "y_s", "z_n", "theta_m" };
	char *dir = ema_test_tmpdir();
	ema_plot *p = NULL;
	double x[N], y[N];

	need_gnuplot();
	ck_assert_int_eq(ema_plot_create(&p, "Acceleration spectra",
					 "frequency (Hz)", "y_n", 0, 0), 0);
	for (int k = 0; k < 4; k++) {
		int panel = k;
		if (k > 0) {
			panel = ema_plot_add_panel(p, ch[k], ch[k]);
			ck_assert_int_eq(panel, k);
		}
		for (int i = 0; i < N; i++) {
			x[i] = 0.5 * (i + 1);
			y[i] = (k + 1) * (1.0 + (i % 80 == 79)) / (i + 1);
		}
		ck_assert_int_eq(ema_plot_add_series(p, panel, "normal", x, y,
						     N, EMA_PLOT_LINES), 0);
		for (int i = 0; i < N; i++)
			y[i] *= 1.2;
		ck_assert_int_eq(ema_plot_add_series(p, panel, "faulty", x, y,
						     N, EMA_PLOT_LINES), 0);
	}
	ck_assert_uint_eq(ema_plot_npanels(p), 4);
	ck_assert_int_eq(ema_plot_add_vline(p, -1, 40.36, "f_b"), 0);
	ck_assert_int_eq(ema_plot_set_log(p, -1, 1, 1), 0);
	ck_assert_int_eq(ema_plot_write(p, dir, "spectra"), 0);
	check_figure(dir, "spectra");
	{	/* shared x: one multiplot, x tic labels only at the bottom */
		char *gp = slurp(dir, "spectra", ".gp");
		ck_assert_ptr_nonnull(strstr(gp, "set multiplot layout 4,1"));
		ck_assert_ptr_nonnull(strstr(gp, "set format x ''"));
		free(gp);
	}
	/* the script reruns by hand and rewrites the svg */
	{
		char cmd[4200], out[256], path[4096];
		snprintf(path, sizeof path, "%s/spectra.svg", dir);
		ck_assert_int_eq(remove(path), 0);
		snprintf(cmd, sizeof cmd, "cd '%s' && gnuplot spectra.gp 2>&1",
			 dir);
		ck_assert_int_eq(ema_test_run(cmd, out, sizeof out), 0);
		check_figure(dir, "spectra");
	}
	ema_plot_free(p);
	ema_test_rmdir(dir);
}
END_TEST

START_TEST(test_bars)
{
	static const char *const cats[4] = { "y_s", "z_s", "y_n", "theta_m" };
	static const char *const groups[3] = { "model", "paper", "rig (Table 2, increase\\_rate)" };
	const double v[12] = {
		0.9, 0.9949, 0.7575,
		0.3, NAN, 0.4401,
		1.2, 1.4072, 1.0647,
		-0.1, -0.6752, NAN,
	};
	char *dir = ema_test_tmpdir();
	ema_plot *p = NULL;
	double x[2] = { 0, 1 }, y[2] = { 0, 1 };

	need_gnuplot();
	ck_assert_int_eq(ema_plot_create(&p, "FC: model vs paper vs rig",
					 "channel", "FC", 700, 400), 0);
	ck_assert_int_eq(ema_plot_set_bars(p, 0, cats, 4, groups, 3, v), 0);
	/* a bar panel takes no series or markers */
	ck_assert_int_eq(ema_plot_add_series(p, 0, "x", x, y, 2,
					     EMA_PLOT_LINES), EMA_ECONFIG);
	ck_assert_int_eq(ema_plot_add_vline(p, 0, 1.0, NULL), EMA_ECONFIG);
	ck_assert_msg(ema_plot_write(p, dir, "fc_bars") == 0, "%s",
		      ema_error_message());
	check_figure(dir, "fc_bars");
	{
		char *dat = slurp(dir, "fc_bars", ".dat");
		ck_assert_ptr_nonnull(strstr(dat, "\"theta_m\" -0.10000000000000001 -0.67520000000000002 NaN"));
		free(dat);
	}
	ema_plot_free(p);
	ema_test_rmdir(dir);
}
END_TEST

/* a gnuplot run that fails leaves no svg (and removes a stale one) */
START_TEST(test_gnuplot_fails)
{
	char *dir = ema_test_tmpdir();
	ema_plot *p = NULL;
	double x[3] = { 0, 1, 2 }, y[3] = { 1, 2, 3 };
	char stale[4096];

	need_gnuplot();
	snprintf(stale, sizeof stale, "%s/broken.svg", dir);
	ck_assert_int_eq(ema_plot_create(&p, "t", "x", "y", 0, 0), 0);
	ck_assert_int_eq(ema_plot_add_series(p, 0, "s", x, y, 3,
					     EMA_PLOT_LINES), 0);
	ck_assert_int_eq(ema_plot_write(p, dir, "broken"), 0);
	ck_assert(exists(dir, "broken", ".svg"));	/* the stale one */
	ck_assert_int_eq(ema_plot_add_command(p, 0,
			 "this_is_not_a_gnuplot_command 1"), 0);
	ck_assert_int_eq(ema_plot_write(p, dir, "broken"), EMA_EIO);
	ck_assert_ptr_nonnull(strstr(ema_error_message(), "gnuplot failed"));
	ck_assert_ptr_nonnull(strstr(ema_error_message(), "broken.gp"));
	ck_assert_msg(!exists(dir, "broken", ".svg"), "svg left behind");
	ck_assert(exists(dir, "broken", ".dat"));
	ck_assert(exists(dir, "broken", ".gp"));
	ck_assert(no_temporaries(dir));
	/* a multi-line command is refused before anything is written */
	ck_assert_int_eq(ema_plot_add_command(p, 0, "set key\nplot x"),
			 EMA_ECONFIG);
	ema_plot_free(p);
	ema_test_rmdir(dir);
}
END_TEST

/* gnuplot not installed: EMA_EIO saying so; .dat and .gp still written */
START_TEST(test_no_gnuplot)
{
	char *dir = ema_test_tmpdir();
	ema_plot *p = NULL;
	double x[3] = { 0, 1, 2 }, y[3] = { 1, 2, 3 };

	ck_assert_int_eq(ema_plot_create(&p, "t", "x", "y", 0, 0), 0);
	ck_assert_int_eq(ema_plot_add_series(p, 0, "s", x, y, 3,
					     EMA_PLOT_POINTS), 0);
	ck_assert_int_eq(ema_plot_set_program(p, "/nonexistent/gnuplot"), 0);
	ck_assert_int_eq(ema_plot_have_gnuplot(p), 0);
	ck_assert_int_eq(ema_plot_write(p, dir, "nognuplot"), EMA_EIO);
	ck_assert_ptr_nonnull(strstr(ema_error_message(),
				     "gnuplot is not installed"));
	ck_assert(exists(dir, "nognuplot", ".dat"));
	ck_assert(exists(dir, "nognuplot", ".gp"));
	ck_assert(!exists(dir, "nognuplot", ".svg"));
	ck_assert(no_temporaries(dir));
	/* a program name searched in PATH that does not exist */
	ck_assert_int_eq(ema_plot_set_program(p, "emaref-no-such-gnuplot"), 0);
	ck_assert_int_eq(ema_plot_write(p, dir, "nognuplot"), EMA_EIO);
	ck_assert_ptr_nonnull(strstr(ema_error_message(), "not installed"));
	ema_plot_free(p);
	ema_test_rmdir(dir);
}
END_TEST

START_TEST(test_bad_arguments)
{
	char *dir = ema_test_tmpdir();
	ema_plot *p = NULL;
	double x[2] = { 0, 1 }, y[2] = { 0, 1 };

	ck_assert_int_eq(ema_plot_create(&p, NULL, NULL, NULL, -1, 0),
			 EMA_ECONFIG);
	ck_assert_ptr_null(p);
	ck_assert_int_eq(ema_plot_create(&p, NULL, NULL, NULL, 0, 0), 0);
	ck_assert_int_eq(ema_plot_write(p, dir, "empty"), EMA_ECONFIG);
	ck_assert_int_eq(ema_plot_add_series(p, 1, "s", x, y, 2,
					     EMA_PLOT_LINES), EMA_ECONFIG);
	ck_assert_int_eq(ema_plot_add_series(p, 0, "s", x, y, 0,
					     EMA_PLOT_LINES), EMA_ECONFIG);
	ck_assert_int_eq(ema_plot_add_vline(p, 0, NAN, "x"), EMA_ECONFIG);
	ck_assert_int_eq(ema_plot_set_xrange(p, 1, 0), EMA_ECONFIG);
	ck_assert_int_eq(ema_plot_add_series(p, 0, "s", x, y, 2,
					     EMA_PLOT_LINES), 0);
	ck_assert_int_eq(ema_plot_write(p, dir, "../escape"), EMA_ECONFIG);
	ck_assert_int_eq(ema_plot_write(p, dir, ".hidden"), EMA_ECONFIG);
	ck_assert_int_eq(ema_plot_write(p, dir, "a b"), EMA_ECONFIG);
	ck_assert_int_eq(ema_plot_write(p, dir, "it's"), EMA_ECONFIG);
	ck_assert_int_eq(ema_plot_write(p, dir, ""), EMA_ECONFIG);
	ema_plot_free(p);
	ema_plot_free(NULL);
	ema_test_rmdir(dir);
}
END_TEST

Suite *make_suite(void)
{
	Suite *s = suite_create("plot");
	TCase *tc;

	tc = ema_tcase(s, "figures", 0, 60);
	tcase_add_test(tc, test_xy);
	tcase_add_test(tc, test_panels);
	tcase_add_test(tc, test_bars);
	tc = ema_tcase(s, "errors", 1, 60);
	tcase_add_test(tc, test_gnuplot_fails);
	tcase_add_test(tc, test_no_gnuplot);
	tcase_add_test(tc, test_bad_arguments);
	return s;
}

EMA_TEST_MAIN()
