/* ema_sweep_plot.c - the figures of a sweep (gnuplot .dat + .gp + .svg in
 * DIR/figures, as the report's figures, validation/output/ema_plot.h):
 *   one varied numeric key (a grid): fc.svg, the FC of every channel
 *     against it, and harmonics.svg, P1..P3 of both cases per channel;
 *   two varied numeric keys (a grid): fc_map_<channel>.svg, a heat map of
 *     the FC of every channel, the paper's operating point marked.
 * Other designs get no figures.  The heat maps are written here (ema_plot
 * draws xy panels and bar charts only); their .svg is drawn by
 * ema_plot_draw(), with ema_plot's conventions (the .gp reads emaref_data,
 * the SVG committed only when complete, with the command's output unit). */
#include "ema_sweep.h"
#include "ema_error.h"
#include "ema_io.h"
#include "ema_plot.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* the paper's value of key slot k (the defaults, derived) */
static double paper_value(const ema_sweep_design *d, int k)
{
	ema_params p;
	ema_derived dd;

	ema_params_default(&p);
	if (ema_params_derive(&p, &dd) != EMA_OK)
		return NAN;
	return ema_param_value(&p, (size_t)d->index[k]);
}

/* "operation.speed_rpm" -> "operation.speed\\_rpm (rpm)" for gnuplot */
static void axis_label(const ema_sweep_design *d, int k, char *buf, size_t n)
{
	const ema_param_desc *pd = ema_param_get((size_t)d->index[k]);
	size_t w = 0;

	for (const char *s = d->keys[k]; *s && w + 3 < n; s++) {
		if (*s == '_')
			buf[w++] = '\\';
		buf[w++] = *s;
	}
	buf[w] = '\0';
	if (pd && pd->unit && *pd->unit && strcmp(pd->unit, "-") != 0)
		snprintf(buf + w, n - w, " (%s)", pd->unit);
}

static void chan_label(int ch, char *buf, size_t n)
{
	const char *s = ema_channel_names[ch], *u = strchr(s, '_');

	snprintf(buf, n, "%.*s\\_%s", (int)(u - s), s, u + 1);
}

static int lines_figures(const char *dir, const ema_sweep_design *d,
			 const ema_sweep_result *res)
{
	const size_t n = d->npoints;
	double *x = malloc(n * sizeof *x), *y = malloc(n * sizeof *y), xp = paper_value(d, 0);
	char xl[256], cl[64], lab[64];
	ema_plot *fig = NULL;
	int rc;

	if (!x || !y) {
		free(x);
		free(y);
		return EMA_ERROR(EMA_ENOMEM, "sweep figures: out of memory");
	}
	for (size_t i = 0; i < n; i++)
		x[i] = d->num[i];
	axis_label(d, 0, xl, sizeof xl);
	/* one panel per channel, each on its own linear scale: one channel's
	 * large FC (x_s at a small preload) no longer flattens the others */
	rc = ema_plot_create(&fig, "Fault characteristic FC (Eq. 34), one panel per channel "
			     "(each its own scale)", xl, "FC", 900, 0);
	for (int ch = 0; !rc && ch < EMA_NDOF; ch++) {
		int panel = 0;
		for (size_t i = 0; i < n; i++)
			y[i] = res[i].status ? NAN : res[i].fc[ch];
		chan_label(ch, cl, sizeof cl);
		if (ch > 0 && (panel = ema_plot_add_panel(fig, cl, "FC")) < 0) {
			rc = panel;
			break;
		}
		if (ch == 0)
			rc = ema_plot_add_command(fig, 0, "set label 1 'x\\_s' at graph 0.01, graph 0.92");
		if (!rc)
			rc = ema_plot_add_series(fig, panel, NULL, x, y, n, EMA_PLOT_LINESPOINTS);
		if (!rc && d->logscale[0])
			rc = ema_plot_set_log(fig, panel, 1, 0);
		if (!rc && isfinite(xp))
			rc = ema_plot_add_vline(fig, panel, xp, ch == 0 ? "paper" : NULL);
	}
	if (!rc)
		rc = ema_plot_write(fig, dir, "fc");
	ema_plot_free(fig);
	fig = NULL;
	if (!rc)
		rc = ema_plot_create(&fig, "Exact harmonics P_1..P_3 of the acceleration, "
				     "normal (lines and points) and faulty (points)", xl, NULL, 900, 0);
	for (int ch = 0; !rc && ch < EMA_NDOF; ch++) {
		int panel = 0;
		chan_label(ch, cl, sizeof cl);
		if (ch > 0) {
			panel = ema_plot_add_panel(fig, cl, ch >= 6 ? "rad/s^2" : "m/s^2");
			if (panel < 0) {
				rc = panel;
				break;
			}
		} else {
			rc = ema_plot_add_command(fig, 0, "set label 1 'x\\_s' at graph 0.01, graph 0.92");
		}
		for (int c = 0; !rc && c < EMA_SWEEP_NCASE; c++)
			for (int h = 0; !rc && h < EMA_NHARM; h++) {
				for (size_t i = 0; i < n; i++)
					y[i] = res[i].status ? NAN : res[i].cs[c].P[ch][h];
				snprintf(lab, sizeof lab, "%s P_%d", ema_sweep_case_names[c], h + 1);
				rc = ema_plot_add_series(fig, panel, ch == 0 ? lab : NULL, x, y, n,
							 c ? EMA_PLOT_POINTS : EMA_PLOT_LINESPOINTS);
			}
		if (!rc)
			rc = ema_plot_set_log(fig, panel, d->logscale[0], 1);
		if (!rc && isfinite(xp))
			rc = ema_plot_add_vline(fig, panel, xp, ch == 0 ? "paper" : NULL);
	}
	if (!rc)
		rc = ema_plot_write(fig, dir, "harmonics");
	ema_plot_free(fig);
	free(x);
	free(y);
	return rc;
}

/* the cell edges of grid value j of n along key slot k: half-way to the
 * neighbours (geometric for a log key), the ends mirrored */
static void cell(const ema_sweep_design *d, int k, size_t j, size_t n,
		 size_t stride, double *lo, double *hi)
{
	const int lg = d->logscale[k];
	double v = d->num[j * stride * (size_t)d->nkeys + (size_t)k], a, b;

	a = j > 0 ? d->num[(j - 1) * stride * (size_t)d->nkeys + (size_t)k] : NAN;
	b = j + 1 < n ? d->num[(j + 1) * stride * (size_t)d->nkeys + (size_t)k] : NAN;
	if (isnan(a))
		a = lg ? v * v / b : 2 * v - b;
	if (isnan(b))
		b = lg ? v * v / a : 2 * v - a;
	*lo = lg ? sqrt(a * v) : 0.5 * (a + v);
	*hi = lg ? sqrt(v * b) : 0.5 * (v + b);
}

static int cmp_double(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;

	return (x > y) - (x < y);
}

static int heat_map(const char *dir, const ema_sweep_design *d,
		    const ema_sweep_result *res, int ch)
{
	const size_t n0 = d->nval[0], n1 = d->nval[1];
	char name[64], path[8600], xl[256], yl[256], cl[64];
	double m = 0, xp = paper_value(d, 0), yp = paper_value(d, 1), *mag;
	double x0, x1, y0, y1, t;
	size_t nfin = 0, nfail = 0;
	ema_out o;
	int rc;

	snprintf(name, sizeof name, "fc_map_%s", ema_channel_names[ch]);
	chan_label(ch, cl, sizeof cl);
	axis_label(d, 0, xl, sizeof xl);
	axis_label(d, 1, yl, sizeof yl);
	/* colour range: +-(95th percentile of |FC|), so that a few extreme
	 * points do not wash the map out (beyond it the colour saturates) */
	mag = malloc(d->npoints * sizeof *mag);
	if (!mag)
		return EMA_ERROR(EMA_ENOMEM, "sweep figures: out of memory");
	for (size_t i = 0; i < d->npoints; i++)
		if (!res[i].status && isfinite(res[i].fc[ch]))
			mag[nfin++] = fabs(res[i].fc[ch]);
	if (nfin) {
		qsort(mag, nfin, sizeof *mag, cmp_double);
		m = mag[(size_t)floor(0.95 * (double)(nfin - 1))];
	}
	free(mag);
	if (!(m > 0))
		m = 1;
	snprintf(path, sizeof path, "%s/%s.dat", dir, name);
	if ((rc = ema_out_open(&o, path)))
		return rc;
	fprintf(o.f, "# FC of %s per grid point, one cell each: %s, %s, cell x_lo, x_hi, "
		"y_lo, y_hi, fc\n# index 0: the points that ran; index 1: the failed ones "
		"(fc NaN)\n", ema_channel_names[ch], d->keys[0], d->keys[1]);
	for (int pass = 0; pass < 2; pass++) {
		size_t rows = 0;
		if (pass)
			fprintf(o.f, "\n\n");
		for (size_t a = 0; a < n0; a++)
			for (size_t b = 0; b < n1; b++) {
				size_t i = a * n1 + b;
				double v = res[i].status ? NAN : res[i].fc[ch];
				if ((pass == 0) != (isfinite(v) != 0))
					continue;
				cell(d, 0, a, n0, n1, &x0, &x1);
				cell(d, 1, b, n1, 1, &y0, &y1);
				fprintf(o.f, "%.17g %.17g %.17g %.17g %.17g %.17g ",
					d->num[2 * i], d->num[2 * i + 1], x0, x1, y0, y1);
				if (isfinite(v))
					fprintf(o.f, "%.17g\n", v);
				else
					fprintf(o.f, "NaN\n");
				rows++;
				nfail += pass;
			}
		if (!rows)	/* keep the block (gnuplot's index) */
			fprintf(o.f, "NaN NaN NaN NaN NaN NaN NaN\n");
	}
	if ((rc = ema_out_commit(&o))) {
		ema_out_abort(&o);
		return rc;
	}
	snprintf(path, sizeof path, "%s/%s.gp", dir, name);
	if ((rc = ema_out_open(&o, path)))
		return rc;
	fprintf(o.f, "# %s.gp - written by emaref sweep; `gnuplot %s.gp` redraws %s.svg\n"
		"set terminal svg size 860,620 dynamic enhanced font 'sans,11'\n"
		"if (exists(\"emaref_output\")) { set output emaref_output } "
		"else { set output '%s.svg' }\n"
		"if (!exists(\"emaref_data\")) emaref_data = '%s.dat'\n"
		"set title 'Fault characteristic FC (Eq. 34) of %s (colour saturates beyond "
		"|FC| = %.3g; grey: failed point)'\n"
		"set xlabel '%s'\nset ylabel '%s'\nset cblabel 'FC'\n"
		"set palette defined (-1 '#2166ac', 0 '#f7f7f7', 1 '#b2182b')\n"
		"set cbrange [%.17g:%.17g]\nset datafile missing 'NaN'\n"
		"set key off\nset tics out\nset style fill solid 1.0 noborder\n",
		name, name, name, name, name, cl, m, xl, yl, -m, m);
	if (d->logscale[0])
		fprintf(o.f, "set logscale x\n");
	if (d->logscale[1])
		fprintf(o.f, "set logscale y\n");
	if (isfinite(xp) && isfinite(yp))
		fprintf(o.f, "set label 1 'paper' at %.17g,%.17g front point pt 7 ps 1.5 "
			"lc rgb 'black' offset 1,0.6\n", xp, yp);
	cell(d, 0, 0, n0, n1, &x0, &t);
	cell(d, 0, n0 - 1, n0, n1, &t, &x1);
	cell(d, 1, 0, n1, 1, &y0, &t);
	cell(d, 1, n1 - 1, n1, 1, &t, &y1);
	fprintf(o.f, "set xrange [%.17g:%.17g]\nset yrange [%.17g:%.17g]\n"
		"plot emaref_data index 0 using 1:2:3:4:5:6:7 with boxxyerror fc palette, \\\n"
		"     emaref_data index 1 using 1:2:3:4:5:6 with boxxyerror fc rgb '#aaaaaa', \\\n"
		"     emaref_data index 0 using 1:2 with points pt 1 ps 0.4 lc rgb '#555555'\n",
		x0, x1, y0, y1);
	(void)nfail;
	if ((rc = ema_out_commit(&o))) {
		ema_out_abort(&o);
		return rc;
	}
	return ema_plot_draw(NULL, dir, name);	/* the .svg (ema_plot.h) */
}

int ema_sweep_figures(const char *dir, const ema_sweep_design *d,
		      const ema_sweep_settings *s, const ema_sweep_result *res)
{
	char fdir[4200];
	int rc;

	if (d->file[0] || (s->cases & 3) != 3 || d->nkeys > 2 ||
	    !d->numeric[0] || (d->nkeys == 2 && !d->numeric[1]))
		return EMA_OK;	/* no figure for this design (ema_sweep.h) */
	if ((rc = ema_path_join(fdir, sizeof fdir, dir, "figures")) ||
	    (rc = ema_mkdir_p(fdir)))
		return rc;
	if (d->nkeys == 1)
		return d->npoints >= 2 ? lines_figures(fdir, d, res) : EMA_OK;
	if (d->nval[0] < 2 || d->nval[1] < 2)
		return EMA_OK;
	for (int ch = 0; ch < EMA_NDOF; ch++)
		if ((rc = heat_map(fdir, d, res, ch)))
			return rc;
	return EMA_OK;
}
