/* ema_conf_case.c - the case format emaref-case/1 (ema_conformance.h):
 * writer and reader.  The reader rebuilds the parameter set from the
 * case's every primary parameter through the parameter table's own checks
 * (so a case is read exactly as a configuration is), derives it, and
 * refuses a case whose derived values are not those its parameters give:
 * a case is self-contained, and a candidate reading only the derived
 * values solves the same problem as one reading only the parameters. */
#include "ema_conformance.h"

#include "ema_error.h"
#include "ema_json.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* derived values read back within this relative difference (they are
 * written with 17 digits; other libm builds may differ in the last bit) */
#define DERIVED_REL 1e-12

static const char *const qname[EMA_CONF_NQ] = {
	"samples", "harmonics", "harmonics_fft", "fc", "fc_fft", "outcome" };
static const char *const qfile[EMA_CONF_NQ] = {
	"samples.csv", "harmonics.json", "harmonics_fft.json", "fc.json", "fc_fft.json",
	"status.json" };

const char *ema_conf_q_name(int q) { return q >= 0 && q < EMA_CONF_NQ ? qname[q] : "?"; }
const char *ema_conf_q_file(int q) { return q >= 0 && q < EMA_CONF_NQ ? qfile[q] : "?"; }

/* The default tolerances (README of the suite, "Tolerances"): samples 1e-6
 * of the column's RMS; the harmonics, exact and FFT-peak, 1e-6 of |P_h| or
 * of the channel's RMS, whichever is larger (a harmonic far below the
 * others of its channel is not held to its own size); FC 1e-5 relative or
 * absolute: FC = sum_h of relative changes of six harmonics, so harmonics
 * within 1e-6 give FC within about 6e-6 (and FC can be near zero). */
static const ema_conf_tol default_tol[EMA_CONF_NQ] = {
	{ 0, 0, 1e-6 }, { 1e-6, 0, 1e-6 }, { 1e-6, 0, 1e-6 }, { 1e-5, 1e-5, 0 },
	{ 1e-5, 1e-5, 0 }, { 0, 0, 0 } };

static int valid_id(const char *s)
{
	size_t n = strlen(s);
	if (n == 0 || n >= 64)
		return 0;
	return s[strspn(s, "abcdefghijklmnopqrstuvwxyz0123456789-_.")] == '\0' && s[0] != '.';
}

json_t *ema_conf_case_new(const ema_params *p, const ema_derived *d, const char *id,
			  const char *description, const char *companion, int diverges,
			  int method_required)
{
	json_t *j, *ask, *tol;
	int faulty = p->fault == EMA_FAULT_SPALL;

	if (!valid_id(id)) {
		EMA_ERROR(EMA_ECONFIG, "case id '%s': must be 1 to 63 of a-z 0-9 - _ .", id);
		return NULL;
	}
	if (faulty && !diverges && (!companion || !valid_id(companion))) {
		EMA_ERROR(EMA_ECONFIG, "case %s: a faulty case names its normal companion "
			  "(companion '%s')", id, companion ? companion : "");
		return NULL;
	}
	if (strlen(description) >= 256 || strchr(description, '\n')) {
		EMA_ERROR(EMA_ECONFIG, "case %s: the description must be one line under 256 bytes", id);
		return NULL;
	}
	j = json_object();
	json_object_set_new(j, "schema", json_string(EMA_CASE_SCHEMA));
	json_object_set_new(j, "id", json_string(id));
	json_object_set_new(j, "description", json_string(description));
	json_object_set_new(j, "case", json_string(faulty ? "faulty" : "normal"));
	if (faulty && companion && *companion)
		json_object_set_new(j, "companion", json_string(companion));
	json_object_set_new(j, "expected_outcome", json_string(diverges ? "diverged" : "solution"));
	json_object_set_new(j, "method_required", json_boolean(method_required));
	json_object_set_new(j, "params", ema_params_json(p, d));
	ask = json_object();
	tol = json_object();
	if (!diverges) {
		double ts = 2 * d->T_b;
		json_object_set_new(ask, "samples", json_pack("{s:f,s:f,s:s}", "t_end", ts,
			"sample_rate", p->sample_rate, "times",
			"t = n / sample_rate for every n with t < t_end, from n = 0"));
		json_object_set_new(ask, "harmonics", json_pack("{s:f,s:f,s:i,s:s}", "t_start",
			p->t_settle, "f_b", d->f_b, "periods", 1, "definition",
			"amplitudes P1..P3 of the acceleration of each channel at h f_b: Fourier "
			"integrals over [t_start, t_start + 1/f_b] (MODEL_SPEC §10)"));
		json_object_set_new(ask, "harmonics_fft", json_pack("{s:f,s:s}", "t_start",
			p->t_settle, "definition",
			"FFT-peak harmonics of the samples in [t_start, t_end) of the run "
			"(MODEL_SPEC §10: rectangular window, largest bin within 2 Hz of h f_b), "
			"t_end = params simulation.t_end"));
		if (faulty) {
			json_object_set_new(ask, "fc", json_pack("{s:s,s:s}", "companion", companion,
				"definition", "FC of each channel from the exact harmonics of this case "
				"and of its companion (MODEL_SPEC §10)"));
			json_object_set_new(ask, "fc_fft", json_pack("{s:s,s:s}", "companion",
				companion, "definition", "FC from the FFT-peak harmonics"));
		}
		for (int q = 0; q < EMA_CONF_OUTCOME; q++) {
			if (!json_object_get(ask, qname[q]))
				continue;
			json_object_set_new(tol, qname[q], json_pack("{s:f,s:f,s:f}", "rel",
				default_tol[q].rel, "abs", default_tol[q].abs, "rms",
				default_tol[q].rms));
		}
	} else
		json_object_set_new(ask, "outcome", json_pack("{s:s}", "expected",
			"the run diverges: the candidate writes status.json {\"outcome\": \"diverged\"}"));
	json_object_set_new(j, "ask", ask);
	json_object_set_new(j, "tolerances", tol);
	json_object_set_new(j, "tolerance_rule", json_string(
		"pass when every |cand - ref| <= max(abs, rel |ref|, rms RMS) (emaref compare); "
		"a tolerance is at least 2 u_ref, the reference's own estimated error"));
	return j;
}

void ema_conf_case_free(ema_conf_case *c)
{
	if (!c)
		return;
	json_decref(c->doc);
	c->doc = NULL;
}

static int str_field(const char *path, json_t *j, const char *key, char *buf, size_t n,
		     int required)
{
	json_t *v = json_object_get(j, key);
	buf[0] = '\0';
	if (!v && !required)
		return 0;
	if (!json_is_string(v))
		return EMA_ERROR(EMA_EINPUT, "%s: %s: expected a string", path, key);
	if (strlen(json_string_value(v)) >= n)
		return EMA_ERROR(EMA_EINPUT, "%s: %s: longer than %zu bytes", path, key, n - 1);
	snprintf(buf, n, "%s", json_string_value(v));
	return 0;
}

static int read_params(ema_conf_case *c, json_t *pj)
{
	json_t *par = json_object_get(pj, "parameters"), *der = json_object_get(pj, "derived");
	const char *key;
	json_t *e;
	char origin[4200];
	int rc;

	if (!json_is_object(par) || !json_is_object(der))
		return EMA_ERROR(EMA_EINPUT, "%s: params.parameters and params.derived must be objects",
				 c->path);
	snprintf(origin, sizeof origin, "%s: params.parameters", c->path);
	ema_params_default(&c->p);
	json_object_foreach(par, key, e) {
		json_t *v = json_object_get(e, "value");
		const char *prov = json_string_value(json_object_get(e, "provenance"));
		char text[64];
		if (!json_is_object(e) || !v)
			return EMA_ERROR(EMA_EINPUT, "%s: params.parameters.%s: expected {\"value\": ...}",
					 c->path, key);
		if (prov && !strcmp(prov, "derived"))
			continue;	/* an auto entry: derived again below */
		if (json_is_number(v))
			ema_fmt_number(text, sizeof text, json_number_value(v));
		else if (json_is_string(v) && strlen(json_string_value(v)) < sizeof text)
			snprintf(text, sizeof text, "%s", json_string_value(v));
		else
			return EMA_ERROR(EMA_EINPUT, "%s: params.parameters.%s.value: expected a number "
					 "or a name", c->path, key);
		if ((rc = ema_params_set_key(&c->p, key, text, origin)))
			return rc;
	}
	if ((rc = ema_params_derive(&c->p, &c->d)))
		return rc;
	for (size_t i = 0; i < ema_derived_count(); i++) {
		const char *k = ema_derived_key(i);
		json_t *v = json_object_get(json_object_get(der, k), "value");
		double x = ema_derived_value(&c->d, i), y;
		if (!json_is_number(v)) {
			if (json_is_string(v) && !isfinite(x))
				continue;	/* "inf" */
			return EMA_ERROR(EMA_EINPUT, "%s: params.derived.%s: missing or not a number",
					 c->path, k);
		}
		y = json_number_value(v);
		if (!(fabs(x - y) <= DERIVED_REL * fmax(fabs(x), fabs(y))))
			return EMA_ERROR(EMA_EINPUT, "%s: params.derived.%s = %.17g, but the case's "
					 "parameters give %.17g (relative difference above %g): the "
					 "case is not self-consistent", c->path, k, y, x, DERIVED_REL);
	}
	return 0;
}

static int read_tol(ema_conf_case *c, json_t *tj, int q)
{
	json_t *t = json_object_get(tj, qname[q]);
	static const char *const part[3] = { "rel", "abs", "rms" };
	double v[3];

	if (!json_is_object(t))
		return EMA_ERROR(EMA_EINPUT, "%s: tolerances.%s: missing (the case asks for %s)",
				 c->path, qname[q], qname[q]);
	for (int k = 0; k < 3; k++) {
		json_t *x = json_object_get(t, part[k]);
		v[k] = x ? json_number_value(x) : 0;
		if (x && (!json_is_number(x) || !isfinite(v[k]) || v[k] < 0))
			return EMA_ERROR(EMA_EINPUT, "%s: tolerances.%s.%s: must be a finite number >= 0",
					 c->path, qname[q], part[k]);
	}
	if (v[0] == 0 && v[1] == 0 && v[2] == 0)
		return EMA_ERROR(EMA_EINPUT, "%s: tolerances.%s: rel, abs and rms are all 0",
				 c->path, qname[q]);
	c->tol[q].rel = v[0];
	c->tol[q].abs = v[1];
	c->tol[q].rms = v[2];
	return 0;
}

int ema_conf_case_load(const char *path, ema_conf_case *c)
{
	json_t *j, *ask, *tol;
	const char *schema, *outcome, *cs;
	int rc;

	memset(c, 0, sizeof *c);
	snprintf(c->path, sizeof c->path, "%s", path);
	if (!(j = ema_json_load(path, JSON_REJECT_DUPLICATES, 0)))
		return ema_error_status();
	c->doc = j;
	if (!json_is_object(j))
		return EMA_ERROR(EMA_EINPUT, "%s: the top level is not a JSON object", path);
	schema = json_string_value(json_object_get(j, "schema"));
	if (!schema || strcmp(schema, EMA_CASE_SCHEMA))
		return EMA_ERROR(EMA_EINPUT, "%s: schema '%s': expected %s", path,
				 schema ? schema : "(none)", EMA_CASE_SCHEMA);
	if ((rc = str_field(path, j, "id", c->id, sizeof c->id, 1)) ||
	    (rc = str_field(path, j, "description", c->description, sizeof c->description, 1)) ||
	    (rc = str_field(path, j, "companion", c->companion, sizeof c->companion, 0)))
		return rc;
	if (!valid_id(c->id))
		return EMA_ERROR(EMA_EINPUT, "%s: id '%s': must be 1 to 63 of a-z 0-9 - _ .", path,
				 c->id);
	outcome = json_string_value(json_object_get(j, "expected_outcome"));
	if (!outcome || (strcmp(outcome, "solution") && strcmp(outcome, "diverged")))
		return EMA_ERROR(EMA_EINPUT, "%s: expected_outcome: must be \"solution\" or \"diverged\"",
				 path);
	c->diverges = !strcmp(outcome, "diverged");
	c->method_required = json_is_true(json_object_get(j, "method_required"));
	if ((rc = read_params(c, json_object_get(j, "params"))))
		return rc;
	c->faulty = c->p.fault == EMA_FAULT_SPALL;
	cs = json_string_value(json_object_get(j, "case"));
	if (!cs || strcmp(cs, c->faulty ? "faulty" : "normal"))
		return EMA_ERROR(EMA_EINPUT, "%s: case '%s', but model.fault = %s", path,
				 cs ? cs : "(none)", ema_fault_name(c->p.fault));
	ask = json_object_get(j, "ask");
	tol = json_object_get(j, "tolerances");
	if (!json_is_object(ask) || !json_is_object(tol))
		return EMA_ERROR(EMA_EINPUT, "%s: ask and tolerances must be objects", path);
	c->asks[EMA_CONF_OUTCOME] = c->diverges;
	if (c->diverges != (json_object_get(ask, "outcome") != NULL))
		return EMA_ERROR(EMA_EINPUT, "%s: ask.outcome: present exactly when expected_outcome "
				 "is \"diverged\"", path);
	for (int q = 0; q < EMA_CONF_OUTCOME; q++) {
		c->asks[q] = json_object_get(ask, qname[q]) != NULL;
		if (c->asks[q] && c->diverges)
			return EMA_ERROR(EMA_EINPUT, "%s: ask.%s: a case expected to diverge asks "
					 "for its outcome only", path, qname[q]);
		if (c->asks[q] && (rc = read_tol(c, tol, q)))
			return rc;
	}
	if ((c->asks[EMA_CONF_FC] || c->asks[EMA_CONF_FC_FFT]) && (!c->faulty || !c->companion[0]))
		return EMA_ERROR(EMA_EINPUT, "%s: ask.fc: only a faulty case with a companion has FC",
				 path);
	if (c->asks[EMA_CONF_SAMPLES]) {
		json_t *s = json_object_get(ask, "samples");
		c->t_samples = json_number_value(json_object_get(s, "t_end"));
		if (!(c->t_samples > 0) || !isfinite(c->t_samples))
			return EMA_ERROR(EMA_EINPUT, "%s: ask.samples.t_end: must be a finite number > 0",
					 path);
		if (json_number_value(json_object_get(s, "sample_rate")) != c->p.sample_rate)
			return EMA_ERROR(EMA_EINPUT, "%s: ask.samples.sample_rate must equal "
					 "simulation.sample_rate = %.17g", path, c->p.sample_rate);
	}
	return 0;
}

void ema_conf_case_run_params(const ema_conf_case *c, ema_params *p)
{
	double t = fmax(c->t_samples, c->p.t_settle + c->d.T_b * (1 + EMA_CONF_PERIOD_MARGIN));

	*p = c->p;
	if (!c->diverges)
		p->t_end = t;
}
