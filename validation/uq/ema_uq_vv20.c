/* ema_uq_vv20.c - the study's ASME V&V 20 table (issue 24): one row per
 * comparison of a published datum with the model, every row decided by
 * the one rule of ema_vv20.h.
 *
 * Like with like: a datum that is an FFT peak of a record (the paper's
 * simulated f_b and FC, the rig's Table 2) is compared with the model
 * processed the same way (experimental_data/processing.json: the record
 * [t_start, t_end) at the stated sample rate, the window, delta and the
 * peak rule of MODEL_SPEC §10), run here at the nominal point as a real
 * record (no tiling), S; the exact harmonic S_exact stays beside it, and
 * the verdicts under S_exact and under the alternative window are shown.
 * The processing's u_num is |S(rtol) - S(rtol/100)| of the records, and
 * for the paper's FC at least the verification report's FFT u_num.
 * u_input is the propagated standard deviation of the exact value (the
 * propagation evaluates exact harmonics only; the processed value is run
 * at the nominal point), plus for the rig's rows the speed calibration's.
 *
 * u_D per datum from experimental_data/data-uncertainty.json: reading
 * resolution (bin width / sqrt 12 of the stated record; a published
 * frequency on no bin of it is flagged), printed digits (one unit of the
 * last digit / sqrt 12 per printed number), a stated repeatability
 * assumption (the rig: peak scalloping of two independent records), and
 * the sensor location as a comparability note.  Table 2's two readings
 * are two rows.  The rig's f_b is the speed calibration, not a row.
 *
 * The rows carry the model-form hypothesis they were computed under; the
 * study computes one, the configuration given (primary). */
#include "ema_uq_study.h"
#include "ema_uq_out_hyp.h"

#include "ema_error.h"
#include "ema_case_results.h"
#include "ema_spec.h"
#include "ema_vv20.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- the data files ----------------------------------------------------- */

static int load_one(const uq_study *s, const char *name, const char *schema, json_t **out)
{
	char path[4200];
	json_error_t e;
	snprintf(path, sizeof path, "%s/%s", ema_expdata_dir(s->ed), name);
	json_t *j = json_load_file(path, 0, &e);
	if (!j)
		return EMA_ERROR(EMA_EINPUT, "%s:%d: %s", path, e.line, e.text);
	const char *sc = json_string_value(json_object_get(j, "schema"));
	if (!sc || strcmp(sc, schema)) {
		json_decref(j);
		return EMA_ERROR(EMA_EINPUT, "%s: schema: expected \"%s\", found %s%s%s", path, schema,
				 sc ? "\"" : "", sc ? sc : "none", sc ? "\"" : "");
	}
	*out = j;
	return 0;
}

int ema_uq_data_load(uq_study *s)
{
	int rc = load_one(s, "processing.json", "emaref-processing/1", &s->proc);
	if (!rc)
		rc = load_one(s, "data-uncertainty.json", "emaref-data-uncertainty/1", &s->dunc);
	return rc;
}

static const char *rec_key(int rec)
{
	return rec == UQ_REC_PAPER ? "paper" : "rig";
}

/* processing.json <rec>.<key>.value as a number */
static int proc_num(const uq_study *s, int rec, const char *key, double *v)
{
	json_t *e = json_object_get(json_object_get(s->proc, rec_key(rec)), key);
	json_t *x = json_object_get(e, "value");
	if (!json_is_number(x))
		return EMA_ERROR(EMA_EINPUT, "%s/processing.json: %s.%s.value: expected a number",
				 ema_expdata_dir(s->ed), rec_key(rec), key);
	*v = json_number_value(x);
	return 0;
}

static int window_of(const uq_study *s, int rec, const char *field, int *w, const char **name)
{
	json_t *e = json_object_get(json_object_get(s->proc, rec_key(rec)), "window");
	const char *v = json_string_value(json_object_get(e, field));
	if (v && !strcmp(v, "rect"))
		*w = EMA_SPEC_RECT;
	else if (v && !strcmp(v, "hann"))
		*w = EMA_SPEC_HANN;
	else
		return EMA_ERROR(EMA_EINPUT, "%s/processing.json: %s.window.%s = %s: expected "
				 "\"rect\" or \"hann\"", ema_expdata_dir(s->ed), rec_key(rec), field,
				 v ? v : "(missing)");
	*name = v;
	return 0;
}

/* the channel whose normal P1 bin is the model's f_b under the processing */
static int fb_channel(const uq_study *s)
{
	json_t *e = json_object_get(json_object_get(s->proc, "paper"), "f_b_channel");
	const char *v = json_string_value(json_object_get(e, "value"));
	int ch = v ? ema_expdata_channel_index(v) : -1;
	return ch >= 0 ? ch : -1;
}

/* ---- the processed records ------------------------------------------- */

static int run_record(uq_study *s, uq_record *R, double rtol, double q[UQ_NWIN][UQ_NQ])
{
	double P[UQ_NWIN][2][EMA_NDOF][EMA_NHARM], f[UQ_NWIN][2][EMA_NDOF][EMA_NHARM];
	int st, fbch = fb_channel(s);
	for (int fault = 0; fault < 2; fault++) {
		ema_params p = s->base;
		ema_case c;
		/* the options of `emaref report` (ema_report.c run_main): the same run */
		ema_case_opts o = { .t_end = R->t_end, .keep_samples = 1, .harmonics = 1 };
		if ((st = ema_params_set_number(&p, "operation.speed_rpm", R->speed_rpm, "uq record")) ||
		    (st = ema_params_set_number(&p, "solver.rtol", rtol, "uq record")) ||
		    (st = ema_params_set_number(&p, "simulation.t_end", R->t_end, "uq record")) ||
		    (st = ema_params_set(&p, fault ? "model.fault=spall" : "model.fault=none",
					 "uq record")))
			return st;
		st = ema_case_run(&p, &o, &c);
		for (int w = 0; w < UQ_NWIN && !st; w++) {
			ema_fft_opts fo = { (ema_spec_window)R->window[w], R->delta, R->t_start };
			st = ema_case_fft(&c, &fo, P[w][fault], f[w][fault]);
		}
		ema_case_free(&c);
		if (st)
			return st;
	}
	for (int w = 0; w < UQ_NWIN; w++) {
		for (size_t i = 0; i < UQ_NQ; i++)
			q[w][i] = NAN;
		q[w][EMA_UQ_Q_FB] = fbch >= 0 ? f[w][0][fbch][0] : NAN;
		for (int fault = 0; fault < 2; fault++)
			for (int ch = 0; ch < EMA_NDOF; ch++)
				for (int h = 0; h < EMA_NHARM; h++)
					q[w][EMA_UQ_Q_P(fault, ch, h)] = P[w][fault][ch][h];
		for (int ch = 0; ch < EMA_NDOF; ch++) {
			double fc;
			if (ema_spec_fc(P[w][0][ch], P[w][1][ch], &fc) == EMA_OK)
				q[w][EMA_UQ_Q_FC(ch)] = fc;
		}
	}
	ema_error_clear();
	return 0;
}

/* Every rank runs the same records (deterministic: the same numbers on
 * each); a failed record leaves its rows with S = S_exact and says why. */
int ema_uq_records(uq_study *s)
{
	for (int k = 0; k < UQ_NREC; k++) {
		uq_record *R = &s->rec[k];
		double dur;
		int rc;
		if ((rc = proc_num(s, k, "t_start_s", &R->t_start)) ||
		    (rc = proc_num(s, k, "delta_hz", &R->delta)) ||
		    (rc = proc_num(s, k, k == UQ_REC_PAPER ? "t_end_s" : "duration_s", &dur)) ||
		    (rc = window_of(s, k, "value", &R->window[0], &R->wname[0])) ||
		    (rc = window_of(s, k, "alternative", &R->window[1], &R->wname[1])))
			return rc;
		R->t_end = k == UQ_REC_PAPER ? dur : R->t_start + dur;
		if (s->o->quick)	/* as `emaref report --quick` */
			R->t_end = 2.0;
		R->speed_rpm = k == UQ_REC_PAPER ? s->speed0 : s->rig_speed;
		R->rtol = s->base.rtol;
		R->rtol_fine = s->base.rtol / 100;
		ema_uq_say(s, "the %s record: [%g, %g) s at %.2f rpm, %s and %s windows, at rtol %g "
			   "and %g", rec_key(k), R->t_start, R->t_end, R->speed_rpm, R->wname[0],
			   R->wname[1], R->rtol, R->rtol_fine);
		double qf[UQ_NWIN][UQ_NQ];
		if ((rc = run_record(s, R, R->rtol, R->q)) || (rc = run_record(s, R, R->rtol_fine, qf))) {
			snprintf(R->why, sizeof R->why, "the %s record failed: %s", rec_key(k),
				 ema_error_message());
			ema_error_clear();
			continue;
		}
		for (int w = 0; w < UQ_NWIN; w++)
			for (size_t i = 0; i < UQ_NQ; i++)
				R->u[w][i] = fabs(R->q[w][i] - qf[w][i]);
		R->done = 1;
	}
	return 0;
}

/* ---- u_D ------------------------------------------------------------------ */

/* one unit of the last printed digit of a published value (0 for NULL) */
double ema_uq_last_unit(const char *printed)
{
	if (!printed)
		return 0;
	const char *dot = strchr(printed, '.');
	int dec = 0;
	if (dot)
		for (const char *p = dot + 1; *p >= '0' && *p <= '9'; p++)
			dec++;
	return pow(10, -dec);
}

/* the standard deviation of ln sinc(d), d uniform on [0, 1/2] bin (the
 * rectangular window's scalloping; Hann's main lobe for hann), by the
 * midpoint rule on 2000 nodes */
static double scalloping_sd(int window)
{
	const int n = 2000;
	double m = 0, m2 = 0;
	for (int i = 0; i < n; i++) {
		double d = 0.5 * (i + 0.5) / n, x = 3.14159265358979323846 * d, g;
		g = d > 0 ? sin(x) / x : 1;
		if (window == EMA_SPEC_HANN)	/* Hann: sinc(d) / (1 - d^2) */
			g /= 1 - d * d;
		g = log(g);
		m += g;
		m2 += g * g;
	}
	m /= n;
	return sqrt(fmax(m2 / n - m * m, 0));
}

static json_t *datum(const uq_study *s, const char *key)
{
	return json_object_get(json_object_get(s->dunc, "data"), key);
}

static json_t *term(const uq_study *s, const char *key, const char *kind)
{
	size_t i;
	json_t *t;
	json_array_foreach(json_object_get(datum(s, key), "terms"), i, t) {
		const char *k = json_string_value(json_object_get(t, "kind"));
		if (k && !strcmp(k, kind))
			return t;
	}
	return NULL;
}

static const char *reason(json_t *t)
{
	const char *r = json_string_value(json_object_get(t, "reason"));
	return r ? r : "";
}

/* a frequency read off a spectrum of duration T: bin / sqrt 12, and
 * whether f lies on a bin k/T (to a tenth of the printed unit) */
static double reading_u(double f, double T, const char *printed, int *on_bin, char *note,
			size_t nn)
{
	double df = 1 / T, k = f / df;
	double tol = 0.1 * ema_uq_last_unit(printed) / df;
	*on_bin = fabs(k - round(k)) <= tol;
	snprintf(note, nn, "reading: bin 1/%g s = %g Hz, u = %.3g Hz%s", T, df, df / sqrt(12.0),
		 *on_bin ? "" : "; FLAGGED: the published frequency lies on no bin of that record");
	return df / sqrt(12.0);
}

/* ---- the rows ------------------------------------------------------------ */

static vv_row *add_row(uq_study *s, const char *q, const char *src, const char *dat,
		       enum vv_kind k, int ch, int h, int rig, double D)
{
	if (s->nrows == UQ_MAX_ROWS)
		return NULL;
	vv_row *r = &s->rows[s->nrows++];
	memset(r, 0, sizeof *r);
	snprintf(r->quantity, sizeof r->quantity, "%s", q);
	r->source = src;
	r->datum = dat;
	r->kind = k;
	r->ch = ch;
	r->h = h;
	r->rig = rig;
	r->reading = -1;
	r->hypothesis = s->hypothesis;
	r->primary = 1;
	r->D = D;
	r->calib = -1;
	return r;
}

/* the rig rows' u_D: printed digits of the cells and their scalloping */
static void rig_u_D(const uq_study *s, vv_row *r, const double rate[3],
		    const ema_expdata_prov pr[3], int only_h)
{
	json_t *rep = term(s, "rig.table2", "repeatability");
	const char *model = json_string_value(json_object_get(rep, "model"));
	int win = s->rec[UQ_REC_RIG].window[0];
	double sdl = rep && model && !strcmp(model, "scalloping") ? sqrt(2.0) * scalloping_sd(win) : 0;
	double up = 0, ur = 0;
	for (int h = 0; h < 3; h++) {
		if (only_h >= 0 && h != only_h)
			continue;
		double lu = ema_uq_last_unit(pr[h].printed) / sqrt(12.0);	/* % */
		double rr = sdl * (1 + rate[h] / 100) * 100;		/* % */
		up += lu * lu;
		ur += rr * rr;
	}
	double scale = r->kind == VV_FC ? 0.01 : 1;	/* FC: the sum of rates / 100 */
	up = sqrt(up) * scale;
	ur = sqrt(ur) * scale;
	r->u_D = hypot(up, ur);
	snprintf(r->u_D_model, sizeof r->u_D_model, "printed digits %.3g; repeatability "
		 "(scalloping of two independent %s-window records, sd of ln P_f/P_n %.3g) %.3g",
		 up, s->rec[UQ_REC_RIG].wname[0] ? s->rec[UQ_REC_RIG].wname[0] : "rect", sdl, ur);
}

static void build_rows(uq_study *s)
{
	double fb, v, T;
	ema_expdata_prov pv;
	char q[48], note[200];
	if (!ema_expdata_sim_fb(s->ed, &fb, &pv) &&
	    !ema_expdata_number(s->ed, EMA_EXPDATA_SIMULATED, "duration", &T, NULL)) {
		vv_row *r = add_row(s, "f_b", "paper (simulated)", "paper.f_b", VV_FB, 0, 0, 0, fb);
		int on;
		if (r) {
			r->u_D = reading_u(fb, T, pv.printed, &on, note, sizeof note);
			snprintf(r->u_D_model, sizeof r->u_D_model, "%s (the paper's %g s record); "
				 "repeatability 0 (%s)", note, T,
				 reason(term(s, "paper.f_b", "repeatability")));
		}
	}
	ema_error_clear();
	for (int ch = 0; ch < EMA_NDOF; ch++)
		if (ema_expdata_sim_has_fc(s->ed, ema_channel_names[ch]) &&
		    !ema_expdata_sim_fc(s->ed, ema_channel_names[ch], &v, &pv)) {
			snprintf(q, sizeof q, "FC %s", ema_channel_names[ch]);
			vv_row *r = add_row(s, q, "paper (simulated)", "paper.fc", VV_FC, ch, 0, 0, v);
			if (r) {
				r->calib = 0;
				r->u_D = ema_uq_last_unit(pv.printed) / sqrt(12.0);
				snprintf(r->u_D_model, sizeof r->u_D_model, "printed digits (\"%s\") %.3g; "
					 "repeatability 0", pv.printed ? pv.printed : "?", r->u_D);
			}
		}
	enum ema_expdata_reading def = ema_expdata_table2_default(s->ed);
	for (size_t i = 0; i < ema_expdata_table2_nrows(s->ed); i++) {
		const char *name = ema_expdata_table2_row_name(s->ed, i);
		int ch = ema_expdata_channel_index(name);
		double rate[3];
		ema_expdata_prov pr[3];
		if (ch < 0 || ema_expdata_table2_row(s->ed, name, rate, pr))
			continue;
		/* Table 2's two readings: two comparisons */
		for (int a = 0; a < 2; a++) {
			enum ema_expdata_reading rd = a ? (enum ema_expdata_reading)!def : def;
			double fa;
			if (ema_expdata_table2_fc(s->ed, name, rd, &fa))
				continue;
			snprintf(q, sizeof q, "FC %s", name);
			vv_row *r = add_row(s, q, a ? "rig (Table 2, other reading)"
						  : "rig (Table 2, default reading)",
					    "rig.table2", VV_FC, ch, 0, 1, fa);
			if (!r)
				continue;
			r->reading = (int)rd;
			r->calib = a ? 2 : 1;
			/* the cells as that reading's rates */
			double rt[3];
			for (int h = 0; h < 3; h++)
				rt[h] = rd == EMA_EXPDATA_INCREASE_RATE ? rate[h] : h < 2 ? -rate[h] : rate[h];
			rig_u_D(s, r, rt, pr, -1);
		}
		for (int h = 0; h < 3; h++) {
			snprintf(q, sizeof q, "rate %s %s", name, ema_expdata_table2_column(s->ed, h + 1));
			vv_row *r = add_row(s, q, "rig (Table 2, increase rate %)", "rig.table2",
					    VV_RATE, ch, h, 1, rate[h]);
			if (r)
				rig_u_D(s, r, rate, pr, h);
		}
	}
	ema_error_clear();
}

static double row_u_num(const vv_row *r, const double *u, const double *q0)
{
	switch (r->kind) {
	case VV_FB:
		return u[EMA_UQ_Q_FB];
	case VV_FC:
		return u[EMA_UQ_Q_FC(r->ch)];
	case VV_RATE: {
		int n = EMA_UQ_Q_P(0, r->ch, r->h), f = EMA_UQ_Q_P(1, r->ch, r->h);
		double pn = q0[n], pf = q0[f];
		return 100 * hypot(u[f] / fabs(pn), pf * u[n] / (pn * pn));
	}
	}
	return NAN;
}

static const char *decide(const vv_row *r, double S, double u_num)
{
	ema_vv20 v = { .S = S, .D = r->D, .u_num = u_num, .u_input = r->u_input, .u_D = r->u_D,
		       .h95 = r->far_from_normal ? r->h95 : NAN };
	ema_vv20_decide(&v);
	return v.verdict;
}

static void append(char *buf, size_t n, const char *fmt, ...)
	__attribute__((format(printf, 3, 4)));
static void append(char *buf, size_t n, const char *fmt, ...)
{
	size_t l = strlen(buf);
	va_list ap;
	if (l + 1 >= n)
		return;
	va_start(ap, fmt);
	vsnprintf(buf + l, n - l, fmt, ap);
	va_end(ap);
}

static void finish_row(uq_study *s, vv_row *r)
{
	const double *q0 = r->rig ? s->q0_rig : s->q0;
	const uq_record *R = &s->rec[r->rig ? UQ_REC_RIG : UQ_REC_PAPER];
	r->S_exact = ema_uq_row_value(r, q0);
	r->u_num_exact = row_u_num(r, s->u_num, q0);
	r->S = r->S_exact;
	r->u_num = r->u_num_exact;
	r->S_alt = r->u_num_alt = NAN;
	if (R->done) {
		r->processed = 1;
		r->S = ema_uq_row_value(r, R->q[0]);
		r->u_num = row_u_num(r, R->u[0], R->q[0]);
		r->S_alt = ema_uq_row_value(r, R->q[1]);
		r->u_num_alt = row_u_num(r, R->u[1], R->q[1]);
		/* the verification report's FFT u_num (its record is the paper's) */
		if (!r->rig && r->kind == VV_FC && isfinite(s->v_fft_u[EMA_UQ_Q_FC(r->ch)]) &&
		    R->window[0] == EMA_SPEC_RECT)
			r->u_num = fmax(r->u_num, s->v_fft_u[EMA_UQ_Q_FC(r->ch)]);
		snprintf(r->processing, sizeof r->processing, "FFT peak, %s window, [%g, %g) s at "
			 "%.6g rpm, delta %g Hz%s", R->wname[0], R->t_start, R->t_end, R->speed_rpm,
			 R->delta, s->o->quick ? " (quick: shortened record)" : "");
	} else {
		snprintf(r->processing, sizeof r->processing, "exact harmonics (%s)", R->why);
	}
	/* u_input: the propagation's standard deviation of the exact value,
	 * its normality, and for the rig's rows the speed calibration's */
	r->u_input = NAN;
	r->h95 = NAN;
	r->lo = r->hi = r->S_exact;
	if (s->nmc) {
		double *v = malloc(s->nmc * sizeof *v);
		ema_moments m;
		if (v) {
			for (size_t k = 0; k < s->nmc; k++)
				v[k] = ema_uq_row_value(r, s->mc_Q + k * UQ_NQ);
			ema_gsa_moments(v, s->nmc, 1, 0, &m);
			r->u_input = m.sd;
			r->lo = m.min;
			r->hi = m.max;
			r->far_from_normal = ema_vv20_far_from_normal(v, s->nmc, &r->skew, &r->exkurt,
								     &r->h95) == 1;
			free(v);
		}
	}
	if (r->rig && isfinite(r->u_input)) {
		double hq[UQ_NQ];
		for (size_t q = 0; q < UQ_NQ; q++)
			hq[q] = s->q0_rig[q] + s->drig[q];	/* value at +1 rpm */
		double d = ema_uq_row_value(r, hq) - r->S_exact;
		r->u_input = hypot(r->u_input, d * s->rig_speed_u);
		if (r->far_from_normal)
			r->h95 = hypot(r->h95, 2 * d * s->rig_speed_u);
	}
	ema_vv20 v = { .S = r->S, .D = r->D, .u_num = r->u_num, .u_input = r->u_input,
		       .u_D = r->u_D, .h95 = r->far_from_normal ? r->h95 : NAN };
	ema_vv20_decide(&v);
	r->E = v.E;
	r->u_val = v.u_val;
	r->ratio = v.ratio;
	r->verdict = v.verdict;
	r->why = v.why;
	r->verdict_exact = decide(r, r->S_exact, r->u_num_exact);
	r->verdict_alt = isfinite(r->S_alt) ? decide(r, r->S_alt, r->u_num_alt) : NULL;

	/* the cause */
	r->cause[0] = 0;
	append(r->cause, sizeof r->cause, "%s", r->why);
	if (!strcmp(r->verdict, EMA_VV20_INCONSISTENT)) {
		int est = 0;
		if (r->processed && strcmp(r->verdict_exact, r->verdict)) {
			append(r->cause, sizeof r->cause, "; processing: under S_exact the verdict is %s",
			       r->verdict_exact);
			est = 1;
		}
		if (r->rig && r->kind != VV_FB && (r->ch == 2 || r->ch == 4)) {	/* y_s, z_s */
			append(r->cause, sizeof r->cause, "; sensor location: the rig's sensor is on the "
			       "base of bearing #2, a point the model does not have");
			est = 1;
		}
		if (strstr(r->u_D_model, "FLAGGED")) {
			append(r->cause, sizeof r->cause, "; the datum's processing: the published "
			       "frequency lies on no bin of the record the paper states, so it was not "
			       "read as stated");
			est = 1;
		}
		if (s->nmc && (r->D < r->lo || r->D > r->hi)) {
			append(r->cause, sizeof r->cause, "; model form (hypothesis %s): D lies outside "
			       "the exact value's range [%.4g, %.4g] over the assumed parameters",
			       r->hypothesis, r->lo, r->hi);
			est = 1;
		}
		if (!est)
			append(r->cause, sizeof r->cause, "; cause not established");
	} else if (r->processed && strcmp(r->verdict_exact, r->verdict)) {
		append(r->cause, sizeof r->cause, "; the verdict changes under S_exact (%s)",
		       r->verdict_exact);
	}
	if (r->verdict_alt && strcmp(r->verdict_alt, r->verdict))
		append(r->cause, sizeof r->cause, "; under the %s window it is %s", R->wname[1],
		       r->verdict_alt);
	if (r->far_from_normal)
		append(r->cause, sizeof r->cause, "; the propagated S is far from normal (skewness "
		       "%.2g, excess kurtosis %.2g): the central 95 %% interval (half-width %.3g) "
		       "replaces 2 u_input", r->skew, r->exkurt, r->h95);
	if (!s->num.verif)
		append(r->cause, sizeof r->cause, "; u_num: the study's own measured u_num (no "
		       "verification report)");
}

double ema_uq_row_value(const vv_row *r, const double *q)
{
	switch (r->kind) {
	case VV_FB:
		return q[EMA_UQ_Q_FB];
	case VV_FC:
		return q[EMA_UQ_Q_FC(r->ch)];
	case VV_RATE: {
		double pn = q[EMA_UQ_Q_P(0, r->ch, r->h)], pf = q[EMA_UQ_Q_P(1, r->ch, r->h)];
		return pn != 0 ? 100 * (pf - pn) / pn : NAN;
	}
	}
	return NAN;
}

void ema_uq_vv20(uq_study *s)
{
	s->nrows = 0;
	build_rows(s);
	for (size_t i = 0; i < s->nrows; i++)
		finish_row(s, &s->rows[i]);
	ema_uq_hypotheses_vv20(s);	/* every published FC under each hypothesis */
}
