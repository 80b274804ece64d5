/* ema_expdata.c - the accessors of the loaded experimental data (see
 * ema_expdata.h): entries by file and key, typed, with the reason in the
 * error record when one is absent or of another type; Table 2's title,
 * rows, cells, FC and readings; the rig's sampling, f_b, peaks and
 * interference lines; the paper's simulated f_b, FC and harmonic changes.
 * ema_expdata_load.c reads, checks and fills the object these read; its
 * layout is in ema_expdata_priv.h.
 */
#include "ema_expdata_priv.h"
#include "ema_columns.h"
#include "ema_error.h"

#include <stdio.h>
#include <string.h>

int ema_expdata_channel_index(const char *name)
{
	return ema_channel_index(name);
}

const struct entry *ema_expdata_find(const ema_expdata *d,
				      enum ema_expdata_file f, const char *key)
{
	const struct file *fl = &d->f[f];

	for (size_t i = 0; i < fl->n; i++)
		if (strcmp(fl->e[i].key, key) == 0)
			return &fl->e[i];
	return NULL;
}

const char *ema_expdata_file_name(enum ema_expdata_file f)
{
	return (int)f >= 0 && f < EMA_EXPDATA_NFILES ? file_names[f] : NULL;
}

const char *ema_expdata_dir(const ema_expdata *d) { return d->dir; }

static int bad_file(enum ema_expdata_file f)
{
	return !((int)f >= 0 && f < EMA_EXPDATA_NFILES);
}

size_t ema_expdata_count(const ema_expdata *d, enum ema_expdata_file f)
{
	return bad_file(f) ? 0 : d->f[f].n;
}

const char *ema_expdata_key(const ema_expdata *d, enum ema_expdata_file f,
			    size_t i)
{
	return bad_file(f) || i >= d->f[f].n ? NULL : d->f[f].e[i].key;
}

/* Entry of type t, with the reason in the error record when absent. */
static int lookup(const ema_expdata *d, enum ema_expdata_file f,
		  const char *key, enum vtype t, const struct entry **e)
{
	if (bad_file(f))
		return EMA_ERROR(EMA_ECONFIG, "no experimental data file %d",
				 (int)f);
	*e = ema_expdata_find(d, f, key);
	if (!*e)
		return EMA_ERROR(EMA_ECONFIG, "%s has no entry '%s'",
				 d->f[f].path, key);
	if ((*e)->type != t)
		return EMA_ERROR(EMA_ECONFIG, "%s: entry '%s' is %s, not %s",
				 d->f[f].path, key, vtype_names[(*e)->type],
				 vtype_names[t]);
	return EMA_OK;
}

int ema_expdata_prov_get(const ema_expdata *d, enum ema_expdata_file f,
			 const char *key, ema_expdata_prov *prov)
{
	const struct entry *e;

	if (bad_file(f))
		return EMA_ERROR(EMA_ECONFIG, "no experimental data file %d",
				 (int)f);
	if (f == EMA_EXPDATA_TABLE2) {
		if (strcmp(key, "table") == 0) {
			*prov = d->table_prov;
			return EMA_OK;
		}
		for (int k = 0; k < EMA_EXPDATA_NREADINGS; k++) {
			char rk[64];
			snprintf(rk, sizeof rk, "readings.%s", reading_names[k]);
			if (strcmp(key, rk) == 0) {
				*prov = d->reading_prov[k];
				return EMA_OK;
			}
		}
	}
	e = ema_expdata_find(d, f, key);
	if (!e)
		return EMA_ERROR(EMA_ECONFIG, "%s has no entry '%s'",
				 d->f[f].path, key);
	*prov = e->prov;
	return EMA_OK;
}

int ema_expdata_number(const ema_expdata *d, enum ema_expdata_file f,
		       const char *key, double *v, ema_expdata_prov *prov)
{
	const struct entry *e;
	int rc = lookup(d, f, key, V_NUMBER, &e);

	if (rc)
		return rc;
	*v = e->num;
	if (prov)
		*prov = e->prov;
	return EMA_OK;
}

int ema_expdata_text(const ema_expdata *d, enum ema_expdata_file f,
		     const char *key, const char **s, ema_expdata_prov *prov)
{
	const struct entry *e;
	int rc = lookup(d, f, key, V_TEXT, &e);

	if (rc)
		return rc;
	*s = e->text;
	if (prov)
		*prov = e->prov;
	return EMA_OK;
}

int ema_expdata_numbers(const ema_expdata *d, enum ema_expdata_file f,
			const char *key, const double **v, size_t *n,
			ema_expdata_prov *prov)
{
	const struct entry *e;
	int rc = lookup(d, f, key, V_NUMBERS, &e);

	if (rc)
		return rc;
	*v = e->nums;
	*n = e->n;
	if (prov)
		*prov = e->prov;
	return EMA_OK;
}

int ema_expdata_texts(const ema_expdata *d, enum ema_expdata_file f,
		      const char *key, const char *const **s, size_t *n,
		      ema_expdata_prov *prov)
{
	const struct entry *e;
	int rc = lookup(d, f, key, V_TEXTS, &e);

	if (rc)
		return rc;
	*s = e->texts;
	*n = e->n;
	if (prov)
		*prov = e->prov;
	return EMA_OK;
}

/* ---- Table 2 accessors ------------------------------------------------- */

const char *ema_expdata_table2_title(const ema_expdata *d) { return d->title; }
const char *ema_expdata_table2_caption(const ema_expdata *d) { return d->caption; }
const char *ema_expdata_table2_note(const ema_expdata *d) { return d->note; }
size_t ema_expdata_table2_nrows(const ema_expdata *d) { return d->nrows; }

const char *ema_expdata_table2_row_name(const ema_expdata *d, size_t i)
{
	return i < d->nrows ? d->rows[i] : NULL;
}

const char *ema_expdata_table2_column(const ema_expdata *d, int h)
{
	(void)d;
	return h >= 1 && h <= NCOL ? column_names[h - 1] : NULL;
}

static int row_index(const ema_expdata *d, const char *channel, size_t *i)
{
	for (*i = 0; *i < d->nrows; (*i)++)
		if (channel && strcmp(channel, d->rows[*i]) == 0)
			return EMA_OK;
	return EMA_ERROR(EMA_ECONFIG, "Table 2 (%s) has no row '%s' (rows: "
			 "y_s, z_s, y_n, z_n)", d->f[EMA_EXPDATA_TABLE2].path,
			 channel ? channel : "(null)");
}

int ema_expdata_table2_row(const ema_expdata *d, const char *channel,
			   double rate[3], ema_expdata_prov prov[3])
{
	size_t i;
	int rc = row_index(d, channel, &i);

	if (rc)
		return rc;
	for (int h = 0; h < NCOL; h++) {
		rate[h] = d->cell[i][h]->num;
		if (prov)
			prov[h] = d->cell[i][h]->prov;
	}
	return EMA_OK;
}

int ema_expdata_table2_fc(const ema_expdata *d, const char *channel,
			  enum ema_expdata_reading r, double *fc)
{
	size_t i;
	int rc;

	if (!((int)r >= 0 && r < EMA_EXPDATA_NREADINGS))
		return EMA_ERROR(EMA_ECONFIG, "no Table 2 reading %d", (int)r);
	if ((rc = row_index(d, channel, &i)))
		return rc;
	*fc = d->fc[r][i];
	return EMA_OK;
}

enum ema_expdata_reading ema_expdata_table2_default(const ema_expdata *d)
{
	return d->deflt;
}

const char *ema_expdata_reading_name(enum ema_expdata_reading r)
{
	return (int)r >= 0 && r < EMA_EXPDATA_NREADINGS ? reading_names[r] : NULL;
}

const char *ema_expdata_reading_description(const ema_expdata *d,
					    enum ema_expdata_reading r)
{
	return (int)r >= 0 && r < EMA_EXPDATA_NREADINGS ? d->rdesc[r] : NULL;
}

const char *ema_expdata_reading_formula(const ema_expdata *d,
					enum ema_expdata_reading r)
{
	return (int)r >= 0 && r < EMA_EXPDATA_NREADINGS ? d->rformula[r] : NULL;
}

/* ---- rig and simulation ------------------------------------------------ */

int ema_expdata_rig_sampling(const ema_expdata *d, double *rate,
			     double *seconds, ema_expdata_prov *prov_rate,
			     ema_expdata_prov *prov_len)
{
	int rc = ema_expdata_number(d, EMA_EXPDATA_RIG, "sample_rate", rate,
				    prov_rate);
	return rc ? rc : ema_expdata_number(d, EMA_EXPDATA_RIG,
					    "record_length", seconds, prov_len);
}

int ema_expdata_rig_fb(const ema_expdata *d, double *fb, ema_expdata_prov *prov)
{
	return ema_expdata_number(d, EMA_EXPDATA_RIG, "f_b", fb, prov);
}

int ema_expdata_rig_peak(const ema_expdata *d, const char *channel, int h,
			 double *f, ema_expdata_prov *prov)
{
	char key[64];

	if (h < 1 || h > NCOL)
		return EMA_ERROR(EMA_ECONFIG, "harmonic %d: the rig data has "
				 "peaks for h = 1, 2, 3", h);
	if (channel && ema_expdata_channel_index(channel) < 0)
		return EMA_ERROR(EMA_ECONFIG, "'%s' is not a channel name "
				 "(x_s ... theta_m)", channel);
	if (h == 1)
		return ema_expdata_rig_fb(d, f, prov);
	if (channel) {
		snprintf(key, sizeof key, "peak_%df_b.%s", h, channel);
		if (ema_expdata_find(d, EMA_EXPDATA_RIG, key))
			return ema_expdata_number(d, EMA_EXPDATA_RIG, key, f,
						  prov);
	}
	snprintf(key, sizeof key, "peak_%df_b", h);
	return ema_expdata_number(d, EMA_EXPDATA_RIG, key, f, prov);
}

int ema_expdata_rig_interference(const ema_expdata *d, const double **f,
				 size_t *n, ema_expdata_prov *prov)
{
	return ema_expdata_numbers(d, EMA_EXPDATA_RIG, "interference", f, n,
				   prov);
}

int ema_expdata_sim_fb(const ema_expdata *d, double *fb, ema_expdata_prov *prov)
{
	return ema_expdata_number(d, EMA_EXPDATA_SIMULATED, "f_b", fb, prov);
}

int ema_expdata_sim_has_fc(const ema_expdata *d, const char *channel)
{
	char key[64];

	if (ema_expdata_channel_index(channel) < 0)
		return 0;
	snprintf(key, sizeof key, "fc.%s", channel);
	return ema_expdata_find(d, EMA_EXPDATA_SIMULATED, key) != NULL;
}

int ema_expdata_sim_fc(const ema_expdata *d, const char *channel, double *fc,
		       ema_expdata_prov *prov)
{
	char key[64];

	if (ema_expdata_channel_index(channel) < 0)
		return EMA_ERROR(EMA_ECONFIG, "'%s' is not a channel name "
				 "(x_s ... theta_m)", channel ? channel : "(null)");
	if (!ema_expdata_sim_has_fc(d, channel))
		return EMA_ERROR(EMA_ECONFIG, "the paper prints no simulated "
				 "FC for %s (Figure 14 shows it only as a bar)",
				 channel);
	snprintf(key, sizeof key, "fc.%s", channel);
	return ema_expdata_number(d, EMA_EXPDATA_SIMULATED, key, fc, prov);
}

int ema_expdata_harmonic_change(const ema_expdata *d, enum ema_expdata_file f,
				int sign[3], ema_expdata_prov *prov)
{
	const char *const *s;
	size_t n;
	int rc;

	if (f == EMA_EXPDATA_TABLE2)
		return EMA_ERROR(EMA_ECONFIG, "table2.json has no "
				 "harmonic_change (use rig or simulated)");
	if ((rc = ema_expdata_texts(d, f, "harmonic_change", &s, &n, prov)))
		return rc;
	for (size_t h = 0; h < NCOL; h++)	/* n == 3, checked at load */
		sign[h] = strcmp(s[h], "increase") == 0 ? 1 : -1;
	return EMA_OK;
}
