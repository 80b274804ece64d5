/* ema_spectrum_out.c - what the spectral pipeline hands to its user: the
 * text summary, spectrum.json, spectrum.csv (with a header stating what the
 * numbers are) and the figures.  Contract: ema_spectrum.h.  Writers compute
 * nothing: every number comes from the ema_spectrum_result.
 */
#include "ema_spectrum.h"
#include "ema_error.h"
#include "ema_io.h"
#include "ema_json.h"
#include "ema_plot.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <jansson.h>

static int is_env(const ema_spectrum_opts *o)
{
	return o->envelope && o->input_kind == EMA_RECORD_TIME;
}

static const char *unit_of(const ema_spectrum_rec *r)
{
	return r->unit ? r->unit : "unit of the input channels";
}

static const char *kind_text(const ema_spectrum_opts *o,
			     const ema_spectrum_rec *r, char *buf, size_t n)
{
	if (o->input_kind == EMA_RECORD_SPECTRUM)
		snprintf(buf, n, "measured spectrum read from the input%s%s",
			 r->spec_kind ? ": " : "",
			 r->spec_kind ? r->spec_kind : "");
	else if (is_env(o))
		snprintf(buf, n, "envelope spectrum (band-pass %g:%g Hz, "
			 "Hilbert envelope, its mean removed)", r->env_lo,
			 r->env_hi);
	else
		snprintf(buf, n, "amplitude spectrum");
	return buf;
}

/* ---- text ---- */

static void print_rec(FILE *f, const ema_spectrum_opts *o,
		      const ema_spectrum_result *res, const ema_spectrum_rec *r)
{
	const ema_record *rec = r->rec;
	size_t c;
	int h;

	if (o->input_kind == EMA_RECORD_SPECTRUM) {
		fprintf(f, "%s: %s\n  spectrum of %zu points, %.10g .. %.10g Hz, "
			"spacing %s %.6g Hz (largest %.6g Hz), %s amplitude in "
			"%s%s\n", r->label, rec->path, r->nbins, r->f[0],
			r->f[r->nbins - 1], r->uniform ? "uniform" : "non-uniform,"
			" mean", r->df, r->resolution,
			r->amp_in == EMA_SPECTRUM_AMP_RMS ? "RMS (reported as peak "
			"= sqrt 2 RMS)" : "one-sided peak", unit_of(r),
			rec->bom ? "; a UTF-8 byte-order mark was removed" : "");
	} else {
		fprintf(f, "%s: %s\n  %.10g Hz%s, %zu samples from t = %.10g s, "
			"resolution %.6g Hz", r->label, rec->path, rec->rate,
			!rec->has_time ? " (stated)" : rec->rate_fitted ?
			" (least-squares fit to the rounded time stamps)" :
			" (time column)", r->n,
			rec->t0 + (double)r->i0 / rec->rate, r->resolution);
		if (o->zero_pad > 1)
			fprintf(f, ", bins %.6g Hz (zero-padded x%d)", r->df,
				o->zero_pad);
		fprintf(f, ", FFT %s\n", r->blue ? "Bluestein (radix-2)" :
			"mixed radix");
		if (rec->headerless)
			fprintf(f, "  no header row: line 1 is data; columns "
				"named col1..%s\n", rec->has_time ?
				"; col1 increases on every row and is the time" : "");
		if (rec->bom)
			fprintf(f, "  a UTF-8 byte-order mark was removed\n");
		if (rec->rate_fitted)
			fprintf(f, "  time stamps rounded to %.3g s: largest "
				"residual %.3g sample intervals\n",
				2 * rec->time_quantum, rec->max_dev);
	}
	if (!strcmp(res->fb_source, "given"))
		fprintf(f, "  f_b = %.6f Hz (given)\n", r->fb);
	else if (r == &res->rec[0] && res->nrec == 2)
		fprintf(f, "  f_b = %.6f Hz (that of the faulty record)\n", r->fb);
	else
		fprintf(f, "  f_b = %.6f Hz (strongest peak in %g:%g Hz of %s%s; "
			"peak bin %.6f Hz)\n", r->fb, o->lo, o->hi,
			rec->names[r->fb_chan],
			o->refine ? ", parabolic refinement" : "", r->fb_bin);
	fprintf(f, "  %-12s %3s %12s %12s %14s %14s %10s\n", "channel", "h",
		"h*f_b_Hz", "peak_bin_Hz", "amplitude", "bg_median", "bg_ratio");
	for (c = 0; c < rec->nchan; c++)
		for (h = 0; h < o->nharm; h++) {
			const ema_spectrum_harm *ph =
				&r->harm[c * (size_t)o->nharm + (size_t)h];
			if (r->dead[c]) {
				fprintf(f, "  %-12s %3d %12.4f %12s %14s %14s %10s\n",
					rec->names[c], h + 1, ph->target, "-",
					"(dead)", "-", "-");
				continue;
			}
			fprintf(f, "  %-12s %3d %12.4f %12.4f %14.6e %14.6e ",
				rec->names[c], h + 1, ph->target, ph->peak_bin,
				ph->amp, ph->bgmed);
			if (isfinite(ph->ratio))
				fprintf(f, "%10.2f\n", ph->ratio);
			else
				fprintf(f, "%10s\n", "-");
		}
}

void ema_spectrum_print(FILE *f, const ema_spectrum_opts *o,
			const ema_spectrum_result *r)
{
	size_t i, c;

	fprintf(f, "emaref spectrum: ");
	if (o->input_kind == EMA_RECORD_SPECTRUM)
		fprintf(f, "measured spectra");
	else
		fprintf(f, "window %s", ema_spec_window_name(o->win));
	fprintf(f, ", delta %g Hz, %d harmonics, background +-%g Hz", o->delta,
		o->nharm, o->bg);
	if (is_env(o))
		fprintf(f, ", envelope %g:%g Hz", o->env_lo, o->env_hi);
	if (o->denoise)
		fprintf(f, ", wavelet denoising db%d",
			(o->wav_member ? o->wav_member : 8) / 2);
	if (o->zero_pad > 1)
		fprintf(f, ", zero padding x%d", o->zero_pad);
	fprintf(f, "\n");
	for (i = 0; i < (size_t)r->nrec; i++)
		print_rec(f, o, r, &r->rec[i]);
	if (r->nrec == 2) {
		fprintf(f, "FC (Eq. 34; normal = --input, faulty = --faulty, "
			"f_b = %.6f Hz for both):\n", r->rec[1].fb);
		for (c = 0; c < r->rec[0].rec->nchan; c++) {
			if (isfinite(r->fc[c]))
				fprintf(f, "  %-12s %.6f\n",
					r->rec[0].rec->names[c], r->fc[c]);
			else
				fprintf(f, "  %-12s -\n", r->rec[0].rec->names[c]);
		}
	}
	for (i = 0; i < r->nwarn; i++)
		fprintf(f, "warning: %s\n", r->warnings[i]);
}

/* ---- JSON ---- */

static json_t *jband(double lo, double hi)
{
	json_t *a = json_array();

	json_array_append_new(a, ema_json_finite(lo));
	json_array_append_new(a, ema_json_finite(hi));
	return a;
}

static json_t *json_options(const ema_spectrum_opts *o,
			    const ema_spectrum_result *r)
{
	json_t *j = json_object(), *fb = json_object();

	json_object_set_new(j, "input_type", json_string(
		o->input_kind == EMA_RECORD_SPECTRUM ? "spectrum" : "time"));
	json_object_set_new(j, "window", json_string(ema_spec_window_name(o->win)));
	json_object_set_new(j, "delta_hz", json_real(o->delta));
	json_object_set_new(j, "harmonics", json_integer(o->nharm));
	json_object_set_new(j, "background_halfwidth_hz", json_real(o->bg));
	json_object_set_new(j, "zero_pad", json_integer(o->zero_pad));
	if (o->fb_given) {
		json_object_set_new(fb, "mode", json_string("given"));
		json_object_set_new(fb, "value_hz", json_real(o->fb));
	} else {
		json_object_set_new(fb, "mode", json_string("search"));
		json_object_set_new(fb, "band_hz", jband(o->lo, o->hi));
		json_object_set_new(fb, "refine", json_string(
			o->refine ? "parabolic-log-amplitude" : "none"));
		json_object_set_new(fb, "channel", o->fb_channel ?
				    json_string(o->fb_channel) : json_null());
		json_object_set_new(fb, "record", json_string(
			r->nrec == 2 ? "faulty" : "input"));
	}
	json_object_set_new(j, "fb", fb);
	if (o->denoise) {
		json_t *d = json_object();
		json_object_set_new(d, "method", json_string("wavelet"));
		json_object_set_new(d, "family", json_string("daubechies (gsl_wavelet_daubechies)"));
		json_object_set_new(d, "member", json_integer(o->wav_member ? o->wav_member : 8));
		json_object_set_new(d, "levels_requested", json_integer(o->wav_levels));
		json_object_set_new(d, "threshold", json_string(
			"soft, universal sigma*sqrt(2 ln N), sigma = MAD(finest details)/0.6745"));
		json_object_set_new(d, "extension", json_string(
			"half-sample symmetric to the next power of two N, cropped back"));
		json_object_set_new(j, "denoise", d);
	} else {
		json_object_set_new(j, "denoise", json_null());
	}
	json_object_set_new(j, "envelope_band_hz", o->envelope ?
			    jband(o->env_lo, o->env_hi) : json_null());
	json_object_set_new(j, "t_start_s", json_real(o->t_start));
	json_object_set_new(j, "t_end_s", ema_json_finite(o->t_end));
	json_object_set_new(j, "rate_hz", o->rate > 0 ? json_real(o->rate) : json_null());
	json_object_set_new(j, "max_abs", json_real(o->max_abs > 0 ? o->max_abs :
						    EMA_RECORD_MAX_ABS));
	json_object_set_new(j, "max_input_bytes", json_integer((json_int_t)(
		o->max_bytes ? o->max_bytes : EMA_RECORD_MAX_BYTES)));
	json_object_set_new(j, "channels", o->channels ? json_string(o->channels) : json_null());
	json_object_set_new(j, "input", json_string(r->rec[0].rec->path));
	json_object_set_new(j, "faulty", r->nrec == 2 ?
			    json_string(r->rec[1].rec->path) : json_null());
	return j;
}

static json_t *json_rec(const ema_spectrum_opts *o,
			const ema_spectrum_result *res,
			const ema_spectrum_rec *r)
{
	json_t *j = json_object(), *ch = json_object();
	const ema_record *rec = r->rec;
	char kb[256];
	size_t c;
	int h;

	json_object_set_new(j, "path", json_string(rec->path));
	json_object_set_new(j, "spectrum_kind", json_string(kind_text(o, r, kb, sizeof kb)));
	json_object_set_new(j, "amplitude_unit", json_string(unit_of(r)));
	json_object_set_new(j, "headerless", json_boolean(rec->headerless));
	json_object_set_new(j, "bom_removed", json_boolean(rec->bom));
	if (o->input_kind == EMA_RECORD_TIME) {
		json_object_set_new(j, "rate_hz", json_real(rec->rate));
		json_object_set_new(j, "rate_source", json_string(
			!rec->has_time ? "--rate" : rec->rate_fitted ?
			"time column, least-squares fit to rounded stamps" :
			"time column"));
		json_object_set_new(j, "time_rounding_s", json_real(rec->time_quantum));
		json_object_set_new(j, "time_max_deviation_intervals", json_real(rec->max_dev));
		json_object_set_new(j, "samples", json_integer((json_int_t)r->n));
		json_object_set_new(j, "t_first_s", json_real(rec->t0 + (double)r->i0 / rec->rate));
		json_object_set_new(j, "duration_s", json_real((double)r->n / rec->rate));
		json_object_set_new(j, "fft", json_string(r->blue ? "bluestein" : "mixed-radix"));
	} else {
		json_object_set_new(j, "points", json_integer((json_int_t)r->nbins));
		json_object_set_new(j, "frequency_range_hz", jband(r->f[0], r->f[r->nbins - 1]));
		json_object_set_new(j, "uniform", json_boolean(r->uniform));
		json_object_set_new(j, "amplitude_input", json_string(
			r->amp_in == EMA_SPECTRUM_AMP_RMS ?
			"rms (converted to peak: x sqrt 2)" : "peak"));
	}
	json_object_set_new(j, "resolution_hz", json_real(r->resolution));
	json_object_set_new(j, "bin_spacing_hz", json_real(r->df));
	json_object_set_new(j, "f_b_hz", json_real(r->fb));
	json_object_set_new(j, "f_b_source", json_string(res->fb_source));
	if (strcmp(res->fb_source, "given")) {
		json_object_set_new(j, "f_b_channel", json_string(rec->names[r->fb_chan]));
		json_object_set_new(j, "f_b_bin_hz", ema_json_finite(r->fb_bin));
		json_object_set_new(j, "f_b_bin_amplitude", ema_json_finite(r->fb_bin_amp));
		json_object_set_new(j, "f_b_at_band_edge", r->fb_edge ?
			json_string(r->fb_edge < 0 ? "lower" : "upper") : json_null());
	}
	json_object_set_new(j, "envelope_band_used_hz", is_env(o) ?
			    jband(r->env_lo, r->env_hi) : json_null());
	if (o->denoise) {
		json_object_set_new(j, "wavelet_levels", json_integer(r->wav_levels));
		json_object_set_new(j, "wavelet_padded_length", json_integer((json_int_t)r->wav_padded));
	}
	for (c = 0; c < rec->nchan; c++) {
		json_t *cj = json_object(), *ha = json_array();
		json_object_set_new(cj, "dead", json_boolean(r->dead[c]));
		for (h = 0; h < o->nharm; h++) {
			const ema_spectrum_harm *ph = &r->harm[c * (size_t)o->nharm + (size_t)h];
			json_t *hj = json_object();
			json_object_set_new(hj, "h", json_integer(h + 1));
			json_object_set_new(hj, "target_hz", ema_json_finite(ph->target));
			json_object_set_new(hj, "peak_bin_hz", ema_json_finite(ph->peak_bin));
			json_object_set_new(hj, "amplitude", ema_json_finite(ph->amp));
			json_object_set_new(hj, "background_median", ema_json_finite(ph->bgmed));
			json_object_set_new(hj, "background_ratio", ema_json_finite(ph->ratio));
			json_array_append_new(ha, hj);
		}
		json_object_set_new(cj, "harmonics", ha);
		if (o->denoise) {
			json_object_set_new(cj, "denoise_sigma", ema_json_finite(r->sigma[c]));
			json_object_set_new(cj, "denoise_threshold", ema_json_finite(r->lambda[c]));
		}
		json_object_set_new(ch, rec->names[c], cj);
	}
	json_object_set_new(j, "channels", ch);
	return j;
}

static int write_json(const char *path, const ema_spectrum_opts *o,
		      const ema_spectrum_result *r)
{
	json_t *root = json_object(), *rj = json_object(), *units = json_object();
	json_t *w = json_array();
	char *text;
	size_t i, c;
	int rc;

	json_object_set_new(root, "schema", json_string("emaref-spectrum"));
	json_object_set_new(root, "schema_version", json_integer(EMA_SPECTRUM_SCHEMA_VERSION));
	json_object_set_new(root, "generator", json_string("emaref spectrum"));
	json_object_set_new(units, "frequency", json_string("Hz"));
	json_object_set_new(units, "time", json_string("s"));
	json_object_set_new(units, "amplitude", json_string(
		"one-sided peak amplitude, in records.*.amplitude_unit"));
	json_object_set_new(units, "background_ratio", json_string("1"));
	json_object_set_new(units, "fc", json_string("1"));
	json_object_set_new(root, "units", units);
	json_object_set_new(root, "options", json_options(o, r));
	for (i = 0; i < (size_t)r->nrec; i++)
		json_object_set_new(rj, r->rec[i].label, json_rec(o, r, &r->rec[i]));
	json_object_set_new(root, "records", rj);
	if (r->nrec == 2) {
		json_t *fc = json_object(), *vals = json_object();
		json_object_set_new(fc, "formula", json_string(
			"Eq. (34): (Pn1-Pf1)/Pn1 + (Pn2-Pf2)/Pn2 + (Pf3-Pn3)/Pn3, "
			"normal = input, faulty = faulty, one f_b for both"));
		json_object_set_new(fc, "f_b_hz", json_real(r->rec[1].fb));
		for (c = 0; c < r->rec[0].rec->nchan; c++)
			json_object_set_new(vals, r->rec[0].rec->names[c],
					    ema_json_finite(r->fc[c]));
		json_object_set_new(fc, "values", vals);
		json_object_set_new(root, "fc", fc);
	} else {
		json_object_set_new(root, "fc", json_null());
	}
	for (i = 0; i < r->nwarn; i++)
		json_array_append_new(w, json_string(r->warnings[i]));
	json_object_set_new(root, "warnings", w);
	text = json_dumps(root, JSON_INDENT(2) | JSON_PRESERVE_ORDER |
			  JSON_REAL_PRECISION(17));
	json_decref(root);
	if (!text)
		return EMA_ERROR(EMA_ENOMEM, "could not format %s", path);
	rc = ema_out_write_string(path, text);
	free(text);
	return rc;
}

/* ---- CSV ---- */

static int write_csv(const char *path, const ema_spectrum_opts *o,
		     const ema_spectrum_rec *r)
{
	ema_out out;
	char kb[256];
	size_t c, k;
	int rc = ema_out_open(&out, path);

	if (rc)
		return rc;
	fprintf(out.f, "# emaref spectrum: the %s record %s\n", r->label, r->rec->path);
	fprintf(out.f, "# kind: %s\n", kind_text(o, r, kb, sizeof kb));
	if (o->input_kind == EMA_RECORD_TIME) {
		fprintf(out.f, "# window: %s\n", ema_spec_window_name(o->win));
		fprintf(out.f, "# resolution_hz: %.17g (rate %.17g Hz / %zu samples)\n",
			r->resolution, r->rec->rate, r->n);
		fprintf(out.f, "# bin_spacing_hz: %.17g%s\n", r->df,
			o->zero_pad > 1 ? " (zero-padded)" : "");
		fprintf(out.f, "# zero_pad: %d\n", o->zero_pad);
		if (o->denoise)
			fprintf(out.f, "# denoise: wavelet db%d\n",
				(o->wav_member ? o->wav_member : 8) / 2);
	} else {
		fprintf(out.f, "# resolution_hz: %.17g (largest spacing)\n",
			r->resolution);
	}
	fprintf(out.f, "# band_hz: %.17g:%.17g\n", r->f[0], r->f[r->nbins - 1]);
	fprintf(out.f, "# amplitude: one-sided peak\n");
	fprintf(out.f, "# unit: %s\n", unit_of(r));
	fprintf(out.f, "f_hz");
	for (c = 0; c < r->rec->nchan; c++)
		fprintf(out.f, ",%s", r->rec->names[c]);
	fprintf(out.f, "\n");
	for (k = 0; k < r->nbins; k++) {
		fprintf(out.f, "%.17g", r->f[k]);
		for (c = 0; c < r->rec->nchan; c++)
			fprintf(out.f, ",%.17g", r->amp[c * r->nbins + k]);
		fprintf(out.f, "\n");
	}
	return ema_out_commit(&out);
}

/* ---- figures ---- */

/* s with '_' escaped for gnuplot's enhanced text (a name, not a
 * subscript), into buf. */
static const char *esc(const char *s, char *buf, size_t n)
{
	size_t k = 0;

	for (; *s && k + 3 < n; s++) {
		if (*s == '_' || *s == '^' || *s == '{' || *s == '}' || *s == '@' ||
		    *s == '&' || *s == '~')
			buf[k++] = '\\';
		buf[k++] = *s;
	}
	buf[k] = '\0';
	return buf;
}

static const char *ylabel_of(const ema_spectrum_rec *r, char *buf, size_t n)
{
	char u[128];

	if (r->unit)
		snprintf(buf, n, "amplitude (%s)", esc(r->unit, u, sizeof u));
	else
		snprintf(buf, n, "amplitude");
	return buf;
}

/* Points of r with f <= fmax, at most EMA_SPECTRUM_FIG_POINTS of them:
 * beyond that each output point is the largest amplitude of its group of
 * consecutive bins (max-hold, so no line is lost). */
static int add_curve(ema_plot *fig, int panel, const char *label,
		     const double *f, const double *a, size_t n, double fmax,
		     int logy)
{
	size_t m = 0, k, g, cnt, out = 0;
	double *x, *y;
	int rc;

	while (m < n && f[m] <= fmax)
		m++;
	if (m == 0)
		return EMA_OK;
	g = (m + EMA_SPECTRUM_FIG_POINTS - 1) / EMA_SPECTRUM_FIG_POINTS;
	cnt = (m + g - 1) / g;
	x = malloc(cnt * sizeof *x);
	y = malloc(cnt * sizeof *y);
	if (!x || !y) {
		free(x);
		free(y);
		return EMA_ERROR(EMA_ENOMEM, "no memory for a figure");
	}
	for (k = 0; k < m; k += g) {
		size_t j, best = k;
		for (j = k; j < k + g && j < m; j++)
			if (a[j] > a[best])
				best = j;
		x[out] = f[best];
		y[out] = logy && !(a[best] > 0) ? NAN : a[best];
		out++;
	}
	rc = ema_plot_add_series(fig, panel, label, x, y, out, EMA_PLOT_LINES);
	free(x);
	free(y);
	return rc < 0 ? rc : EMA_OK;
}

static int figure_analysed(const ema_spectrum_opts *o,
			   const ema_spectrum_result *r, const char *dir,
			   const char *name)
{
	const ema_spectrum_rec *r0 = &r->rec[0];
	double fb = r->rec[r->nrec - 1].fb;
	double fmax = (o->nharm + 0.5) * fb + o->bg;
	char title[512], ylab[256];
	ema_plot *fig = NULL;
	size_t c, i;
	int rc, h;

	snprintf(title, sizeof title, "%s %s, f_b = %.4f Hz (P_h, x background "
		 "ratio)", o->input_kind == EMA_RECORD_SPECTRUM ? "Measured" :
		 is_env(o) ? "Envelope" : "Amplitude",
		 r->nrec == 2 ? "spectra" : "spectrum", fb);
	ylabel_of(r0, ylab, sizeof ylab);
	if ((rc = ema_plot_create(&fig, title, "frequency (Hz)", ylab, 0, 0)))
		return rc;
	for (c = 0; c < r0->rec->nchan && !rc; c++) {
		double *marks = malloc((size_t)o->nharm * sizeof *marks);
		char **lab = calloc((size_t)o->nharm, sizeof *lab);
		int pnl = 0;
		if (!marks || !lab) {
			free(marks);
			free(lab);
			rc = EMA_ERROR(EMA_ENOMEM, "no memory for a figure");
			break;
		}
		if (c > 0)
			pnl = ema_plot_add_panel(fig, NULL, ylab);
		if (pnl < 0) {
			rc = pnl;
			free(marks);
			free(lab);
			break;
		}
		for (i = 0; i < (size_t)r->nrec && !rc; i++) {
			const ema_spectrum_rec *ri = &r->rec[i];
			char sl[300], nm[256];
			esc(ri->rec->names[c], nm, sizeof nm);
			if (r->nrec == 2)
				snprintf(sl, sizeof sl, "%s, %s", nm,
					 i ? "faulty (F)" : "normal (N)");
			else
				snprintf(sl, sizeof sl, "%s", nm);
			rc = add_curve(fig, pnl, sl, ri->f,
				       ri->amp + c * ri->nbins, ri->nbins, fmax, 0);
		}
		for (h = 0; h < o->nharm && !rc; h++) {
			char buf[256];
			size_t len = 0;
			marks[h] = (h + 1) * fb;
			len += (size_t)snprintf(buf, sizeof buf, "%df_b", h + 1);
			for (i = 0; i < (size_t)r->nrec; i++) {
				const ema_spectrum_harm *ph = &r->rec[i].harm[
					c * (size_t)o->nharm + (size_t)h];
				if (len >= sizeof buf)
					break;
				if (r->rec[i].dead[c])
					len += (size_t)snprintf(buf + len, sizeof buf - len,
								"%s dead", r->nrec == 2 ?
								(i ? " F" : " N") : "");
				else if (isfinite(ph->ratio))
					len += (size_t)snprintf(buf + len, sizeof buf - len,
								"%s %.3g x%.0f", r->nrec == 2 ?
								(i ? " F" : " N") : ":",
								ph->amp, ph->ratio);
				else
					len += (size_t)snprintf(buf + len, sizeof buf - len,
								"%s %.3g", r->nrec == 2 ?
								(i ? " F" : " N") : ":", ph->amp);
			}
			lab[h] = malloc(strlen(buf) + 1);
			if (!lab[h])
				rc = EMA_ERROR(EMA_ENOMEM, "no memory");
			else
				strcpy(lab[h], buf);
		}
		if (!rc)
			rc = ema_plot_add_vlines(fig, pnl, marks,
						 (const char *const *)lab,
						 (size_t)o->nharm);
		for (h = 0; h < o->nharm; h++)
			free(lab[h]);
		free(lab);
		free(marks);
		if (rc > 0)
			rc = 0;
	}
	if (!rc)
		rc = ema_plot_set_xrange(fig, 0, fmax);
	if (!rc)
		rc = ema_plot_write(fig, dir, name);
	ema_plot_free(fig);
	return rc;
}

static int figure_full(const ema_spectrum_opts *o, const ema_spectrum_result *r,
		       const char *dir)
{
	const ema_spectrum_rec *r0 = &r->rec[0];
	ema_plot *fig = NULL;
	size_t c, i;
	int rc;

	char ylab[256];

	if ((rc = ema_plot_create(&fig, "Amplitude spectrum (max-hold reduced "
				  "for display), envelope band marked",
				  "frequency (Hz)", ylabel_of(r0, ylab, sizeof ylab),
				  0, 0)))
		return rc;
	for (c = 0; c < r0->rec->nchan && !rc; c++) {
		double edges[2] = { r0->env_lo, r0->env_hi };
		const char *el[2] = { "envelope band", NULL };
		int pnl = c == 0 ? 0 : ema_plot_add_panel(fig, NULL, ylab);
		if (pnl < 0) {
			rc = pnl;
			break;
		}
		for (i = 0; i < (size_t)r->nrec && !rc; i++) {
			const ema_spectrum_rec *ri = &r->rec[i];
			char sl[300], nm[256];
			esc(ri->rec->names[c], nm, sizeof nm);
			snprintf(sl, sizeof sl, "%s%s", nm, r->nrec == 2 ?
				 (i ? ", faulty" : ", normal") : "");
			rc = add_curve(fig, pnl, sl, ri->f,
				       ri->amp_raw + c * ri->nbins, ri->nbins,
				       INFINITY, 1);
		}
		if (!rc)
			rc = ema_plot_set_log(fig, pnl, 0, 1);
		if (!rc)
			rc = ema_plot_add_command(fig, pnl, "set format y '10^{%L}'");
		if (!rc)
			rc = ema_plot_add_vlines(fig, pnl, edges, el, 2);
		if (rc > 0)
			rc = 0;
	}
	(void)o;
	if (!rc)
		rc = ema_plot_write(fig, dir, "amplitude");
	ema_plot_free(fig);
	return rc;
}

static int fig_note(ema_spectrum_result *r, int rc, const char *name)
{
	char **nw, buf[1024];

	if (rc == EMA_OK)
		return EMA_OK;
	if (rc != EMA_EIO)
		return rc;
	snprintf(buf, sizeof buf, "figure %s.svg not rendered (its .gp and "
		 ".dat are written): %s", name, ema_error_message());
	nw = realloc(r->warnings, (r->nwarn + 1) * sizeof *nw);
	if (!nw)
		return EMA_ERROR(EMA_ENOMEM, "no memory");
	r->warnings = nw;
	nw[r->nwarn] = malloc(strlen(buf) + 1);
	if (!nw[r->nwarn])
		return EMA_ERROR(EMA_ENOMEM, "no memory");
	strcpy(nw[r->nwarn++], buf);
	return EMA_OK;
}

int ema_spectrum_write(const ema_spectrum_opts *o, ema_spectrum_result *r,
		       const char *dir, int figures)
{
	char path[4096];
	int rc;

	if ((rc = ema_mkdir_p(dir)))
		return rc;
	if (figures) {
		const char *name = is_env(o) ? "envelope" : "amplitude";
		rc = fig_note(r, figure_analysed(o, r, dir, name), name);
		if (!rc && is_env(o))
			rc = fig_note(r, figure_full(o, r, dir), "amplitude");
		if (rc)
			return rc;
	}
	if ((rc = ema_path_join(path, sizeof path, dir, "spectrum.csv")) ||
	    (rc = write_csv(path, o, &r->rec[0])))
		return rc;
	if (r->nrec == 2 &&
	    ((rc = ema_path_join(path, sizeof path, dir, "spectrum_faulty.csv")) ||
	     (rc = write_csv(path, o, &r->rec[1]))))
		return rc;
	if ((rc = ema_path_join(path, sizeof path, dir, "spectrum.json")))
		return rc;
	return write_json(path, o, r);
}
