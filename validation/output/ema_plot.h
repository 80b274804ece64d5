/* ema_plot.h - figures for the reports, written as gnuplot data + script + svg.
 *
 * What: a figure is one or more panels stacked vertically and sharing the x
 * axis (spectra of several channels, time series), or a panel holding a
 * clustered bar chart (categories x groups: "FC model vs paper vs rig").
 * ema_plot_write(fig, dir, name) writes, in dir,
 *   <name>.dat  every data block, with a header comment naming its columns;
 *   <name>.gp   a self-contained gnuplot script (terminal
 *               `svg size W,H dynamic enhanced font 'sans,11'`, output
 *               '<name>.svg', data read from '<name>.dat' by relative path),
 *               so that `cd dir && gnuplot <name>.gp` restyles and reruns it;
 *   <name>.svg  produced by running gnuplot on <name>.gp with dir as the
 *               working directory.
 *
 * Method: .dat and .gp are written atomically (ema_io: temporary + rename).
 * gnuplot is run by fork/execvp (no shell, no command string built from
 * paths) as `gnuplot -e "emaref_output='<name>.svg.tmp.<pid>'" <name>.gp`;
 * the script sends its output there when emaref_output is defined and to
 * '<name>.svg' otherwise.  The temporary is renamed onto <name>.svg only if
 * gnuplot exits with status 0 and the file looks like a complete SVG
 * document (begins with "<?xml" or "<svg", contains "</svg>").  On any
 * failure the temporary and any older <name>.svg are removed, so a figure
 * never shows data other than that of its .dat.
 *
 * Text: titles, labels, series names and categories are gnuplot "enhanced"
 * text, so "f_b" renders with a subscript and "10^3" with a superscript;
 * write "\\_" for a literal underscore.  Single quotes are escaped and
 * control characters become spaces, so no text can end the script's
 * string or line.
 *
 * References: gnuplot 5.4 documentation (multiplot layout margins/spacing,
 * histograms, svg terminal).
 *
 * Ownership: ema_plot_create() returns a figure the caller frees with
 * ema_plot_free() (NULL accepted).  Every add/set function copies its
 * arguments (strings and arrays); the caller keeps ownership of its own.
 *
 * Errors: EMA_ENOMEM; EMA_ECONFIG for a bad argument (panel index, figure
 * name, mixing bars and series in one panel, an empty figure); EMA_EIO when
 * a file cannot be written, when gnuplot is not installed (the message says
 * so; .dat and .gp are still written), or when gnuplot fails (its first
 * error lines are in the message).
 */
#ifndef EMA_PLOT_H
#define EMA_PLOT_H

#include <stddef.h>

typedef struct ema_plot ema_plot;

enum ema_plot_style {
	EMA_PLOT_LINES = 0,
	EMA_PLOT_POINTS,
	EMA_PLOT_LINESPOINTS,
	EMA_PLOT_IMPULSES,	/* vertical lines from 0: spectra, harmonics */
	EMA_PLOT_BOXES,
	EMA_PLOT_STEPS
};

/* A figure with one xy panel (index 0).  title and labels may be NULL or
 * "" (none).  width, height in pixels; 0 picks 800 and 300 + 200 per
 * extra panel at write time. */
int ema_plot_create(ema_plot **out, const char *title, const char *xlabel,
		    const char *ylabel, int width, int height);
void ema_plot_free(ema_plot *fig);

/* Append a panel below the others (shared x: only the bottom panel shows
 * the x label and x tic labels).  Returns its index (>= 1) or a negative
 * status.  title is drawn inside the panel's top-left corner. */
int ema_plot_add_panel(ema_plot *fig, const char *title, const char *ylabel);
size_t ema_plot_npanels(const ema_plot *fig);

/* Logarithmic axes of a panel (panel -1: every panel).  The x axis is
 * shared, so logx applies to the whole figure whatever the panel. */
int ema_plot_set_log(ema_plot *fig, int panel, int logx, int logy);
/* Fixed ranges (lo < hi, finite); by default gnuplot autoscales and the
 * stacked panels get the x range of all their data. */
int ema_plot_set_xrange(ema_plot *fig, double lo, double hi);
int ema_plot_set_yrange(ema_plot *fig, int panel, double lo, double hi);

/* Add a series of n >= 1 points (x[i], y[i]) to an xy panel; non-finite
 * values are written as NaN and skipped by gnuplot.  label may be NULL
 * (no key entry). */
int ema_plot_add_series(ema_plot *fig, int panel, const char *label,
			const double *x, const double *y, size_t n,
			enum ema_plot_style style);

/* Vertical dashed marker at x with an optional label (h f_b, an event
 * time) on an xy panel (panel -1: every xy panel). */
int ema_plot_add_vline(ema_plot *fig, int panel, double x, const char *label);
/* n markers at once; labels may be NULL (none) or hold NULL entries. */
int ema_plot_add_vlines(ema_plot *fig, int panel, const double *x,
			const char *const *labels, size_t n);

/* Make a panel a clustered bar chart: ncat categories along x, ngroups
 * bars in each; values[c * ngroups + g] is the bar of category c, group
 * g; a non-finite value is a missing bar.  A panel holds either bars or
 * series; a second call replaces the bars. */
int ema_plot_set_bars(ema_plot *fig, int panel, const char *const *categories,
		      size_t ncat, const char *const *groups, size_t ngroups,
		      const double *values);

/* A raw gnuplot command placed in a panel's section just before its plot
 * command ("set key top left"); the caller is responsible for its syntax.
 * panel -1: the figure's preamble (after the terminal settings). */
int ema_plot_add_command(ema_plot *fig, int panel, const char *cmd);

/* The program run by ema_plot_write (default: $EMAREF_GNUPLOT if set,
 * else "gnuplot" looked up in PATH). */
int ema_plot_set_program(ema_plot *fig, const char *program);

/* Write <name>.dat, <name>.gp and <name>.svg in dir (created if needed).
 * name: letters, digits, '_', '-', '.', not starting with '.', at most 200
 * characters.  Returns EMA_OK, or an error with .dat/.gp written and no
 * <name>.svg (see above). */
int ema_plot_write(const ema_plot *fig, const char *dir, const char *name);

/* Run gnuplot (program, or NULL for the default above) on dir/<name>.gp,
 * which reads its data from the gnuplot variable emaref_data (the .dat or,
 * inside an output unit, its pending temporary) and writes emaref_output:
 * <name>.svg when complete.  Inside an output unit (ema_io.h) the .svg is
 * committed with the unit, and a gnuplot that is missing or fails is a
 * warning of the unit (EMA_OK; the old .svg removed in the commit), not
 * an error; outside one, the errors above. */
int ema_plot_draw(const char *program, const char *dir, const char *name);

/* 1 when dir/<name>.svg was drawn: pending in the output unit, or (outside
 * one) present. */
int ema_plot_drawn(const char *dir, const char *name);

/* 1 if the gnuplot program of fig can be found (a path that is executable,
 * or a name found in PATH), else 0. */
int ema_plot_have_gnuplot(const ema_plot *fig);

#endif
