#!/usr/bin/env bash
# make installcheck: install into a temporary DESTDIR with PREFIX=/usr,
# build tests/install/prog.c with exactly the line include/emaref/emaref.h
# documents,
#     cc prog.c $(pkg-config --cflags --libs emaref)
# (pkg-config pointed at the staged tree by PKG_CONFIG_PATH and
# PKG_CONFIG_SYSROOT_DIR, as for any staged install), run it against the
# installed shared library, and check what it prints against the
# installed program.  Also: the static variant (--static) links, the
# soname is recorded, and only the public headers are installed.
set -euo pipefail
cd "$(dirname "$0")/../.."
stage=$(mktemp -d)
trap 'rm -rf "$stage"' EXIT
make -s install DESTDIR="$stage" PREFIX=/usr >/dev/null
export PKG_CONFIG_PATH="$stage/usr/lib/pkgconfig" PKG_CONFIG_SYSROOT_DIR="$stage"
fail() { echo "installcheck: $*" >&2; exit 1; }
bash tests/install/api.sh "$stage"	# the API: headers, exported symbols, no MPI, C++, ctypes

cd "$stage"
cp "$OLDPWD/tests/install/prog.c" .
cc prog.c $(pkg-config --cflags --libs emaref) -o prog ||
	fail "the documented line does not build prog.c"
readelf -d prog | grep -q 'NEEDED.*libemaref\.so\.[0-9]' ||
	fail "prog is not linked against the shared library by its soname"
LD_LIBRARY_PATH="$stage/usr/lib" ./prog > out.txt || fail "prog failed"
# the static archive with the --static line's dependencies
cc prog.c $(pkg-config --cflags emaref) "$stage/usr/lib/libemaref.a" \
	$(pkg-config --static --libs-only-l emaref | sed 's/-lemaref //') -o prog-static ||
	fail "libemaref.a with 'pkg-config --static --libs' does not build prog.c"
./prog-static > out-static.txt || fail "prog-static failed"
cmp -s out.txt out-static.txt || fail "shared and static builds print different results"

emaref="$stage/usr/bin/emaref"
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
	[ ! -e "$stage/usr/include/emaref/$h" ] || fail "private header $h installed"
done
echo "installcheck: prog built with 'cc prog.c \$(pkg-config --cflags --libs emaref)', ran against libemaref.so ($(readelf -d prog | sed -n 's/.*NEEDED.*\[\(libemaref[^]]*\)\].*/\1/p')): $(tr '\n' ' ' < out.txt)"
