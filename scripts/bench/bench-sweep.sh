#!/usr/bin/env bash
# bench-sweep.sh - the sweep's part of `make bench` (issue 12):
#   1. the per-point cost at the paper's operating point (build/perf-sweep:
#      fixed t_settle 0.25 s + 2 periods against the detected steady state),
#      pinned to one core like scripts/bench/bench.sh;
#   2. the parallel efficiency of `emaref sweep` under mpirun --bind-to none
#      (a shared machine: see scripts/reports/operating-map.sh) at np = 2 on a
#      grid of 64 points: T(1 rank) / (2 T(2 ranks)), from the sweeps' own
#      wall times (sweep.json wall_time_s: MPI up to the last point
#      journaled).  64, not 16 as before: since sweeps take dop853 (issue
#      14) a point costs about 15 ms, and with 8 points per rank the last
#      point alone held the load balance near 86 %.  Three alternating
#      pairs of runs; the pair with the median efficiency is reported.
#   bash scripts/bench/bench-sweep.sh PROG
set -euo pipefail
if [ $# -lt 1 ]; then
	echo "usage: bash scripts/bench/bench-sweep.sh PROG" >&2
	exit 2
fi
prog=$1
perf="$(dirname "$prog")/perf-sweep"
[ -x "$perf" ] || { echo "bench-sweep.sh: $perf not found; build it with make bench" >&2; exit 2; }
echo
echo "== emaref sweep (issue 12); load average $(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null || echo '?')"
pin=()
if command -v taskset >/dev/null 2>&1 && taskset -c 0 true 2>/dev/null; then
	pin=(taskset -c 0)
fi
${pin[@]+"${pin[@]}"} "$perf" -n "${SWEEP_BENCH_N:-5}"

if ! command -v mpirun >/dev/null 2>&1; then
	echo "parallel efficiency: mpirun not found (apt-get install openmpi-bin)"
	exit 0
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
grid=(--grid operation.speed_rpm=150:195:8 --grid spall.width=0.0008:0.0011:8)
root=()
[ "$(id -u)" = 0 ] && root=(--allow-run-as-root)
# three alternating pairs (1 rank, then 2); the pair with the median
# efficiency is reported, so that one disturbed run does not decide it
wall() { sed -n 's/^  "wall_time_s": \([0-9.e+-]*\),*$/\1/p' "$1/sweep.json" | head -1; }
# the points' own wall times summed (sweep.json statistics.point_wall_s.sum)
psum() { python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["statistics"]["point_wall_s"]["sum"])' "$1/sweep.json"; }
pairs=()
for r in 1 2 3; do
	"$prog" sweep --quiet "${grid[@]}" --out "$tmp/np1-$r"
	mpirun "${root[@]}" --bind-to none -np 2 "$prog" sweep --quiet "${grid[@]}" --out "$tmp/np2-$r"
	a=$(wall "$tmp/np1-$r"); b=$(wall "$tmp/np2-$r")
	pairs+=("$(awk -v a="$a" -v b="$b" 'BEGIN { printf "%.6f", a / (2 * b) }') $r $a $b")
done
read -r _ rm t1 t2 < <(printf '%s\n' "${pairs[@]}" | sort -n | sed -n 2p)
effs=$(printf '%s\n' "${pairs[@]}" | awk '{ printf "%s%.1f", (NR > 1 ? ", " : ""), 100 * $1 }')
mv "$tmp/np1-$rm" "$tmp/np1"
mv "$tmp/np2-$rm" "$tmp/np2"
p1=$(psum "$tmp/np1")
p2=$(psum "$tmp/np2")
cmp <(cut -d, -f1-62 "$tmp/np1/sweep.csv") <(cut -d, -f1-62 "$tmp/np2/sweep.csv") >/dev/null &&
	same="identical results" || same="RESULTS DIFFER"
# control: what two independent processes get from this machine right now
# (two copies of build/perf-sweep -n 1 at once against one alone: pure
# computation, no MPI; another job sharing the cores lowers this, not the
# sweep's hand-out)
c0=$(date +%s.%N)
"$perf" -n 1 >/dev/null
c1=$(date +%s.%N)
"$perf" -n 1 >/dev/null &
"$perf" -n 1 >/dev/null
wait
c2=$(date +%s.%N)
awk -v a="$c0" -v b="$c1" -v c="$c2" 'BEGIN {
	printf "control: two independent runs of perf-sweep at once take %.3f s, one alone %.3f s: this machine now gives two processes %.1f %% of twice one\n",
		c - b, b - a, 100 * (b - a) / (c - b)
}'
awk -v t1="$t1" -v t2="$t2" -v p1="$p1" -v p2="$p2" -v same="$same" -v effs="$effs" 'BEGIN {
	e = t1 / (2 * t2);
	printf "parallel efficiency at np = 2, 64 points: %.1f %% (the median of three pairs: %s %%; 1 rank %.3f s, 2 ranks %.3f s; %s); target >= 90 %%: %s\n",
		100 * e, effs, t1, t2, same, (e >= 0.9 ? "met" : "NOT met")
	printf "  of which: load balance (sum of point times / (2 x wall)) %.1f %%; per-point time with 2 ranks / with 1 rank %.2f (above 1: the ranks slow each other or other jobs share the cores)\n",
		100 * p2 / (2 * t2), p2 / p1
}'
