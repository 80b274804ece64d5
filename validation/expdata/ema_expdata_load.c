/* ema_expdata_load.c - loader of experimental_data/ (see ema_expdata.h):
 * where the files are (ema_expdata_default_dir), reading and checking
 * them into the object (ema_expdata_load) and freeing it.  The accessors
 * that read the object are in ema_expdata.c, its layout in
 * ema_expdata_priv.h.
 *
 * Method: each file is read whole (at most 16 MiB) and parsed with jansson
 * (duplicate keys rejected) and checked against the schema "emaref-expdata/1" of
 * experimental_data/README.md: the top-level keys, every entry's value,
 * unit and provenance, then the keys and types that file must have.  The
 * parsed tree is kept for the lifetime of the object, so the strings handed
 * out point into it.  Table 2's FC for both readings is Eq. (34) applied to
 * the printed cells (MODEL_SPEC.md §11).
 */
#include "ema_expdata_priv.h"
#include "ema_error.h"
#include "ema_data.h"
#include "ema_file.h"
#include "ema_io.h"
#include "ema_json.h"

#include <jansson.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define SCHEMA "emaref-expdata/1"
#define EXPDATA_MAX_BYTES ((size_t)16 << 20)	/* each file: 16 MiB */

static const char *const file_kinds[EMA_EXPDATA_NFILES] = {
	"table2", "rig", "simulated"
};

/* ---- messages ---------------------------------------------------------- */

static int bad(const struct file *fl, const char *key, const char *fmt, ...)
	__attribute__((format(printf, 3, 4)));
static int bad(const struct file *fl, const char *key, const char *fmt, ...)
{
	char msg[1024];
	va_list ap;

	va_start(ap, fmt);
	vsnprintf(msg, sizeof msg, fmt, ap);
	va_end(ap);
	return EMA_ERROR(EMA_EINPUT, "%s: %s: %s", fl->path, key, msg);
}

static const char *jtype(const json_t *j)
{
	switch (json_typeof(j)) {
	case JSON_OBJECT: return "an object";
	case JSON_ARRAY: return "an array";
	case JSON_STRING: return "a string";
	case JSON_INTEGER: case JSON_REAL: return "a number";
	case JSON_TRUE: case JSON_FALSE: return "a boolean";
	default: return "null";
	}
}

/* A required string member of obj, non-empty; *s points into the tree. */
static int get_str(const struct file *fl, const json_t *obj, const char *where,
		   const char *name, int required, const char **s)
{
	char key[512];
	json_t *j = json_object_get(obj, name);

	snprintf(key, sizeof key, "%s%s%s", where, *where ? "." : "", name);
	*s = NULL;
	if (!j) {
		if (required)
			return bad(fl, key, "missing (a string is required)");
		return EMA_OK;
	}
	if (!json_is_string(j))
		return bad(fl, key, "expected a string, found %s", jtype(j));
	if (required && json_string_length(j) == 0)
		return bad(fl, key, "must not be empty");
	*s = json_string_value(j);
	return EMA_OK;
}

static int get_obj(const struct file *fl, const json_t *obj, const char *where,
		   const char *name, json_t **out)
{
	char key[512];
	json_t *j = json_object_get(obj, name);

	snprintf(key, sizeof key, "%s%s%s", where, *where ? "." : "", name);
	if (!j)
		return bad(fl, key, "missing (an object is required)");
	if (!json_is_object(j))
		return bad(fl, key, "expected an object, found %s", jtype(j));
	*out = j;
	return EMA_OK;
}

/* A "provenance" object {location, quote} below where. */
static int get_prov(const struct file *fl, const json_t *obj, const char *where,
		    ema_expdata_prov *p)
{
	char key[512];
	json_t *pj;
	int rc;

	if ((rc = get_obj(fl, obj, where, "provenance", &pj)))
		return rc;
	snprintf(key, sizeof key, "%s%sprovenance", where, *where ? "." : "");
	if ((rc = get_str(fl, pj, key, "location", 1, &p->location)) ||
	    (rc = get_str(fl, pj, key, "quote", 1, &p->quote)))
		return rc;
	p->citation = fl->citation;
	return EMA_OK;
}

/* ---- one file ---------------------------------------------------------- */

static int parse_entry(struct file *fl, const char *k, json_t *ej,
		       struct entry *e)
{
	char where[512];
	json_t *v;
	int rc;

	snprintf(where, sizeof where, "entries.%s", k);
	memset(e, 0, sizeof *e);
	e->key = k;
	if (!json_is_object(ej))
		return bad(fl, where, "expected an object, found %s", jtype(ej));
	v = json_object_get(ej, "value");
	if (!v)
		return bad(fl, where, "missing key 'value'");
	if (json_is_number(v)) {
		e->type = V_NUMBER;
		e->num = json_number_value(v);
	} else if (json_is_string(v)) {
		e->type = V_TEXT;
		e->text = json_string_value(v);
	} else if (json_is_array(v) && json_array_size(v) > 0) {
		size_t i, n = json_array_size(v);
		int num = json_is_number(json_array_get(v, 0));

		e->type = num ? V_NUMBERS : V_TEXTS;
		e->n = n;
		if (num)
			e->nums = malloc(n * sizeof *e->nums);
		else
			e->texts = malloc(n * sizeof *e->texts);
		if (!e->nums && !e->texts)
			return EMA_ERROR(EMA_ENOMEM, "%s: %s: out of memory",
					 fl->path, where);
		for (i = 0; i < n; i++) {
			json_t *x = json_array_get(v, i);
			if (num && json_is_number(x)) {
				e->nums[i] = json_number_value(x);
			} else if (!num && json_is_string(x)) {
				e->texts[i] = json_string_value(x);
			} else {
				return bad(fl, where,
					   "value[%zu]: expected %s like value[0], found %s",
					   i, num ? "a number" : "a string",
					   jtype(x));
			}
		}
	} else {
		return bad(fl, where, "value: expected a number, a string or a "
			   "non-empty array, found %s%s", jtype(v),
			   json_is_array(v) ? " (empty)" : "");
	}
	if (e->type == V_NUMBER && !isfinite(e->num))
		return bad(fl, where, "value is not finite");
	if ((rc = get_str(fl, ej, where, "unit", 0, &e->prov.unit)))
		return rc;
	if (!e->prov.unit)
		return bad(fl, where, "missing key 'unit' (\"\" for text)");
	if ((rc = get_str(fl, ej, where, "printed", 0, &e->prov.printed)) ||
	    (rc = get_str(fl, ej, where, "note", 0, &e->prov.note)) ||
	    (rc = get_prov(fl, ej, where, &e->prov)))
		return rc;
	return EMA_OK;
}

/* One file (fl->path set) checked: its parsed tree root (a reference
 * taken) or, when root is NULL, its text of len bytes parsed. */
static int parse_file(ema_expdata *d, enum ema_expdata_file which, const char *text,
		      size_t len, json_t *root)
{
	struct file *fl = &d->f[which];
	json_t *src, *entries, *v;
	const char *s, *k;
	size_t i;
	int rc;

	if (root)
		fl->root = json_incref(root);
	else if (!(fl->root = ema_json_load_buffer(text, len, fl->path, JSON_REJECT_DUPLICATES)))
		return ema_error_status();
	if (!json_is_object(fl->root))
		return bad(fl, "(top level)", "expected an object, found %s",
			   jtype(fl->root));
	if ((rc = get_str(fl, fl->root, "", "schema", 1, &s)))
		return rc;
	if (strcmp(s, SCHEMA) != 0)
		return bad(fl, "schema", "is \"%s\", this loader reads \"%s\"",
			   s, SCHEMA);
	if ((rc = get_str(fl, fl->root, "", "kind", 1, &s)))
		return rc;
	if (strcmp(s, file_kinds[which]) != 0)
		return bad(fl, "kind", "is \"%s\", %s must be \"%s\"", s,
			   file_names[which], file_kinds[which]);
	if ((rc = get_obj(fl, fl->root, "", "source", &src)) ||
	    (rc = get_str(fl, src, "source", "citation", 1, &fl->citation)) ||
	    (rc = get_obj(fl, fl->root, "", "entries", &entries)))
		return rc;
	fl->n = json_object_size(entries);
	fl->e = calloc(fl->n ? fl->n : 1, sizeof *fl->e);
	if (!fl->e)
		return EMA_ERROR(EMA_ENOMEM, "%s: out of memory", fl->path);
	i = 0;
	json_object_foreach(entries, k, v) {
		if ((rc = parse_entry(fl, k, v, &fl->e[i])))
			return rc;
		fl->e[i].prov.file = file_names[which];
		fl->e[i].prov.key = fl->e[i].key;
		i++;
	}
	return EMA_OK;
}

static int load_file(ema_expdata *d, enum ema_expdata_file which)
{
	struct file *fl = &d->f[which];
	char *text;
	size_t len;
	int rc;

	if ((rc = ema_path_join(fl->path, sizeof fl->path, d->dir,
				file_names[which])))
		return rc;
	if (access(fl->path, R_OK) != 0)
		return EMA_ERROR(EMA_EIO, "cannot read %s (the paper's data "
				 "files belong in %s)", fl->path, d->dir);
	if ((rc = ema_file_read(fl->path, EXPDATA_MAX_BYTES, "JSON", NULL, &text, &len)))
		return rc;
	rc = parse_file(d, which, text, len, NULL);
	free(text);
	return rc;
}

/* A required entry of a given type. */
static int need(const ema_expdata *d, enum ema_expdata_file f, const char *key,
		enum vtype t)
{
	const struct entry *e = ema_expdata_find(d, f, key);
	char where[512];

	snprintf(where, sizeof where, "entries.%s", key);
	if (!e)
		return bad(&d->f[f], where, "missing (%s is required)",
			   vtype_names[t]);
	if (e->type != t)
		return bad(&d->f[f], where, "value: expected %s, found %s",
			   vtype_names[t], vtype_names[e->type]);
	return EMA_OK;
}

/* Keys "<prefix><channel>" must name a channel of the program. */
static int check_channel_keys(const ema_expdata *d, enum ema_expdata_file f,
			      const char *prefix)
{
	const struct file *fl = &d->f[f];
	size_t np = strlen(prefix);

	for (size_t i = 0; i < fl->n; i++) {
		const char *k = fl->e[i].key;
		const char *dot;

		if (strncmp(k, prefix, np) != 0)
			continue;
		dot = k + np;
		if (ema_expdata_channel_index(dot) < 0) {
			char where[512];
			snprintf(where, sizeof where, "entries.%s", k);
			return bad(fl, where, "'%s' is not a channel name "
				   "(x_s, x_n, y_s, y_n, z_s, z_n, theta_s, "
				   "theta_m)", dot);
		}
	}
	return EMA_OK;
}

static int check_change(const ema_expdata *d, enum ema_expdata_file f)
{
	const struct entry *e = ema_expdata_find(d, f, "harmonic_change");
	int rc = need(d, f, "harmonic_change", V_TEXTS);

	if (rc)
		return rc;
	if (e->n != NCOL)
		return bad(&d->f[f], "entries.harmonic_change.value",
			   "expected 3 strings (harmonics 1..3), found %zu",
			   e->n);
	for (size_t i = 0; i < e->n; i++)
		if (strcmp(e->texts[i], "decrease") != 0 &&
		    strcmp(e->texts[i], "increase") != 0)
			return bad(&d->f[f], "entries.harmonic_change.value",
				   "[%zu] is \"%s\", expected \"decrease\" or "
				   "\"increase\"", i, e->texts[i]);
	return EMA_OK;
}

/* ---- Table 2 ----------------------------------------------------------- */

static int load_table2(ema_expdata *d)
{
	struct file *fl = &d->f[EMA_EXPDATA_TABLE2];
	json_t *tab, *cols, *rows, *rd, *r;
	const char *s;
	int rc;

	if ((rc = get_obj(fl, fl->root, "", "table", &tab)) ||
	    (rc = get_str(fl, tab, "table", "title", 1, &d->title)) ||
	    (rc = get_str(fl, tab, "table", "caption", 1, &d->caption)) ||
	    (rc = get_str(fl, tab, "table", "note", 0, &d->note)) ||
	    (rc = get_str(fl, tab, "table", "unit", 1, &s)) ||
	    (rc = get_prov(fl, tab, "table", &d->table_prov)))
		return rc;
	if (strcmp(s, "%") != 0)
		return bad(fl, "table.unit", "is \"%s\", expected \"%%\"", s);
	d->table_prov.file = file_names[EMA_EXPDATA_TABLE2];
	d->table_prov.key = "table";
	d->table_prov.unit = "%";
	d->table_prov.note = d->note;
	cols = json_object_get(tab, "columns");
	if (!cols)
		return bad(fl, "table.columns", "missing (an array of 3 strings "
			   "is required)");
	if (!json_is_array(cols) || json_array_size(cols) != NCOL)
		return bad(fl, "table.columns", "expected an array of 3 strings, "
			   "found %s", jtype(cols));
	for (size_t h = 0; h < NCOL; h++) {
		json_t *c = json_array_get(cols, h);
		if (!json_is_string(c) ||
		    strcmp(json_string_value(c), column_names[h]) != 0)
			return bad(fl, "table.columns", "[%zu] must be \"%s\"",
				   h, column_names[h]);
	}
	rows = json_object_get(tab, "rows");
	if (!rows)
		return bad(fl, "table.rows", "missing (an array of channel "
			   "names is required)");
	if (!json_is_array(rows) || json_array_size(rows) == 0 ||
	    json_array_size(rows) > MAXROWS)
		return bad(fl, "table.rows", "expected an array of 1 to %d "
			   "channel names, found %s", MAXROWS, jtype(rows));
	d->nrows = json_array_size(rows);
	for (size_t i = 0; i < d->nrows; i++) {
		json_t *c = json_array_get(rows, i);
		if (!json_is_string(c) ||
		    ema_expdata_channel_index(json_string_value(c)) < 0)
			return bad(fl, "table.rows", "[%zu] must be a channel "
				   "name (x_s ... theta_m)", i);
		d->rows[i] = json_string_value(c);
		for (size_t j = 0; j < i; j++)
			if (strcmp(d->rows[j], d->rows[i]) == 0)
				return bad(fl, "table.rows", "\"%s\" appears "
					   "twice", d->rows[i]);
	}
	/* cells "<row>.<column>", in % */
	for (size_t i = 0; i < d->nrows; i++) {
		double t[NCOL];
		for (size_t h = 0; h < NCOL; h++) {
			char key[64];
			const struct entry *e;

			snprintf(key, sizeof key, "%s.%s", d->rows[i],
				 column_names[h]);
			if ((rc = need(d, EMA_EXPDATA_TABLE2, key, V_NUMBER)))
				return rc;
			e = ema_expdata_find(d, EMA_EXPDATA_TABLE2, key);
			if (strcmp(e->prov.unit, "%") != 0)
				return bad(fl, key, "unit: is \"%s\", expected "
					   "\"%%\"", e->prov.unit);
			d->cell[i][h] = e;
			t[h] = e->num;
		}
		/* Eq. (34), spec §11: r_h = (P_fh - P_nh)/P_nh, so the
		 * decrease terms of Eq. (34) are -r_1 and -r_2. */
		d->fc[EMA_EXPDATA_INCREASE_RATE][i] = (-t[0] - t[1] + t[2]) / 100;
		d->fc[EMA_EXPDATA_FC_TERMS][i] = (t[0] + t[1] + t[2]) / 100;
	}
	/* readings */
	if ((rc = get_obj(fl, fl->root, "", "readings", &rd)) ||
	    (rc = get_str(fl, rd, "readings", "default", 1, &s)))
		return rc;
	d->deflt = EMA_EXPDATA_NREADINGS;
	for (int k = 0; k < EMA_EXPDATA_NREADINGS; k++) {
		char where[64];

		if (strcmp(s, reading_names[k]) == 0)
			d->deflt = (enum ema_expdata_reading)k;
		snprintf(where, sizeof where, "readings.%s", reading_names[k]);
		if ((rc = get_obj(fl, rd, "readings", reading_names[k], &r)) ||
		    (rc = get_str(fl, r, where, "description", 1,
				  &d->rdesc[k])) ||
		    (rc = get_str(fl, r, where, "fc_formula", 1,
				  &d->rformula[k])) ||
		    (rc = get_prov(fl, r, where, &d->reading_prov[k])))
			return rc;
		d->reading_prov[k].file = file_names[EMA_EXPDATA_TABLE2];
		d->reading_prov[k].key = reading_names[k];
		d->reading_prov[k].unit = "1";
		d->reading_prov[k].note = d->rdesc[k];
	}
	if (d->deflt == EMA_EXPDATA_NREADINGS)
		return bad(fl, "readings.default", "is \"%s\", expected "
			   "\"increase_rate\" or \"fc_terms\"", s);
	return need(d, EMA_EXPDATA_TABLE2, "fc_order_text", V_TEXT);
}

static int load_rig(ema_expdata *d)
{
	static const struct { const char *k; enum vtype t; } req[] = {
		{ "sample_rate", V_NUMBER }, { "record_length", V_NUMBER },
		{ "f_b", V_NUMBER }, { "peak_2f_b", V_NUMBER },
		{ "peak_3f_b", V_NUMBER }, { "interference", V_NUMBERS },
		{ "channels_measured", V_TEXTS }, { "channels_fc", V_TEXTS },
		{ "sensor_nut", V_TEXT }, { "sensor_screw", V_TEXT },
		{ "slot_width", V_NUMBER }, { "slot_direction", V_TEXT },
		{ "slot", V_TEXT }, { "motor", V_TEXT }, { "ball_screw", V_TEXT },
		{ "accelerometer", V_TEXT }, { "daq", V_TEXT },
	};
	int rc;

	for (size_t i = 0; i < sizeof req / sizeof req[0]; i++)
		if ((rc = need(d, EMA_EXPDATA_RIG, req[i].k, req[i].t)))
			return rc;
	if ((rc = check_channel_keys(d, EMA_EXPDATA_RIG, "peak_2f_b.")) ||
	    (rc = check_channel_keys(d, EMA_EXPDATA_RIG, "peak_3f_b.")))
		return rc;
	for (int h = 2; h <= 3; h++) {
		char k[32];
		snprintf(k, sizeof k, "peak_%df_b", h);
		for (size_t i = 0; i < d->f[EMA_EXPDATA_RIG].n; i++) {
			const struct entry *e = &d->f[EMA_EXPDATA_RIG].e[i];
			if (strncmp(e->key, k, strlen(k)) == 0 &&
			    e->key[strlen(k)] == '.' && e->type != V_NUMBER) {
				char where[512];
				snprintf(where, sizeof where, "entries.%s",
					 e->key);
				return bad(&d->f[EMA_EXPDATA_RIG], where,
					   "value: expected a number, found %s",
					   vtype_names[e->type]);
			}
		}
	}
	return check_change(d, EMA_EXPDATA_RIG);
}

static int load_simulated(ema_expdata *d)
{
	static const struct { const char *k; enum vtype t; } req[] = {
		{ "f_b", V_NUMBER }, { "screw_speed", V_NUMBER },
		{ "fc.y_n", V_NUMBER }, { "fc.y_s", V_NUMBER },
		{ "fc.theta_m", V_NUMBER }, { "method", V_TEXT },
		{ "method_order", V_NUMBER }, { "step", V_NUMBER },
		{ "duration", V_NUMBER },
	};
	const struct file *fl = &d->f[EMA_EXPDATA_SIMULATED];
	int rc;

	for (size_t i = 0; i < sizeof req / sizeof req[0]; i++)
		if ((rc = need(d, EMA_EXPDATA_SIMULATED, req[i].k, req[i].t)))
			return rc;
	if ((rc = check_channel_keys(d, EMA_EXPDATA_SIMULATED, "fc.")))
		return rc;
	for (size_t i = 0; i < fl->n; i++)
		if (strncmp(fl->e[i].key, "fc.", 3) == 0 &&
		    fl->e[i].type != V_NUMBER) {
			char where[512];
			snprintf(where, sizeof where, "entries.%s",
				 fl->e[i].key);
			return bad(fl, where, "value: expected a number, "
				   "found %s", vtype_names[fl->e[i].type]);
		}
	return check_change(d, EMA_EXPDATA_SIMULATED);
}

/* ---- public ------------------------------------------------------------ */

const char *ema_expdata_default_dir(char *buf, size_t n)
{
	const char *e = getenv("EMAREF_EXPDATA");

	if (e && *e) {
		snprintf(buf, n, "%s", e);
		return buf;
	}
	return ema_data_path("experimental_data", buf, n);
}

void ema_expdata_free(ema_expdata *d)
{
	if (!d)
		return;
	for (int f = 0; f < EMA_EXPDATA_NFILES; f++) {
		struct file *fl = &d->f[f];
		if (fl->e)
			for (size_t i = 0; i < fl->n; i++) {
				free(fl->e[i].nums);
				free(fl->e[i].texts);
			}
		free(fl->e);
		json_decref(fl->root);
	}
	free(d);
}

/* The object of d with its dir set: every file (its tree root[f], its
 * text[f], or read from the directory when text is NULL) parsed, then the
 * cross-checks. */
static int load_all(ema_expdata *d, const char *const *text, const size_t *len,
		    json_t *const *root, ema_expdata **out)
{
	int rc = EMA_OK;

	for (int f = 0; f < EMA_EXPDATA_NFILES && !rc; f++) {
		if (!text)
			rc = load_file(d, (enum ema_expdata_file)f);
		else if (!(rc = ema_path_join(d->f[f].path, sizeof d->f[f].path, d->dir,
					      file_names[f])))
			rc = parse_file(d, (enum ema_expdata_file)f, text[f], len[f],
					root ? root[f] : NULL);
	}
	if (rc || (rc = load_table2(d)) || (rc = load_rig(d)) ||
	    (rc = load_simulated(d))) {
		ema_expdata_free(d);
		return rc;
	}
	*out = d;
	return EMA_OK;
}

static int new_object(const char *dir, ema_expdata **d)
{
	*d = calloc(1, sizeof **d);
	if (!*d)
		return EMA_ERROR(EMA_ENOMEM, "out of memory loading "
				 "experimental data");
	if (!dir) {
		ema_expdata_default_dir((*d)->dir, sizeof (*d)->dir);
		return EMA_OK;
	}
	if (strlen(dir) >= sizeof (*d)->dir) {
		free(*d);
		*d = NULL;
		return EMA_ERROR(EMA_EIO, "data directory name too "
				 "long: %s", dir);
	}
	strcpy((*d)->dir, dir);
	return EMA_OK;
}

int ema_expdata_load(const char *dir, ema_expdata **out)
{
	ema_expdata *d;
	int rc;

	*out = NULL;
	if ((rc = new_object(dir, &d)))
		return rc;
	return load_all(d, NULL, NULL, NULL, out);
}

int ema_expdata_load_trees(const char *label, const char *const text[EMA_EXPDATA_NFILES],
			   const size_t len[EMA_EXPDATA_NFILES],
			   json_t *const root[EMA_EXPDATA_NFILES], ema_expdata **out)
{
	ema_expdata *d;
	int rc;

	*out = NULL;
	if ((rc = new_object(label ? label : "(memory)", &d)))
		return rc;
	return load_all(d, text, len, root, out);
}
