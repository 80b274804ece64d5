#!/usr/bin/env bash
# bench.sh - the speed benchmark of issue 2, run by `make bench`.
#
#   bash scripts/bench/bench.sh PROG [bench-emaref options]
#
# PROG is the emaref program; the benchmark binary bench-emaref
# (scripts/bench/bench-emaref.c) is expected next to it, built by make.  This
# script builds nothing.  It pins the run to one core when taskset exists
# (the targets are for one core), prints the machine, then the benchmark's
# table: median wall time, steps and right-hand sides of the paper case
# (normal and faulty, rk45) and of GSL rk8pd and ARKODE Dormand-Prince on
# the same right-hand side, ns per ball-force evaluation, and the targets.
# Options after PROG go to bench-emaref (-n N repetitions, default 5;
# BENCH_ARGS in the environment does the same).  Exits 0 unless a run fails.
set -euo pipefail

if [ $# -lt 1 ]; then
	echo "usage: bash scripts/bench/bench.sh PROG [bench-emaref options]" >&2
	exit 2
fi
prog=$1
shift
bench="$(dirname "$prog")/bench-emaref"
if [ ! -x "$bench" ]; then
	echo "bench.sh: $bench not found; build it with make bench" >&2
	exit 2
fi

cpu=$(grep -m1 'model name' /proc/cpuinfo 2>/dev/null | sed 's/.*: *//' || true)
[ -n "$cpu" ] || cpu=$(uname -m)
load=$(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null || echo "?")
# idle ticks per core (cpuN idle+iowait) from /proc/stat
idle_ticks() {
	awk '/^cpu[0-9]/ { sub("cpu", "", $1); print $1, $5 + $6 }' /proc/stat 2>/dev/null
}
pin=()
where="not pinned (no taskset)"
if command -v taskset >/dev/null 2>&1; then
	# the core that was idlest over the last half second (other jobs may
	# share the machine), else the first core we may run on
	core=$(taskset -cp $$ 2>/dev/null | sed 's/.*: *//; s/[,-].*//')
	if [ -r /proc/stat ]; then
		a=$(idle_ticks); sleep 0.5; b=$(idle_ticks)
		best=$(paste <(echo "$a") <(echo "$b") |
			awk '{ d = $4 - $2; if (d > m || n == 0) { m = d; c = $1; n = 1 } }
			     END { if (n) print c }')
		if [ -n "$best" ] && taskset -c "$best" true 2>/dev/null; then
			core=$best
		fi
	fi
	core=${core:-0}
	if taskset -c "$core" true 2>/dev/null; then
		pin=(taskset -c "$core")
		where="pinned to core $core (taskset; the idlest core just before)"
	fi
fi

echo "emaref benchmark: $bench (make bench)"
echo "machine: $(nproc) cores, $cpu"
echo "date:    $(date '+%Y-%m-%d %H:%M:%S %Z'); load average $load; $where"
echo

# shellcheck disable=SC2086
${pin[@]+"${pin[@]}"} "$bench" ${BENCH_ARGS:-} "$@"
