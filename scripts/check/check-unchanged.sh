#!/usr/bin/env bash
# Proof that a restructuring moved no number (issue 9).
#   bash scripts/check/check-unchanged.sh capture DIR [EMAREF]   write the outputs
#   bash scripts/check/check-unchanged.sh compare DIR_A DIR_B    byte-compare them
# capture runs, with the given binary (default build/emaref):
#   simulate normal and faulty, 0.2 s          -> samples.csv, run.json
#   report --quick                             -> results.json
#   verify --quick                             -> verification.json
#   reference, 2 ms at 64 bits (+ check run)   -> JSON and samples CSV
# and writes every JSON with its wall times, revision, date and machine
# removed (python3's json, keys sorted), so that compare is a plain cmp of
# files that must be identical byte for byte.
set -euo pipefail
cd "$(dirname "$0")/../.."

strip_json() {	# strip_json IN OUT
	python3 - "$1" "$2" <<'PY'
import json, os, re, sys
DROP = re.compile(r'wall_time|revision|^date$|^machine$|^host|^generated|^command$')
TMP = os.environ.get('CU_TMP', '')
def clean(o):
    if isinstance(o, str) and TMP:
        return o.replace(TMP, 'TMP')
    if isinstance(o, dict):
        return {k: clean(v) for k, v in o.items() if not DROP.search(k)}
    if isinstance(o, list):
        return [clean(v) for v in o]
    return o
with open(sys.argv[1]) as f:
    d = json.load(f)
with open(sys.argv[2], 'w') as f:
    json.dump(clean(d), f, indent=1, sort_keys=True)
    f.write('\n')
PY
}

capture() {
	local out=$1 bin=${2:-build/emaref} tmp
	mkdir -p "$out"
	tmp=$(mktemp -d)
	export CU_TMP=$tmp	# temporary paths in the outputs compare as TMP
	trap 'rm -rf "$tmp"' RETURN
	for c in none spall; do
		"$bin" simulate --quiet --fault $c --t-end 0.2 --out "$tmp/sim-$c" >/dev/null
		cp "$tmp/sim-$c/samples.csv" "$out/simulate-$c-samples.csv"
		strip_json "$tmp/sim-$c/run.json" "$out/simulate-$c-run.json"
	done
	"$bin" report --quick --quiet --out "$tmp/report" >/dev/null
	strip_json "$tmp/report/results.json" "$out/report-results.json"
	"$bin" verify --quick --out "$tmp/verify" >/dev/null
	strip_json "$tmp/verify/verification.json" "$out/verify-verification.json"
	"$bin" reference --window 0.002 --bits 64 --rtol 1e-15 --out "$tmp/ref" >/dev/null
	cp "$tmp/ref/reference-normal-samples.csv" "$out/reference-samples.csv"
	strip_json "$tmp/ref/reference-normal.json" "$out/reference.json"
	echo "captured into $out"
}

compare() {
	local a=$1 b=$2 f bad=0
	for f in "$a"/*; do
		if cmp -s "$f" "$b/$(basename "$f")"; then
			echo "identical  $(basename "$f")"
		else
			echo "DIFFERENT  $(basename "$f")"; bad=1
		fi
	done
	[ "$(ls "$a" | wc -l)" = "$(ls "$b" | wc -l)" ] || { echo "file sets differ"; bad=1; }
	return $bad
}

case "${1:-}" in
capture) capture "$2" "${3:-build/emaref}" ;;
compare) compare "$2" "$3" ;;
*) echo "usage: $0 capture DIR [EMAREF] | compare DIR_A DIR_B" >&2; exit 2 ;;
esac
