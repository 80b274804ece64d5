/* ema_plot_gp.c - the .dat and .gp files of a figure (see ema_plot.h and
 * ema_plot_priv.h): every series or bar chart as one data block of the
 * .dat (blocks separated by two blank lines, addressed by gnuplot's
 * `index`), and a self-contained gnuplot script drawing them, stacked
 * panels in a multiplot layout with zero spacing.  Text is escaped so that
 * no label can end the script's string or line.
 *
 * References: gnuplot 5.4 manual: "multiplot" (layout, margins, spacing),
 * "histograms" (clustered), "svg" terminal, "exists".
 */
#include "ema_plot_priv.h"
#include "ema_io.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* gnuplot single-quoted string: '' stands for ', control chars -> ' '. */
static void put_quoted(FILE *f, const char *s)
{
	fputc('\'', f);
	for (; s && *s; s++) {
		unsigned char c = (unsigned char)*s;
		if (c == '\'')
			fputs("''", f);
		else if (c < 0x20 || c == 0x7f)
			fputc(' ', f);
		else
			fputc(c, f);
	}
	fputc('\'', f);
}

/* A category for a data file: double-quoted, without " or control chars. */
static void put_datastr(FILE *f, const char *s)
{
	fputc('"', f);
	for (; s && *s; s++) {
		unsigned char c = (unsigned char)*s;
		fputc(c == '"' ? '\'' : (c < 0x20 || c == 0x7f) ? ' ' : c, f);
	}
	fputc('"', f);
}

static void put_num(FILE *f, double v)
{
	if (isfinite(v))
		fprintf(f, "%.17g", v);
	else
		fputs("NaN", f);
}

/* Label text for a comment line of the .dat. */
static void put_comment(FILE *f, const char *s)
{
	for (; s && *s; s++)
		fputc((unsigned char)*s < 0x20 ? ' ' : *s, f);
}

static const char *style_name(enum ema_plot_style s)
{
	switch (s) {
	case EMA_PLOT_POINTS: return "points pt 7 ps 0.5";
	case EMA_PLOT_LINESPOINTS: return "linespoints pt 7 ps 0.5 lw 1.2";
	case EMA_PLOT_IMPULSES: return "impulses lw 1.5";
	case EMA_PLOT_BOXES: return "boxes";
	case EMA_PLOT_STEPS: return "steps lw 1.2";
	default: return "lines lw 1.2";
	}
}

int ema_plot_write_dat(const ema_plot *fig, const char *path, const char *name)
{
	ema_out o;
	size_t block = 0;
	int rc = ema_out_open(&o, path);

	if (rc)
		return rc;
	fprintf(o.f, "# %s.dat - data of figure '", name);
	put_comment(o.f, fig->title);
	fprintf(o.f, "', written by emaref (validation/output/ema_plot.c).\n"
		"# Blocks are separated by two blank lines; %s.gp reads "
		"block k with `index k`.\n# NaN marks a missing value.\n", name);
	for (size_t i = 0; i < fig->np; i++) {
		const struct panel *p = &fig->p[i];

		if (p->kind == PANEL_BARS) {
			if (block++)
				fputs("\n\n", o.f);
			fprintf(o.f, "# block %zu: panel %zu, bar chart; "
				"columns: category", block - 1, i);
			for (size_t g = 0; g < p->ngroups; g++) {
				fputs(" | ", o.f);
				put_comment(o.f, p->groups[g]);
			}
			fputc('\n', o.f);
			for (size_t c = 0; c < p->ncat; c++) {
				put_datastr(o.f, p->cats[c]);
				for (size_t g = 0; g < p->ngroups; g++) {
					fputc(' ', o.f);
					put_num(o.f, p->vals[c * p->ngroups + g]);
				}
				fputc('\n', o.f);
			}
			continue;
		}
		for (size_t k = 0; k < p->ns; k++) {
			const struct series *s = &p->s[k];

			if (block++)
				fputs("\n\n", o.f);
			fprintf(o.f, "# block %zu: panel %zu, series '",
				block - 1, i);
			put_comment(o.f, s->label);
			fputs("'; columns: x (", o.f);
			put_comment(o.f, fig->xlabel);
			fputs(") y (", o.f);
			put_comment(o.f, p->ylabel);
			fputs(")\n", o.f);
			for (size_t j = 0; j < s->n; j++) {
				put_num(o.f, s->x[j]);
				fputc(' ', o.f);
				put_num(o.f, s->y[j]);
				fputc('\n', o.f);
			}
		}
	}
	return ema_out_commit(&o);
}

/* x range shared by the stacked xy panels: the data's, or the user's. */
static int shared_xrange(const ema_plot *fig, double *lo, double *hi)
{
	int any = 0;

	if (fig->has_xrange) {
		*lo = fig->xlo;
		*hi = fig->xhi;
		return 1;
	}
	*lo = INFINITY;
	*hi = -INFINITY;
	for (size_t i = 0; i < fig->np; i++)
		for (size_t k = 0; k < fig->p[i].ns; k++)
			for (size_t j = 0; j < fig->p[i].s[k].n; j++) {
				double x = fig->p[i].s[k].x[j];
				if (!isfinite(x) || (fig->logx && x <= 0))
					continue;
				if (x < *lo)
					*lo = x;
				if (x > *hi)
					*hi = x;
				any = 1;
			}
	return any && *lo < *hi;
}

/* 1 if both xy panels have the same series labels in the same order */
static int same_labels(const struct panel *a, const struct panel *b)
{
	if (a->kind != PANEL_XY || b->kind != PANEL_XY || a->ns != b->ns)
		return 0;
	for (size_t k = 0; k < a->ns; k++) {
		const char *x = a->s[k].label, *y = b->s[k].label;
		if ((x == NULL) != (y == NULL) || (x && strcmp(x, y) != 0))
			return 0;
	}
	return 1;
}

static void write_panel(const ema_plot *fig, FILE *f, size_t i, size_t *block, int have_x, double xlo,
			double xhi)
{
	const struct panel *p = &fig->p[i];
	int bottom = i + 1 == fig->np;
	int stacked = fig->np > 1;

	fprintf(f, "\n# ---- panel %zu%s\n", i, p->kind == PANEL_BARS ?
		" (bar chart)" : "");
	fputs("unset arrow\nunset label\nunset logscale\n"
	      "set autoscale\nset style data lines\n", f);
	if (p->title) {
		fputs("set label ", f);
		put_quoted(f, p->title);
		fputs(" at graph 0.02, graph 0.88 left front\n", f);
	}
	if (p->ylabel) {
		fputs("set ylabel ", f);
		put_quoted(f, p->ylabel);
		fputc('\n', f);
	} else {
		fputs("unset ylabel\n", f);
	}
	if (p->has_yrange)
		fprintf(f, "set yrange [%.17g:%.17g]\n", p->ylo, p->yhi);
	if (p->logy)
		fputs("set logscale y\n", f);

	if (p->kind == PANEL_BARS) {
		if (fig->xlabel && (bottom || !stacked)) {
			fputs("set xlabel ", f);
			put_quoted(f, fig->xlabel);
			fputc('\n', f);
		} else {
			fputs("unset xlabel\n", f);
		}
		fputs("set format x '%g'\nset xtics nomirror\n"
		      "set style histogram clustered gap 1\n"
		      "set style fill solid 0.85 border -1\n"
		      "set boxwidth 0.9 relative\nset xzeroaxis lt -1\n", f);
		for (size_t c = 0; c < p->ncmd; c++)
			fprintf(f, "%s\n", p->cmd[c]);
		for (size_t g = 0; g < p->ngroups; g++) {
			fprintf(f, "%semaref_data index %zu using %zu%s with "
				"histograms title ", g ? ", \\\n     " : "plot ",
				*block, g + 2, g ? "" : ":xtic(1)");
			put_quoted(f, p->groups[g]);
		}
		fputs("\nset xzeroaxis lt 0\nset style fill empty\n", f);
		(*block)++;
		return;
	}

	if (have_x)
		fprintf(f, "set xrange [%.17g:%.17g]\n", xlo, xhi);
	if (fig->logx)
		fputs("set logscale x\n", f);
	fputs("set xtics mirror\n", f);
	if (stacked && !bottom) {
		fputs("set format x ''\nunset xlabel\n", f);
	} else {
		fputs("set format x '%g'\n", f);
		if (fig->xlabel) {
			fputs("set xlabel ", f);
			put_quoted(f, fig->xlabel);
			fputc('\n', f);
		} else {
			fputs("unset xlabel\n", f);
		}
	}
	for (size_t k = 0; k < p->nm; k++) {
		fprintf(f, "set arrow from first %.17g, graph 0 to first %.17g, "
			"graph 1 nohead dashtype 2 lc rgb '#808080' back\n",
			p->m[k].x, p->m[k].x);
		if (p->m[k].label) {
			fputs("set label ", f);
			put_quoted(f, p->m[k].label);
			fprintf(f, " at first %.17g, graph 0.98 right rotate by "
				"90 offset character -0.4, 0 "
				"textcolor rgb '#606060' front\n", p->m[k].x);
		}
	}
	/* stacked panels repeating the first panel's series: one key */
	fputs(i > 0 && same_labels(&fig->p[0], p) ? "unset key\n" :
	      "set key\n", f);
	for (size_t c = 0; c < p->ncmd; c++)
		fprintf(f, "%s\n", p->cmd[c]);
	if (p->ns == 0) {
		/* an empty panel still takes its place in the layout */
		fputs("set xzeroaxis\nplot NaN notitle\n", f);
		return;
	}
	for (size_t k = 0; k < p->ns; k++) {
		const struct series *s = &p->s[k];

		fprintf(f, "%semaref_data index %zu using 1:2 with %s ",
			k ? ", \\\n     " : "plot ", *block,
			style_name(s->style));
		if (s->label) {
			fputs("title ", f);
			put_quoted(f, s->label);
		} else {
			fputs("notitle", f);
		}
		(*block)++;
	}
	fputc('\n', f);
}

int ema_plot_write_gp(const ema_plot *fig, const char *path, const char *name,
		    int w, int h)
{
	ema_out o;
	double xlo = 0, xhi = 0;
	int have_x = shared_xrange(fig, &xlo, &xhi);
	size_t block = 0;
	int rc = ema_out_open(&o, path);

	if (rc)
		return rc;
	fprintf(o.f,
		"# %s.gp - gnuplot script of figure '", name);
	put_comment(o.f, fig->title);
	fprintf(o.f, "', written by emaref\n"
		"# (validation/output/ema_plot.c).  Self-contained: restyle and "
		"rerun with\n#     gnuplot %s.gp\n"
		"# in this directory; it reads %s.dat and writes %s.svg.\n"
		"# (emaref itself runs it with -e \"emaref_output='...'\" to "
		"write a temporary\n# that is renamed onto %s.svg when "
		"complete.)\n\n", name, name, name, name);
	fprintf(o.f, "set terminal svg size %d,%d dynamic enhanced font "
		"'sans,11'\n", w, h);
	fprintf(o.f, "if (exists(\"emaref_output\")) { set output "
		"emaref_output } else { set output '%s.svg' }\n", name);
	/* emaref runs it on the pending temporary of the .dat (ema_io.h) */
	fprintf(o.f, "if (!exists(\"emaref_data\")) emaref_data = '%s.dat'\n", name);
	fputs("set datafile missing 'NaN'\nset encoding utf8\n"
	      "set grid lc rgb '#d8d8d8'\nset key top right noopaque\n"
	      "set tics nomirror\nset border 3\n", o.f);
	for (size_t c = 0; c < fig->ncmd; c++)
		fprintf(o.f, "%s\n", fig->cmd[c]);
	if (fig->np > 1) {
		/* stacked panels, no vertical gap: they share x */
		fprintf(o.f, "set multiplot layout %zu,1 margins 0.10,0.97,"
			"%.3f,%.3f spacing 0,0.03", fig->np,
			60.0 / h, fig->title ? 1 - 40.0 / h : 1 - 15.0 / h);
		if (fig->title) {
			fputs(" title ", o.f);
			put_quoted(o.f, fig->title);
		}
		fputc('\n', o.f);
	} else if (fig->title) {
		fputs("set title ", o.f);
		put_quoted(o.f, fig->title);
		fputc('\n', o.f);
	}
	for (size_t i = 0; i < fig->np; i++)
		write_panel(fig, o.f, i, &block, have_x, xlo, xhi);
	if (fig->np > 1)
		fputs("unset multiplot\n", o.f);
	fputs("unset output\n", o.f);
	return ema_out_commit(&o);
}
