/* ema_report_figs.c - the figures of the paper-case report: acceleration
 * spectra (decimated for plotting, peaks kept), the y_n time history with
 * the event times of MODEL_SPEC §7, and FC per channel (gnuplot through
 * ema_plot). */
#include "ema_report_priv.h"
#include "ema_error.h"
#include "ema_io.h"
#include "ema_plot.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int note_fig(report *r, int rc, const char *dir, const char *name)
{
	if (rc == EMA_OK && !ema_plot_drawn(dir, name)) {
		/* gnuplot failed inside the output unit: a warning of the run
		 * (ema_plot.h), and the report does not show the figure */
		size_t nw = ema_out_unit_nwarn();
		snprintf(r->fig_error, sizeof r->fig_error, "%s",
			 nw ? ema_out_unit_warning(nw - 1) : "a figure was not drawn");
		return EMA_OK;
	}
	if (rc == EMA_OK) {
		snprintf(r->fig[r->nfig++], sizeof r->fig[0], "%s", name);
		return EMA_OK;
	}
	/* a missing gnuplot leaves .dat and .gp: say so, do not fail */
	snprintf(r->fig_error, sizeof r->fig_error, "%s", ema_error_message());
	return rc == EMA_EIO ? EMA_OK : rc;
}

/* Plotted spectra are decimated to EMA_FIG_BUCKETS buckets of equal width,
 * each drawn by its smallest and its largest bin in frequency order (their
 * true frequencies and amplitudes): every peak, h f_b's included, and the
 * floor between peaks survive, at a fraction of the data (issue 11: the
 * full-resolution spectra.dat was 0.6 MB).  The harmonics themselves are
 * computed from the full spectrum, never from this. */
/* EMA_FIG_BUCKETS, EMA_FIG_BUCKETS_TEXT: ema_report_priv.h */

/* f, a: n points; out: at most 2 EMA_FIG_BUCKETS points; returns their count. */
static size_t decimate_minmax(const double *f, const double *a, size_t n,
			      double *fo, double *ao)
{
	size_t m = (n + EMA_FIG_BUCKETS - 1) / EMA_FIG_BUCKETS, no = 0;

	if (n <= 2 * EMA_FIG_BUCKETS) {
		memcpy(fo, f, n * sizeof *f);
		memcpy(ao, a, n * sizeof *a);
		return n;
	}
	for (size_t b = 0; b < n; b += m) {
		size_t e = b + m < n ? b + m : n, lo = b, hi = b;
		for (size_t k = b; k < e; k++) {
			if (a[k] < a[lo])
				lo = k;
			if (a[k] > a[hi])
				hi = k;
		}
		fo[no] = f[lo < hi ? lo : hi];
		ao[no++] = a[lo < hi ? lo : hi];
		if (lo != hi) {
			fo[no] = f[lo < hi ? hi : lo];
			ao[no++] = a[lo < hi ? hi : lo];
		}
	}
	return no;
}

int ema_report_fig_spectra(report *r, const char *dir)
{
	static const int chans[] = { EMA_YN, EMA_YS, EMA_ZN, EMA_ZS, EMA_THM };
	const ema_case *cn = &r->run[0].c, *cf = &r->run[1].c;
	const double fb = cn->d.f_b, fs = cn->p.sample_rate;
	size_t k0 = 0, n;
	ema_spec *s = NULL;
	ema_plot *fig = NULL;
	double *amp = NULL, *fr = NULL, *fd = NULL, *ad = NULL, marks[3] = { fb, 2 * fb, 3 * fb };
	const char *labels[3] = { "f_b", "2f_b", "3f_b" };
	int rc;

	while (k0 < cn->ns && cn->t[k0] < cn->p.t_settle)
		k0++;
	n = cn->ns - k0;
	if (n < 16 || cf->ns != cn->ns)
		return EMA_OK;
	if ((rc = ema_spec_alloc(&s, n, EMA_SPEC_RECT, EMA_SPEC_FFT_AUTO)))
		return rc;
	size_t nb = ema_spec_nbins(s), nshow = (size_t)(EMA_FIG_FMAX_FB * fb * n / fs) + 1;
	if (nshow > nb)
		nshow = nb;
	amp = malloc(nb * sizeof(double));
	fr = malloc(nb * sizeof(double));
	fd = malloc(nb * sizeof(double));
	ad = malloc(nb * sizeof(double));
	if (!amp || !fr || !fd || !ad) {
		rc = EMA_ERROR(EMA_ENOMEM, "spectra figure: out of memory");
		goto out;
	}
	for (size_t k = 0; k < nb; k++)
		fr[k] = k * fs / n;
	for (size_t i = 0; i < sizeof chans / sizeof chans[0]; i++) {
		char ylab[64];
		int ch = chans[i], pnl = 0;
		snprintf(ylab, sizeof ylab, "%s (%s)", ema_channel_names[ch], ema_report_unit(ch));
		if (i == 0)
			rc = ema_plot_create(&fig, "Acceleration spectra, normal and faulty (rectangular "
					     "window; drawn decimated: each of " EMA_FIG_BUCKETS_TEXT
					     " frequency buckets by its smallest and largest bin)",
					     "frequency (Hz)", ylab, 900, 1100);
		else
			rc = pnl = ema_plot_add_panel(fig, NULL, ylab);
		if (rc < 0)
			goto out;
		for (int fault = 0; fault < 2; fault++) {
			const ema_case *c = fault ? cf : cn;
			if ((rc = ema_spec_amplitude(s, c->a + 8 * k0 + ch, 8, amp)))
				goto out;
			size_t nd = decimate_minmax(fr + 1, amp + 1, nshow - 1, fd, ad);
			if ((rc = ema_plot_add_series(fig, pnl, fault ? "faulty" : "normal",
						      fd, ad, nd, EMA_PLOT_LINES)))
				goto out;
		}
		ema_plot_set_log(fig, pnl, 0, 1);
		ema_plot_add_command(fig, pnl, "set format y '10^{%L}'");
		ema_plot_add_command(fig, pnl, "set lmargin 14");
		ema_plot_add_vlines(fig, pnl, marks, labels, 3);
	}
	ema_plot_set_xrange(fig, 0, EMA_FIG_FMAX_FB * fb);
	rc = note_fig(r, ema_plot_write(fig, dir, "spectra"), dir, "spectra");
out:
	ema_plot_free(fig);
	ema_spec_free(s);
	free(amp);
	free(fr);
	free(fd);
	free(ad);
	return rc;
}

int ema_report_fig_time(report *r, const char *dir)
{
	const ema_case *cn = &r->run[0].c, *cf = &r->run[1].c;
	const double T = cn->d.T_b, ta = cn->p.t_settle;
	double *t = NULL, *a = NULL;
	size_t k0 = 0, n = 0, nev = 0;
	ema_plot *fig = NULL;
	int rc;

	while (k0 < cn->ns && cn->t[k0] < ta)
		k0++;
	while (k0 + n < cn->ns && cn->t[k0 + n] < ta + 3 * T)
		n++;
	if (n < 4 || cf->ns != cn->ns)
		return EMA_OK;
	t = malloc(n * sizeof(double));
	a = malloc(n * sizeof(double));
	if (!t || !a) {
		rc = EMA_ERROR(EMA_ENOMEM, "time figure: out of memory");
		goto out;
	}
	/* two panels sharing t, each on its own y scale: at the faulty case's
	 * scale the normal case is a flat line */
	if ((rc = ema_plot_create(&fig, "y_n acceleration over three ball-passage periods "
				  "(each panel on its own scale)", "t (s)",
				  "normal: a_{y_n} (m/s^2)", 900, 650)))
		goto out;
	if ((rc = ema_plot_add_panel(fig, NULL, "faulty: a_{y_n} (m/s^2)")) < 0)
		goto out;
	for (int fault = 0; fault < 2; fault++) {
		const ema_case *c = fault ? cf : cn;
		for (size_t k = 0; k < n; k++) {
			t[k] = c->t[k0 + k];
			a[k] = c->a[8 * (k0 + k) + EMA_YN];
		}
		/* the panel's y label names the case: no key over the labels */
		if ((rc = ema_plot_add_series(fig, fault, NULL, t, a, n, EMA_PLOT_LINES)))
			goto out;
		/* head room: the event labels stand above the curve */
		if ((rc = ema_plot_add_command(fig, fault, "set offsets 0, 0, graph 0.3, 0")))
			goto out;
	}
	/* §7 events: balls entering and leaving on both panels, the spall's
	 * events (faulty) on the faulty panel only */
	for (double te = ta; nev < 64;) {
		enum ema_event_kind kind;
		te = ema_event_next(&cf->d, EMA_FAULT_SPALL, te, &kind);
		if (te >= ta + 3 * T)
			break;
		if (kind != EMA_EV_IMPACT_END) {	/* t_f after the impact */
			static const char *const lab[EMA_EV_NKIND] = {
				"in", "out", "spall in", "impact", "", "spall out",
				"cap in", "cap out" };
			int both = kind == EMA_EV_ENTER || kind == EMA_EV_LEAVE;
			if ((rc = ema_plot_add_vline(fig, both ? -1 : 1, te, lab[kind])))
				goto out;
			nev++;
		}
	}
	ema_plot_set_xrange(fig, ta, ta + 3 * T);
	rc = note_fig(r, ema_plot_write(fig, dir, "yn_time"), dir, "yn_time");
out:
	ema_plot_free(fig);
	free(t);
	free(a);
	return rc;
}

int ema_report_fig_fc(report *r, const char *dir)
{
	const char *cats[EMA_NDOF], *groups[4] = {
		"model (exact)", "model (FFT rect.)", "paper (simulated)",
		"rig (Table 2, increase-rate reading)" };
	double v[EMA_NDOF * 4];
	ema_plot *fig = NULL;
	int rc;

	for (int ch = 0; ch < EMA_NDOF; ch++) {
		const char *name = ema_channel_names[ch];
		double x;
		cats[ch] = name;
		v[ch * 4 + 0] = r->fc[W_EXACT][ch];
		v[ch * 4 + 1] = r->fc[W_RECT][ch];
		v[ch * 4 + 2] = ema_expdata_sim_fc(r->x, name, &x, NULL) == EMA_OK ? x : NAN;
		v[ch * 4 + 3] = ema_expdata_table2_fc(r->x, name, EMA_EXPDATA_INCREASE_RATE,
						      &x) == EMA_OK ? x : NAN;
	}
	ema_error_clear();
	if ((rc = ema_plot_create(&fig, "Fault characteristic FC (Eq. 34)", "channel",
				  "FC", 900, 500)))
		return rc;
	ema_plot_add_command(fig, 0, "set key bottom right opaque box");
	if (!(rc = ema_plot_set_bars(fig, 0, cats, EMA_NDOF, groups, 4, v)))
		rc = note_fig(r, ema_plot_write(fig, dir, "fc"), dir, "fc");
	ema_plot_free(fig);
	return rc;
}
