/* ema_plot.c - gnuplot figure writer (see ema_plot.h): the figure model
 * and the functions that build it.
 *
 * Method: the figure is kept as data (panels, series, markers, bars) and
 * written out at ema_plot_write() time: one .dat with one block per series
 * or bar chart (blocks separated by two blank lines, addressed by gnuplot's
 * `index`), one .gp that draws them (multiplot layout with zero spacing
 * for stacked panels), and the .svg from a gnuplot child process.  The
 * writers of the .dat and .gp are in ema_plot_gp.c, ema_plot_write() and
 * the child process in ema_plot_run.c; the structures they share are in
 * ema_plot_priv.h.
 *
 * References: gnuplot 5.4 manual: "multiplot" (layout, margins, spacing),
 * "histograms" (clustered), "svg" terminal, "exists".
 */
#include "ema_plot_priv.h"
#include "ema_error.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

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
