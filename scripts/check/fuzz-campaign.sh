#!/usr/bin/env bash
# The long fuzzing campaign of README "Fuzzing": every harness of
# tests/fuzz/ in turn (one at a time, niced), for SECONDS each (a list
# "name=seconds ..." overrides per harness), on the work corpus of
# `make fuzz`; prints one summary line per harness:
#   name  executions  seconds  exec/s  corpus  result
#   bash scripts/check/fuzz-campaign.sh 600                 every harness 600 s
#   bash scripts/check/fuzz-campaign.sh 600 record=1800     record 1800 s
#   bash scripts/check/fuzz-campaign.sh 1e7x simulate=1800  1e7 executions each
#                                                     (a count ends in x),
#                                                     simulate 1800 s
# It prints the revision it ran on first (uncommitted changes flagged).
set -uo pipefail
cd "$(dirname "$0")/../.."
secs=${1:-600}; shift || true
declare -A per
for a in "$@"; do per[${a%%=*}]=${a#*=}; done
make -s fuzz-build >/dev/null || exit 1
B=${FUZZ_BUILD:-build/fuzz}
mkdir -p "$B/artifacts"
rev=$(git rev-parse --short HEAD 2>/dev/null || echo "?")
git diff --quiet HEAD -- tests/fuzz common reference solvers validation 2>/dev/null || rev="$rev (with uncommitted changes)"
echo "revision $rev; $(date -u '+%Y-%m-%d %H:%M UTC'); load average $(cut -d' ' -f1-3 /proc/loadavg)"
printf '%-9s %12s %8s %8s %7s  %s\n' harness executions seconds exec/s corpus result
for f in tests/fuzz/fuzz_*.c; do
	n=$(basename "$f" .c); n=${n#fuzz_}
	t=${per[$n]:-$secs}
	[ "$t" = 0 ] && continue
	mkdir -p "$B/corpus/$n"
	log="$B/campaign-$n.log"
	case $t in
	*x) lim=(-runs="$(printf '%.0f' "${t%x}")") ;;
	*) lim=(-max_total_time="$t") ;;
	esac
	EMAREF_SRC=$PWD nice -n 19 "$B/fuzz_$n" -timeout=20 -rss_limit_mb=2048 \
		-print_final_stats=1 "${lim[@]}" \
		-artifact_prefix="$B/artifacts/$n-" "$B/corpus/$n" "tests/fuzz/corpus/$n" \
		> "$log" 2>&1
	rc=$?
	ex=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
	el=$(sed -n 's/^Done [0-9]* runs in \([0-9]*\) second.*/\1/p' "$log")
	cs=$(ls "$B/corpus/$n" | wc -l)
	if [ $rc = 0 ]; then res="no crash"; else
		res="CRASH: $(grep -m1 -E 'SUMMARY|ERROR' "$log") ($(grep -o "$B/artifacts/[^ ]*" "$log" | tail -1))"
	fi
	printf '%-9s %12s %8s %8s %7s  %s\n' "$n" "${ex:-?}" "${el:-?}" \
		"$(( ${ex:-0} / (${el:-1} > 0 ? ${el:-1} : 1) ))" "$cs" "$res"
done
