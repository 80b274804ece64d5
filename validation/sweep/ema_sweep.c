/* ema_sweep.c - one point of a sweep, the signature and the journal
 * (ema_sweep.h): a point's cases run to their steady state with its
 * harmonics, FC and f_b (ema_sweep_run_point, ema_sweep_run_params), the
 * hash of the design, base parameters and settings that names a sweep, and
 * the journal of finished points (open or resume, append, close).  The
 * design (grids, the design CSV, its checks and each point's parameters)
 * is in ema_sweep_design.c.
 */
#include "ema_sweep.h"
#include "ema_error.h"
#include "ema_io.h"
#include "ema_json.h"
#include "ema_spec.h"

#include <errno.h>
#include <jansson.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

const char *const ema_sweep_case_names[EMA_SWEEP_NCASE] = { "normal", "faulty" };

static double now_s(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int ema_sweep_cases_parse(const char *s, int *cases)
{
	char buf[256], *save = NULL, *tok;

	*cases = 0;
	if (strlen(s) >= sizeof buf)
		return -1;
	strcpy(buf, s);
	for (tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
		if (!strcmp(tok, ema_sweep_case_names[0]))
			*cases |= 1;
		else if (!strcmp(tok, ema_sweep_case_names[1]))
			*cases |= 2;
		else
			return -1;
	}
	return *cases ? 0 : -1;
}

int ema_sweep_base_method(ema_params *base)
{
	int fixed;

	ema_sweep_method_default(base);	/* dop853 unless given */
	if (!ema_case_stepper(base->method, &fixed) || fixed)
		return EMA_ERROR(EMA_ECONFIG, "solver.method = %s: the sweep needs an "
				 "adaptive double-precision integrator (dop853, rk45, radau5)",
				 base->method);
	return EMA_OK;
}

long ema_sweep_todo(const unsigned char *done, const ema_sweep_result *res, size_t n,
		    long *todo, size_t *nfailed)
{
	long ntodo = 0;

	for (size_t i = 0; i < n; i++) {
		if (!done[i])
			todo[ntodo++] = (long)i;
		else
			*nfailed += res[i].status != 0;
	}
	return ntodo;
}

/* ---- one point ------------------------------------------------------ */

/* a point's fields before anything is known */
static void result_init(ema_sweep_result *r, long point)
{
	memset(r, 0, sizeof *r);
	r->point = point;
	r->f_b = NAN;
	for (int ch = 0; ch < EMA_NDOF; ch++)
		r->fc[ch] = NAN;
	for (int c = 0; c < EMA_SWEEP_NCASE; c++) {
		r->cs[c].t_settle = r->cs[c].change = NAN;
		for (int ch = 0; ch < EMA_NDOF; ch++)
			for (int h = 0; h < EMA_NHARM; h++)
				r->cs[c].P[ch][h] = NAN;
	}
}

void ema_sweep_run_point(const ema_sweep_design *d, const ema_params *base,
			 const ema_sweep_settings *s, size_t i,
			 ema_sweep_result *r)
{
	const double t0 = now_s();
	ema_params p;

	ema_error_clear();
	if (ema_sweep_point_params(d, base, i, &p) == EMA_OK) {
		ema_sweep_run_params(&p, s, (long)i, r);
		return;
	}
	result_init(r, (long)i);
	r->status = ema_error_status() ? ema_error_status() : EMA_ECONFIG;
	snprintf(r->message, sizeof r->message, "%s", ema_error_message());
	r->wall_s = now_s() - t0;
}

void ema_sweep_run_params(const ema_params *p0, const ema_sweep_settings *s,
			  long point, ema_sweep_result *r)
{
	const double t0 = now_s();
	ema_params p = *p0, pd = *p0;
	ema_derived dd;
	int rc;

	result_init(r, point);
	ema_error_clear();
	if ((rc = ema_params_derive(&pd, &dd)) == EMA_OK)
		r->f_b = dd.f_b;
	if (rc) {
		r->status = rc;
		snprintf(r->message, sizeof r->message, "%s", ema_error_message());
		r->wall_s = now_s() - t0;
		return;
	}
	for (int c = 0; c < EMA_SWEEP_NCASE; c++) {
		ema_sweep_case_result *cr = &r->cs[c];
		ema_params q = p;
		ema_steady st;

		if (!(s->cases & (1 << c)))
			continue;
		q.fault = c ? EMA_FAULT_SPALL : EMA_FAULT_NONE;
		cr->status = ema_steady_run(&q, &s->steady, &st);
		cr->periods = st.periods;
		cr->steps = st.st.steps;
		cr->rejected = st.st.rejected;
		cr->rhs_evals = st.st.rhs_evals;
		cr->wall_s = st.wall_s;
		if (cr->status == EMA_OK) {
			cr->t_settle = st.t_settle;
			cr->change = st.change;
			memcpy(cr->P, st.c.P, sizeof cr->P);
		} else if (!r->status) {
			r->status = cr->status;
			snprintf(r->message, sizeof r->message, "%s: %.1000s",
				 ema_sweep_case_names[c], st.message);
		}
		ema_case_free(&st.c);
	}
	if (!r->status && (s->cases & 3) == 3) {
		int w = 0;
		for (int ch = 0; ch < EMA_NDOF; ch++) {
			double fc;
			ema_error_clear();
			if (ema_spec_fc(r->cs[0].P[ch], r->cs[1].P[ch], &fc) == EMA_OK)
				r->fc[ch] = fc;
			else if (w >= 0 && (size_t)w < sizeof r->message)
				w += snprintf(r->message + w, sizeof r->message - (size_t)w,
					      "%sfc_%s: %s", w ? "; " : "",
					      ema_channel_names[ch], ema_error_message());
		}
	}
	r->wall_s = now_s() - t0;
}

/* ---- signature ------------------------------------------------------ */

static void fnv(uint64_t *h, const char *s)
{
	for (; *s; s++) {
		*h ^= (unsigned char)*s;
		*h *= 1099511628211ULL;
	}
	*h ^= 0xff;
	*h *= 1099511628211ULL;
}

void ema_sweep_signature(const ema_sweep_design *d, const ema_params *base,
			 const ema_sweep_settings *s, char out[17])
{
	uint64_t h = 14695981039346656037ULL;
	char buf[256];
	ema_params p = *base;
	ema_derived dd;
	json_t *j;

	fnv(&h, "emaref-sweep/2");
	fnv(&h, s->version ? s->version : "");	/* another emaref, other numbers */
	for (int k = 0; k < d->nkeys; k++)
		fnv(&h, d->keys[k]);
	for (size_t i = 0; i < d->npoints * (size_t)d->nkeys; i++)
		fnv(&h, d->text[i]);
	/* the base parameters: every entry's value */
	for (size_t i = 0; i < ema_param_count(); i++) {
		if (ema_param_format(&p, i, buf, sizeof buf) == EMA_OK)
			fnv(&h, buf);
	}
	(void)dd;
	(void)j;
	snprintf(buf, sizeof buf, "cases %d tol %.17g max %d min %d", s->cases,
		 s->steady.tol, s->steady.max_periods, s->steady.min_periods);
	fnv(&h, buf);
	snprintf(out, 17, "%016llx", (unsigned long long)h);
}

/* ---- journal -------------------------------------------------------- */

static double unnum(json_t *v)
{
	return json_is_number(v) ? json_number_value(v) : NAN;
}

static json_t *result_json(const ema_sweep_result *r)
{
	json_t *o = json_object(), *cs = json_object(), *fc = json_array();

	json_object_set_new(o, "point", json_integer(r->point));
	json_object_set_new(o, "status", json_integer(r->status));
	json_object_set_new(o, "message", json_string(r->message));
	json_object_set_new(o, "rank", json_integer(r->rank));
	json_object_set_new(o, "f_b", ema_json_finite(r->f_b));
	json_object_set_new(o, "wall_s", ema_json_finite(r->wall_s));
	for (int c = 0; c < EMA_SWEEP_NCASE; c++) {
		const ema_sweep_case_result *cr = &r->cs[c];
		json_t *x = json_object(), *P = json_array();
		for (int ch = 0; ch < EMA_NDOF; ch++)
			for (int h = 0; h < EMA_NHARM; h++)
				json_array_append_new(P, ema_json_finite(cr->P[ch][h]));
		json_object_set_new(x, "status", json_integer(cr->status));
		json_object_set_new(x, "P", P);
		json_object_set_new(x, "t_settle", ema_json_finite(cr->t_settle));
		json_object_set_new(x, "change", ema_json_finite(cr->change));
		json_object_set_new(x, "periods", json_integer(cr->periods));
		json_object_set_new(x, "steps", json_integer((json_int_t)cr->steps));
		json_object_set_new(x, "rejected", json_integer((json_int_t)cr->rejected));
		json_object_set_new(x, "rhs_evals", json_integer((json_int_t)cr->rhs_evals));
		json_object_set_new(x, "wall_s", ema_json_finite(cr->wall_s));
		json_object_set_new(cs, ema_sweep_case_names[c], x);
	}
	json_object_set_new(o, "cases", cs);
	for (int ch = 0; ch < EMA_NDOF; ch++)
		json_array_append_new(fc, ema_json_finite(r->fc[ch]));
	json_object_set_new(o, "fc", fc);
	return o;
}

static int result_from_json(json_t *o, ema_sweep_result *r)
{
	json_t *cs = json_object_get(o, "cases"), *fc = json_object_get(o, "fc");
	const char *msg = json_string_value(json_object_get(o, "message"));

	memset(r, 0, sizeof *r);
	if (!json_is_integer(json_object_get(o, "point")) || !json_is_object(cs) ||
	    !json_is_array(fc) || json_array_size(fc) != EMA_NDOF || !msg)
		return -1;
	r->point = (long)json_integer_value(json_object_get(o, "point"));
	r->status = (int)json_integer_value(json_object_get(o, "status"));
	r->rank = (int)json_integer_value(json_object_get(o, "rank"));
	snprintf(r->message, sizeof r->message, "%s", msg);
	r->f_b = unnum(json_object_get(o, "f_b"));
	r->wall_s = unnum(json_object_get(o, "wall_s"));
	for (int ch = 0; ch < EMA_NDOF; ch++)
		r->fc[ch] = unnum(json_array_get(fc, (size_t)ch));
	for (int c = 0; c < EMA_SWEEP_NCASE; c++) {
		ema_sweep_case_result *cr = &r->cs[c];
		json_t *x = json_object_get(cs, ema_sweep_case_names[c]);
		json_t *P = json_object_get(x, "P");
		if (!json_is_object(x) || !json_is_array(P) ||
		    json_array_size(P) != EMA_NDOF * EMA_NHARM)
			return -1;
		for (int ch = 0; ch < EMA_NDOF; ch++)
			for (int h = 0; h < EMA_NHARM; h++)
				cr->P[ch][h] = unnum(json_array_get(P, (size_t)(ch * EMA_NHARM + h)));
		cr->status = (int)json_integer_value(json_object_get(x, "status"));
		cr->t_settle = unnum(json_object_get(x, "t_settle"));
		cr->change = unnum(json_object_get(x, "change"));
		cr->periods = (int)json_integer_value(json_object_get(x, "periods"));
		cr->steps = (unsigned long)json_integer_value(json_object_get(x, "steps"));
		cr->rejected = (unsigned long)json_integer_value(json_object_get(x, "rejected"));
		cr->rhs_evals = (unsigned long)json_integer_value(json_object_get(x, "rhs_evals"));
		cr->wall_s = unnum(json_object_get(x, "wall_s"));
	}
	return 0;
}

static int journal_new(ema_sweep_journal *j, const char *signature)
{
	char head[256];
	int rc;

	snprintf(head, sizeof head, "{\"emaref_sweep_journal\": 1, \"signature\": \"%s\"}\n",
		 signature);
	if ((rc = ema_out_write_string_now(j->path, head)))	/* not in the unit */
		return rc;
	j->f = ema_out_append(j->path);
	if (!j->f)
		return EMA_ERROR(EMA_EIO, "%s: cannot append: %s", j->path, strerror(errno));
	return EMA_OK;
}

int ema_sweep_journal_open(ema_sweep_journal *j, const char *dir,
			   const char *signature, int resume, size_t npoints,
			   unsigned char *done, ema_sweep_result *res,
			   size_t *ndone)
{
	FILE *f;
	char *buf = NULL, *line, *nl;
	long size;
	size_t complete;
	int rc = EMA_OK, lineno = 0;

	memset(j, 0, sizeof *j);
	*ndone = 0;
	if ((rc = ema_mkdir_p(dir)) ||
	    (rc = ema_path_join(j->path, sizeof j->path, dir, "sweep.journal")))
		return rc;
	if (resume <= 0) {	/* a journal of finished points is never discarded silently */
		size_t lines = 0;
		int ch;
		if (resume == 0 && (f = fopen(j->path, "r"))) {
			while ((ch = getc(f)) != EOF)
				lines += ch == '\n';
			fclose(f);
			if (lines > 1)
				return EMA_ERROR(EMA_ECONFIG, "%s holds %zu finished point(s) of "
						 "an earlier sweep: --resume continues it, --force "
						 "discards it", j->path, lines - 1);
		}
		return journal_new(j, signature);
	}
	if (!(f = fopen(j->path, "r")))
		return journal_new(j, signature);
	if (fseek(f, 0, SEEK_END) || (size = ftell(f)) < 0 || fseek(f, 0, SEEK_SET) ||
	    !(buf = malloc((size_t)size + 1)) ||
	    fread(buf, 1, (size_t)size, f) != (size_t)size) {
		fclose(f);
		free(buf);
		return EMA_ERROR(EMA_EIO, "%s: cannot read the journal", j->path);
	}
	fclose(f);
	buf[size] = '\0';
	/* only whole lines count: a torn last line is cut off */
	nl = strrchr(buf, '\n');
	complete = nl ? (size_t)(nl - buf) + 1 : 0;
	buf[complete] = '\0';
	line = buf;
	while (*line && rc == EMA_OK) {
		json_error_t je;
		json_t *o;
		char *end = strchr(line, '\n');
		*end = '\0';
		lineno++;
		o = json_loads(line, 0, &je);
		if (!o) {
			rc = EMA_ERROR(EMA_EINPUT, "%s:%d: not a journal line (%s)", j->path,
				       lineno, je.text);
		} else if (lineno == 1) {
			const char *sig = json_string_value(json_object_get(o, "signature"));
			if (!json_is_integer(json_object_get(o, "emaref_sweep_journal")) || !sig)
				rc = EMA_ERROR(EMA_EINPUT, "%s:1: not an emaref sweep journal",
					       j->path);
			else if (strcmp(sig, signature) != 0)
				rc = EMA_ERROR(EMA_ECONFIG, "%s was written by another sweep "
					       "(signature %s; this one is %s: a different "
					       "design, parameter set or setting): remove it or "
					       "run without --resume", j->path, sig, signature);
		} else {
			ema_sweep_result r;
			if (result_from_json(o, &r) || r.point < 0 || (size_t)r.point >= npoints)
				rc = EMA_ERROR(EMA_EINPUT, "%s:%d: not a point of this sweep",
					       j->path, lineno);
			else if (!done[r.point]) {
				done[r.point] = 1;
				res[r.point] = r;
				++*ndone;
			}
		}
		json_decref(o);
		line = end + 1;
	}
	free(buf);
	if (rc)
		return rc;
	if (lineno == 0)	/* not even the header: start again */
		return journal_new(j, signature);
	if (truncate(j->path, (off_t)complete) != 0)
		return EMA_ERROR(EMA_EIO, "%s: cannot cut the torn last line: %s",
				 j->path, strerror(errno));
	j->f = ema_out_append(j->path);
	if (!j->f)
		return EMA_ERROR(EMA_EIO, "%s: cannot append: %s", j->path, strerror(errno));
	return EMA_OK;
}

int ema_sweep_journal_append(ema_sweep_journal *j, const ema_sweep_result *r)
{
	json_t *o = result_json(r);
	char *s = o ? json_dumps(o, JSON_COMPACT | JSON_REAL_PRECISION(17)) : NULL;
	int bad;

	json_decref(o);
	if (!s)
		return EMA_ERROR(EMA_ENOMEM, "sweep journal: out of memory");
	bad = fputs(s, j->f) == EOF || fputc('\n', j->f) == EOF || fflush(j->f) ||
	      fsync(fileno(j->f));
	free(s);
	if (bad)
		return EMA_ERROR(EMA_EWRITE, "%s: cannot append point %ld: %s", j->path,
				 r->point, strerror(errno));
	return EMA_OK;
}

void ema_sweep_journal_close(ema_sweep_journal *j)
{
	if (j->f)
		fclose(j->f);
	j->f = NULL;
}

json_t *ema_sweep_result_json(const ema_sweep_result *r);
json_t *ema_sweep_result_json(const ema_sweep_result *r)
{
	return result_json(r);
}
