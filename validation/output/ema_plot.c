/* ema_plot.c - gnuplot figure writer (see ema_plot.h).
 *
 * Method: the figure is kept as data (panels, series, markers, bars) and
 * written out at ema_plot_write() time: one .dat with one block per series
 * or bar chart (blocks separated by two blank lines, addressed by gnuplot's
 * `index`), one .gp that draws them (multiplot layout with zero spacing
 * for stacked panels), and the .svg from a gnuplot child process.  The
 * child is started with fork/execvp, its working directory set with
 * chdir(), stdin and stdout on /dev/null and stderr on a pipe whose first
 * lines go into the error message.
 *
 * References: gnuplot 5.4 manual: "multiplot" (layout, margins, spacing),
 * "histograms" (clustered), "svg" terminal, "exists".
 */
#include "ema_plot.h"
#include "ema_error.h"
#include "ema_io.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#define DEFAULT_W 800
#define DEFAULT_H1 300		/* one panel */
#define DEFAULT_HPANEL 200	/* each further panel */
#define MAX_NAME 200
#define ERRBUF 1024

struct series {
	char *label;
	double *x, *y;
	size_t n;
	enum ema_plot_style style;
};

struct marker {
	double x;
	char *label;
};

enum { PANEL_XY = 0, PANEL_BARS = 1 };

struct panel {
	char *title, *ylabel;
	int kind, logy;
	int has_yrange;
	double ylo, yhi;
	struct series *s;
	size_t ns, scap;
	struct marker *m;
	size_t nm, mcap;
	char **cmd;
	size_t ncmd, ccap;
	/* bars */
	char **cats, **groups;
	size_t ncat, ngroups;
	double *vals;
};

struct ema_plot {
	char *title, *xlabel, *program;
	int width, height, logx;
	int has_xrange;
	double xlo, xhi;
	struct panel *p;
	size_t np, pcap;
	char **cmd;		/* preamble commands */
	size_t ncmd, ccap;
};

/* ---- small helpers ---------------------------------------------------- */

static char *dupstr(const char *s)
{
	char *d;
	size_t n;

	if (!s || !*s)
		return NULL;
	n = strlen(s) + 1;
	d = malloc(n);
	if (d)
		memcpy(d, s, n);
	return d;
}

/* dupstr that reports ENOMEM: 0 on success (NULL for an empty source). */
static int dup_into(char **dst, const char *s)
{
	char *d = dupstr(s);

	if (s && *s && !d)
		return EMA_ERROR(EMA_ENOMEM, "out of memory copying a figure "
				 "label");
	free(*dst);
	*dst = d;
	return EMA_OK;
}

/* Grow an array of elements of size sz to hold n + 1. */
static int grow(void **a, size_t *cap, size_t n, size_t sz)
{
	void *b;
	size_t c;

	if (n < *cap)
		return EMA_OK;
	c = *cap ? 2 * *cap : 4;
	b = realloc(*a, c * sz);
	if (!b)
		return EMA_ERROR(EMA_ENOMEM, "out of memory growing a figure");
	*a = b;
	*cap = c;
	return EMA_OK;
}

static int push_cmd(char ***cmd, size_t *n, size_t *cap, const char *s)
{
	int rc;
	char *d;

	if (!s || !*s)
		return EMA_ERROR(EMA_ECONFIG, "empty gnuplot command");
	if (strpbrk(s, "\n\r"))
		return EMA_ERROR(EMA_ECONFIG, "gnuplot command \"%s\" must be "
				 "one line", s);
	if ((rc = grow((void **)cmd, cap, *n, sizeof **cmd)))
		return rc;
	if (!(d = dupstr(s)))
		return EMA_ERROR(EMA_ENOMEM, "out of memory");
	(*cmd)[(*n)++] = d;
	return EMA_OK;
}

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

static int check_panel(const ema_plot *fig, int panel, int allow_all)
{
	if (allow_all && panel == -1)
		return EMA_OK;
	if (panel < 0 || (size_t)panel >= fig->np)
		return EMA_ERROR(EMA_ECONFIG, "figure has %zu panel(s); panel "
				 "%d does not exist", fig->np, panel);
	return EMA_OK;
}

/* ---- building ---------------------------------------------------------- */

static void panel_clear(struct panel *p)
{
	for (size_t i = 0; i < p->ns; i++) {
		free(p->s[i].label);
		free(p->s[i].x);
		free(p->s[i].y);
	}
	free(p->s);
	for (size_t i = 0; i < p->nm; i++)
		free(p->m[i].label);
	free(p->m);
	for (size_t i = 0; i < p->ncmd; i++)
		free(p->cmd[i]);
	free(p->cmd);
	for (size_t i = 0; i < p->ncat; i++)
		free(p->cats[i]);
	free(p->cats);
	for (size_t i = 0; i < p->ngroups; i++)
		free(p->groups[i]);
	free(p->groups);
	free(p->vals);
	free(p->title);
	free(p->ylabel);
}

void ema_plot_free(ema_plot *fig)
{
	if (!fig)
		return;
	for (size_t i = 0; i < fig->np; i++)
		panel_clear(&fig->p[i]);
	free(fig->p);
	for (size_t i = 0; i < fig->ncmd; i++)
		free(fig->cmd[i]);
	free(fig->cmd);
	free(fig->title);
	free(fig->xlabel);
	free(fig->program);
	free(fig);
}

int ema_plot_add_panel(ema_plot *fig, const char *title, const char *ylabel)
{
	struct panel *p;
	int rc;

	if ((rc = grow((void **)&fig->p, &fig->pcap, fig->np, sizeof *fig->p)))
		return rc;
	p = &fig->p[fig->np];
	memset(p, 0, sizeof *p);
	fig->np++;
	if ((rc = dup_into(&p->title, title)) ||
	    (rc = dup_into(&p->ylabel, ylabel)))
		return rc;	/* the panel stays, empty, and is freed later */
	return (int)(fig->np - 1);
}

int ema_plot_create(ema_plot **out, const char *title, const char *xlabel,
		    const char *ylabel, int width, int height)
{
	ema_plot *fig;
	int rc;

	*out = NULL;
	if (width < 0 || height < 0 || width > 20000 || height > 20000)
		return EMA_ERROR(EMA_ECONFIG, "figure size %d x %d pixels must "
				 "be between 0 (default) and 20000", width,
				 height);
	fig = calloc(1, sizeof *fig);
	if (!fig)
		return EMA_ERROR(EMA_ENOMEM, "out of memory creating a figure");
	fig->width = width;
	fig->height = height;
	if ((rc = dup_into(&fig->title, title)) ||
	    (rc = dup_into(&fig->xlabel, xlabel)) ||
	    (rc = ema_plot_add_panel(fig, NULL, ylabel)) < 0) {
		ema_plot_free(fig);
		return rc;
	}
	*out = fig;
	return EMA_OK;
}

size_t ema_plot_npanels(const ema_plot *fig) { return fig->np; }

int ema_plot_set_log(ema_plot *fig, int panel, int logx, int logy)
{
	int rc = check_panel(fig, panel, 1);

	if (rc)
		return rc;
	fig->logx = logx != 0;
	for (size_t i = 0; i < fig->np; i++)
		if (panel == -1 || (size_t)panel == i)
			fig->p[i].logy = logy != 0;
	return EMA_OK;
}

static int check_range(const char *axis, double lo, double hi)
{
	if (!(isfinite(lo) && isfinite(hi) && lo < hi))
		return EMA_ERROR(EMA_ECONFIG, "%s range [%.17g, %.17g] must be "
				 "finite with lo < hi", axis, lo, hi);
	return EMA_OK;
}

int ema_plot_set_xrange(ema_plot *fig, double lo, double hi)
{
	int rc = check_range("x", lo, hi);

	if (rc)
		return rc;
	fig->has_xrange = 1;
	fig->xlo = lo;
	fig->xhi = hi;
	return EMA_OK;
}

int ema_plot_set_yrange(ema_plot *fig, int panel, double lo, double hi)
{
	int rc = check_panel(fig, panel, 0);

	if (rc || (rc = check_range("y", lo, hi)))
		return rc;
	fig->p[panel].has_yrange = 1;
	fig->p[panel].ylo = lo;
	fig->p[panel].yhi = hi;
	return EMA_OK;
}

int ema_plot_add_series(ema_plot *fig, int panel, const char *label,
			const double *x, const double *y, size_t n,
			enum ema_plot_style style)
{
	struct panel *p;
	struct series *s;
	int rc = check_panel(fig, panel, 0);

	if (rc)
		return rc;
	p = &fig->p[panel];
	if (p->kind == PANEL_BARS)
		return EMA_ERROR(EMA_ECONFIG, "panel %d is a bar chart; series "
				 "go into an xy panel", panel);
	if (n == 0 || !x || !y)
		return EMA_ERROR(EMA_ECONFIG, "series '%s' has no points",
				 label ? label : "");
	if ((int)style < EMA_PLOT_LINES || style > EMA_PLOT_STEPS)
		return EMA_ERROR(EMA_ECONFIG, "series style %d is not an "
				 "ema_plot_style", (int)style);
	if ((rc = grow((void **)&p->s, &p->scap, p->ns, sizeof *p->s)))
		return rc;
	s = &p->s[p->ns];
	memset(s, 0, sizeof *s);
	s->x = malloc(n * sizeof *s->x);
	s->y = malloc(n * sizeof *s->y);
	if (!s->x || !s->y || (rc = dup_into(&s->label, label))) {
		free(s->x);
		free(s->y);
		free(s->label);
		return EMA_ERROR(EMA_ENOMEM, "out of memory copying a series "
				 "of %zu points", n);
	}
	memcpy(s->x, x, n * sizeof *x);
	memcpy(s->y, y, n * sizeof *y);
	s->n = n;
	s->style = style;
	p->ns++;
	return EMA_OK;
}

static int add_marker(struct panel *p, double x, const char *label)
{
	int rc;

	if ((rc = grow((void **)&p->m, &p->mcap, p->nm, sizeof *p->m)))
		return rc;
	p->m[p->nm].x = x;
	p->m[p->nm].label = NULL;
	if ((rc = dup_into(&p->m[p->nm].label, label)))
		return rc;
	p->nm++;
	return EMA_OK;
}

int ema_plot_add_vline(ema_plot *fig, int panel, double x, const char *label)
{
	int rc = check_panel(fig, panel, 1);

	if (rc)
		return rc;
	if (!isfinite(x))
		return EMA_ERROR(EMA_ECONFIG, "marker '%s' at x = %.17g: x must "
				 "be finite", label ? label : "", x);
	if (panel >= 0 && fig->p[panel].kind == PANEL_BARS)
		return EMA_ERROR(EMA_ECONFIG, "panel %d is a bar chart; markers "
				 "go into an xy panel", panel);
	for (size_t i = 0; i < fig->np; i++)
		if ((panel == -1 && fig->p[i].kind == PANEL_XY) ||
		    (size_t)panel == i)
			if ((rc = add_marker(&fig->p[i], x, label)))
				return rc;
	return EMA_OK;
}

int ema_plot_add_vlines(ema_plot *fig, int panel, const double *x,
			const char *const *labels, size_t n)
{
	int rc;

	for (size_t i = 0; i < n; i++)
		if ((rc = ema_plot_add_vline(fig, panel, x[i],
					     labels ? labels[i] : NULL)))
			return rc;
	return EMA_OK;
}

static char **dup_list(const char *const *s, size_t n)
{
	char **d = calloc(n, sizeof *d);

	if (!d)
		return NULL;
	for (size_t i = 0; i < n; i++) {
		const char *src = s[i] ? s[i] : "";
		size_t len = strlen(src) + 1;
		d[i] = malloc(len);
		if (!d[i]) {
			for (size_t j = 0; j < i; j++)
				free(d[j]);
			free(d);
			return NULL;
		}
		memcpy(d[i], src, len);
	}
	return d;
}

int ema_plot_set_bars(ema_plot *fig, int panel, const char *const *categories,
		      size_t ncat, const char *const *groups, size_t ngroups,
		      const double *values)
{
	struct panel *p;
	char **c, **g;
	double *v;
	int rc = check_panel(fig, panel, 0);

	if (rc)
		return rc;
	p = &fig->p[panel];
	if (p->ns > 0 || p->nm > 0)
		return EMA_ERROR(EMA_ECONFIG, "panel %d already holds series "
				 "or markers; a bar chart needs its own panel",
				 panel);
	if (ncat == 0 || ngroups == 0 || !categories || !groups || !values)
		return EMA_ERROR(EMA_ECONFIG, "bar chart needs at least one "
				 "category and one group (got %zu x %zu)",
				 ncat, ngroups);
	c = dup_list(categories, ncat);
	g = dup_list(groups, ngroups);
	v = malloc(ncat * ngroups * sizeof *v);
	if (!c || !g || !v) {
		for (size_t i = 0; c && i < ncat; i++)
			free(c[i]);
		for (size_t i = 0; g && i < ngroups; i++)
			free(g[i]);
		free(c);
		free(g);
		free(v);
		return EMA_ERROR(EMA_ENOMEM, "out of memory copying a bar "
				 "chart");
	}
	memcpy(v, values, ncat * ngroups * sizeof *v);
	for (size_t i = 0; i < p->ncat; i++)
		free(p->cats[i]);
	for (size_t i = 0; i < p->ngroups; i++)
		free(p->groups[i]);
	free(p->cats);
	free(p->groups);
	free(p->vals);
	p->cats = c;
	p->groups = g;
	p->vals = v;
	p->ncat = ncat;
	p->ngroups = ngroups;
	p->kind = PANEL_BARS;
	return EMA_OK;
}

int ema_plot_add_command(ema_plot *fig, int panel, const char *cmd)
{
	int rc = check_panel(fig, panel, 1);

	if (rc)
		return rc;
	if (panel == -1)
		return push_cmd(&fig->cmd, &fig->ncmd, &fig->ccap, cmd);
	return push_cmd(&fig->p[panel].cmd, &fig->p[panel].ncmd,
			&fig->p[panel].ccap, cmd);
}

int ema_plot_set_program(ema_plot *fig, const char *program)
{
	if (!program || !*program)
		return EMA_ERROR(EMA_ECONFIG, "gnuplot program name is empty");
	return dup_into(&fig->program, program);
}

static const char *program_of(const ema_plot *fig)
{
	const char *e;

	if (fig->program)
		return fig->program;
	e = getenv("EMAREF_GNUPLOT");
	return e && *e ? e : "gnuplot";
}

/* ---- writing ----------------------------------------------------------- */

static int check_name(const char *name)
{
	size_t n = name ? strlen(name) : 0;

	if (n == 0 || n > MAX_NAME || name[0] == '.')
		goto bad;
	for (size_t i = 0; i < n; i++) {
		char c = name[i];
		if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
		      (c >= '0' && c <= '9') || c == '_' || c == '-' ||
		      c == '.'))
			goto bad;
	}
	return EMA_OK;
bad:
	return EMA_ERROR(EMA_ECONFIG, "figure name '%s' must be 1 to %d "
			 "letters, digits, '_', '-' or '.', not starting with "
			 "'.'", name ? name : "(null)", MAX_NAME);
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

static int write_dat(const ema_plot *fig, const char *path, const char *name)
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

static void write_panel(const ema_plot *fig, FILE *f, const char *name,
			size_t i, size_t *block, int have_x, double xlo,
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
			fprintf(f, "%s'%s.dat' index %zu using %zu%s with "
				"histograms title ", g ? ", \\\n     " : "plot ",
				name, *block, g + 2, g ? "" : ":xtic(1)");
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
				"90 offset character -0.4, 0 font ',9' "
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

		fprintf(f, "%s'%s.dat' index %zu using 1:2 with %s ",
			k ? ", \\\n     " : "plot ", name, *block,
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

static int write_gp(const ema_plot *fig, const char *path, const char *name,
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
		write_panel(fig, o.f, name, i, &block, have_x, xlo, xhi);
	if (fig->np > 1)
		fputs("unset multiplot\n", o.f);
	fputs("unset output\n", o.f);
	return ema_out_commit(&o);
}

int ema_plot_have_gnuplot(const ema_plot *fig)
{
	const char *prog = program_of(fig);
	const char *path;
	char buf[4096];

	if (strchr(prog, '/'))
		return access(prog, X_OK) == 0;
	path = getenv("PATH");
	if (!path || !*path)
		path = "/usr/bin:/bin";
	while (*path) {
		const char *end = strchr(path, ':');
		size_t n = end ? (size_t)(end - path) : strlen(path);
		struct stat st;

		if (n == 0)	/* an empty PATH element is the working dir */
			snprintf(buf, sizeof buf, "./%s", prog);
		else
			snprintf(buf, sizeof buf, "%.*s/%s", (int)n, path, prog);
		if (stat(buf, &st) == 0 && S_ISREG(st.st_mode) &&
		    access(buf, X_OK) == 0)
			return 1;
		path += n;
		if (*path == ':')
			path++;
	}
	return 0;
}

/* Run prog -e "emaref_output='tmpname'" script in dir.  Returns the
 * child's exit status (127: could not exec), or -1 if it could not be
 * started; err receives the start of its stderr. */
static int run_gnuplot(const char *prog, const char *dir, const char *expr,
		       const char *script, char *err, size_t nerr)
{
	int fd[2];
	pid_t pid;
	size_t len = 0;
	int st;

	err[0] = '\0';
	if (pipe(fd) != 0)
		return -1;
	fflush(NULL);
	pid = fork();
	if (pid < 0) {
		close(fd[0]);
		close(fd[1]);
		return -1;
	}
	if (pid == 0) {
		int null = open("/dev/null", O_RDWR);
		char *argv[5];

		if (null >= 0) {
			dup2(null, 0);
			dup2(null, 1);
		}
		dup2(fd[1], 2);
		close(fd[0]);
		close(fd[1]);
		if (chdir(dir) != 0)
			_exit(126);
		argv[0] = (char *)prog;
		argv[1] = (char *)"-e";
		argv[2] = (char *)expr;
		argv[3] = (char *)script;
		argv[4] = NULL;
		execvp(prog, argv);
		_exit(127);
	}
	close(fd[1]);
	for (;;) {
		char sink[512];
		ssize_t r;

		if (len + 1 < nerr)
			r = read(fd[0], err + len, nerr - 1 - len);
		else
			r = read(fd[0], sink, sizeof sink);
		if (r < 0 && errno == EINTR)
			continue;
		if (r <= 0)
			break;
		if (len + 1 < nerr)
			len += (size_t)r;
	}
	err[len] = '\0';
	close(fd[0]);
	while (waitpid(pid, &st, 0) < 0)
		if (errno != EINTR)
			return -1;
	if (!WIFEXITED(st))
		return -1;
	return WEXITSTATUS(st);
}

/* 1 if the file at path begins like an SVG document and is closed. */
static int svg_complete(const char *path)
{
	FILE *f = fopen(path, "rb");
	char head[8], tail[4096];
	long n;
	size_t r;
	int ok = 0;

	if (!f)
		return 0;
	r = fread(head, 1, 5, f);
	head[r] = '\0';
	if (strncmp(head, "<?xml", 5) == 0 || strncmp(head, "<svg", 4) == 0) {
		fseek(f, 0, SEEK_END);
		n = ftell(f);
		fseek(f, n > (long)sizeof tail - 1 ?
		      n - (long)sizeof tail + 1 : 0, SEEK_SET);
		r = fread(tail, 1, sizeof tail - 1, f);
		tail[r] = '\0';
		ok = strstr(tail, "</svg>") != NULL;
	}
	fclose(f);
	return ok;
}

/* Collapse gnuplot's stderr into one line for the message. */
static void one_line(char *s)
{
	for (char *p = s; *p; p++)
		if (*p == '\n' || *p == '\r' || *p == '\t')
			*p = ' ';
}

/* dir + "/" + name + ext */
static int join_ext(char *buf, size_t n, const char *dir, const char *name,
		    const char *ext)
{
	char base[MAX_NAME + 16];

	snprintf(base, sizeof base, "%s%s", name, ext);
	return ema_path_join(buf, n, dir, base);
}

int ema_plot_write(const ema_plot *fig, const char *dir, const char *name)
{
	char dat[4096], gp[4096], svg[4096], tmp[4096], tmpname[MAX_NAME + 40];
	char expr[400], script[300], err[ERRBUF];
	const char *prog = program_of(fig);
	int w, h, rc, st;
	size_t nseries = 0;

	if ((rc = check_name(name)))
		return rc;
	for (size_t i = 0; i < fig->np; i++)
		nseries += fig->p[i].ns + fig->p[i].ncat;
	if (nseries == 0)
		return EMA_ERROR(EMA_ECONFIG, "figure '%s' has no data (add a "
				 "series or bars)", name);
	w = fig->width ? fig->width : DEFAULT_W;
	h = fig->height ? fig->height :
		DEFAULT_H1 + DEFAULT_HPANEL * (int)(fig->np - 1);
	snprintf(tmpname, sizeof tmpname, "%s.svg.tmp.%ld", name,
		 (long)getpid());
	snprintf(script, sizeof script, "%s.gp", name);
	snprintf(expr, sizeof expr, "emaref_output='%s'", tmpname);
	if ((rc = ema_mkdir_p(dir)))
		return rc;
	if ((rc = join_ext(dat, sizeof dat, dir, name, ".dat")) ||
	    (rc = join_ext(gp, sizeof gp, dir, name, ".gp")) ||
	    (rc = join_ext(svg, sizeof svg, dir, name, ".svg")) ||
	    (rc = ema_path_join(tmp, sizeof tmp, dir, tmpname)))
		return rc;

	if ((rc = write_dat(fig, dat, name)) ||
	    (rc = write_gp(fig, gp, name, w, h))) {
		remove(svg);
		return rc;
	}
	if (!ema_plot_have_gnuplot(fig)) {
		remove(svg);
		return EMA_ERROR(EMA_EIO, "gnuplot is not installed ('%s' not "
				 "found in PATH): %s and %s were written but "
				 "not %s; install gnuplot (e.g. apt-get install "
				 "gnuplot-nox) and run `cd %s && gnuplot %s`",
				 prog, dat, gp, svg, dir, script);
	}
	st = run_gnuplot(prog, dir, expr, script, err, sizeof err);
	one_line(err);
	if (st != 0 || !svg_complete(tmp)) {
		remove(tmp);
		remove(svg);
		if (st == 127)
			return EMA_ERROR(EMA_EIO, "gnuplot is not installed "
					 "(cannot run '%s'): %s and %s were "
					 "written but not %s", prog, dat, gp,
					 svg);
		if (st == 126)
			return EMA_ERROR(EMA_EIO, "cannot enter %s to run "
					 "gnuplot", dir);
		if (st < 0)
			return EMA_ERROR(EMA_EIO, "cannot run %s: %s", prog,
					 strerror(errno));
		return EMA_ERROR(EMA_EIO, "gnuplot failed on %s (exit status "
				 "%d%s): %s", gp, st, st == 0 ?
				 ", output is not a complete SVG file" : "",
				 err[0] ? err : "(no message)");
	}
	if (rename(tmp, svg) != 0) {
		int e = errno;
		remove(tmp);
		return EMA_ERROR(EMA_EIO, "cannot rename %s to %s: %s", tmp,
				 svg, strerror(e));
	}
	return EMA_OK;
}
