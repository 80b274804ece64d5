#!/usr/bin/env bash
# The browser test (issue 11; make browsertest, scripts/run check):
#   1. the checker must reject the fixtures (fixtures/shifted-table.html is
#      the harmonics table exactly as the old report wrote it);
#   2. fresh quick reports (scripts/reports/reports.sh with REPORTS_QUICK=1, no PDF)
#      and the committed reports of record (paper case, verification,
#      uncertainty, conformance) pass every check.
# Screenshots: build/browser/shots/ (fresh-*, record-*, fixtures/).
# Needs /usr/bin/chromium (or $CHROMIUM) and node; installs the pinned
# puppeteer-core (package-lock.json) with `npm ci`, downloading no browser.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
bin=$(realpath "${1:-$root/build/emaref}")
out=$root/build/browser
export PUPPETEER_SKIP_DOWNLOAD=1
export CHROMIUM=${CHROMIUM:-/usr/bin/chromium}
[ -x "$CHROMIUM" ] || { echo "browser test: $CHROMIUM not found (apt-get install chromium)" >&2; exit 2; }
command -v node >/dev/null || { echo "browser test: node not found" >&2; exit 2; }

cd "$here"
want=$(node -p "require('./package-lock.json').packages['node_modules/puppeteer-core'].version")
have=$(node -p "try { require('./node_modules/puppeteer-core/package.json').version } catch (e) { '' }")
if [ "$want" != "$have" ]; then
	echo "installing the pinned puppeteer-core $want (npm ci; no browser download)"
	npm ci --no-audit --no-fund --loglevel=error
fi
rm -rf "$out"
mkdir -p "$out/shots"

echo "== browser test: the fixtures must be rejected"
node check-reports.mjs --expect-fail "$out/shots/fixtures" fixtures/*.html | tee "$out/fixtures.log"
grep -q 'table "Normal case": row 8 has 8 cells, the header 13' "$out/fixtures.log" ||
	{ echo "browser test: the shifted harmonics table was not caught" >&2; exit 1; }
grep -q 'a table cell breaks the number "6.09e-21"' "$out/fixtures.log" ||
	{ echo "browser test: the number broken across lines was not caught" >&2; exit 1; }
grep -q 'literal "\*\*" in the rendered text' "$out/fixtures.log" ||
	{ echo "browser test: the literal ** was not caught" >&2; exit 1; }

echo "== browser test: fresh quick reports"
REPORTS_QUICK=1 REPORTS_DIR="$out/reports" REPORTS_PDF=0 bash "$root/scripts/reports/reports.sh" "$bin" >/dev/null
node check-reports.mjs "$out/shots/fresh" "$out/reports/paper-case/report.html" \
	"$out/reports/verification/verification.html" "$out/reports/uncertainty/uq.html"

echo "== browser test: the committed reports of record"
node check-reports.mjs "$out/shots/record" "$root/reports/paper-case/report.html" \
	"$root/reports/verification/verification.html" "$root/reports/uncertainty/uq.html" \
	"$root/reports/conformance/conformance.html"
echo "browser test passed; screenshots in $out/shots/"
