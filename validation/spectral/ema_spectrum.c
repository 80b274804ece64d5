/* ema_spectrum.c - the spectral pipeline of measured records: record ->
 * spectrum -> peaks -> FC.  Method, checks and contract: ema_spectrum.h.
 */
#include "ema_spectrum.h"
#include "ema_error.h"

#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include <gsl/gsl_statistics_double.h>

/* A sample within this fraction of a sample interval of t_start or t_end
 * counts as lying on it (t = n/f_s written in decimal). */
static const double TIME_SLACK = 1e-6;

void ema_spectrum_opts_init(ema_spectrum_opts *o)
{
	memset(o, 0, sizeof *o);
	o->win = EMA_SPEC_RECT;
	o->delta = 2.0;
	o->nharm = 3;
	o->refine = 1;
	o->t_end = INFINITY;
	o->bg = 25.0;
	o->zero_pad = 1;
}

/* ---- results ---- */

static void rec_free(ema_spectrum_rec *r)
{
	ema_record_free(r->rec);
	free(r->f);
	free(r->amp);
	free(r->amp_raw);
	free(r->sigma);
	free(r->lambda);
	free(r->dead);
	free(r->harm);
}

void ema_spectrum_free(ema_spectrum_result *res)
{
	size_t i;

	if (!res)
		return;
	rec_free(&res->rec[0]);
	rec_free(&res->rec[1]);
	free(res->fc);
	for (i = 0; i < res->nwarn; i++)
		free(res->warnings[i]);
	free(res->warnings);
	free(res);
}

static int warn(ema_spectrum_result *res, const char *fmt, ...)
	__attribute__((format(printf, 2, 3)));
static int warn(ema_spectrum_result *res, const char *fmt, ...)
{
	va_list ap;
	char buf[1024], **nw;

	va_start(ap, fmt);
	vsnprintf(buf, sizeof buf, fmt, ap);
	va_end(ap);
	nw = realloc(res->warnings, (res->nwarn + 1) * sizeof *nw);
	if (!nw)
		return EMA_ERROR(EMA_ENOMEM, "no memory");
	res->warnings = nw;
	nw[res->nwarn] = malloc(strlen(buf) + 1);
	if (!nw[res->nwarn])
		return EMA_ERROR(EMA_ENOMEM, "no memory");
	strcpy(nw[res->nwarn++], buf);
	return EMA_OK;
}

/* Channel names joined by commas (to read the faulty record with the
 * input's channels). */
static char *join_names(const ema_record *r)
{
	size_t c, len = 1;
	char *s;

	for (c = 0; c < r->nchan; c++)
		len += strlen(r->names[c]) + 1;
	s = malloc(len);
	if (!s)
		return NULL;
	s[0] = '\0';
	for (c = 0; c < r->nchan; c++) {
		if (c)
			strcat(s, ",");
		strcat(s, r->names[c]);
	}
	return s;
}

/* ---- per record: the spectrum ---- */

/* Analysed range of a time record: t_start <= t < t_end, compared in
 * doubles before any conversion to an index. */
static int crop(const ema_spectrum_opts *o, ema_spectrum_rec *r)
{
	const ema_record *rec = r->rec;
	double fs = rec->rate, first, last, nd = (double)rec->n;
	double tend = rec->t0 + (nd - 1) / fs;
	size_t i1;

	first = ceil((o->t_start - rec->t0) * fs - TIME_SLACK);
	last = isfinite(o->t_end) ? ceil((o->t_end - rec->t0) * fs - TIME_SLACK)
				  : nd;
	if (!(first < nd) || !(last > 0) || !(last > first))
		return EMA_ERROR(EMA_ECONFIG,
				 "%s: the analysed time range [%g, %g) s lies "
				 "outside the record (%.10g .. %.10g s)",
				 rec->path, o->t_start, o->t_end, rec->t0, tend);
	r->i0 = first > 0 ? (size_t)first : 0;
	i1 = last < nd ? (size_t)last : rec->n;
	if (i1 - r->i0 < EMA_SPECTRUM_MIN_SAMPLES)
		return EMA_ERROR(EMA_ECONFIG,
				 "%s: fewer than %d samples in the analysed time "
				 "range [%g, %g) s (record %.10g .. %.10g s)",
				 rec->path, EMA_SPECTRUM_MIN_SAMPLES, o->t_start,
				 o->t_end, rec->t0, tend);
	r->n = i1 - r->i0;
	return EMA_OK;
}

/* 1 when x[0..n-1] is constant to rounding. */
static int is_constant(const double *x, size_t n)
{
	double lo = x[0], hi = x[0];
	size_t i;

	for (i = 1; i < n; i++) {
		lo = fmin(lo, x[i]);
		hi = fmax(hi, x[i]);
	}
	return hi - lo <= 4 * DBL_EPSILON * fmax(fabs(lo), fabs(hi));
}

static int spectra_of_time(const ema_spectrum_opts *o, ema_spectrum_rec *r,
			   ema_spectrum_result *res)
{
	const ema_record *rec = r->rec;
	ema_spec *sp = NULL, *spe = NULL;
	ema_spec_wavelet *wv = NULL;
	double *x = NULL, *env = NULL, fs = rec->rate;
	size_t c, k, N;
	int rc;

	rc = crop(o, r);
	if (rc)
		return rc;
	if ((size_t)o->zero_pad > ((size_t)1 << 40) / r->n)
		return EMA_ERROR(EMA_ECONFIG, "--zero-pad %d times %zu samples "
				 "is too long a transform", o->zero_pad, r->n);
	N = (size_t)o->zero_pad * r->n;
	rc = ema_spec_alloc_padded(&sp, r->n, N, o->win, EMA_SPEC_FFT_AUTO);
	if (rc)
		goto done;
	if (o->envelope) {
		if (N == r->n)
			spe = sp;
		else if ((rc = ema_spec_alloc(&spe, r->n, o->win,
					      EMA_SPEC_FFT_AUTO)))
			goto done;
	}
	r->nbins = ema_spec_nbins(sp);
	r->df = fs / (double)N;
	r->resolution = fs / (double)r->n;
	r->uniform = 1;
	r->blue = ema_spec_uses_bluestein(sp);
	if (o->denoise) {
		ema_spec_wavelet_opts wo = { o->wav_member, o->wav_levels };
		rc = ema_spec_wavelet_alloc(&wv, r->n, &wo);
		if (rc)
			goto done;
		r->wav_levels = ema_spec_wavelet_levels(wv);
		r->wav_padded = ema_spec_wavelet_padded(wv);
	}
	if (o->envelope) {
		r->env_lo = o->env_lo;
		r->env_hi = fmin(o->env_hi, fs / 2);
		if (!(r->env_hi > r->env_lo)) {
			rc = EMA_ERROR(EMA_ECONFIG,
				       "%s: envelope band %g:%g Hz lies above the "
				       "Nyquist frequency %g Hz", rec->path,
				       o->env_lo, o->env_hi, fs / 2);
			goto done;
		}
		/* a band of fewer than 4 unpadded bins holds no envelope to
		 * speak of (zero padding interpolates, it does not resolve) */
		if (r->env_hi - r->env_lo < 4 * r->resolution) {
			rc = EMA_ERROR(EMA_ECONFIG,
				       "%s: --envelope %g:%g Hz is %g Hz wide, narrower "
				       "than 4 bins of %g Hz (the record's resolution "
				       "1/T, zero padding aside); give a band of at "
				       "least %g Hz", rec->path, o->env_lo, o->env_hi,
				       r->env_hi - r->env_lo, r->resolution,
				       4 * r->resolution);
			goto done;
		}
		if (r->env_hi < o->env_hi &&
		    (rc = warn(res, "%s record: the envelope band's upper edge "
			       "%g Hz is above its Nyquist frequency; the band "
			       "used is %g:%g Hz", r->label, o->env_hi,
			       r->env_lo, r->env_hi)))
			goto done;
	}
	x = malloc(r->n * sizeof *x);
	env = o->envelope ? malloc(r->n * sizeof *env) : NULL;
	r->f = malloc(r->nbins * sizeof *r->f);
	r->amp = malloc(rec->nchan * r->nbins * sizeof *r->amp);
	r->amp_raw = o->envelope ? malloc(rec->nchan * r->nbins *
					  sizeof *r->amp_raw) : NULL;
	r->sigma = calloc(rec->nchan, sizeof *r->sigma);
	r->lambda = calloc(rec->nchan, sizeof *r->lambda);
	r->dead = calloc(rec->nchan, sizeof *r->dead);
	if (!x || (o->envelope && (!env || !r->amp_raw)) || !r->f || !r->amp ||
	    !r->sigma || !r->lambda || !r->dead) {
		rc = EMA_ERROR(EMA_ENOMEM, "no memory for %s", rec->path);
		goto done;
	}
	for (k = 0; k < r->nbins; k++)
		r->f[k] = (double)k * r->df;
	for (c = 0; c < rec->nchan; c++) {
		const double *src = ema_record_channel(rec, c) + r->i0;
		double *a = r->amp + c * r->nbins;
		memcpy(x, src, r->n * sizeof *x);
		r->dead[c] = is_constant(x, r->n);
		if (r->dead[c]) {
			memset(a, 0, r->nbins * sizeof *a);
			if (r->amp_raw)
				memset(r->amp_raw + c * r->nbins, 0,
				       r->nbins * sizeof *a);
			continue;
		}
		if (wv && (rc = ema_spec_wavelet_denoise(wv, x, &r->sigma[c],
							 &r->lambda[c])))
			goto done;
		if (o->envelope) {
			if ((rc = ema_spec_amplitude(sp, x, 1,
						     r->amp_raw + c * r->nbins)))
				goto done;
			if ((rc = ema_spec_envelope(spe, x, 1, fs, r->env_lo,
						    r->env_hi, env)))
				goto done;
			rc = ema_spec_amplitude(sp, env, 1, a);
		} else {
			rc = ema_spec_amplitude(sp, x, 1, a);
		}
		if (rc)
			goto done;
	}
done:
	free(x);
	free(env);
	if (spe != sp)
		ema_spec_free(spe);
	ema_spec_free(sp);
	ema_spec_wavelet_free(wv);
	return rc;
}

static const char *amp_name(ema_spectrum_amp a)
{
	return a == EMA_SPECTRUM_AMP_RMS ? "rms" : "peak";
}

static int spectra_of_file(const ema_spectrum_opts *o, ema_spectrum_rec *r,
			   ema_spectrum_result *res)
{
	const ema_record *rec = r->rec;
	const char *ha = ema_record_meta(rec, "amplitude");
	const char *hu = ema_record_meta(rec, "unit");
	ema_spectrum_amp hk = EMA_SPECTRUM_AMP_UNSTATED;
	size_t c, k;
	double scale;
	int rc;

	if (ha) {
		int rms = strstr(ha, "rms") || strstr(ha, "RMS");
		int pk = strstr(ha, "peak") != NULL;
		if (rms == pk)
			return EMA_ERROR(EMA_EINPUT,
					 "%s: the header's '# amplitude: %s' says "
					 "neither 'peak' nor 'rms'", rec->path, ha);
		hk = rms ? EMA_SPECTRUM_AMP_RMS : EMA_SPECTRUM_AMP_PEAK;
	}
	if (o->amp_kind && hk && o->amp_kind != hk)
		return EMA_ERROR(EMA_ECONFIG,
				 "%s: --amplitude %s contradicts the header's "
				 "'# amplitude: %s'", rec->path,
				 amp_name(o->amp_kind), ha);
	r->amp_in = o->amp_kind ? o->amp_kind : hk;
	if (!r->amp_in)
		return EMA_ERROR(EMA_ECONFIG,
				 "%s: state whether the amplitudes are one-sided "
				 "peak or RMS values (--amplitude peak|rms, or a "
				 "header line '# amplitude: peak')", rec->path);
	if (o->unit && hu && strcmp(o->unit, hu))
		return EMA_ERROR(EMA_ECONFIG,
				 "%s: --unit '%s' contradicts the header's "
				 "'# unit: %s'", rec->path, o->unit, hu);
	r->unit = o->unit ? o->unit : hu;
	if (!r->unit || !*r->unit)
		return EMA_ERROR(EMA_ECONFIG,
				 "%s: state the amplitude unit (--unit TEXT, or "
				 "a header line '# unit: g')", rec->path);
	r->spec_kind = ema_record_meta(rec, "kind");
	r->nbins = rec->n;
	r->n = rec->n;
	r->df = rec->df;
	r->resolution = rec->df_max;
	r->uniform = rec->uniform;
	if (rec->df_max > 2 * o->delta)
		return EMA_ERROR(EMA_ECONFIG,
				 "%s: frequency spacing up to %g Hz is coarser "
				 "than the peak window 2 delta = %g Hz: a "
				 "harmonic can fall between two points (raise "
				 "--delta)", rec->path, rec->df_max,
				 2 * o->delta);
	if (rec->df_max > o->delta &&
	    (rc = warn(res, "%s record: frequency spacing up to %g Hz exceeds "
		       "delta = %g Hz: the peak window holds at most two "
		       "points", r->label, rec->df_max, o->delta)))
		return rc;
	if (!rec->uniform &&
	    (rc = warn(res, "%s record: the frequencies are not uniformly "
		       "spaced (mean %g Hz, largest %g Hz)", r->label, rec->df,
		       rec->df_max)))
		return rc;
	r->f = malloc(r->nbins * sizeof *r->f);
	r->amp = malloc(rec->nchan * r->nbins * sizeof *r->amp);
	r->dead = calloc(rec->nchan, sizeof *r->dead);
	if (!r->f || !r->amp || !r->dead)
		return EMA_ERROR(EMA_ENOMEM, "no memory for %s", rec->path);
	memcpy(r->f, rec->x, r->nbins * sizeof *r->f);
	scale = r->amp_in == EMA_SPECTRUM_AMP_RMS ? sqrt(2.0) : 1.0;
	for (c = 0; c < rec->nchan; c++) {
		const double *src = ema_record_channel(rec, c);
		double mx = 0;
		for (k = 0; k < r->nbins; k++) {
			r->amp[c * r->nbins + k] = scale * src[k];
			mx = fmax(mx, src[k]);
		}
		r->dead[c] = !(mx > 0);
	}
	return EMA_OK;
}

/* Read one record and compute its spectra. */
static int prepare(const ema_spectrum_opts *o, ema_spectrum_rec *r,
		   ema_spectrum_result *res);

static int load(const ema_spectrum_opts *o, const char *path,
		const char *channels, ema_spectrum_rec *r,
		ema_spectrum_result *res)
{
	ema_record_opts ro;
	int rc;

	memset(&ro, 0, sizeof ro);
	ro.rate = o->rate;
	ro.channels = channels;
	ro.kind = o->input_kind;
	ro.max_abs = o->max_abs;
	ro.max_bytes = o->max_bytes;
	rc = ema_record_read(path, &ro, &r->rec);
	if (rc)
		return rc;
	return prepare(o, r, res);
}

/* Spectra, f_b channel and dead channels of the record held by r. */
static int prepare(const ema_spectrum_opts *o, ema_spectrum_rec *r,
		   ema_spectrum_result *res)
{
	const char *path = r->rec->path;
	size_t c, ndead = 0;
	int rc;

	if (r->rec->kind != o->input_kind)
		return EMA_ERROR(EMA_ECONFIG, "%s is a %s, the options are for a "
				 "%s", path, r->rec->kind == EMA_RECORD_SPECTRUM ?
				 "spectrum" : "time record", o->input_kind ==
				 EMA_RECORD_SPECTRUM ? "spectrum" : "time record");
	rc = o->input_kind == EMA_RECORD_SPECTRUM ? spectra_of_file(o, r, res)
						  : spectra_of_time(o, r, res);
	if (rc)
		return rc;
	if (o->input_kind == EMA_RECORD_TIME)
		r->unit = o->unit;
	r->fb_chan = 0;
	if (o->fb_channel) {
		r->fb_chan = ema_record_find(r->rec, o->fb_channel);
		if (r->fb_chan < 0)
			return EMA_ERROR(EMA_ECONFIG, "%s: --fb-channel '%s' is "
					 "not among the analysed channels",
					 path, o->fb_channel);
	}
	for (c = 0; c < r->rec->nchan; c++) {
		if (!r->dead[c])
			continue;
		ndead++;
		if ((rc = warn(res, "%s record: channel '%s' is constant over "
			       "the analysed range (a dead channel?): its lines, "
			       "background ratios and FC are not computed",
			       r->label, r->rec->names[c])))
			return rc;
	}
	if (ndead == r->rec->nchan)
		return EMA_ERROR(EMA_EINPUT, "%s: %s constant over the analysed "
				 "range (a dead sensor or an unconnected "
				 "input): there is no spectrum to analyse",
				 path, r->rec->nchan == 1 ? "the channel is" :
				 "every channel is");
	return EMA_OK;
}

/* ---- peaks ---- */

static int search_fb(const ema_spectrum_opts *o, ema_spectrum_rec *r,
		     ema_spectrum_result *res)
{
	const double *a = r->amp + (size_t)r->fb_chan * r->nbins;
	int rc;

	if (r->dead[r->fb_chan])
		return EMA_ERROR(EMA_EINPUT, "%s: channel '%s', on which f_b is "
				 "searched, is constant (dead); choose another "
				 "with --fb-channel", r->rec->path,
				 r->rec->names[r->fb_chan]);
	rc = ema_spectrum_find(r->f, a, r->nbins, o->lo, o->hi, o->refine,
			       &r->fb, &r->fb_bin, &r->fb_bin_amp, &r->fb_edge);
	if (rc)
		return rc;
	if (r->fb_edge)
		return warn(res, "f_b = %.6f Hz is the maximum at the %s edge of "
			    "--fb-search %g:%g Hz in the %s record: the line "
			    "may lie outside the band; widen it", r->fb,
			    r->fb_edge < 0 ? "lower" : "upper", o->lo, o->hi,
			    r->label);
	return EMA_OK;
}

static int harmonics(const ema_spectrum_opts *o, ema_spectrum_rec *r,
		     double fb, ema_spectrum_result *res)
{
	size_t c;
	int h, rc;
	double last = r->f[r->nbins - 1];

	r->fb = fb;
	if (o->nharm * fb - o->delta > last)
		return EMA_ERROR(EMA_ECONFIG,
				 "%s: harmonic %d of f_b = %g Hz (%g Hz) lies "
				 "beyond the spectrum's last point %g Hz", r->rec->path,
				 o->nharm, fb, o->nharm * fb, last);
	r->harm = calloc(r->rec->nchan * (size_t)o->nharm, sizeof *r->harm);
	if (!r->harm)
		return EMA_ERROR(EMA_ENOMEM, "no memory");
	for (c = 0; c < r->rec->nchan; c++) {
		const double *a = r->amp + c * r->nbins;
		for (h = 1; h <= o->nharm; h++) {
			ema_spectrum_harm *ph =
				&r->harm[c * (size_t)o->nharm + (size_t)(h - 1)];
			ph->target = h * fb;
			if (r->dead[c]) {
				ph->peak_bin = ph->amp = ph->bgmed = NAN;
				ph->ratio = NAN;
				continue;
			}
			rc = ema_spectrum_peak(r->f, a, r->nbins, ph->target,
					       o->delta, &ph->amp, &ph->peak_bin);
			if (rc)
				return rc;
			rc = ema_spectrum_background(r->f, a, r->nbins,
						     ph->target, o->bg,
						     &ph->bgmed);
			if (rc)
				return rc;
			ph->ratio = ph->bgmed > 0 ? ph->amp / ph->bgmed : NAN;
			if (!isfinite(ph->ratio) &&
			    (rc = warn(res, "%s record, channel '%s', h = %d: the "
				       "background median within %g Hz is zero; no "
				       "background ratio", r->label,
				       r->rec->names[c], h, o->bg)))
				return rc;
		}
	}
	return EMA_OK;
}

static int check_opts(const ema_spectrum_opts *o, int two)
{
	if (o->fb_given ? !(o->fb > 0) || !isfinite(o->fb)
			: !(o->lo >= 0) || !(o->hi > o->lo) || !isfinite(o->hi))
		return EMA_ERROR(EMA_ECONFIG, "f_b must be given (> 0) or "
				 "searched in 0 <= lo < hi");
	if (o->nharm < 1 || o->nharm > 1000 || (two && o->nharm < 3))
		return EMA_ERROR(EMA_ECONFIG, "%d harmonics: at least 1, and 3 "
				 "for FC", o->nharm);
	if (!(o->delta > 0) || !isfinite(o->delta) || !(o->bg > 0) ||
	    !isfinite(o->bg))
		return EMA_ERROR(EMA_ECONFIG, "delta %g and background "
				 "half-width %g Hz must be positive", o->delta,
				 o->bg);
	if (o->zero_pad < 1 || o->zero_pad > EMA_SPECTRUM_MAX_PAD)
		return EMA_ERROR(EMA_ECONFIG, "zero padding %d must be in 1..%d",
				 o->zero_pad, EMA_SPECTRUM_MAX_PAD);
	if (!(o->t_end > o->t_start) || !isfinite(o->t_start))
		return EMA_ERROR(EMA_ECONFIG, "t_end %g s must exceed t_start "
				 "%g s", o->t_end, o->t_start);
	return EMA_OK;
}

static ema_spectrum_result *result_new(void)
{
	ema_spectrum_result *res = calloc(1, sizeof *res);

	if (!res)
		return NULL;
	res->rec[0].label = "input";
	res->rec[1].label = "faulty";
	res->nrec = 1;
	return res;
}

/* Everything after the records are read and their spectra taken. */
static int analyse(const ema_spectrum_opts *o, ema_spectrum_result *res)
{
	ema_spectrum_rec *ri = &res->rec[0], *rf = &res->rec[1];
	double fb;
	size_t c;
	int rc;

	if (res->nrec == 2) {
		if (o->envelope && (ri->env_lo != rf->env_lo ||
				    ri->env_hi != rf->env_hi))
			return EMA_ERROR(EMA_ECONFIG,
				       "--envelope %g:%g Hz: the band used would be "
				       "%g:%g Hz for the input record but %g:%g Hz "
				       "for the faulty one (Nyquist %g and %g Hz); "
				       "FC must compare the same band: give an "
				       "upper edge <= %g Hz", o->env_lo, o->env_hi,
				       ri->env_lo, ri->env_hi, rf->env_lo,
				       rf->env_hi, ri->rec->rate / 2,
				       rf->rec->rate / 2,
				       fmin(ri->env_hi, rf->env_hi));
		if (o->input_kind == EMA_RECORD_SPECTRUM &&
		    strcmp(ri->unit, rf->unit))
			return EMA_ERROR(EMA_ECONFIG, "the two spectra have different "
				       "units ('%s' and '%s'): FC compares "
				       "amplitudes", ri->unit, rf->unit);
	}
	if (o->fb_given) {
		fb = o->fb;
		res->fb_source = "given";
	} else if (res->nrec == 2) {
		if ((rc = search_fb(o, rf, res)))
			return rc;
		fb = rf->fb;
		ri->fb_bin = rf->fb_bin;
		ri->fb_bin_amp = NAN;
		ri->fb_chan = rf->fb_chan;
		res->fb_source = "search on faulty";
	} else {
		if ((rc = search_fb(o, ri, res)))
			return rc;
		fb = ri->fb;
		res->fb_source = "search on input";
	}
	if ((rc = harmonics(o, ri, fb, res)))
		return rc;
	if (res->nrec < 2)
		return EMA_OK;
	if ((rc = harmonics(o, rf, fb, res)))
		return rc;
	res->fc = malloc(ri->rec->nchan * sizeof *res->fc);
	if (!res->fc)
		return EMA_ERROR(EMA_ENOMEM, "no memory");
	for (c = 0; c < ri->rec->nchan; c++) {
		double pn[3], pf[3];
		int h;
		res->fc[c] = NAN;
		if (ri->dead[c] || rf->dead[c])
			continue;
		for (h = 0; h < 3; h++) {
			pn[h] = ri->harm[c * (size_t)o->nharm + (size_t)h].amp;
			pf[h] = rf->harm[c * (size_t)o->nharm + (size_t)h].amp;
		}
		if (ema_spec_fc(pn, pf, &res->fc[c])) {
			res->fc[c] = NAN;
			if ((rc = warn(res, "channel '%s': no FC (%s)",
				       ri->rec->names[c], ema_error_message())))
				return rc;
		}
	}
	return EMA_OK;
}

int ema_spectrum_run(const ema_spectrum_opts *o, ema_spectrum_result **out)
{
	ema_spectrum_result *res;
	int rc;

	*out = NULL;
	if ((rc = check_opts(o, o->faulty != NULL)))
		return rc;
	if (!o->input)
		return EMA_ERROR(EMA_ECONFIG, "no input record");
	if (!(res = result_new()))
		return EMA_ERROR(EMA_ENOMEM, "no memory");
	rc = load(o, o->input, o->channels, &res->rec[0], res);
	if (!rc && o->faulty) {
		char *names = join_names(res->rec[0].rec);
		res->nrec = 2;
		rc = names ? load(o, o->faulty, names, &res->rec[1], res)
			   : EMA_ERROR(EMA_ENOMEM, "no memory");
		free(names);
	}
	if (!rc)
		rc = analyse(o, res);
	if (rc) {
		ema_spectrum_free(res);
		return rc;
	}
	*out = res;
	return EMA_OK;
}

int ema_spectrum_run_records(const ema_spectrum_opts *o, ema_record *input,
			     ema_record *faulty, ema_spectrum_result **out)
{
	ema_spectrum_result *res = NULL;
	size_t c;
	int rc;

	*out = NULL;
	if (!input || !(res = result_new())) {
		ema_record_free(input);
		ema_record_free(faulty);
		return input ? EMA_ERROR(EMA_ENOMEM, "no memory")
			     : EMA_ERROR(EMA_ECONFIG, "no input record");
	}
	res->rec[0].rec = input;
	res->rec[1].rec = faulty;
	res->nrec = faulty ? 2 : 1;
	if ((rc = check_opts(o, faulty != NULL)))
		goto fail;
	if (faulty) {
		rc = faulty->nchan == input->nchan ? EMA_OK : EMA_ECONFIG;
		for (c = 0; !rc && c < input->nchan; c++)
			if (strcmp(input->names[c], faulty->names[c]))
				rc = EMA_ECONFIG;
		if (rc) {
			rc = EMA_ERROR(EMA_ECONFIG, "%s and %s do not hold the same "
				       "channels in the same order", input->path,
				       faulty->path);
			goto fail;
		}
	}
	if ((rc = prepare(o, &res->rec[0], res)) ||
	    (faulty && (rc = prepare(o, &res->rec[1], res))) ||
	    (rc = analyse(o, res)))
		goto fail;
	*out = res;
	return EMA_OK;
fail:
	ema_spectrum_free(res);
	return rc;
}
