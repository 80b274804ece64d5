#!/usr/bin/env bash
# The third rung of the reference ladder (issue 10): is the agreement of
# `emaref reference` stable?
#   bash scripts/reports/reference-ladder.sh [--case C] [--window S] [--bits B] [--rtol X] [EMAREF]
# Rung 1 is (B, X), rung 2 (B + 64, X / 1e4), rung 3 (B + 128, X / 1e8).
# `emaref reference` prints the digits on which rungs 1 and 2 agree
# (agreeing digits); this script runs it twice, (1, 2) and (2, 3), with the
# generator's own --bits-check/--rtol-check, and prints per quantity the
# agreeing digits d12 and d23 and whether the rung-1-2 values agree with
# the rung-3 values to d12 digits.  Stable: d23 >= d12 and every value
# printed by the first run agrees with the third rung to its d12 digits.
# Exit 0 stable, 1 not, 2 usage.  Defaults: normal, 2 ms, 64 bits, 1e-15.
set -euo pipefail
cd "$(dirname "$0")/../.."
case_=normal window=0.002 bits=64 rtol=1e-15 bin=build/emaref
while [ $# -gt 0 ]; do
	case $1 in
	--case) case_=$2; shift 2 ;;
	--window) window=$2; shift 2 ;;
	--bits) bits=$2; shift 2 ;;
	--rtol) rtol=$2; shift 2 ;;
	-h|--help) sed -n 2,12p "$0"; exit 0 ;;
	-*) echo "reference-ladder: unknown option $1" >&2; exit 2 ;;
	*) bin=$1; shift ;;
	esac
done
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
r2=$(python3 -c "print('%.3g' % ($rtol / 1e4))")
r3=$(python3 -c "print('%.3g' % ($rtol / 1e8))")
"$bin" reference --case "$case_" --window "$window" --bits "$bits" --rtol "$rtol" \
	--out "$tmp/a" >/dev/null
"$bin" reference --case "$case_" --window "$window" --bits $((bits + 64)) --rtol "$r2" \
	--bits-check $((bits + 128)) --rtol-check "$r3" --out "$tmp/b" >/dev/null
python3 - "$tmp/a/reference-$case_" "$tmp/b/reference-$case_" "$bits" "$rtol" <<'PY'
import csv, json, sys
from decimal import Decimal
a, b, bits, rtol = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4]
ja, jb = json.load(open(a + '.json')), json.load(open(b + '.json'))
def digits(j):
    s = j['samples']
    return s.get('agreeing_digits', s.get('certified_digits'))
da, db = digits(ja), digits(jb)
ra = list(csv.DictReader(l for l in open(a + '-samples.csv') if not l.startswith('#')))
rb = list(csv.DictReader(l for l in open(b + '-samples.csv') if not l.startswith('#')))
assert len(ra) == len(rb)
print('rungs: 1 = %d bits, rtol %s; 2 = +64 bits, rtol/1e4; 3 = +128 bits, rtol/1e8' % (bits, rtol))
print('%-12s %5s %5s  %s' % ('quantity', 'd12', 'd23', 'rung-1/2 values within their d12 digits of rung 3'))
bad = 0
for q in da:
    d12, d23 = da[q], db[q]
    # every value of the first run: |v_a - v_b| <= 10^-d12 max|v| (the digits'
    # definition, relative to the largest |q| over the window)
    big = max(abs(Decimal(r[q])) for r in rb) or Decimal(1)
    worst = max(abs(Decimal(x[q]) - Decimal(y[q])) for x, y in zip(ra, rb)) / big
    ok = d12 is not None and d23 is not None and d23 >= d12 and worst <= Decimal(10) ** -(d12 - 1)
    bad += not ok
    print('%-12s %5s %5s  %s (max diff %.2e of max|q|)' % (q, d12, d23, 'yes' if ok else 'NO', worst))
print('stable' if not bad else '%d quantities not stable' % bad)
sys.exit(1 if bad else 0)
PY
