/* ema_uq.c - the uncertainty study's computation (ema_uq.h describes
 * every step; ema_uq_out.c writes the results). */
#include "ema_uq_study.h"

#include "ema_error.h"
#include "ema_calib.h"
#include "ema_sweep_exec.h"
#include "ema_io.h"
#include "ema_uq_out_gcal.h"
#include "ema_uq_out_hyp.h"

#include <jansson.h>
#include <stdint.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <stdarg.h>

static double now(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* a message of kind k to the caller's callback (rank 0, unless quiet) */
static void say(const uq_study *s, ema_uq_msg_kind k, const char *fmt, va_list ap)
{
	char text[1024];

	if (!s->o->message)
		return;
	if (s->o->quiet || ema_exec_rank() != 0)
		return;
	vsnprintf(text, sizeof text, fmt, ap);
	s->o->message(s->o->message_ctx, k, text);
}

void ema_uq_say(const uq_study *s, const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	say(s, EMA_UQ_MSG_NOTE, fmt, ap);
	va_end(ap);
}

static void progress(const uq_study *s, ema_uq_msg_kind k, const char *fmt, ...)
	__attribute__((format(printf, 3, 4)));
static void progress(const uq_study *s, ema_uq_msg_kind k, const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	say(s, k, fmt, ap);
	va_end(ap);
}

/* ---- evaluations: batches of points through the sweep engine --------
 * Every rank runs the same study: each batch is handed to ema_sweep_exec
 * (every rank computes, rank 0 collects), then rank 0's results and
 * bookkeeping are broadcast, so every rank continues with the same numbers
 * and takes the same decisions (the calibration's next simplex point, the
 * next batch).  Started alone this is a serial loop. */

typedef struct batch_ctx {
	uq_study *s;
	const ema_params *P;	/* the points' parameters, or */
	const double *U;	/* unit rows of the global inputs */
	double *Q;
	int *status;
	size_t n, done;
	const char *what;
	double t0;
	uint64_t *keys;		/* journal keys (0: none) */
	const int *idx;		/* the ranges of U's columns (NULL: the study's) */
	size_t nidx;
} batch_ctx;

/* the bookkeeping rank 0 broadcasts after a batch */
typedef struct uq_book {
	size_t evals, failed;
	char fail_msg[3][512];
	double eval_s;
	unsigned long rhs;
} uq_book;

static void batch_point(batch_ctx *b, long point, ema_params *p, int *ok)
{
	*ok = 1;
	if (b->P) {
		*p = b->P[point];
	} else if (ema_uq_point(&b->s->base, &b->s->R, b->idx ? b->idx : b->s->idx,
				b->idx ? b->nidx : b->s->k,
				b->U + (size_t)point * (b->idx ? b->nidx : b->s->k), p, "uq sample")) {
		*ok = 0;
	}
}

static void batch_run(void *ctx, long point, ema_sweep_result *r)
{
	batch_ctx *b = ctx;
	ema_params p;
	int ok;
	batch_point(b, point, &p, &ok);
	if (ok) {
		ema_sweep_run_params(&p, &b->s->set, point, r);
		return;
	}
	memset(r, 0, sizeof *r);
	r->point = point;
	r->status = EMA_ECONFIG;
	snprintf(r->message, sizeof r->message, "%s", ema_error_message());
}

static void batch_record(void *ctx, const ema_sweep_result *r)
{
	batch_ctx *b = ctx;
	uq_study *s = b->s;
	if (r->point < 0 || (size_t)r->point >= b->n)
		return;
	ema_uq_from_result(r, b->Q + (size_t)r->point * UQ_NQ);
	if (b->status)
		b->status[r->point] = r->status;
	ema_uq_journal_append(&s->journal, b->keys ? b->keys[r->point] : 0, r->status,
			      b->Q + (size_t)r->point * UQ_NQ, r->cs[0].rhs_evals + r->cs[1].rhs_evals,
			      r->wall_s, r->status ? r->message : "");
	s->evals++;
	s->eval_s += r->wall_s;
	for (int c = 0; c < 2; c++)
		s->rhs += r->cs[c].rhs_evals;
	if (r->status) {
		if (s->failed < 3)
			snprintf(s->fail_msg[s->failed], sizeof s->fail_msg[0], "%.500s", r->message);
		s->failed++;
	}
	b->done++;
	if (b->what && (b->done % 8 == 0 || b->done == b->n)) {
		double el = now() - b->t0;
		progress(s, b->done == b->n ? EMA_UQ_MSG_PROGRESS_END : EMA_UQ_MSG_PROGRESS,
			 "%s %zu/%zu points, %.1f s, about %.0f s left",
			 b->what, b->done, b->n, el, el / b->done * (b->n - b->done));
	}
}

/* the batch b (its own copy: the sweep engine's callbacks get &b) */
static int eval_batch(batch_ctx b);

int ema_uq_eval_batch(uq_study *s, const char *what, const ema_params *P,
		      const double *U, size_t n, double *Q, int *status)
{
	batch_ctx b = { .s = s, .P = P, .U = U, .Q = Q, .status = status, .n = n,
			.what = what, .t0 = now() };
	return eval_batch(b);
}

int ema_uq_eval_units(uq_study *s, const char *what, const int *idx, size_t nidx,
		      const double *U, size_t n, double *Q)
{
	batch_ctx b = { .s = s, .U = U, .Q = Q, .n = n, .what = what, .t0 = now(),
			.idx = idx, .nidx = nidx };
	return eval_batch(b);
}

static int eval_batch(batch_ctx b)
{
	uq_study *s = b.s;
	size_t n = b.n;
	double *Q = b.Q;
	int *status = b.status;
	long *todo = malloc((n ? n : 1) * sizeof *todo);
	b.keys = calloc(n ? n : 1, sizeof *b.keys);
	if (!todo || !b.keys) {
		free(todo);
		free(b.keys);
		return EMA_ERROR(EMA_ENOMEM, "a batch of %zu points", n);
	}
	for (size_t i = 0; i < n * UQ_NQ; i++)
		Q[i] = NAN;
	/* the points the journal holds (--resume) are taken from it, on
	 * every rank alike; the others run */
	long ntodo = 0;
	for (size_t i = 0; i < n; i++) {
		ema_params p;
		int ok;
		batch_point(&b, (long)i, &p, &ok);
		ema_error_clear();
		b.keys[i] = ok ? ema_uq_point_key(&p, &s->set) : 0;
		const uq_journal_entry *e = b.keys[i] ? ema_uq_journal_find(&s->journal, b.keys[i])
						      : NULL;
		if (!e) {
			todo[ntodo++] = (long)i;
			continue;
		}
		memcpy(Q + i * UQ_NQ, e->q, UQ_NQ * sizeof *Q);
		if (status)
			status[i] = e->status;
		s->evals++;
		s->eval_s += e->wall_s;
		s->rhs += e->rhs;
		if (e->status) {
			if (s->failed < 3)
				snprintf(s->fail_msg[s->failed], sizeof s->fail_msg[0], "%.500s", e->message);
			s->failed++;
		}
		s->journal.reused++;
	}
	int rc = ntodo ? ema_sweep_exec(todo, ntodo, batch_run, &b, batch_record, &b) : 0;
	ema_uq_journal_flush(&s->journal);
	free(todo);
	free(b.keys);
	if (rc)
		return rc;
	if (ema_exec_size() > 1) {
		uq_book bk = { s->evals, s->failed, { { 0 } }, s->eval_s, s->rhs };
		memcpy(bk.fail_msg, s->fail_msg, sizeof bk.fail_msg);
		if ((rc = ema_exec_bcast(Q, n * UQ_NQ * sizeof *Q)) ||
		    (status && (rc = ema_exec_bcast(status, n * sizeof *status))) ||
		    (rc = ema_exec_bcast(&bk, sizeof bk)))
			return rc;
		s->evals = bk.evals;
		s->failed = bk.failed;
		memcpy(s->fail_msg, bk.fail_msg, sizeof bk.fail_msg);
		s->eval_s = bk.eval_s;
		s->rhs = bk.rhs;
	}
	for (size_t r = 0; r < n; r++) {
		for (size_t i = 0; i < UQ_NQ; i++) {
			double v = Q[r * UQ_NQ + i];
			if (isfinite(v)) {
				s->qmin[i] = fmin(s->qmin[i], v);
				s->qmax[i] = fmax(s->qmax[i], v);
			}
		}
		ema_uq_identity_add(s, Q + r * UQ_NQ);
	}
	return 0;
}

/* one point; its status (0, or the failure, the message in fail_msg) */
double ema_uq_pattern_fraction(const double *Q, size_t n, int ch)
{
	size_t yes = 0, all = 0;
	for (size_t r = 0; r < n; r++) {
		const double *q = Q + r * UQ_NQ;
		double n1 = q[EMA_UQ_Q_P(0, ch, 0)], f1 = q[EMA_UQ_Q_P(1, ch, 0)];
		double n2 = q[EMA_UQ_Q_P(0, ch, 1)], f2 = q[EMA_UQ_Q_P(1, ch, 1)];
		double n3 = q[EMA_UQ_Q_P(0, ch, 2)], f3 = q[EMA_UQ_Q_P(1, ch, 2)];
		if (!isfinite(n1 + f1 + n2 + f2 + n3 + f3))
			continue;
		all++;
		yes += f1 < n1 && f2 < n2 && f3 > n3;
	}
	return all ? (double)yes / (double)all : NAN;
}

int ema_uq_eval_point(uq_study *s, const ema_params *p, double *q)
{
	int st = 0;
	int rc = ema_uq_eval_batch(s, NULL, p, NULL, 1, q, &st);
	return rc ? rc : st;
}

/* the rows of a design of the global inputs, with progress */
static int eval_design(uq_study *s, const char *what, const double *U,
		       size_t n, double *Q)
{
	return ema_uq_eval_batch(s, what, NULL, U, n, Q, NULL);
}

/* ---- local sensitivities ------------------------------------------- */

/* the step of range ri (0 with L->why set when there is none) */
static double local_step(uq_study *s, size_t ri)
{
	const ema_range *r = &s->R.r[ri];
	uq_local *L = &s->loc[ri];
	L->p0 = r->nominal;
	if (r->dist == EMA_DIST_DISCRETE) {
		snprintf(L->why, sizeof L->why, "discrete: no derivative (see Morris and Sobol)");
		return 0;
	}
	if (!isfinite(r->nominal) || isnan(ema_range_unit(r, r->nominal))) {
		snprintf(L->why, sizeof L->why, "nominal %g outside the range [%g, %g]: no derivative there "
			 "(see Morris and Sobol)", r->nominal, r->lo, r->hi);
		return 0;
	}
	double range = r->hi - r->lo;
	L->s = r->nominal != 0 ? fabs(r->nominal) : 0.5 * range;
	/* from the measured noise (the study's u_num, ema_uq_numerics.c): a
	 * difference of u_num should be a 1e-3 part of the change over the
	 * step: h/s = 1e3 max_q u_num/|Q| (FC quantities), bounded */
	double urel = 0;
	for (int ch = 0; ch < EMA_NDOF; ch++) {
		int q = EMA_UQ_Q_FC(ch);
		if (isfinite(s->u_num[q]) && s->q0[q] != 0)
			urel = fmax(urel, s->u_num[q] / fabs(s->q0[q]));
	}
	double h = fmin(fmax(1e3 * urel * L->s, 1e-4 * range), 5e-2 * range);
	/* keep p0 +- 2h inside the range */
	double room = fmin(r->nominal - r->lo, r->hi - r->nominal) / 2;
	if (r->param < 0)	/* spall.position: p0 +- 2h on the nominal's crossing */
		room = ema_range_position_room(r, &s->base) / 2;
	if (room > 0 && h > room)
		h = room;
	if (!(h > 0))
		snprintf(L->why, sizeof L->why, "nominal at the edge of the range: no central difference");
	return h > 0 ? h : 0;
}

/* every range's four points p0 -2h, -h, +h, +2h in one batch */
static int run_local(uq_study *s)
{
	static const double off[4] = { -2, -1, 1, 2 };
	size_t n = 4 * s->R.n;
	ema_params *P = malloc(n * sizeof *P);
	double *Q = malloc(n * UQ_NQ * sizeof *Q);
	int *st = calloc(n, sizeof *st), rc = 0;
	if (!P || !Q || !st) {
		rc = EMA_ERROR(EMA_ENOMEM, "local sensitivities of %zu parameters", s->R.n);
		goto out;
	}
	for (size_t i = 0; i < s->R.n; i++) {
		double h = local_step(s, i);
		s->loc[i].h = h;
		for (int j = 0; j < 4; j++) {
			P[4 * i + j] = s->base;
			if (h > 0 && (rc = ema_range_set(&s->R.r[i], &P[4 * i + j],
							 s->R.r[i].nominal + off[j] * h, "uq local")))
				goto out;
		}
	}
	ema_uq_say(s, "local sensitivities of %zu parameters (%zu points)", s->R.n, n);
	if ((rc = ema_uq_eval_batch(s, "local", P, NULL, n, Q, st)))
		goto out;
	for (size_t i = 0; i < s->R.n; i++) {
		uq_local *L = &s->loc[i];
		const double h = L->h, *q1 = Q + (4 * i + 1) * UQ_NQ, *q2 = Q + (4 * i + 2) * UQ_NQ;
		const double *q0m = Q + 4 * i * UQ_NQ, *q3 = Q + (4 * i + 3) * UQ_NQ;
		if (!(h > 0))
			continue;
		int failed = 0;
		for (int j = 0; j < 4; j++)
			failed |= st[4 * i + j] != 0;
		if (failed) {
			snprintf(L->why, sizeof L->why, "a point within 2h of %s = %.6g failed",
				 s->R.r[i].key, s->R.r[i].nominal);
			continue;
		}
		for (size_t q = 0; q < UQ_NQ; q++) {
			double y0 = s->q0[q];
			L->d1[q] = (q2[q] - q1[q]) / (2 * h);
			L->d2[q] = (q3[q] - q0m[q]) / (4 * h);
			double m = fmax(fabs(L->d1[q]), fabs(L->d2[q]));
			L->agree[q] = m > 0 ? fabs(L->d1[q] - L->d2[q]) / m : 0;
			double c2 = (q2[q] - 2 * y0 + q1[q]) / (h * h);
			L->e[q] = y0 != 0 ? L->d1[q] * L->s / y0 : NAN;
			L->e2[q] = y0 != 0 ? 0.5 * c2 * L->s * L->s / y0 : NAN;
			/* the derivative's error: the measured noise u_num through the
			 * central difference (u / (sqrt 2 h)) and the truncation
			 * (d(h) - d(2h))/3, Richardson */
			L->derr[q] = hypot(s->u_num[q] / (sqrt(2.0) * h), (L->d1[q] - L->d2[q]) / 3);
			/* curvature over the parameter's range (half-width w), not |p| */
			double w = 0.5 * (s->R.r[i].hi - s->R.r[i].lo);
			if (q >= EMA_UQ_Q_FC(0) && fabs(0.5 * c2 * w * w) > fabs(L->d1[q] * w) &&
			    fabs(c2 * h * h) > 10 * s->u_num[q])
				L->curvature = 1;
		}
		for (size_t q = 0; q < UQ_NQ; q++) {
			double sr = (q2[q] - s->q0[q]) / h, sl = (s->q0[q] - q1[q]) / h;
			double big = fmax(fabs(sr), fabs(sl)), un = isfinite(s->u_num[q]) ? s->u_num[q] : 0;
			L->slope_right[q] = sr;
			L->slope_left[q] = sl;
			/* above the noise: 10 u_num, and a relative 1e-6 (the
			 * study's steady-state noise is far above u_num) */
			double noise = fmax(10 * un, 1e-6 * fabs(s->q0[q]));
			L->symmetric[q] = sr * sl < 0 && fabs(sr + sl) / 2 < 0.1 * big && big * h > noise;
			/* the channels with published FC (y, z, theta) */
			if (q >= EMA_UQ_Q_FC(2) && L->symmetric[q])
				L->symmetry_point = 1;
		}
		L->done = 1;
	}
out:
	free(P);
	free(Q);
	free(st);
	return rc;
}

/* ---- global methods ------------------------------------------------ */

static int run_morris(uq_study *s)
{
	size_t k = s->k, r = s->morris_r, n = r * (k + 1);
	double *U = malloc(n * k * sizeof *U), *Q = malloc(n * UQ_NQ * sizeof *Q);
	int *step = malloc(r * k * sizeof *step), *sign = malloc(r * k * sizeof *sign);
	s->mor = malloc(UQ_NQ * k * sizeof *s->mor);
	int rc = 0;
	if (!U || !Q || !step || !sign || !s->mor) {
		rc = EMA_ERROR(EMA_ENOMEM, "Morris design of %zu points", n);
		goto out;
	}
	/* at least 4 levels, and as many as every discrete value needs (5
	 * crossings: 6 levels, so that the nominal middle one is sampled) */
	size_t nv[EMA_RANGES_MAX];
	for (size_t i = 0; i < k; i++) {
		const ema_range *ri = &s->R.r[s->idx[i]];
		nv[i] = ri->dist == EMA_DIST_DISCRETE ? ri->nvalues : 0;
	}
	int levels = ema_gsa_morris_levels(k, nv, 4, 64);
	if (levels < 0) {
		rc = levels;
		goto out;
	}
	s->morris_levels = levels;
	if ((rc = ema_gsa_morris_design(k, r, levels, s->o->seed, U, step, sign)))
		goto out;
	ema_uq_say(s, "Morris: %zu trajectories, %d levels, %zu points", r, levels, n);
	eval_design(s, "Morris", U, n, Q);
	rc = ema_gsa_morris(k, r, levels, UQ_NQ, Q, step, sign, s->mor);
out:
	free(U);
	free(Q);
	free(step);
	free(sign);
	return rc;
}

static int run_mc(uq_study *s)
{
	/* the Sobol rows A and B are a QMC sample of the ranges only when
	 * Sobol varied every range; when the screening held some at nominal
	 * the propagation (u_input) has its own design over all of them */
	if (s->sob_Q && s->sob_k == s->k) {
		s->nmc = 2 * s->N;
		s->mc_Q = s->sob_Q;
	} else {
		size_t n = (s->sob_Q ? 2 : 1) * s->o->samples, k = s->k;
		double *U = malloc(n * k * sizeof *U);
		s->mc_Q = malloc(n * UQ_NQ * sizeof *s->mc_Q);
		if (!U || !s->mc_Q) {
			free(U);
			return EMA_ERROR(EMA_ENOMEM, "QMC design of %zu points", n);
		}
		int rc = ema_gsa_qmc_design(k, n, U);
		if (!rc) {
			ema_uq_say(s, "propagation: %zu QMC points", n);
			eval_design(s, "propagation", U, n, s->mc_Q);
		}
		free(U);
		if (rc)
			return rc;
		s->nmc = n;
	}
	for (size_t q = 0; q < UQ_NQ; q++)
		ema_gsa_moments(s->mc_Q, s->nmc, UQ_NQ, q, &s->mc[q]);
	for (int ch = 0; ch < EMA_NDOF; ch++)
		s->pattern[ch] = ema_uq_pattern_fraction(s->mc_Q, s->nmc, ch);
	return 0;
}

/* ---- the study ------------------------------------------------------ */

int ema_uq_methods(const char *text, unsigned *flags)
{
	static const struct { const char *n; unsigned f; } m[] = {
		{ "local", EMA_UQ_LOCAL }, { "morris", EMA_UQ_MORRIS }, { "sobol", EMA_UQ_SOBOL },
		{ "mc", EMA_UQ_MC }, { "calibrate", EMA_UQ_CALIBRATE }, { "scan", EMA_UQ_SCAN },
		{ "all", EMA_UQ_ALL },
	};
	char buf[256], *save = NULL;
	if (strlen(text) >= sizeof buf)
		return EMA_ERROR(EMA_ECONFIG, "--method %s: too long", text);
	snprintf(buf, sizeof buf, "%s", text);
	*flags = 0;
	for (char *t = strtok_r(buf, ",", &save); t; t = strtok_r(NULL, ",", &save)) {
		size_t i;
		for (i = 0; i < sizeof m / sizeof m[0]; i++)
			if (!strcmp(t, m[i].n))
				break;
		if (i == sizeof m / sizeof m[0])
			return EMA_ERROR(EMA_ECONFIG, "--method %s: unknown method '%s' (allowed: local, "
					 "morris, sobol, mc, calibrate, scan, all, comma-separated)", text, t);
		*flags |= m[i].f;
	}
	if (!*flags)
		return EMA_ERROR(EMA_ECONFIG, "--method is empty");
	return 0;
}

static void study_free(uq_study *s)
{
	if (s->mc_Q != s->sob_Q)
		free(s->mc_Q);
	free(s->sob_Q);
	free(s->sob_U);
	free(s->sob);
	free(s->sob_var);
	free(s->mor);
	ema_uq_ident_free(&s->gid);
	ema_expdata_free(s->ed);
	json_decref(s->proc);
	json_decref(s->dunc);
	ema_uq_hypotheses_free(s);
	ema_uq_journal_close(&s->journal);
	uq_scan_free(&s->scan);
}

int ema_uq_run(const ema_params *base, const ema_uq_opts *o)
{
	uq_study *s = calloc(1, sizeof *s);
	if (!s)
		return EMA_ERROR(EMA_ENOMEM, "uncertainty study");
	double t0 = now();
	int rc;
	s->o = o;
	s->base = *base;
	{
		ema_uq_eval_opts eo = { 0 };
		ema_uq_settings(&eo, &s->set);
	}
	s->N = o->samples;
	s->morris_r = o->morris_r;
	s->rig_range = -1;
	for (size_t i = 0; i < UQ_NQ; i++) {
		s->qmin[i] = INFINITY;
		s->qmax[i] = -INFINITY;
		s->u_num_verif[i] = s->v_value[i] = s->v_fft_u[i] = NAN;
	}
	if ((rc = ema_ranges_load(&s->R, o->ranges, base)))
		goto out;
	if ((rc = ema_mkdir_p(o->out_dir)) ||
	    (rc = ema_uq_journal_open(&s->journal, o->out_dir, o->resume)))
		goto out;
	if (o->resume)
		ema_uq_say(s, "resuming: %zu points in %s", s->journal.resumed, s->journal.path);
	for (size_t i = 0; i < s->R.n; i++) {
		if (!s->R.r[i].rig_only)
			s->idx[s->k++] = (int)i;
		else if (!strcmp(s->R.r[i].key, "operation.speed_rpm"))
			s->rig_range = (int)i;
	}
	if (s->k == 0) {
		rc = EMA_ERROR(EMA_ECONFIG, "%s: no range of scope paper to vary", o->ranges);
		goto out;
	}
	if ((o->methods & EMA_UQ_SOBOL) && s->k > 20) {
		rc = EMA_ERROR(EMA_ECONFIG, "%s: %zu ranges; Sobol indices support at most 20", o->ranges, s->k);
		goto out;
	}
	{
		char dir[4096];
		const char *ed = o->expdata_dir ? o->expdata_dir : ema_expdata_default_dir(dir, sizeof dir);
		if ((rc = ema_expdata_load(ed, &s->ed)) || (rc = ema_uq_data_load(s)))
			goto out;
	}
	/* the rows' hypothesis: the primary one of ema_hyp.c (its name first),
	 * at the configured spall position, where S is evaluated */
	snprintf(s->hypothesis, sizeof s->hypothesis, "%s; spall at %s (phi_f = %g, k_f = %d)",
		 base->profile == EMA_PROFILE_PAPER && !(base->h_f < INFINITY)
		 ? "paper errata profile, no depth cap" : "the configuration as given",
		 base->phi_f == 0 ? "+y" : "the configured angle", base->phi_f, base->k_f);
	snprintf(s->hypothesis_reason, sizeof s->hypothesis_reason,
		 "the primary hypothesis (the paper's equations and Eq. (30) as printed: the reading "
		 "that adds nothing to the text) at MODEL_SPEC's spall location (the paper states "
		 "the rig's cut is in the y direction and nothing of the simulated spall's location); "
		 "the other readings and the spall's whole arc are in 'hypotheses' and 'spall_scan'");
	if (o->verification && (rc = ema_uq_read_verification(s, o->verification)))
		goto out;
	/* the nominal point, at the paper's speed and at the rig's */
	ema_uq_say(s, "nominal point (normal and faulty, each to its detected steady state, %s at rtol %g)",
	    base->method, base->rtol);
	if ((rc = ema_uq_eval_point(s, &s->base, s->q0))) {
		rc = EMA_ERROR(rc, "the nominal point failed: %s", s->fail_msg[0]);
		goto out;
	}
	{
		ema_expdata_prov pv;
		double T;
		if ((rc = ema_expdata_rig_fb(s->ed, &s->rig_fb, &pv)) ||
		    (rc = ema_expdata_number(s->ed, EMA_EXPDATA_RIG, "record_length", &T, NULL)))
			goto out;
		/* the speed calibration: the rig's f_b read off a 5 s record */
		double df = 1 / T, kb = s->rig_fb / df;
		s->rig_fb_u = df / sqrt(12.0);
		s->rig_fb_on_bin = fabs(kb - round(kb)) < 1e-6 * kb;
	}
	{
		ema_params p = s->base;
		char set[64];
		s->speed0 = base->n_s;
		s->rig_speed = s->speed0 * s->rig_fb / s->q0[EMA_UQ_Q_FB];
		snprintf(set, sizeof set, "operation.speed_rpm=%.17g", s->rig_speed);
		if ((rc = ema_params_set(&p, set, "uq rig speed")))
			goto out;
		ema_uq_say(s, "nominal point at the rig's speed %.2f rpm (f_b %.1f Hz)", s->rig_speed, s->rig_fb);
		if ((rc = ema_uq_eval_point(s, &p, s->q0_rig)))
			goto out;
		double qp[UQ_NQ];
		snprintf(set, sizeof set, "operation.speed_rpm=%.17g", s->rig_speed + 1);
		if ((rc = ema_params_set(&p, set, "uq rig speed")) || (rc = ema_uq_eval_point(s, &p, qp)))
			goto out;
		for (size_t q = 0; q < UQ_NQ; q++)
			s->drig[q] = qp[q] - s->q0_rig[q];
		s->rig_speed_u = s->rig_speed * s->rig_fb_u / s->rig_fb;
	}
	if ((rc = ema_uq_numerics(s)) || (rc = ema_uq_numerics_check(s)) ||
	    (rc = ema_uq_records(s)))
		goto out;
	if (o->methods & (EMA_UQ_LOCAL | EMA_UQ_CALIBRATE)) {
		if ((rc = run_local(s)))
			goto out;
		s->has_local = 1;
	}
	if ((o->methods & EMA_UQ_SCAN) && (rc = ema_uq_scan(s, &s->scan)))
		goto out;
	if ((o->methods & EMA_UQ_MORRIS) && (rc = run_morris(s)))
		goto out;
	if ((o->methods & EMA_UQ_SOBOL) && (rc = ema_uq_sobol(s)))
		goto out;
	if ((o->methods & (EMA_UQ_MC | EMA_UQ_SOBOL)) && (rc = run_mc(s)))
		goto out;
	ema_uq_calib_targets(s);
	if ((o->methods & EMA_UQ_CALIBRATE) && s->scan.done) {
		if ((rc = ema_uq_gcal_run(s, &s->gcal)))
			goto out;
	} else if (o->methods & EMA_UQ_CALIBRATE)
		for (int c = 0; c < 3; c++)
			if (s->cal[c].nt && (rc = ema_uq_calibrate(s, &s->cal[c])))
				goto out;
	if (s->scan.done && (rc = ema_uq_hypotheses(s)))
		goto out;
	ema_uq_vv20(s);
	if ((o->methods & (EMA_UQ_LOCAL | EMA_UQ_CALIBRATE)) && (rc = ema_uq_ident(s)))
		goto out;
	s->wall_s = now() - t0;
	rc = ema_uq_write(s);
out:
	study_free(s);
	free(s);
	return rc;
}
