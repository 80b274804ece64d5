#!/usr/bin/env bash
# The installed library as an API (make installcheck; tests/install/check.sh
# calls it with its staged install, or it stages one itself):
#   - the installed headers are exactly include/emaref/*.h, each compiles on
#     its own from the installed include directory alone (so the set is
#     closed: a public header includes only public headers), as C99 and as
#     C++11, and each that declares anything has extern "C" and includes
#     ema_export.h (EMAREF_API);
#   - three sets are equal: include/emaref/API.txt, the functions and
#     objects the installed headers declare (gcc -aux-info), and
#     `nm -D --defined-only` of the installed libemaref.so;
#   - libemaref.so links no MPI (NEEDED) and refers to no MPI symbol;
#   - a C++ program (tests/install/prog.cpp), built with
#         g++ prog.cpp $(pkg-config --cflags --libs emaref)
#     and run: its derived quantities equal `emaref params`, its run's
#     samples.csv and run.json (wall time aside) equal `emaref simulate`'s
#     byte for byte, its exact harmonics of a known signal are exact;
#   - a Python ctypes program (tests/install/prog.py) loading the library
#     from `pkg-config --variable=libdir emaref`: the same derived
#     quantities and harmonics, and the error record.
# usage: api.sh [STAGE]   (STAGE: a DESTDIR that make install filled)
set -euo pipefail
cd "$(dirname "$0")/../.."
src=$PWD
fail() { echo "installcheck (api): $*" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
stage=${1:-}
if [ -z "$stage" ]; then
	stage=$work/stage
	make -s install DESTDIR="$stage" PREFIX=/usr >/dev/null
fi
pc=$(find "$stage" -name emaref.pc -path '*/pkgconfig/*' | head -1)
[ -n "$pc" ] || fail "no emaref.pc under $stage"
export PKG_CONFIG_PATH=${pc%/*} PKG_CONFIG_SYSROOT_DIR=$stage
libdir=$(pkg-config --variable=libdir emaref)
incdir=$(pkg-config --variable=includedir emaref)/emaref
so=$libdir/libemaref.so
[ -e "$so" ] && [ -d "$incdir" ] || fail "no $so or $incdir"
cd "$work"

# -- the installed headers ------------------------------------------------
diff <(cd "$src/include/emaref" && ls *.h) <(cd "$incdir" && ls) >/dev/null ||
	fail "installed headers differ from include/emaref/*.h: $(diff <(cd "$src/include/emaref" \
		&& ls *.h) <(cd "$incdir" && ls) | grep '^[<>]' | tr '\n' ' ')"
deps=$(pkg-config --cflags-only-I emaref)
nh=0
for h in "$incdir"/*.h; do
	b=${h##*/}
	printf '#include <%s>\nint ema_api_probe;\n' "$b" > one.c
	cp one.c one.cpp
	gcc -std=c99 -Wall -Wextra -pedantic -Werror $deps -fsyntax-only one.c 2>err.txt ||
		fail "$b does not compile alone as C99 from $incdir: $(head -3 err.txt)"
	g++ -std=c++11 -Wall -Wextra -pedantic -Werror $deps -fsyntax-only one.cpp 2>err.txt ||
		fail "$b does not compile alone as C++11: $(head -3 err.txt)"
	# (emaref.h only includes the others; ema_export.h only defines)
	case $b in emaref.h | ema_export.h) ;; *)
		grep -q '^extern "C" {' "$h" || fail "$b has no extern \"C\" guard"
		grep -q '^#include "ema_export.h"' "$h" || fail "$b does not include ema_export.h" ;;
	esac
	nh=$((nh + 1))
done

# -- the exported set = API.txt = the declared set -------------------------
list() { grep -v '^#' "$1" | grep -v '^$' | sort; }
list "$src/include/emaref/API.txt" > api.txt
nm -D --defined-only "$so" | awk '{print $3}' | sort > nm.txt
for h in "$incdir"/*.h; do echo "#include <${h##*/}>"; done > all.c
gcc -std=c11 $deps -fsyntax-only -aux-info aux.txt all.c
{ grep -F "/* $incdir/" aux.txt | grep -v '\*/ static ' |
	sed 's/^[^*]*\*\/ //; s/ (.*//; s/.*[ *]//'
  cat "$incdir"/*.h |
	sed -n 's/^EMAREF_API extern [^;]*[ *]\([a-z_0-9]*\)\(\[[^]]*\]\)\{0,1\};.*/\1/p'
} | sort -u > decl.txt
same_set() {	# same_set A B WHAT: fail unless the sorted lists A and B are equal
	[ -z "$(comm -3 "$1" "$2")" ] ||
		fail "$3 differ: only in API.txt: $(comm -23 "$1" "$2" | tr '\n' ' ')|" \
			"only in the other: $(comm -13 "$1" "$2" | tr '\n' ' ')"
}
same_set api.txt nm.txt "include/emaref/API.txt and nm -D of libemaref.so"
same_set api.txt decl.txt "include/emaref/API.txt and the declarations of the installed headers"
napi=$(wc -l < api.txt)

# -- no MPI ---------------------------------------------------------------
if readelf -d "$so" | grep NEEDED | grep -qi mpi; then
	fail "libemaref.so links MPI: $(readelf -d "$so" | grep NEEDED | grep -i mpi)"
fi
if nm -D --undefined-only "$so" | grep -q ' MPI_'; then
	fail "libemaref.so refers to MPI: $(nm -D --undefined-only "$so" | grep ' MPI_' | head -3)"
fi
soname=$(readelf -d "$so" | sed -n 's/.*SONAME.*\[\(.*\)\].*/\1/p')
ldd "$libdir/$soname" | grep -qi mpi && fail "ldd libemaref.so shows MPI"

# -- what the program says ------------------------------------------------
emaref=$(find "$stage" -path '*/bin/emaref' | head -1)
"$emaref" params --json > params.json
want() {	# want KEY: the derived quantity KEY as emaref params gives it
	python3 -c "import json, sys
print(repr(json.load(open('params.json'))['derived'][sys.argv[1]]['value']))" "$1"
}
same_num() {	# same_num NAME FILE
	local got w
	got=$(awk -v k="$1" '$1==k{print $2}' "$2")
	w=$(want "$1")
	awk -v a="$got" -v b="$w" 'BEGIN{exit !(a+0==b+0 && a!="")}' ||
		fail "$2: $1 = $got, emaref params says $w"
}
tend=0.02

# -- C++ ------------------------------------------------------------------
cp "$src/tests/install/prog.cpp" .
g++ prog.cpp $(pkg-config --cflags --libs emaref) -o prog-cpp ||
	fail "g++ prog.cpp \$(pkg-config --cflags --libs emaref) does not build"
LD_LIBRARY_PATH=$libdir ./prog-cpp cpp "$tend" > cpp.txt || fail "prog-cpp failed"
for k in f_b k_n; do same_num $k cpp.txt; done
grep -qx 'harm ok' cpp.txt || fail "prog-cpp: exact harmonics: $(cat cpp.txt)"
"$emaref" simulate --set simulation.t_end=$tend --out sim --quiet
cmp -s cpp/samples.csv sim/samples.csv ||
	fail "prog-cpp's samples.csv differs from emaref simulate's"
python3 - cpp/run.json sim/run.json <<'PY' ||
import json, sys
def strip(o):
    if isinstance(o, dict):
        return {k: strip(v) for k, v in o.items() if 'wall_time' not in k}
    return [strip(v) for v in o] if isinstance(o, list) else o
a, b = (strip(json.load(open(f))) for f in sys.argv[1:])
sys.exit(a != b)
PY
	fail "prog-cpp's run.json differs from emaref simulate's (wall time aside)"
ns=$(awk '$1=="samples"{print $2}' cpp.txt)

# -- Python ctypes ----------------------------------------------------------
cp "$src/tests/install/prog.py" .
python3 prog.py "$libdir/$soname" > py.txt || fail "prog.py (ctypes) failed"
for k in f_b k_n; do same_num $k py.txt; done
grep -qx 'harm ok' py.txt || fail "prog.py: exact harmonics: $(cat py.txt)"

echo "installcheck (api): $nh headers compile alone (C99, C++11); libemaref.so exports the" \
	"$napi symbols of API.txt, all declared, no more; no MPI; C++ run of $tend s ($ns samples)" \
	"= emaref simulate; C++ and ctypes: f_b, k_n = emaref params, exact harmonics"
