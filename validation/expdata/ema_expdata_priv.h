/* ema_expdata_priv.h - what the two files of the experimental-data module
 * share (validation/expdata/: ema_expdata_load.c reads and checks the JSON
 * files and fills the object, ema_expdata.c answers the accessors of
 * ema_expdata.h from it): the layout of the loaded object, the names of the
 * files, readings, columns and value types, and the lookup of an entry by
 * key.  Not installed; not part of the library's interface.
 */
#ifndef EMA_EXPDATA_PRIV_H
#define EMA_EXPDATA_PRIV_H

#include "ema_expdata.h"

#include <jansson.h>
#include <stddef.h>

#define NCOL 3
#define NCHAN 8

static const char *const file_names[EMA_EXPDATA_NFILES] = {
	"table2.json", "rig.json", "simulated.json"
};
static const char *const reading_names[EMA_EXPDATA_NREADINGS] = {
	"increase_rate", "fc_terms"
};
static const char *const column_names[NCOL] = { "f_b", "2f_b", "3f_b" };

enum vtype { V_NUMBER, V_TEXT, V_NUMBERS, V_TEXTS };
static const char *const vtype_names[] = {
	"a number", "a string", "an array of numbers", "an array of strings"
};

struct entry {
	const char *key;
	enum vtype type;
	double num;
	const char *text;
	double *nums;		/* V_NUMBERS */
	const char **texts;	/* V_TEXTS */
	size_t n;
	ema_expdata_prov prov;
};

struct file {
	json_t *root;
	char path[4096];
	const char *citation;
	struct entry *e;
	size_t n;
};

#define MAXROWS NCHAN
struct ema_expdata {
	char dir[4096];
	struct file f[EMA_EXPDATA_NFILES];
	/* Table 2 */
	const char *title, *caption, *note;
	size_t nrows;
	const char *rows[MAXROWS];
	const struct entry *cell[MAXROWS][NCOL];
	double fc[EMA_EXPDATA_NREADINGS][MAXROWS];
	enum ema_expdata_reading deflt;
	const char *rdesc[EMA_EXPDATA_NREADINGS], *rformula[EMA_EXPDATA_NREADINGS];
	ema_expdata_prov table_prov, reading_prov[EMA_EXPDATA_NREADINGS];
};

/* The entry of file f named key, NULL when there is none. */
const struct entry *ema_expdata_find(const ema_expdata *d,
				      enum ema_expdata_file f, const char *key);

#endif
