/* ema_sweep_out.c - the outputs of a sweep: sweep.csv, sweep.json and
 * summary.md (ema_sweep.h), each written atomically (ema_io). */
#include "ema_sweep.h"
#include "ema_error.h"
#include "ema_io.h"
#include "ema_json.h"
#include "ema_runinfo.h"

#include <jansson.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

json_t *ema_sweep_result_json(const ema_sweep_result *r);

static int has_case(const ema_sweep_settings *s, int c)
{
	return (s->cases >> c) & 1;
}

static int both(const ema_sweep_settings *s)
{
	return (s->cases & 3) == 3;
}

static void put_num(FILE *f, double v)
{
	if (isfinite(v))
		fprintf(f, "%.17g", v);
}

static void put_quoted(FILE *f, const char *s)
{
	fputc('"', f);
	for (; *s; s++) {
		if (*s == '"')
			fputc('"', f);
		fputc(*s == '\n' || *s == '\r' ? ' ' : *s, f);
	}
	fputc('"', f);
}

static int write_csv(const char *dir, const ema_sweep_design *d,
		     const ema_sweep_settings *s, const ema_sweep_result *res)
{
	char path[4200];
	ema_out o;
	int rc;

	if ((rc = ema_path_join(path, sizeof path, dir, "sweep.csv")) ||
	    (rc = ema_out_open(&o, path)))
		return rc;
	fputs("point", o.f);
	for (int k = 0; k < d->nkeys; k++)
		fprintf(o.f, ",%s", d->keys[k]);
	fputs(",f_b", o.f);
	for (int c = 0; c < EMA_SWEEP_NCASE; c++)
		if (has_case(s, c))
			for (int h = 0; h < EMA_NHARM; h++)
				for (int ch = 0; ch < EMA_NDOF; ch++)
					fprintf(o.f, ",%s_P%d_%s", ema_sweep_case_names[c],
						h + 1, ema_channel_names[ch]);
	if (both(s))
		for (int ch = 0; ch < EMA_NDOF; ch++)
			fprintf(o.f, ",fc_%s", ema_channel_names[ch]);
	fputs(",status,message", o.f);
	for (int c = 0; c < EMA_SWEEP_NCASE; c++)
		if (has_case(s, c))
			fprintf(o.f, ",%1$s_t_settle_s,%1$s_periods,%1$s_change,%1$s_steps,"
				"%1$s_rejected,%1$s_rhs_evals,%1$s_wall_s",
				ema_sweep_case_names[c]);
	fputs(",wall_s\n", o.f);
	for (size_t i = 0; i < d->npoints; i++) {
		const ema_sweep_result *r = &res[i];
		fprintf(o.f, "%zu", i);
		for (int k = 0; k < d->nkeys; k++)
			fprintf(o.f, ",%s", d->text[i * (size_t)d->nkeys + (size_t)k]);
		fputc(',', o.f);
		put_num(o.f, r->f_b);
		for (int c = 0; c < EMA_SWEEP_NCASE; c++)
			if (has_case(s, c))
				for (int h = 0; h < EMA_NHARM; h++)
					for (int ch = 0; ch < EMA_NDOF; ch++) {
						fputc(',', o.f);
						put_num(o.f, r->cs[c].P[ch][h]);
					}
		if (both(s))
			for (int ch = 0; ch < EMA_NDOF; ch++) {
				fputc(',', o.f);
				put_num(o.f, r->fc[ch]);
			}
		fprintf(o.f, ",%s,", r->status ? "failed" : "ok");
		put_quoted(o.f, r->message);
		for (int c = 0; c < EMA_SWEEP_NCASE; c++)
			if (has_case(s, c)) {
				const ema_sweep_case_result *cr = &r->cs[c];
				fputc(',', o.f);
				put_num(o.f, cr->t_settle);
				fprintf(o.f, ",%d,", cr->periods);
				put_num(o.f, cr->change);
				fprintf(o.f, ",%lu,%lu,%lu,", cr->steps, cr->rejected, cr->rhs_evals);
				put_num(o.f, cr->wall_s);
			}
		fputc(',', o.f);
		put_num(o.f, r->wall_s);
		fputc('\n', o.f);
	}
	if ((rc = ema_out_commit(&o)))
		ema_out_abort(&o);
	return rc;
}

static json_t *point_value(const ema_sweep_design *d, size_t i, int k)
{
	double v = d->num[i * (size_t)d->nkeys + (size_t)k];

	return d->numeric[k] && isfinite(v) ? json_real(v) :
	       json_string(d->text[i * (size_t)d->nkeys + (size_t)k]);
}

/* min, mean, max of the finite v[] */
static json_t *stat3(const double *v, size_t n)
{
	double lo = INFINITY, hi = -INFINITY, sum = 0;
	size_t m = 0;
	json_t *o = json_object();

	for (size_t i = 0; i < n; i++)
		if (isfinite(v[i])) {
			lo = fmin(lo, v[i]);
			hi = fmax(hi, v[i]);
			sum += v[i];
			m++;
		}
	json_object_set_new(o, "count", json_integer((json_int_t)m));
	json_object_set_new(o, "min", m ? json_real(lo) : json_null());
	json_object_set_new(o, "mean", m ? json_real(sum / (double)m) : json_null());
	json_object_set_new(o, "max", m ? json_real(hi) : json_null());
	json_object_set_new(o, "sum", json_real(sum));
	return o;
}

static int write_json(const char *dir, const ema_sweep_design *d,
		      const ema_params *base, const ema_sweep_settings *s,
		      const ema_sweep_result *res, const ema_sweep_run_info *info)
{
	char path[4200], sig[17], unit[64];
	json_t *root = json_object(), *des = json_object(), *keys = json_array(),
	       *pts = json_array(), *sol = json_object(), *st = json_object(),
	       *cases = json_array(), *units = json_object();
	ema_params p = *base;
	ema_derived dd;
	double *tmp = malloc((d->npoints + 1) * sizeof *tmp);
	size_t nok = 0;
	int rc;

	if (!root || !tmp) {
		json_decref(root);
		free(tmp);
		return EMA_ERROR(EMA_ENOMEM, "sweep.json: out of memory");
	}
	ema_sweep_signature(d, base, s, sig);
	json_object_set_new(root, "schema", json_string("emaref-sweep/1"));
	json_object_set_new(root, "command", json_string(info->command ? info->command : ""));
	{	/* revision, date, machine (ema_runinfo.h), as every report */
		ema_runinfo prov;
		ema_runinfo_get(&prov, info->command);
		json_object_set_new(root, "revision", json_string(prov.revision));
		json_object_set_new(root, "date", json_string(prov.date));
		json_object_set_new(root, "machine", json_string(prov.machine));
	}
	json_object_set_new(root, "ranks", json_integer(info->ranks));
	json_object_set_new(root, "wall_time_s", ema_json_finite(info->wall_s));
	json_object_set_new(root, "signature", json_string(sig));
	/* the design */
	json_object_set_new(des, "source", json_string(d->file[0] ? d->file : "grid"));
	for (int k = 0; k < d->nkeys; k++) {
		json_t *o = json_object(), *vals = json_array();
		const ema_param_desc *pd = ema_param_get((size_t)d->index[k]);
		json_object_set_new(o, "name", json_string(d->keys[k]));
		json_object_set_new(o, "unit", json_string(pd && pd->unit ? pd->unit : ""));
		ema_param_range((size_t)d->index[k], unit, sizeof unit);
		json_object_set_new(o, "allowed", json_string(unit));
		if (!d->file[0]) {
			json_object_set_new(o, "grid", json_string(d->spec[k]));
			json_object_set_new(o, "log", json_boolean(d->logscale[k]));
			for (size_t i = 0; i < d->nval[k]; i++) {
				double v = strtod(d->val[k][i], NULL);
				json_array_append_new(vals, d->numeric[k] ? json_real(v) :
						      json_string(d->val[k][i]));
			}
			json_object_set_new(o, "values", vals);
		} else {
			json_decref(vals);
		}
		json_array_append_new(keys, o);
	}
	json_object_set_new(des, "keys", keys);
	json_object_set_new(des, "points", json_integer((json_int_t)d->npoints));
	json_object_set_new(des, "order", json_string(d->file[0] ?
		"the rows of the design file" :
		"full factorial, the first key varying slowest"));
	json_object_set_new(root, "design", des);
	/* the fixed parameters with provenance */
	if (ema_params_derive(&p, &dd) == EMA_OK)
		json_object_set_new(root, "parameters", ema_params_json(&p, &dd));
	/* solver settings */
	json_object_set_new(sol, "method", json_string(base->method));
	json_object_set_new(sol, "rtol", json_real(base->rtol));
	json_object_set_new(sol, "atol_scale", json_real(base->atol_scale));
	json_object_set_new(sol, "harmonics", json_string(ema_harm_method_text(EMA_HARM_QUADRATURE)));
	{
		json_t *ss = json_object();
		json_object_set_new(ss, "tolerance", json_real(s->steady.tol > 0 ? s->steady.tol :
				    base->atol_scale * base->rtol));
		json_object_set_new(ss, "max_periods", json_integer(s->steady.max_periods > 0 ?
				    s->steady.max_periods : 200));
		json_object_set_new(ss, "min_periods", json_integer(s->steady.min_periods > 0 ?
				    s->steady.min_periods : 2));
		json_object_set_new(ss, "criterion", json_string(
			"whole periods T_b until max |u(t+T_b) - u(t)| / scale_u <= tolerance over "
			"u = x_s, x_n, y_s, y_n, z_s, z~_n - z_s - eta theta~_s, theta~_s - "
			"theta~_m and their velocities (scale_u: the integrator's tolerance "
			"scales); the harmonics are those of the converged period"));
		json_object_set_new(sol, "steady_state", ss);
	}
	for (int c = 0; c < EMA_SWEEP_NCASE; c++)
		if (has_case(s, c))
			json_array_append_new(cases, json_string(ema_sweep_case_names[c]));
	json_object_set_new(sol, "cases", cases);
	json_object_set_new(root, "solver", sol);
	json_object_set_new(units, "f_b", json_string("Hz"));
	json_object_set_new(units, "P", json_string("m/s^2 (theta_s, theta_m: rad/s^2), "
		"amplitude of the h-th harmonic of the acceleration; P[channel][h-1]"));
	json_object_set_new(units, "fc", json_string("1 (Eq. 34)"));
	json_object_set_new(units, "t_settle", json_string("s"));
	json_object_set_new(units, "change", json_string("1 (of the tolerance scales)"));
	json_object_set_new(units, "wall_s", json_string("s"));
	json_object_set_new(root, "units", units);
	/* every point */
	for (size_t i = 0; i < d->npoints; i++) {
		json_t *o = ema_sweep_result_json(&res[i]), *v = json_object(), *P, *cs;
		for (int k = 0; k < d->nkeys; k++)
			json_object_set_new(v, d->keys[k], point_value(d, i, k));
		json_object_set_new(o, "values", v);
		json_object_set_new(o, "status", json_string(res[i].status ? "failed" : "ok"));
		json_object_set_new(o, "status_code", json_integer(res[i].status));
		/* P as {channel: [P1, P2, P3]} for the cases that ran */
		cs = json_object_get(o, "cases");
		for (int c = 0; c < EMA_SWEEP_NCASE; c++) {
			json_t *x = json_object_get(cs, ema_sweep_case_names[c]);
			if (!has_case(s, c)) {
				json_object_del(cs, ema_sweep_case_names[c]);
				continue;
			}
			P = json_object();
			for (int ch = 0; ch < EMA_NDOF; ch++) {
				json_t *a = json_array();
				for (int h = 0; h < EMA_NHARM; h++)
					json_array_append_new(a,
						ema_json_finite(res[i].cs[c].P[ch][h]));
				json_object_set_new(P, ema_channel_names[ch], a);
			}
			json_object_set_new(x, "P", P);
		}
		{
			json_t *fc = json_object();
			for (int ch = 0; ch < EMA_NDOF; ch++)
				json_object_set_new(fc, ema_channel_names[ch],
						    ema_json_finite(res[i].fc[ch]));
			json_object_set_new(o, "fc", fc);
		}
		json_array_append_new(pts, o);
		nok += res[i].status == 0;
	}
	json_object_set_new(root, "points", pts);
	/* statistics */
	json_object_set_new(st, "points", json_integer((json_int_t)d->npoints));
	json_object_set_new(st, "ok", json_integer((json_int_t)nok));
	json_object_set_new(st, "failed", json_integer((json_int_t)(d->npoints - nok)));
	json_object_set_new(st, "resumed", json_integer((json_int_t)info->resumed));
	for (size_t i = 0; i < d->npoints; i++)
		tmp[i] = res[i].wall_s;
	json_object_set_new(st, "point_wall_s", stat3(tmp, d->npoints));
	json_object_set_new(st, "points_per_s", info->wall_s > 0 ?
			    json_real((double)(d->npoints - info->resumed) / info->wall_s) :
			    json_null());
	for (int c = 0; c < EMA_SWEEP_NCASE; c++) {
		json_t *x;
		if (!has_case(s, c))
			continue;
		x = json_object();
		for (size_t i = 0; i < d->npoints; i++)
			tmp[i] = res[i].cs[c].t_settle;
		json_object_set_new(x, "t_settle_s", stat3(tmp, d->npoints));
		for (size_t i = 0; i < d->npoints; i++)
			tmp[i] = res[i].cs[c].periods;
		json_object_set_new(x, "periods", stat3(tmp, d->npoints));
		for (size_t i = 0; i < d->npoints; i++)
			tmp[i] = (double)res[i].cs[c].steps;
		json_object_set_new(x, "steps", stat3(tmp, d->npoints));
		for (size_t i = 0; i < d->npoints; i++)
			tmp[i] = (double)res[i].cs[c].rhs_evals;
		json_object_set_new(x, "rhs_evals", stat3(tmp, d->npoints));
		for (size_t i = 0; i < d->npoints; i++)
			tmp[i] = res[i].cs[c].wall_s;
		json_object_set_new(x, "wall_s", stat3(tmp, d->npoints));
		json_object_set_new(st, ema_sweep_case_names[c], x);
	}
	json_object_set_new(root, "statistics", st);
	free(tmp);
	{
		char *text = json_dumps(root, JSON_INDENT(2) | JSON_REAL_PRECISION(17));
		json_decref(root);
		if (!text)
			return EMA_ERROR(EMA_ENOMEM, "sweep.json: out of memory");
		if (!(rc = ema_path_join(path, sizeof path, dir, "sweep.json"))) {
			size_t n = strlen(text);
			char *t2 = realloc(text, n + 2);
			if (t2) {
				text = t2;
				strcpy(text + n, "\n");
			}
			rc = ema_out_write_string(path, text);
		}
		free(text);
	}
	return rc;
}

/* ---- summary.md ----------------------------------------------------- */

/* "key=value, key=value" of point i */
static void where(const ema_sweep_design *d, size_t i, char *buf, size_t n)
{
	size_t w = 0;

	buf[0] = '\0';
	for (int k = 0; k < d->nkeys && w < n; k++)
		w += (size_t)snprintf(buf + w, n - w, "%s%s = %s", k ? ", " : "",
				      d->keys[k], d->text[i * (size_t)d->nkeys + (size_t)k]);
}

/* the paper's pattern on channel ch at point r: P1, P2 fall, P3 rises */
static int pattern(const ema_sweep_result *r, int ch)
{
	const double *n = r->cs[0].P[ch], *f = r->cs[1].P[ch];

	return f[0] < n[0] && f[1] < n[1] && f[2] > n[2];
}

/* the kind of a failed point: 0 state outside the physical range, 1 no
 * periodic steady state, 2 divergence (state not finite, step underflow,
 * step budget), 3 other */
static const char *const fail_kind_name[4] = {
	"State outside the physical range", "No periodic steady state",
	"Divergence", "Other failures"
};

static int fail_kind(const ema_sweep_result *r)
{
	if (strstr(r->message, "physical range"))
		return 0;
	if (strstr(r->message, "no periodic steady state"))
		return 1;
	if (r->status == EMA_EDIVERGE || r->status == EMA_ESTEP || r->status == EMA_EMAXSTEP)
		return 2;
	return 3;
}

static int write_summary(const char *dir, const ema_sweep_design *d,
			 const ema_sweep_settings *s, const ema_sweep_result *res,
			 const ema_sweep_run_info *info)
{
	static const int chans[] = { EMA_YN, EMA_YS, EMA_ZN, EMA_ZS, EMA_THM };
	char path[4200], buf[1024];
	size_t nok = 0, nk = (size_t)d->nkeys, stride[EMA_SWEEP_MAXKEYS];
	double wsum = 0;
	ema_out o;
	int rc, nfail = 0;

	if ((rc = ema_path_join(path, sizeof path, dir, "summary.md")) ||
	    (rc = ema_out_open(&o, path)))
		return rc;
	for (size_t i = 0; i < d->npoints; i++) {
		nok += res[i].status == 0;
		wsum += res[i].wall_s;
	}
	fprintf(o.f, "# Sweep summary (generated by emaref sweep)\n\n");
	fprintf(o.f, "- command: `%s`\n", info->command ? info->command : "");
	fprintf(o.f, "- ranks: %d; wall time %.3g s", info->ranks, info->wall_s);
	if (info->resumed)
		fprintf(o.f, " (this run; %zu points taken from the journal)", info->resumed);
	fprintf(o.f, "\n- points: %zu (%zu ok, %zu failed); per point %.3g s of wall "
		"time on average (both cases, steady state detected)\n",
		d->npoints, nok, d->npoints - nok, d->npoints ? wsum / (double)d->npoints : 0.0);
	for (int c = 0; c < EMA_SWEEP_NCASE; c++) {
		double lo = INFINITY, hi = -INFINITY;
		if (!has_case(s, c))
			continue;
		for (size_t i = 0; i < d->npoints; i++)
			if (res[i].status == 0) {
				lo = fmin(lo, res[i].cs[c].t_settle);
				hi = fmax(hi, res[i].cs[c].t_settle);
			}
		if (lo <= hi)
			fprintf(o.f, "- %s case: settling time used %.4g .. %.4g s\n",
				ema_sweep_case_names[c], lo, hi);
	}
	/* every failed point, grouped by kind (issue 24) */
	for (int k = 0; k < 4; k++) {
		size_t nk_fail = 0;
		for (size_t i = 0; i < d->npoints; i++)
			nk_fail += res[i].status && fail_kind(&res[i]) == k;
		if (!nk_fail)
			continue;
		if (!nfail)
			fprintf(o.f, "\n## Failed points\n\n");
		fprintf(o.f, "### %s (%zu point%s)\n\n", fail_kind_name[k], nk_fail,
			nk_fail == 1 ? "" : "s");
		for (size_t i = 0; i < d->npoints; i++)
			if (res[i].status && fail_kind(&res[i]) == k) {
				where(d, i, buf, sizeof buf);
				fprintf(o.f, "- point %zu (%s): %s\n", i, buf, res[i].message);
				nfail++;
			}
		fprintf(o.f, "\n");
	}
	if (!both(s)) {
		fprintf(o.f, "\nFC needs both cases (--cases normal,faulty).\n");
		goto done;
	}
	/* grid strides: neighbours along each key */
	if (!d->file[0]) {
		size_t st = 1;
		for (size_t k = nk; k-- > 0; ) {
			stride[k] = st;
			st *= d->nval[k];
		}
	}
	fprintf(o.f, "\n## FC by channel\n\n");
	{
		/* the paper's operating point, when it is a point of the design */
		ema_params def;
		ema_derived dd;
		ema_params_default(&def);
		ema_params_derive(&def, &dd);
		for (size_t i = 0; i < d->npoints; i++) {
			int same = 1;
			for (size_t k = 0; k < nk && same; k++)
				same = d->numeric[k] && d->num[i * nk + k] ==
				       ema_param_value(&def, (size_t)d->index[k]);
			if (!same)
				continue;
			where(d, i, buf, sizeof buf);
			fprintf(o.f, "At the paper's operating point (%s): ", buf);
			if (res[i].status)
				fprintf(o.f, "failed (%s)", res[i].message);
			for (size_t c = 0; !res[i].status && c < sizeof chans / sizeof chans[0]; c++)
				fprintf(o.f, "%sFC(%s) = %.4g", c ? ", " : "",
					ema_channel_names[chans[c]], res[i].fc[chans[c]]);
			fprintf(o.f, "\n\n");
			break;
		}
	}
	for (size_t c = 0; c < sizeof chans / sizeof chans[0]; c++) {
		int ch = chans[c];
		size_t imax = (size_t)-1, imin = (size_t)-1, npos = 0, nneg = 0, nflip = 0,
		       npat = 0, nfin = 0;
		for (size_t i = 0; i < d->npoints; i++) {
			double v = res[i].fc[ch];
			if (res[i].status || !isfinite(v))
				continue;
			nfin++;
			if (imax == (size_t)-1 || v > res[imax].fc[ch])
				imax = i;
			if (imin == (size_t)-1 || v < res[imin].fc[ch])
				imin = i;
			npos += v > 0;
			nneg += v < 0;
			npat += pattern(&res[i], ch);
		}
		fprintf(o.f, "### %s\n\n", ema_channel_names[ch]);
		if (!nfin) {
			fprintf(o.f, "no finite FC\n\n");
			continue;
		}
		where(d, imax, buf, sizeof buf);
		fprintf(o.f, "- largest FC %.4g at %s\n", res[imax].fc[ch], buf);
		where(d, imin, buf, sizeof buf);
		fprintf(o.f, "- smallest FC %.4g at %s\n", res[imin].fc[ch], buf);
		fprintf(o.f, "- sign: positive at %zu, negative at %zu of %zu points\n",
			npos, nneg, nfin);
		size_t flips_k[EMA_SWEEP_MAXKEYS] = { 0 };
		if (!d->file[0]) {
			int listed = 0;
			for (size_t i = 0; i < d->npoints; i++)
				for (size_t k = 0; k < nk; k++) {
					size_t r = (i / stride[k]) % d->nval[k], j = i + stride[k];
					double a = res[i].fc[ch], b;
					if (r + 1 >= d->nval[k] || res[i].status || res[j].status)
						continue;
					b = res[j].fc[ch];
					if (!(a * b < 0))
						continue;
					nflip++;
					flips_k[k]++;
					if (listed++ < 8) {
						where(d, i, buf, sizeof buf);
						fprintf(o.f, "%s between %s and %s = %s (FC %.3g -> %.3g)\n",
							listed == 1 ? "- sign flips:\n  -" : "  -", buf,
							d->keys[k], d->text[j * nk + k], a, b);
					}
				}
			if (!nflip)
				fprintf(o.f, "- no sign flip between neighbouring grid points\n");
			else if (nflip > 8)
				fprintf(o.f, "  - ... %zu sign flips in all\n", nflip);
		}
		fprintf(o.f, "- the paper's pattern (P1, P2 fall, P3 rises) holds at %zu of "
			"%zu points", npat, nfin);
		if (npat) {
			fprintf(o.f, "; there the keys range over");
			for (size_t k = 0; k < nk; k++) {
				double lo = INFINITY, hi = -INFINITY;
				if (!d->numeric[k])
					continue;
				for (size_t i = 0; i < d->npoints; i++)
					if (!res[i].status && isfinite(res[i].fc[ch]) &&
					    pattern(&res[i], ch)) {
						lo = fmin(lo, d->num[i * nk + k]);
						hi = fmax(hi, d->num[i * nk + k]);
					}
				fprintf(o.f, "%s %s %.6g .. %.6g", k ? "," : "", d->keys[k], lo, hi);
			}
		}
		fprintf(o.f, "\n\n");
		/* the same in one generated sentence */
		fprintf(o.f, "In words: FC(%s) lies between %.4g and %.4g over the %zu points that ran",
			ema_channel_names[ch], res[imin].fc[ch], res[imax].fc[ch], nfin);
		if (!d->file[0] && nflip) {
			size_t kb = 0;
			for (size_t k = 1; k < nk; k++)
				if (flips_k[k] > flips_k[kb])
					kb = k;
			fprintf(o.f, "; its sign changes %zu time%s between neighbouring points (", nflip,
				nflip == 1 ? "" : "s");
			for (size_t k = 0; k < nk; k++)
				fprintf(o.f, "%s%zu along %s", k ? ", " : "", flips_k[k], d->keys[k]);
			fprintf(o.f, "), so %s sets its sign most", d->keys[kb]);
		} else if (!d->file[0]) {
			fprintf(o.f, "; its sign is %s everywhere", npos ? "positive" : "negative");
		}
		fprintf(o.f, "; the paper's pattern holds %s (%zu of %zu points).\n\n",
			npat == 0 ? "nowhere" : npat == nfin ? "everywhere" : "in part", npat, nfin);
	}
done:
	if ((rc = ema_out_commit(&o)))
		ema_out_abort(&o);
	return rc;
}

int ema_sweep_write(const char *dir, const ema_sweep_design *d,
		    const ema_params *base, const ema_sweep_settings *s,
		    const ema_sweep_result *res, const ema_sweep_run_info *info)
{
	int rc;

	if ((rc = ema_mkdir_p(dir)) || (rc = write_csv(dir, d, s, res)) ||
	    (rc = write_json(dir, d, base, s, res, info)) ||
	    (rc = write_summary(dir, d, s, res, info)))
		return rc;
	return ema_sweep_figures(dir, d, s, res);
}
