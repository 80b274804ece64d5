/* ema_conf_mpfr.c - the samples of record of a conformance case from the
 * MPFR integrator (ema_conformance.h, issue 23 item 2).
 *
 * Two runs of the MPFR model (reference/ema_mp_model.h, the binary64
 * parameter set: the double code's parameters exactly) by the MPFR
 * Gragg-Bulirsch-Stoer integrator (ema_mp_case_run) over the samples
 * window [0, t_samples): the reference at (bits, rtol) and a check with
 * both coarser.  The driver stops on every sample time, so the samples
 * carry no interpolation error; they are rounded to the nearest doubles
 * in the absolute frame (ema_mp_run.h).  The reference's samples are the
 * case's samples.csv; the check's are compared with them by compare
 * itself (ema_conf_measure_u), so that the agreeing digits are compare's
 * (each column's error relative to its RMS).  The defaults: 120 and 96
 * bits (both below 128, where MPFR has its two-limb fast paths), rtol
 * 1e-22 and 1e-21; with rtol 1e-21 and 1e-19 normal-600rpm had 15.90
 * agreeing digits and faulty-600rpm 14.97, short of 15, and with 1e-22
 * and 1e-20 normal-preload-low (balls losing contact) 14.51, where the
 * check alone was short: 15.35 at 1e-21, and the reference agrees with
 * a run at 160 bits, rtol 1e-24, to 15.52 (reference/suite/README.md).
 *
 * The exact and FFT-peak harmonics and FC are not touched: they stay the
 * two double integrators' of ema_conf_reference, whose u_ref the
 * harmonics' tolerance check used.
 */
#include "ema_conformance.h"

#include "ema_error.h"
#include "ema_io.h"
#include "ema_json.h"
#include "ema_mp_run.h"
#include "ema_results.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

void ema_conf_mp_opts_default(ema_conf_mp_opts *o)
{
	o->bits = 120;
	o->bits_check = 96;
	o->rtol = 1e-22;
	o->rtol_check = 1e-21;
	o->min_digits = 15;
	o->revision = NULL;
}

int ema_conf_mp_applies(const ema_conf_case *c)
{
	return c->asks[EMA_CONF_SAMPLES] && !c->diverges && !c->method_required;
}

static double now_s(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* one MPFR run of case cc over its samples window */
static int mp_run(const ema_conf_case *cc, long bits, double rtol, ema_case *c)
{
	ema_params p;
	ema_derived d;
	int rc;

	ema_conf_case_run_params(cc, &p);
	p.t_end = cc->t_samples;
	p.rtol = rtol;
	if ((rc = ema_params_derive(&p, &d)))
		return rc;
	return ema_mp_case_run(&p, &d, bits, c);
}

static json_t *mp_run_json(const ema_case *c, long bits)
{
	return json_pack("{s:s,s:I,s:f,s:I,s:I,s:I,s:f}", "method", c->method, "bits",
			 (json_int_t)bits, "rtol", c->rtol, "steps", (json_int_t)c->st.steps,
			 "rejected", (json_int_t)c->st.rejected, "rhs_evals",
			 (json_int_t)c->st.rhs_evals, "wall_time_s", c->wall_s);
}

int ema_conf_mp_samples(ema_conf_case *cc, const ema_conf_mp_opts *o, const char *dir,
			double *wall_s)
{
	ema_conf_mp_opts dflt;
	ema_case cr, ck;
	ema_cmp_ref *ref = NULL;
	json_t *j = NULL, *u, *s, *runs, *w;
	char path[4200], tmp[4200], f[4300], dst[4300], keep[4300];
	double t0 = now_s(), digits;
	int rc;

	*wall_s = 0;
	if (!o) {
		ema_conf_mp_opts_default(&dflt);
		o = &dflt;
	}
	if (!ema_conf_mp_applies(cc))
		return EMA_ERROR(EMA_ECONFIG, "case %s: no MPFR samples (it %s)", cc->id,
				 cc->diverges ? "diverges" : cc->method_required ?
				 "requires its method" : "asks for no samples");
	if (!(o->bits > o->bits_check && o->rtol < o->rtol_check))
		return EMA_ERROR(EMA_ECONFIG, "MPFR samples: the reference (%ld bits, rtol %g) must "
				 "be finer than the check (%ld bits, rtol %g) in both", o->bits,
				 o->rtol, o->bits_check, o->rtol_check);
	memset(&cr, 0, sizeof cr);
	memset(&ck, 0, sizeof ck);
	tmp[0] = '\0';
	keep[0] = '\0';
	snprintf(path, sizeof path, "%s/reference.json", dir);
	if (access(path, R_OK) != 0)
		return EMA_ERROR(EMA_EINPUT, "%s: missing: make the case's references first "
				 "(emaref conformance --make-reference)", path);
	if (!(j = ema_json_load(path, JSON_REJECT_DUPLICATES, 0)))
		return ema_error_status();
	if (!json_is_object(json_object_get(j, "uncertainty")) ||
	    !json_is_object(json_object_get(j, "runs")) ||
	    !json_is_object(json_object_get(j, "samples"))) {
		json_decref(j);
		return EMA_ERROR(EMA_EINPUT, "%s: no uncertainty, runs or samples: make the "
				 "case's references first (emaref conformance --make-reference)", path);
	}
	if ((rc = mp_run(cc, o->bits, o->rtol, &cr)) ||
	    (rc = mp_run(cc, o->bits_check, o->rtol_check, &ck)))
		goto out;
	/* the earlier samples are kept aside until the new ones are proven:
	 * a case short of the digits keeps its earlier references whole */
	snprintf(tmp, sizeof tmp, "%s/.mpfr-check", dir);
	snprintf(dst, sizeof dst, "%s/samples.csv", dir);
	if ((rc = ema_mkdir_p(tmp)))
		goto out;
	if (access(dst, F_OK) == 0) {
		snprintf(keep, sizeof keep, "%s/samples.keep", tmp);
		if (rename(dst, keep) != 0) {
			rc = EMA_ERROR(EMA_EIO, "%s: cannot set aside: %s", dst, strerror(errno));
			keep[0] = '\0';
			goto out;
		}
	}
	if ((rc = ema_conf_write_samples(&cr, cc->t_samples, dst)))
		goto out;
	/* the check as a candidate against the reference's samples */
	if ((rc = ema_cmp_ref_open(path, NULL, &ref)))
		goto out;
	u = json_object_get(j, "uncertainty");
	snprintf(f, sizeof f, "%s/samples.csv", tmp);
	if ((rc = ema_conf_write_samples(&ck, cc->t_samples, f)) ||
	    (rc = ema_conf_measure_u(cc, ref, EMA_CONF_SAMPLES, f, u)))
		goto out;
	json_object_set_new(json_object_get(u, "samples"), "estimate", json_string(
		"max |reference - check| per column (two MPFR runs, the check coarser in "
		"precision and tolerance), not a bound"));
	digits = json_number_value(json_object_get(json_object_get(u, "samples"),
						   "agreeing_digits"));
	s = json_object_get(j, "samples");
	json_object_set_new(s, "method", json_pack("{s:s,s:I,s:f,s:I,s:f,s:s,s:s}", "integrator",
		cr.method, "bits", (json_int_t)o->bits, "rtol", o->rtol, "check_bits",
		(json_int_t)o->bits_check, "check_rtol", o->rtol_check, "parameter_set",
		"binary64", "revision", o->revision ? o->revision : "unknown"));
	runs = json_object_get(j, "runs");
	json_object_set_new(runs, "samples_reference", mp_run_json(&cr, o->bits));
	json_object_set_new(runs, "samples_check", mp_run_json(&ck, o->bits_check));
	w = json_object_get(j, "wall_time_s");
	json_object_set_new(j, "wall_time_s",
			    json_real((json_is_number(w) ? json_number_value(w) : 0) +
				      now_s() - t0));
	if (!(digits >= o->min_digits)) {
		rc = EMA_ERROR(EMA_ETOL, "case %s: the MPFR samples agree to %.2f digits, fewer "
			       "than %g (reference %ld bits rtol %g, check %ld bits rtol %g); its "
			       "earlier references are kept", cc->id, digits, o->min_digits,
			       o->bits, o->rtol, o->bits_check, o->rtol_check);
		goto out;
	}
	if ((rc = ema_json_write(j, path)))
		goto out;
	if (keep[0])	/* proven and recorded: the earlier samples go */
		unlink(keep);
out:
	ema_cmp_ref_close(ref);
	/* on any failure the earlier samples come back */
	if (keep[0] && access(keep, F_OK) == 0 && rename(keep, dst) != 0 && !rc)
		rc = EMA_ERROR(EMA_EIO, "%s: cannot restore: %s", dst, strerror(errno));
	if (tmp[0] && access(tmp, F_OK) == 0) {
		snprintf(f, sizeof f, "%s/samples.csv", tmp);
		unlink(f);
		rmdir(tmp);
	}
	json_decref(j);
	ema_case_free(&cr);
	ema_case_free(&ck);
	*wall_s = now_s() - t0;
	return rc;
}

/* whether id is one of the comma-separated list (NULL: every id) */
static int listed(const char *list, const char *id)
{
	size_t n = strlen(id);

	if (!list)
		return 1;
	for (const char *p = list; *p;) {
		const char *e = strchr(p, ',');
		size_t k = e ? (size_t)(e - p) : strlen(p);
		if (k == n && !strncmp(p, id, n))
			return 1;
		if (!e)
			break;
		p = e + 1;
	}
	return 0;
}

typedef struct mp_job {
	char file[4200], id[64];
	double cost;		/* its number of samples */
	int rank;
} mp_job;

static int job_cmp(const void *a, const void *b)
{
	const mp_job *x = a, *y = b;
	if (x->cost != y->cost)
		return x->cost < y->cost ? 1 : -1;
	return strcmp(x->id, y->id);
}

int ema_conf_mp_references(const char *suite, const char *only, const ema_conf_mp_opts *o,
			   int rank, int nranks, int *made, int *failed)
{
	char dir[4200], msg[2048];
	char **files = NULL;
	size_t n = 0;
	mp_job *jobs = NULL;
	double *load = NULL;
	size_t nj = 0;
	int rc, first = 0;

	*made = 0;
	*failed = 0;
	if (nranks < 1 || rank < 0 || rank >= nranks)
		return EMA_ERROR(EMA_ECONFIG, "MPFR samples: rank %d of %d", rank, nranks);
	if ((rc = ema_conf_suite_files(suite, &files, &n)))
		return rc;
	jobs = calloc(n ? n : 1, sizeof *jobs);
	load = calloc((size_t)nranks, sizeof *load);
	if (!jobs || !load) {
		rc = EMA_ERROR(EMA_ENOMEM, "MPFR samples: out of memory");
		goto out;
	}
	for (size_t i = 0; i < n; i++) {
		ema_conf_case cc;
		if ((rc = ema_conf_case_load(files[i], &cc))) {
			ema_conf_case_free(&cc);
			goto out;
		}
		if (listed(only, cc.id) && ema_conf_mp_applies(&cc)) {
			snprintf(jobs[nj].file, sizeof jobs[nj].file, "%s", files[i]);
			snprintf(jobs[nj].id, sizeof jobs[nj].id, "%s", cc.id);
			jobs[nj].cost = cc.t_samples * cc.p.sample_rate;
			nj++;
		}
		ema_conf_case_free(&cc);
	}
	/* longest first, each to the least loaded rank (lowest on ties) */
	qsort(jobs, nj, sizeof *jobs, job_cmp);
	for (size_t i = 0; i < nj; i++) {
		int r = 0;
		for (int k = 1; k < nranks; k++)
			if (load[k] < load[r])
				r = k;
		jobs[i].rank = r;
		load[r] += jobs[i].cost;
	}
	for (size_t i = 0; i < nj; i++) {
		ema_conf_case cc;
		double wall;
		int r;
		if (jobs[i].rank != rank)
			continue;
		snprintf(dir, sizeof dir, "%s/refs/%s", suite, jobs[i].id);
		r = ema_conf_case_load(jobs[i].file, &cc);
		if (!r)
			r = ema_conf_mp_samples(&cc, o, dir, &wall);
		ema_conf_case_free(&cc);
		if (r) {
			(*failed)++;
			if (!first) {
				first = r;
				snprintf(msg, sizeof msg, "%s", ema_error_message());
			}
		} else {
			(*made)++;
		}
	}
	if (first)	/* the first error is the one reported */
		rc = *failed > 1 ? EMA_ERROR(first, "%s (and %d more cases failed)", msg, *failed - 1)
				 : EMA_ERROR(first, "%s", msg);
out:
	for (size_t i = 0; i < n; i++)
		free(files[i]);
	free(files);
	free(jobs);
	free(load);
	return rc;
}
