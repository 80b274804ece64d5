/* ema_expdata.h - the paper's published numbers, read from experimental_data/.
 *
 * What: typed, validated access to the three data files of
 * experimental_data/ (table2.json, rig.json, simulated.json): Table 2 of
 * Yin et al. 2022 as printed, the FC of both readings of MODEL_SPEC.md §11
 * computed from it, the test rig's facts and the paper's simulated values,
 * each number with its provenance (section, table or figure, the sentence it
 * comes from) so that a report can cite it.  Nothing of the paper is typed
 * into this code: every number comes from the files.
 *
 * Method: jansson parses each file; ema_expdata_load() checks the common
 * schema "emaref-expdata/1" (documented in experimental_data/README.md) and
 * the keys each file must have, and computes the FC of Table 2 for both
 * readings with Eq. (34):
 *   reading "increase_rate" (default, spec §11): each cell is the signed
 *     increase rate r_h = (P_fh - P_nh)/P_nh in %, FC = (-r1 - r2 + r3)/100;
 *   reading "fc_terms": each cell is the h-th signed term of Eq. (34) in %,
 *     FC = (t1 + t2 + t3)/100.
 *
 * References: Z. Yin et al., Actuators 2022, 11(8), 226 (Sections 4-6,
 * Table 2, Figures 12-19); MODEL_SPEC.md §10-§11.
 *
 * Ownership: ema_expdata_load() returns an object the caller frees with
 * ema_expdata_free() (NULL accepted).  Every string and array returned by an
 * accessor, and every pointer in an ema_expdata_prov, belongs to that object
 * and lives until it is freed.  The object is read-only after loading and
 * may be shared between threads.
 *
 * Errors: EMA_EIO when a file cannot be read; EMA_EINPUT when it is not JSON
 * or breaks the schema, the message naming the file and the key
 * ("experimental_data/rig.json: entries.f_b.value: expected a number, found
 * a string"); EMA_ECONFIG for a question the data cannot answer (unknown
 * channel, a channel the paper gives no value for).
 */
#ifndef EMA_EXPDATA_H
#define EMA_EXPDATA_H

#include <stddef.h>

#include <jansson.h>

typedef struct ema_expdata ema_expdata;

/* The three files, for the generic accessors and provenance look-ups. */
enum ema_expdata_file {
	EMA_EXPDATA_TABLE2 = 0,		/* table2.json */
	EMA_EXPDATA_RIG = 1,		/* rig.json */
	EMA_EXPDATA_SIMULATED = 2	/* simulated.json */
};
#define EMA_EXPDATA_NFILES 3

/* The two readings of Table 2 (spec §11). */
enum ema_expdata_reading {
	EMA_EXPDATA_INCREASE_RATE = 0,	/* default */
	EMA_EXPDATA_FC_TERMS = 1
};
#define EMA_EXPDATA_NREADINGS 2

/* Where a number comes from.  Every field but note and printed is non-NULL
 * and non-empty; note and printed may be NULL. */
typedef struct ema_expdata_prov {
	const char *file;	/* "table2.json" */
	const char *key;	/* entry key, "y_s.3f_b" */
	const char *location;	/* "Section 6 (Discussion), Table 2, row y_s, ..." */
	const char *quote;	/* the sentence of the paper it comes from */
	const char *printed;	/* the value as printed ("25.6 kHz"), or NULL */
	const char *unit;	/* "Hz", "s", "%", "1", "" for text */
	const char *note;	/* remarks, disagreements, or NULL */
	const char *citation;	/* the paper (file's source.citation) */
} ema_expdata_prov;

/* Default data directory: $EMAREF_EXPDATA if set, else experimental_data/
 * of the data root (common/ema_data.h: $EMAREF_DATADIR, the installed
 * PREFIX/share/emaref, the build tree, the working directory).  Never
 * NULL. */
const char *ema_expdata_default_dir(char *buf, size_t n);

/* Load and validate the three files from dir (NULL: the default directory).
 * On success *out is a new object and EMA_OK is returned; on failure *out is
 * NULL and EMA_EIO or EMA_EINPUT is returned with the file and key in the
 * message. */
int ema_expdata_load(const char *dir, ema_expdata **out);
/* The same from texts in memory: text[f] of len[f] bytes for file f (in
 * the order of enum ema_expdata_file), or, where root[f] is not NULL
 * (root itself may be NULL), file f already parsed: the object takes a
 * reference and only reads it, so a tool that changes one file and keeps
 * the others (a fuzzer, an editor) checks the set without parsing them
 * again.  label stands for the directory in messages and
 * ema_expdata_dir() ("(memory)" when NULL). */
int ema_expdata_load_trees(const char *label, const char *const text[EMA_EXPDATA_NFILES],
			   const size_t len[EMA_EXPDATA_NFILES],
			   json_t *const root[EMA_EXPDATA_NFILES], ema_expdata **out);
void ema_expdata_free(ema_expdata *d);

/* Base name of a file ("rig.json"), NULL for an invalid enum. */
const char *ema_expdata_file_name(enum ema_expdata_file f);
/* The directory the object was loaded from. */
const char *ema_expdata_dir(const ema_expdata *d);

/* ---- generic entries (every file) --------------------------------------
 * Entries are listed in file order; keys are those of the file's "entries"
 * object and are documented in experimental_data/README.md. */
size_t ema_expdata_count(const ema_expdata *d, enum ema_expdata_file f);
const char *ema_expdata_key(const ema_expdata *d, enum ema_expdata_file f,
			    size_t i);	/* NULL when i is out of range */
/* Provenance of an entry (or of "table"/"readings.<name>" in table2.json);
 * EMA_ECONFIG if there is no such key. */
int ema_expdata_prov_get(const ema_expdata *d, enum ema_expdata_file f,
			 const char *key, ema_expdata_prov *prov);
/* Value of an entry: a number, a text, or an array of numbers.  prov may
 * be NULL.  EMA_ECONFIG if the key is absent or of another type. */
int ema_expdata_number(const ema_expdata *d, enum ema_expdata_file f,
		       const char *key, double *v, ema_expdata_prov *prov);
int ema_expdata_text(const ema_expdata *d, enum ema_expdata_file f,
		     const char *key, const char **s, ema_expdata_prov *prov);
int ema_expdata_numbers(const ema_expdata *d, enum ema_expdata_file f,
			const char *key, const double **v, size_t *n,
			ema_expdata_prov *prov);
/* Array-of-text entry (e.g. rig "channels_fc"); *s[i] owned by d. */
int ema_expdata_texts(const ema_expdata *d, enum ema_expdata_file f,
		      const char *key, const char *const **s, size_t *n,
		      ema_expdata_prov *prov);

/* ---- Table 2 ----------------------------------------------------------- */
/* Title as printed ("Amplitude Increase Rate (%)"), caption, note. */
const char *ema_expdata_table2_title(const ema_expdata *d);
const char *ema_expdata_table2_caption(const ema_expdata *d);
const char *ema_expdata_table2_note(const ema_expdata *d);
/* Rows in printed order: "y_s", "z_s", "y_n", "z_n". */
size_t ema_expdata_table2_nrows(const ema_expdata *d);
const char *ema_expdata_table2_row_name(const ema_expdata *d, size_t i);
/* Column label h = 1..3 ("f_b", "2f_b", "3f_b"), NULL otherwise. */
const char *ema_expdata_table2_column(const ema_expdata *d, int h);
/* The three printed cells of a row, in %.  prov (may be NULL) receives
 * prov[0..2], one per cell.  EMA_ECONFIG if channel is not a row. */
int ema_expdata_table2_row(const ema_expdata *d, const char *channel,
			   double rate[3], ema_expdata_prov prov[3]);
/* FC of a row under a reading, computed from the printed cells. */
int ema_expdata_table2_fc(const ema_expdata *d, const char *channel,
			  enum ema_expdata_reading r, double *fc);
/* The file's default reading and a reading's name ("increase_rate",
 * "fc_terms"), description and formula text; NULL for a bad enum. */
enum ema_expdata_reading ema_expdata_table2_default(const ema_expdata *d);
const char *ema_expdata_reading_name(enum ema_expdata_reading r);
const char *ema_expdata_reading_description(const ema_expdata *d,
					    enum ema_expdata_reading r);
const char *ema_expdata_reading_formula(const ema_expdata *d,
					enum ema_expdata_reading r);

/* ---- the test rig (rig.json) ------------------------------------------ */
/* Sampling rate (Hz) and record length (s). */
int ema_expdata_rig_sampling(const ema_expdata *d, double *rate,
			     double *seconds, ema_expdata_prov *prov_rate,
			     ema_expdata_prov *prov_len);
/* Observed ball-passage frequency, Hz. */
int ema_expdata_rig_fb(const ema_expdata *d, double *fb,
		       ema_expdata_prov *prov);
/* Observed peak near h f_b (h = 1, 2, 3) in channel (NULL: the general
 * value); a channel-specific entry "peak_<h>f_b.<channel>" overrides the
 * general one (y_n, h = 3: 130 Hz).  h = 1 is f_b.  EMA_ECONFIG for a bad h
 * or an unknown channel name. */
int ema_expdata_rig_peak(const ema_expdata *d, const char *channel, int h,
			 double *f, ema_expdata_prov *prov);
/* Interference lines of the screw-shaft spectra, Hz (rig "interference"). */
int ema_expdata_rig_interference(const ema_expdata *d, const double **f,
				 size_t *n, ema_expdata_prov *prov);

/* ---- the paper's simulation (simulated.json) -------------------------- */
int ema_expdata_sim_fb(const ema_expdata *d, double *fb,
		       ema_expdata_prov *prov);
/* 1 if the paper prints a simulated FC for channel, else 0. */
int ema_expdata_sim_has_fc(const ema_expdata *d, const char *channel);
/* Simulated FC of channel; EMA_ECONFIG if the paper gives no number for it
 * (Figure 14 shows the others only as bars) or the name is unknown. */
int ema_expdata_sim_fc(const ema_expdata *d, const char *channel, double *fc,
		       ema_expdata_prov *prov);
/* Direction of the change of harmonic h = 1..3 when the spall is present:
 * -1 decrease, +1 increase (file: "simulated" or "rig"). */
int ema_expdata_harmonic_change(const ema_expdata *d, enum ema_expdata_file f,
				int sign[3], ema_expdata_prov *prov);

/* Channel names of the program, in the order of q: "x_s", "x_n", "y_s",
 * "y_n", "z_s", "z_n", "theta_s", "theta_m".  Returns the index or -1. */
int ema_expdata_channel_index(const char *name);

#endif
