#!/usr/bin/env bash
# make installcheck: what `make install` gives a user, tried outside the
# build tree.
#  1. Install into a temporary prefix P (mktemp; PREFIX=P, no DESTDIR), and
#     stage a second install with DESTDIR: the program finds its data from
#     its own location (common/ema_data.h), so both run where they lie.
#  2. From a temporary directory outside the tree, with no EMAREF_* variable
#     set: `P/bin/emaref --version` names P/share/emaref (installed) as its
#     data; `report --quick --out r`, `verify --quick --out v`, `uq --quick
#     --out u` (no verification report at hand: u_num is the study's
#     own measured one, and it says so) and `spectrum` on the installed CWRU
#     outer-race record each exit 0 and write their files; the spectrum
#     finds the record's line (within 1 Hz of the measured 107.64 Hz).
#     INSTALLCHECK_JOBS=no skips this step (about 2 minutes; for quick
#     iterations on the library part, never in CI).
#  3. Build tests/install/prog.c with exactly the line
#     include/emaref/emaref.h documents,
#         cc prog.c $(pkg-config --cflags --libs emaref)
#     (pkg-config pointed at P/lib/pkgconfig), run it against the installed
#     shared library, and check what it prints against the installed
#     program.  Also: the static variant (--static) links, the soname is
#     recorded, and only the public headers are installed.
set -euo pipefail
cd "$(dirname "$0")/../.."
src=$PWD
stage=$(mktemp -d)
trap 'rm -rf "$stage"' EXIT
stage=$(realpath "$stage")
prefix=$stage/usr
fail() { echo "installcheck: $*" >&2; exit 1; }
make -s install PREFIX="$prefix" >/dev/null
make -s install DESTDIR="$stage/dest" PREFIX=/opt/emaref >/dev/null
export PKG_CONFIG_PATH="$prefix/lib/pkgconfig"
unset EMAREF_DATADIR EMAREF_EXPDATA EMAREF_SRC EMAREF_BIN PKG_CONFIG_SYSROOT_DIR
emaref="$prefix/bin/emaref"
bash "$src/tests/install/api.sh" "$stage/dest"	# the API: headers, exported symbols, no MPI, C++, ctypes

# ---- 1-2: the installed program's jobs, outside the tree ----
mkdir "$stage/run"
cd "$stage/run"
want="data $prefix/share/emaref (installed)"
got=$("$emaref" --version | sed -n 2p)
[ "$got" = "$want" ] || fail "emaref --version: '$got', expected '$want'"
got=$("$stage/dest/opt/emaref/bin/emaref" --version | sed -n 2p)
[ "$got" = "data $stage/dest/opt/emaref/share/emaref (installed)" ] ||
	fail "the DESTDIR-staged emaref --version: '$got'"
job() {	# job NAME ARGS... : run emaref NAME ARGS in the run directory
	local n=$1 rc=0
	"$emaref" "$@" > "$n.log" 2>&1 || rc=$?
	[ $rc = 0 ] || { tail -20 "$n.log" >&2; fail "emaref $* exited $rc"; }
}
has() {	# has FILE...: each exists and is not empty
	for f in "$@"; do [ -s "$f" ] || fail "$f was not written"; done
}
if [ "${INSTALLCHECK_JOBS:-yes}" != no ]; then
	job report --quick --out r
	has r/report.html r/report.md r/results.json
	job verify --quick --out v
	has v/verification.html v/verification.md v/verification.json
	job uq --quick --out u
	has u/uq.html u/uq.md u/uq.json
	grep -q "no verification report.*u_num is the study's own" uq.log ||
		fail "uq --quick does not say where its u_num comes from: $(head -3 uq.log)"
	grep -q '"source": "the study.s own measured u_num' u/uq.json ||
		fail "u/uq.json does not name the study's own measured u_num as its source"
	rec="$prefix/share/emaref/experimental_data/records/cwru/cwru_12k_de_or007_6_0hp.csv"
	job spectrum --input "$rec" --fb-search 95:120 --window hann --envelope 1000:5000 \
		--out s
	has s/spectrum.json s/spectrum.csv
	python3 - s/spectrum.json <<'PY' || fail "spectrum of the installed record: see above"
import json, sys
fb = json.load(open(sys.argv[1]))["records"]["input"]["f_b_hz"]
if not abs(fb - 107.64) <= 1.0:
    sys.exit("installcheck: f_b = %.17g Hz, not within 1 Hz of 107.64 Hz" % fb)
PY
	# conformance on the installed suite (no --suite), its diagnosis from
	# the installed mutation study: the normal case's samples as a faulty
	# candidate fail, and the failing case is named with its ingredients
	share="$prefix/share/emaref/reference/suite"
	mkdir -p cf/faulty-paper
	cp "$share/refs/normal-paper/samples.csv" cf/faulty-paper/
	rc=0
	"$emaref" conformance --candidate-dir cf --only faulty-paper --out c > conformance.log \
		2>&1 || rc=$?
	[ $rc = 1 ] || { tail -5 conformance.log >&2
		fail "conformance on the installed suite: exit $rc, want 1"; }
	grep -q "faulty-paper sensitive to: [a-z]" conformance.log ||
		fail "the installed suite's mutation study was not read: $(grep sensitive conformance.log)"
	jobs="report, verify, uq, spectrum and conformance ran from $stage/run; "
else
	jobs="(INSTALLCHECK_JOBS=no: the jobs were not run) "
fi

# ---- 3: a C user's program ----
cp "$src/tests/install/prog.c" .
cc prog.c $(pkg-config --cflags --libs emaref) -o prog ||
	fail "the documented line does not build prog.c"
readelf -d prog | grep -q 'NEEDED.*libemaref\.so\.[0-9]' ||
	fail "prog is not linked against the shared library by its soname"
LD_LIBRARY_PATH="$prefix/lib" ./prog > out.txt || fail "prog failed"
# the static archive with the --static line's dependencies
cc prog.c $(pkg-config --cflags emaref) "$prefix/lib/libemaref.a" \
	$(pkg-config --static --libs-only-l emaref | sed 's/-lemaref //') -o prog-static ||
	fail "libemaref.a with 'pkg-config --static --libs' does not build prog.c"
./prog-static > out-static.txt || fail "prog-static failed"
cmp -s out.txt out-static.txt || fail "shared and static builds print different results"

v=$("$emaref" --version | awk '{print $2; exit}')
grep -qx "version $v" out.txt || fail "library version $(head -1 out.txt) != emaref --version ($v)"
for k in f_b k_n; do
	want=$("$emaref" params --json | tr -d '\n ' |
		sed -n "s/.*\"$k\":{\"value\":\([^,}]*\).*/\1/p")
	got=$(awk -v k=$k '$1==k{print $2}' out.txt)
	awk -v a="$got" -v b="$want" 'BEGIN{exit !(a+0==b+0 && a!="")}' ||
		fail "$k: library $got, emaref params $want"
done
awk '$1=="samples"{exit !($2==256)}' out.txt || fail "expected 256 samples in 0.01 s at 25.6 kHz: $(grep samples out.txt)"
for h in ema_report.h ema_verify.h ema_doc.h ema_plot.h cli.h; do
	[ ! -e "$prefix/include/emaref/$h" ] || fail "private header $h installed"
done
echo "installcheck: installed to a temporary prefix; $jobs""prog built with 'cc prog.c \$(pkg-config --cflags --libs emaref)', ran against libemaref.so ($(readelf -d prog | sed -n 's/.*NEEDED.*\[\(libemaref[^]]*\)\].*/\1/p')): $(tr '\n' ' ' < out.txt)"
