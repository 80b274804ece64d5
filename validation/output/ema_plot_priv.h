/* ema_plot_priv.h - what the files of the figure writer share
 * (validation/output/: ema_plot.c the figure model and the functions that
 * build it, ema_plot_gp.c the .dat and .gp writers, ema_plot_run.c
 * ema_plot_write() and the gnuplot child process).  Not installed; not part
 * of the library's interface. */
#ifndef EMA_PLOT_PRIV_H
#define EMA_PLOT_PRIV_H

#include "ema_plot.h"

#include <stddef.h>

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

/* Write the figure's data blocks to path (atomically, ema_io), named
 * name.dat in its header comment.  0 or the ema_out status. */
int ema_plot_write_dat(const ema_plot *fig, const char *path, const char *name);
/* Write the gnuplot script of the figure to path (atomically), drawing
 * name.dat into name.svg (or emaref_output) at w x h pixels.  0 or the
 * ema_out status. */
int ema_plot_write_gp(const ema_plot *fig, const char *path, const char *name,
		      int w, int h);

#endif
