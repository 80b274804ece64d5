/* ema_data.h - where emaref's data files are: the one resolver of data paths.
 *
 * The data root is the directory that holds experimental_data/ (the
 * paper's numbers, assumed-ranges.ini, records/) and reference/ (paper.ini,
 * solutions/, MODEL_SPEC.md, suite/): the source tree, or
 * PREFIX/share/emaref once installed (make install copies them there in
 * the same layout), so that one relative name ("reference/solutions/
 * reference-normal.json") serves both.  The root is the first of
 *   1. $EMAREF_DATADIR when set and not empty, taken as given (a wrong
 *      directory shows in the error of the first file opened there);
 *   2. beside the running program (/proc/self/exe, symbolic links
 *      resolved), then beside the object holding this code (dladdr: the
 *      shared library when emaref is used as a library):
 *      DIR/../share/emaref (installed: PREFIX/bin/emaref,
 *      PREFIX/lib/libemaref.so), then the build tree up to three levels
 *      above DIR (build/emaref; build/tests/test_*, build/fuzz/fuzz_*;
 *      build/san/tests/test_*);
 *   3. the working directory.
 * A candidate of 2 counts when it holds reference/paper.ini; 3 is taken
 * whatever it holds, so that a missing file is named relative to where
 * the user stands.  Nothing is cached: the environment is read each time.
 */
#ifndef EMA_DATA_H
#define EMA_DATA_H

#include <stddef.h>

/* The data root (above) into buf of n bytes (PATH_MAX is enough); returns
 * buf, never NULL.  An absolute path but for the working directory ("."). */
const char *ema_data_root(char *buf, size_t n);

/* ROOT/rel into buf of n bytes, or rel alone when the root is the working
 * directory (so outputs written from the source tree name files as
 * before); returns buf, never NULL (a name longer than n is cut, and then
 * fails to open under its shortened name). */
const char *ema_data_path(const char *rel, char *buf, size_t n);

/* How the root was found, for messages: "EMAREF_DATADIR", "installed",
 * "build tree" or "working directory" (the rule that gave ema_data_root
 * now). */
const char *ema_data_origin(void);

#endif
