#!/usr/bin/env bash
# Checks that the ball loop of reference/ema_model.c (the program's hot
# spot) is vectorised: gcc must report the loop after the
# "#pragma omp simd" as vectorised, and the AVX2 clone of ball_sum must use
# packed square roots on 256-bit registers (no scalar sqrt calls, which
# errno-setting math would force).  Usage: check-vectorized.sh CC CFLAGS...
set -euo pipefail
cc=$1; shift
src=reference/ema_model.c
# the first `for` after the pragma is the ball loop
loop=$(awk '/pragma omp simd/ { p = 1 } p && /for \(/ { print NR; exit }' "$src")
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
if ! "$cc" "$@" -fopt-info-vec-optimized -c "$src" -o "$tmp/m.o" 2> "$tmp/vec.txt"; then
	echo "FAIL: $src does not compile with: $cc $*" >&2
	cat "$tmp/vec.txt" >&2
	exit 1
fi
# gcc names the loop by its header or its first statement
pat="ema_model.c:($loop|$((loop + 1))):[0-9]*: optimized: loop vectorized"
if ! grep -Eq "$pat" "$tmp/vec.txt"; then
	echo "FAIL: the ball loop ($src:$loop) is not vectorised:" >&2
	cat "$tmp/vec.txt" >&2
	exit 1
fi
objdump -d --no-show-raw-insn "$tmp/m.o" |
	awk '/<ball_sum\.avx2>:/,/ret/' > "$tmp/avx2.s"
packed=$(grep -c 'vsqrtpd.*%ymm' "$tmp/avx2.s" || true)
calls=$(grep -c 'call.*sqrt' "$tmp/avx2.s" || true)
if [ "$packed" -lt 4 ] || [ "$calls" -ne 0 ]; then
	echo "FAIL: ball_sum.avx2 has $packed packed 256-bit sqrt and $calls sqrt calls" >&2
	exit 1
fi
echo "vectorised: $src:$loop ($(grep -Ec "$pat" "$tmp/vec.txt") clones), ball_sum.avx2: $packed vsqrtpd ymm, no sqrt calls"
