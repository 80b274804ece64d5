/* ema_conf_run.c - the conformance runner (ema_conformance.h): every case
 * of a suite's manifest, the candidate run once per case (a shell command
 * with {case} and {out} replaced, under a timeout, its stdout and stderr
 * kept in OUT/candidate.log) or its outputs read from a folder per case,
 * and each file of the protocol compared with the case's reference by
 * emaref compare at the case's tolerances.  The digits a candidate proves
 * are capped by the reference's own agreeing digits. */
#include "ema_conformance.h"

#include "ema_compare.h"
#include "ema_error.h"
#include "ema_io.h"
#include "ema_json.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#define PATHN 4096

const char *ema_conf_status_name(ema_conf_status s)
{
	switch (s) {
	case EMA_CONF_PASS: return "pass";
	case EMA_CONF_FAIL: return "fail";
	case EMA_CONF_NOT_ATTEMPTED: return "not attempted";
	default: return "error";
	}
}

static double now_s(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* s single-quoted for sh into *out (grown), '\'' for each quote */
static int append_quoted(char *buf, size_t n, size_t *k, const char *s)
{
	if (*k + 1 >= n)
		return -1;
	buf[(*k)++] = '\'';
	for (; *s; s++) {
		if (*s == '\'') {
			if (*k + 5 >= n)
				return -1;
			memcpy(buf + *k, "'\\''", 4);
			*k += 4;
		} else {
			if (*k + 2 >= n)
				return -1;
			buf[(*k)++] = *s;
		}
	}
	if (*k + 2 >= n)
		return -1;
	buf[(*k)++] = '\'';
	buf[*k] = '\0';
	return 0;
}

/* cmd with {case} and {out} replaced by the quoted paths */
static int expand(const char *cmd, const char *cs, const char *out, char *buf, size_t n)
{
	size_t k = 0;
	int seen_out = 0;

	buf[0] = '\0';
	for (const char *s = cmd; *s;) {
		if (!strncmp(s, "{case}", 6)) {
			if (append_quoted(buf, n, &k, cs))
				goto long_;
			s += 6;
		} else if (!strncmp(s, "{out}", 5)) {
			if (append_quoted(buf, n, &k, out))
				goto long_;
			s += 5;
			seen_out = 1;
		} else {
			if (k + 2 >= n)
				goto long_;
			buf[k++] = *s++;
			buf[k] = '\0';
		}
	}
	if (!seen_out)
		return EMA_ERROR(EMA_ECONFIG, "--candidate-cmd '%s': must contain {out} (and "
				 "normally {case})", cmd);
	return 0;
long_:
	return EMA_ERROR(EMA_ECONFIG, "--candidate-cmd: the command is too long once expanded");
}

/* Run sh -c cmd with stdout and stderr to log, killed (its process group)
 * after timeout_s; *code: its exit status, 124 on a timeout, 128 + signal. */
static int run_cmd(const char *cmd, const char *log, double timeout_s, int *code)
{
	double t0 = now_s();
	pid_t pid;
	int st;

	fflush(NULL);
	pid = fork();
	if (pid < 0)
		return EMA_ERROR(EMA_EIO, "cannot start the candidate: %s", strerror(errno));
	if (pid == 0) {
		int fd = open(log, O_WRONLY | O_CREAT | O_TRUNC, 0644);
		setpgid(0, 0);
		if (fd >= 0) {
			dup2(fd, 1);
			dup2(fd, 2);
			close(fd);
		}
		execl("/bin/sh", "sh", "-c", cmd, (char *)NULL);
		_exit(127);
	}
	setpgid(pid, pid);
	for (;;) {
		pid_t w = waitpid(pid, &st, WNOHANG);
		if (w == pid)
			break;
		if (w < 0 && errno != EINTR)
			return EMA_ERROR(EMA_EIO, "waiting for the candidate: %s", strerror(errno));
		if (now_s() - t0 > timeout_s) {
			kill(-pid, SIGKILL);
			waitpid(pid, &st, 0);
			*code = 124;
			return 0;
		}
		struct timespec ts = { 0, 20000000 };
		nanosleep(&ts, NULL);
	}
	*code = WIFEXITED(st) ? WEXITSTATUS(st) : WIFSIGNALED(st) ? 128 + WTERMSIG(st) : 1;
	return 0;
}

static int exists(const char *p)
{
	struct stat sb;
	return stat(p, &sb) == 0 && S_ISREG(sb.st_mode);
}

/* The reference's agreeing digits of quantity q (17 when not stated). */
static double ref_digits(json_t *ref, int q)
{
	json_t *u = json_object_get(json_object_get(ref, "uncertainty"), ema_conf_q_name(q));
	json_t *d = json_object_get(u, "agreeing_digits");
	return json_is_number(d) ? json_number_value(d) : EMA_CMP_DIGITS_MAX;
}

/* status.json of a candidate: its outcome ("" when it has none) */
static int read_outcome(const char *path, char *outcome, size_t n, char *msg, size_t mn)
{
	json_t *j = ema_json_load(path, JSON_REJECT_DUPLICATES, 0);
	const char *o;

	outcome[0] = '\0';
	if (!j) {
		snprintf(msg, mn, "%s", ema_error_message());
		ema_error_clear();
		return -1;
	}
	o = json_string_value(json_object_get(j, "outcome"));
	if (!o || (strcmp(o, "diverged") && strcmp(o, "solution"))) {
		snprintf(msg, mn, "status.json: outcome must be \"diverged\" or \"solution\"");
		json_decref(j);
		return -1;
	}
	snprintf(outcome, n, "%s", o);
	json_decref(j);
	return 0;
}

/* Compare one file of the candidate with the case's reference. */
static void score(const ema_conf_case *cc, const char *refpath, json_t *refdoc, int q,
		  const char *file, ema_conf_qres *qr)
{
	ema_cmp_opts o;
	ema_cmp_ref *ref = NULL;
	ema_cmp_result *r = NULL;
	const ema_cmp_item *w = NULL;
	double cap = ref_digits(refdoc, q);

	ema_cmp_opts_default(&o);
	o.quantity = q == EMA_CONF_SAMPLES ? EMA_CMP_SAMPLES
		     : q == EMA_CONF_FC || q == EMA_CONF_FC_FFT ? EMA_CMP_FC : EMA_CMP_HARMONICS;
	o.fft = q == EMA_CONF_HARMONICS_FFT || q == EMA_CONF_FC_FFT;
	o.subset = 1;	/* any columns, any channels (the protocol) */
	o.tol_rel = cc->tol[q].rel;
	o.tol_abs = cc->tol[q].abs;
	o.tol_rms = cc->tol[q].rms;
	if (ema_cmp_ref_open(refpath, &o, &ref) || ema_cmp_run_ref(ref, file, &o, &r)) {
		qr->status = EMA_CONF_ERROR;
		snprintf(qr->message, sizeof qr->message, "%s", ema_error_message());
		ema_error_clear();
		ema_cmp_ref_close(ref);
		return;
	}
	qr->max_abs = 0;
	for (size_t i = 0; i < r->n; i++) {
		const ema_cmp_item *it = &r->items[i];
		if (!w || it->margin > w->margin)
			w = it;
		qr->max_abs = fmax(qr->max_abs, it->abs_err);
	}
	qr->digits = fmin(r->min_digits, cap);
	qr->margin = w ? w->margin : NAN;
	qr->status = r->all_pass ? EMA_CONF_PASS : EMA_CONF_FAIL;
	if (w && isfinite(w->t_worst))
		snprintf(qr->where, sizeof qr->where, "%s at t = %.9g s", w->name, w->t_worst);
	else if (w)
		snprintf(qr->where, sizeof qr->where, "%s", w->name);
	if (!r->all_pass) {
		char where[sizeof qr->where];	/* a copy: gcc's -Wrestrict sees one object */
		memcpy(where, qr->where, sizeof where);
		snprintf(qr->message, sizeof qr->message, "%zu of %zu items out of tolerance; worst "
			 "%s: |d| = %.3g, %.3g times its limit (%s)", r->n_fail, r->n, where,
			 w->abs_err, w->margin, w->decided_by);
	}
	ema_cmp_free(r);
	ema_cmp_ref_close(ref);
}

static void score_case(const ema_conf_case *cc, const char *refpath, json_t *refdoc,
		       const char *out, int require, ema_conf_case_res *cr)
{
	char f[PATHN + 64], outcome[16] = "", msg[512] = "";
	int n_att = 0, n_fail = 0, n_err = 0, n_asked = 0;
	int have_status = 0;

	snprintf(f, sizeof f, "%s/status.json", out);
	if (exists(f)) {
		have_status = 1;
		if (read_outcome(f, outcome, sizeof outcome, msg, sizeof msg))
			have_status = -1;
	}
	for (int q = 0; q < EMA_CONF_NQ; q++) {
		ema_conf_qres *qr = &cr->q[q];
		qr->asked = cc->asks[q];
		qr->digits = NAN;
		qr->max_abs = NAN;
		qr->margin = NAN;
		if (!qr->asked)
			continue;
		n_asked++;
		snprintf(f, sizeof f, "%s/%s", out, ema_conf_q_file(q));
		if (have_status < 0) {
			qr->attempted = 1;
			qr->status = EMA_CONF_ERROR;
			snprintf(qr->message, sizeof qr->message, "%s", msg);
		} else if (q == EMA_CONF_OUTCOME) {
			char s[PATHN + 64];
			snprintf(s, sizeof s, "%s/samples.csv", out);
			qr->attempted = have_status || exists(s);
			qr->status = !qr->attempted ? EMA_CONF_NOT_ATTEMPTED
				     : !strcmp(outcome, "diverged") ? EMA_CONF_PASS : EMA_CONF_FAIL;
			if (qr->status == EMA_CONF_FAIL)
				snprintf(qr->message, sizeof qr->message, "the model diverges in this "
					 "case, but the candidate reports a solution");
		} else if (have_status && !strcmp(outcome, "diverged")) {
			qr->attempted = 1;
			qr->status = EMA_CONF_FAIL;
			snprintf(qr->message, sizeof qr->message, "the candidate reports divergence; "
				 "the reference has a solution");
		} else if (!exists(f)) {
			qr->status = EMA_CONF_NOT_ATTEMPTED;
			snprintf(qr->message, sizeof qr->message, "%s not written", ema_conf_q_file(q));
		} else {
			qr->attempted = 1;
			score(cc, refpath, refdoc, q, f, qr);
		}
		if (qr->status == EMA_CONF_NOT_ATTEMPTED && require) {
			qr->status = EMA_CONF_FAIL;
			snprintf(qr->message, sizeof qr->message, "%s not written (--require)",
				 ema_conf_q_file(q));
		}
		n_att += qr->attempted;
		n_fail += qr->status == EMA_CONF_FAIL;
		n_err += qr->status == EMA_CONF_ERROR;
	}
	cr->status = n_err ? EMA_CONF_ERROR : n_fail ? EMA_CONF_FAIL
		     : n_att == 0 ? EMA_CONF_NOT_ATTEMPTED : EMA_CONF_PASS;
	(void)n_asked;
}

/* the candidate's outputs of a previous run must not be scored again */
static void clear_outputs(const char *out)
{
	char f[PATHN + 64];
	for (int q = 0; q < EMA_CONF_NQ; q++) {
		snprintf(f, sizeof f, "%s/%s", out, ema_conf_q_file(q));
		unlink(f);
	}
}

/* The enum ema_conf_q of a quantity's name, or -1. */
static int q_of(const char *name)
{
	for (int q = 0; name && q < EMA_CONF_NQ; q++)
		if (!strcmp(ema_conf_q_name(q), name))
			return q;
	return -1;
}

/* The mutation study of the suite, SUITE/mutants.json (schema
 * emaref-mutants/1, written by reference/suite/mutants.py) into *doc: NULL
 * and 0 when the file is absent; EMA_EIO or EMA_EINPUT (the file and key
 * named) when it cannot be read or is not the study. */
static int mutants_load(const char *suite, char *path, size_t n, json_t **doc)
{
	json_t *j, *m, *e, *c, *ids;
	const char *s;
	size_t i, k;

	*doc = NULL;
	snprintf(path, n, "%s/mutants.json", suite);
	if (!exists(path))
		return 0;
	if (!(j = ema_json_load(path, JSON_REJECT_DUPLICATES, 0)))
		return ema_error_status();
	s = json_string_value(json_object_get(j, "schema"));
	if (!s || strcmp(s, EMA_MUTANTS_SCHEMA)) {
		json_decref(j);
		return EMA_ERROR(EMA_EINPUT, "%s: schema: expected \"%s\"", path, EMA_MUTANTS_SCHEMA);
	}
	ids = json_object_get(j, "cases");
	m = json_object_get(j, "mutants");
	if (!json_is_array(ids) || !json_is_array(m)) {
		json_decref(j);
		return EMA_ERROR(EMA_EINPUT, "%s: %s: expected an array", path,
				 json_is_array(ids) ? "mutants" : "cases");
	}
	json_array_foreach(ids, i, c)
		if (!json_is_string(c)) {
			json_decref(j);
			return EMA_ERROR(EMA_EINPUT, "%s: cases[%zu]: expected a case id", path, i);
		}
	json_array_foreach(m, i, e) {
		json_t *by = json_object_get(e, "caught_by");
		if (!json_is_string(json_object_get(e, "name")) ||
		    !json_is_string(json_object_get(e, "ingredient")) || !json_is_array(by)) {
			json_decref(j);
			return EMA_ERROR(EMA_EINPUT, "%s: mutants[%zu]: needs name and ingredient "
					 "(strings) and caught_by (an array)", path, i);
		}
		json_array_foreach(by, k, c) {
			json_t *mg = json_object_get(c, "margin");
			const char *f = json_string_value(json_object_get(c, "first"));
			if (!json_is_string(json_object_get(c, "case"))) {
				json_decref(j);
				return EMA_ERROR(EMA_EINPUT, "%s: mutants[%zu].caught_by[%zu].case: "
						 "expected a case id", path, i, k);
			}
			if (q_of(f) < 0) {	/* f is j's: the message first */
				int rc = EMA_ERROR(EMA_EINPUT, "%s: mutants[%zu].caught_by[%zu].first "
						   "= \"%s\": expected a quantity (samples, harmonics, "
						   "harmonics_fft, fc, fc_fft, outcome)", path, i, k,
						   f ? f : "(not a string)");
				json_decref(j);
				return rc;
			}
			if (mg && !json_is_null(mg) && !json_is_number(mg)) {
				json_decref(j);
				return EMA_ERROR(EMA_EINPUT, "%s: mutants[%zu].caught_by[%zu].margin: "
						 "expected a number or null", path, i, k);
			}
		}
	}
	*doc = j;
	return 0;
}

/* 1 when the study doc records for case id a SHA-256 under key other than
 * the manifest entry's (the study was made on another case or reference) */
static int changed(json_t *doc, json_t *entry, const char *key, const char *id)
{
	const char *now = json_string_value(json_object_get(entry, key));
	const char *then = json_string_value(json_object_get(json_object_get(doc, key), id));
	return now && then && strcmp(now, then);
}

/* What case id is sensitive to, from the mutation study doc read from path
 * (NULL: there is none): the ingredients whose mutants it catches, each
 * with the quantity that catches it first.  entry: the case's manifest
 * entry, whose SHA-256 of the case and reference are compared with the
 * study's. */
static void sensitivity(json_t *doc, const char *path, const char *id, json_t *entry,
			ema_conf_case_res *cr)
{
	json_t *e, *c;
	const char *rev;
	size_t i, k, more = 0;
	int in = 0;
	int w;

	if (!doc) {
		snprintf(cr->sens_note, sizeof cr->sens_note, "not known: this suite has no "
			 "mutation study (%s absent; reference/suite/mutants.sh makes it)", path);
		return;
	}
	json_array_foreach(json_object_get(doc, "cases"), i, c)
		in |= !strcmp(json_string_value(c), id);
	if (!in) {
		snprintf(cr->sens_note, sizeof cr->sens_note, "not known: case %s is not in the "
			 "mutation study %s", id, path);
		return;
	}
	cr->sens_known = 1;
	json_array_foreach(json_object_get(doc, "mutants"), i, e)
		json_array_foreach(json_object_get(e, "caught_by"), k, c) {
			ema_conf_sens *x;
			json_t *mg = json_object_get(c, "margin");
			if (strcmp(json_string_value(json_object_get(c, "case")), id))
				continue;
			if (cr->n_sens == EMA_CONF_NSENS) {
				more++;
				continue;
			}
			x = &cr->sens[cr->n_sens++];
			snprintf(x->mutant, sizeof x->mutant, "%s",
				 json_string_value(json_object_get(e, "name")));
			snprintf(x->ingredient, sizeof x->ingredient, "%s",
				 json_string_value(json_object_get(e, "ingredient")));
			x->q = q_of(json_string_value(json_object_get(c, "first")));
			x->margin = json_is_number(mg) ? json_number_value(mg) : NAN;
		}
	rev = json_string_value(json_object_get(doc, "revision"));
	w = snprintf(cr->sens_note, sizeof cr->sens_note, "from the mutation study %s (revision "
		     "%s): %zu of its %zu mutants caught by this case", path, rev ? rev : "unknown",
		     cr->n_sens + more, json_array_size(json_object_get(doc, "mutants")));
	if (more && w > 0 && (size_t)w < sizeof cr->sens_note)
		w += snprintf(cr->sens_note + w, sizeof cr->sens_note - (size_t)w, ", %zu not "
			      "listed", more);
	if ((changed(doc, entry, "case_sha256", id) || changed(doc, entry, "reference_sha256", id))
	    && w > 0 && (size_t)w < sizeof cr->sens_note)
		snprintf(cr->sens_note + w, sizeof cr->sens_note - (size_t)w, "; made on another "
			 "version of this case or its reference (a SHA-256 differs from the "
			 "manifest's): make conformance-mutants again");
}

/* 1 when id is one of the comma-separated ids of list */
static int in_list(const char *list, const char *id)
{
	size_t n = strlen(id);
	for (const char *s = list; *s;) {
		const char *e = strchr(s, ',');
		size_t k = e ? (size_t)(e - s) : strlen(s);
		if (k == n && !strncmp(s, id, n))
			return 1;
		s += k + (e != NULL);
	}
	return 0;
}

static int join(char *buf, size_t n, const char *dir, const char *rel)
{
	int k = rel[0] == '/' ? snprintf(buf, n, "%s", rel) : snprintf(buf, n, "%s/%s", dir, rel);
	if (k < 0 || (size_t)k >= n)
		return EMA_ERROR(EMA_ECONFIG, "%s/%s: path too long", dir, rel);
	return 0;
}

int ema_conf_run(const ema_conf_opts *o, ema_conf_result **res)
{
	char mpath[PATHN + 32], cpath[PATHN], rpath[PATHN], out[PATHN], cmd[16384];
	char log[PATHN + 32], mutpath[PATHN + 32];
	json_t *man, *cases, *mut;
	ema_conf_result *r;
	size_t i;
	int rc = 0;

	*res = NULL;
	if (!o->cmd == !o->cand_dir)
		return EMA_ERROR(EMA_ECONFIG, "give exactly one of --candidate-cmd and --candidate-dir");
	if (!(o->timeout_s > 0))
		return EMA_ERROR(EMA_ECONFIG, "--timeout %g: must be > 0 s", o->timeout_s);
	snprintf(mpath, sizeof mpath, "%s/manifest.json", o->suite);
	if (!(man = ema_json_load(mpath, JSON_REJECT_DUPLICATES, 0)))
		return ema_error_status();
	cases = json_object_get(man, "cases");
	if (!json_is_array(cases) || json_array_size(cases) == 0) {
		json_decref(man);
		return EMA_ERROR(EMA_EINPUT, "%s: cases: expected a non-empty array", mpath);
	}
	if ((rc = mutants_load(o->suite, mutpath, sizeof mutpath, &mut))) {
		json_decref(man);
		return rc;
	}
	if (!(r = calloc(1, sizeof *r)) ||
	    !(r->cases = calloc(json_array_size(cases), sizeof *r->cases))) {
		free(r);
		json_decref(man);
		json_decref(mut);
		return EMA_ERROR(EMA_ENOMEM, "out of memory");
	}
	r->require = o->require;
	r->min_digits = EMA_CMP_DIGITS_MAX;
	for (i = 0; i < json_array_size(cases); i++) {
		json_t *e = json_array_get(cases, i), *refdoc;
		const char *cf = json_string_value(json_object_get(e, "case"));
		const char *rf = json_string_value(json_object_get(e, "reference"));
		ema_conf_case cc;
		ema_conf_case_res *cr;
		double t0;

		if (!cf || !rf) {
			rc = EMA_ERROR(EMA_EINPUT, "%s: cases[%zu]: case and reference must be strings",
				       mpath, i);
			break;
		}
		if ((rc = join(cpath, sizeof cpath, o->suite, cf)) ||
		    (rc = join(rpath, sizeof rpath, o->suite, rf)))
			break;
		if ((rc = ema_conf_case_load(cpath, &cc))) {
			ema_conf_case_free(&cc);
			break;
		}
		if (o->only && !in_list(o->only, cc.id)) {
			ema_conf_case_free(&cc);
			continue;
		}
		if (!(refdoc = ema_json_load(rpath, JSON_REJECT_DUPLICATES, 0))) {
			ema_conf_case_free(&cc);
			rc = EMA_ERROR(ema_error_status(), "case %s: its reference %s cannot be read "
				       "(make suite generates it): %s", cc.id, rpath,
				       ema_error_message());
			break;
		}
		cr = &r->cases[r->n++];
		snprintf(cr->id, sizeof cr->id, "%s", cc.id);
		snprintf(cr->description, sizeof cr->description, "%s", cc.description);
		cr->exit_code = -1;
		sensitivity(mut, mutpath, cc.id, e, cr);
		t0 = now_s();
		if (o->cmd) {
			/* the one place the candidate's output folder is taken:
			 * an output-directory lock (issue 'outputs') belongs here */
			if ((rc = join(out, sizeof out, o->work, cc.id)) || (rc = ema_mkdir_p(out)))
				goto next_err;
			clear_outputs(out);
			snprintf(log, sizeof log, "%s/candidate.log", out);
			if ((rc = expand(o->cmd, cpath, out, cmd, sizeof cmd)) ||
			    (rc = run_cmd(cmd, log, o->timeout_s, &cr->exit_code)))
				goto next_err;
			snprintf(cr->stderr_file, sizeof cr->stderr_file, "%s", log);
		} else if ((rc = join(out, sizeof out, o->cand_dir, cc.id)))
			goto next_err;
		score_case(&cc, rpath, refdoc, out, o->require, cr);
		if (cr->exit_code == 124)
			for (int q = 0; q < EMA_CONF_NQ; q++)
				if (cr->q[q].asked && cr->q[q].status == EMA_CONF_NOT_ATTEMPTED)
					snprintf(cr->q[q].message, sizeof cr->q[q].message,
						 "timed out after %g s", o->timeout_s);
		cr->wall_s = now_s() - t0;
next_err:
		json_decref(refdoc);
		ema_conf_case_free(&cc);
		if (rc)
			break;
	}
	json_decref(man);
	json_decref(mut);
	if (!rc && r->n == 0)
		rc = EMA_ERROR(EMA_ECONFIG, "--only %s: no case of that id in %s", o->only ? o->only : "",
			       mpath);
	if (rc) {
		ema_conf_result_free(r);
		return rc;
	}
	for (i = 0; i < r->n; i++) {
		ema_conf_case_res *cr = &r->cases[i];
		r->passed += cr->status == EMA_CONF_PASS;
		r->failed += cr->status == EMA_CONF_FAIL;
		r->not_attempted += cr->status == EMA_CONF_NOT_ATTEMPTED;
		r->errors += cr->status == EMA_CONF_ERROR;
		for (int q = 0; q < EMA_CONF_NQ; q++)
			if (cr->q[q].attempted && isfinite(cr->q[q].digits))
				r->min_digits = fmin(r->min_digits, cr->q[q].digits);
	}
	*res = r;
	return 0;
}

void ema_conf_result_free(ema_conf_result *r)
{
	if (!r)
		return;
	free(r->cases);
	free(r);
}

int ema_conf_exit_code(const ema_conf_result *r)
{
	if (r->errors)
		return 2;
	if (r->failed || r->passed == 0)
		return 1;
	return 0;
}
