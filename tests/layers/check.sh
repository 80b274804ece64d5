#!/usr/bin/env bash
# The layer check fails on a wrong arrow (issue 20): scripts/check/check-layers.sh
# is run on a copy of the sources, first clean (it must pass), then with
# wrong arrows injected, one of each kind it guards against (it must fail
# and name exactly the files that carry them):
#   - upward: validation/analysis/ema_harm.c includes uq's ema_uq.h;
#   - upward, the defect this check was built for: run/ema_case_results.c
#     includes output's ema_results.h (ema_case_write was defined in run/);
#   - between peers: sweep/ema_sweep.c includes verify's ema_verify.h;
#   - a public header reaching up: include/emaref/ema_harm.h (analysis)
#     includes run's ema_run.h;
#   - a folder of validation/ that has no place in the order.
# And scripts/check/check-quiet.sh fails on a library archive one of whose objects
# writes to stderr (as validation/uq did), and passes on one that writes
# only to the files it is handed.
# usage: tests/layers/check.sh CC CFLAGS...   (the arguments of check-layers.sh)
set -uo pipefail
src=$(cd "$(dirname "$0")/../.." && pwd)
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail=0
mkdir -p "$tmp/src/scripts/check"
cp -r "$src/common" "$src/reference" "$src/solvers" "$src/validation" "$src/include" "$tmp/src/"
cp "$src/scripts/check/check-layers.sh" "$tmp/src/scripts/check/"

if ! bash "$tmp/src/scripts/check/check-layers.sh" "$@" >"$tmp/clean.log" 2>&1; then
	echo "layers test: the check fails on the clean copy:"; cat "$tmp/clean.log"
	exit 1
fi

inject() {	# inject FILE HEADER: FILE's first line includes HEADER
	sed -i "1i #include \"$2\"" "$tmp/src/$1"
}
inject validation/analysis/ema_harm.c ema_uq.h
inject validation/run/ema_case_results.c ema_results.h
inject validation/sweep/ema_sweep.c ema_verify.h
inject include/emaref/ema_harm.h ema_run.h
mkdir "$tmp/src/validation/newjob"
printf '#include "ema_error.h"\n' >"$tmp/src/validation/newjob/new.c"

bash "$tmp/src/scripts/check/check-layers.sh" "$@" >"$tmp/bad.log" 2>&1
rc=$?
if [ $rc = 0 ]; then
	echo "layers test: the check passes with wrong arrows injected:"; cat "$tmp/bad.log"
	exit 1
fi
sed -n 's/^layers: \([^ ]*\) .*/\1/p' "$tmp/bad.log" | sort >"$tmp/named"
sort >"$tmp/want" <<'LIST'
include/emaref/ema_harm.h
validation/analysis/ema_harm.c
validation/newjob
validation/run/ema_case_results.c
validation/sweep/ema_sweep.c
LIST
if ! cmp -s "$tmp/named" "$tmp/want"; then
	echo "layers test: the check named other files than the injected ones:"
	diff "$tmp/want" "$tmp/named"; cat "$tmp/bad.log"
	fail=1
fi
for h in ema_uq.h ema_results.h ema_verify.h ema_run.h; do
	grep -q "$h" "$tmp/bad.log" || { echo "layers test: no error names $h"; fail=1; }
done

# the quiet check: a writer to a FILE * it is handed passes, stderr fails
cc=$1
cat >"$tmp/quiet.c" <<'C'
#include <stdio.h>
void ema_quiet_write(FILE *f, double x);
void ema_quiet_write(FILE *f, double x) { fprintf(f, "%.17g\n", x); }
C
cat >"$tmp/loud.c" <<'C'
#include <stdio.h>
void ema_loud_note(const char *s);
void ema_loud_note(const char *s) { fprintf(stderr, "emaref: %s\n", s); }
C
"$cc" -c -o "$tmp/quiet.o" "$tmp/quiet.c" && "$cc" -c -o "$tmp/loud.o" "$tmp/loud.c" &&
	ar rcs "$tmp/quiet.a" "$tmp/quiet.o" && ar rcs "$tmp/loud.a" "$tmp/quiet.o" "$tmp/loud.o" ||
	{ echo "layers test: cannot build the quiet-check archives"; exit 1; }
if ! bash "$src/scripts/check/check-quiet.sh" "$tmp/quiet.a" >"$tmp/quiet.log"; then
	echo "layers test: check-quiet fails on an archive that writes only to its FILE *:"
	cat "$tmp/quiet.log"; fail=1
fi
if bash "$src/scripts/check/check-quiet.sh" "$tmp/loud.a" >"$tmp/loud.log"; then
	echo "layers test: check-quiet passes on an archive that writes to stderr"; fail=1
elif [ "$(grep -c '^quiet: .* uses ' "$tmp/loud.log")" != 1 ] ||
     ! grep -q '^quiet: loud.o uses stderr$' "$tmp/loud.log"; then
	echo "layers test: check-quiet does not name exactly loud.o:"; cat "$tmp/loud.log"; fail=1
fi
[ $fail = 0 ] && echo "layers test: the layer check passes on the clean tree and names each of" \
	"$(wc -l <"$tmp/want") injected wrong arrows; the quiet check names the object that" \
	"writes to stderr"
exit $fail
