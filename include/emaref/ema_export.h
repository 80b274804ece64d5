/* ema_export.h - the export macro of libemaref's public API.
 *
 * The library is compiled with -fvisibility=hidden; EMAREF_API on a
 * declaration in a public header (include/emaref/) makes that function or
 * object part of the shared library's interface, and nothing else is.
 * include/emaref/API.txt lists the exported symbols; tests/install/api.sh
 * checks that `nm -D --defined-only libemaref.so`, that list and the
 * declarations of the installed headers are the same set.
 *
 * Every public header includes this one and wraps its declarations in
 * extern "C" for C++ users.
 */
#ifndef EMA_EXPORT_H
#define EMA_EXPORT_H

#if defined(__GNUC__) || defined(__clang__)
#define EMAREF_API __attribute__((visibility("default")))
#else
#define EMAREF_API
#endif

#endif
