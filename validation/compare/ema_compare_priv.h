/* ema_compare_priv.h - what the files of the comparison share
 * (validation/compare/: ema_compare_read.c the readers of the reference
 * and of the candidate, ema_compare.c the measures, the comparison and its
 * JSON).  Not installed; not part of the library's interface. */
#ifndef EMA_COMPARE_PRIV_H
#define EMA_COMPARE_PRIV_H

#include "ema_compare.h"

#include "ema_columns.h"
#include "ema_model.h"
#include "ema_run.h"
#include "ema_spec.h"

#include <jansson.h>
#include <stddef.h>

#define NQ EMA_NCOLUMNS	/* positions, velocities, accelerations */
#define PATHN 4096

typedef struct cmp_ref {
	char kind[32];
	char json[PATHN];		/* the JSON file ("" for a bare CSV) */
	char samples[PATHN];		/* its samples CSV ("" if none) */
	int comoving;			/* shipped reference solution frame */
	double eta, omega_s;		/* NaN when the reference has none */
	char case_name[16];		/* "normal", "faulty" or "" */
	json_t *params;			/* {"model.fault": {...}, ...} or NULL */
	int harm_have[EMA_NDOF];
	double P[EMA_NDOF][EMA_NHARM];
	int harm_any;
	int fc_have[EMA_NDOF];
	double fc[EMA_NDOF];
	int fc_any;
	char harm_file[PATHN], fc_file[2 * PATHN + 8], why_no_fc[256], why_no_harm[256];
	/* samples */
	size_t n;
	double *t;
	double *col[NQ];
	int tcol, qcol[NQ];		/* while reading */
	int hdr;
	size_t ncap;
} cmp_ref;

typedef struct cand_samples {
	const char *path;
	cmp_ref *r;
	int nf;			/* header fields */
	int tcol;
	int qcol[NQ];
	double *col[NQ];
	size_t n, ignored;
	size_t nmax;		/* reference samples compared (the window's) */
	double dt;
	char chdr[4096];	/* the last '#' line before the first row */
	int chdr_used;
} cand_samples;

/* Harmonics (fc = 0) or FC (fc = 1) of a candidate CSV file. */
typedef struct cand_table {
	const char *path;
	int fc;
	int header;
	int have[EMA_NDOF];
	double P[EMA_NDOF][EMA_NHARM];
	double F[EMA_NDOF];
} cand_table;

/* Files (ema_compare_read.c). */
int ema_cmp_is_dir(const char *p);
/* 1 if s ends with suf, ignoring case. */
int ema_cmp_ends_with(const char *s, const char *suf);
/* A JSON object from path (duplicate keys rejected); NULL with the error
 * recorded when it cannot be read, is not JSON or not an object.  The
 * caller json_decref()s it. */
json_t *ema_cmp_load_json(const char *path);

/* The reference: ref_load reads its JSON (or notes a bare samples CSV) into
 * r, ref_samples then reads its samples CSV (absolute frame), ref_free frees
 * what they allocated (not r itself).  0 or a negative status. */
int ema_cmp_ref_load(const char *ref, const ema_cmp_opts *o, cmp_ref *r);
int ema_cmp_ref_samples(cmp_ref *r);
void ema_cmp_ref_free(cmp_ref *r);

/* The candidate: ema_csv_each() row callbacks for a samples CSV (ctx a
 * cand_samples) and a harmonics or FC CSV (ctx a cand_table); the table of
 * a candidate JSON document; the first non-comment line of a CSV file. */
int ema_cmp_cand_row(void *ctx, size_t line, int nf, char **f);
int ema_cmp_table_row(void *ctx, size_t line, int nf, char **f);
int ema_cmp_cand_json(const char *path, int fc, const ema_cmp_opts *o, cand_table *c);
int ema_cmp_csv_header(const char *path, char *buf, size_t n);
/* The last '#' comment line before the first data line of path, without
 * its '#' and blanks, into buf ("" if none).  0 or EMA_EIO. */
int ema_cmp_comment_header(const char *path, char *buf, size_t n);
/* A parameter table of an emaref JSON document (params.parameters,
 * parameters.parameters or parameters) and its case ("normal"/"faulty",
 * "" unknown; results.json: results_case).  Borrowed reference or NULL. */
json_t *ema_cmp_doc_params(json_t *doc, const char *results_case, char *case_name,
			   size_t n);
/* 0 when the parameter tables a (reference, file fa) and b (candidate, fb)
 * are of the same problem; EMA_EINPUT naming the first difference. */
int ema_cmp_params_same(json_t *a, const char *fa, const char *case_a, json_t *b,
			const char *fb, const char *case_b);

#endif
