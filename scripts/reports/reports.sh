#!/usr/bin/env bash
# The reports of record (issue 11), regenerated with the full settings:
#   bash scripts/reports/reports.sh [EMAREF]          (make reports)
#   reports/verification/   emaref verify   (first: the paper-case report
#                                            takes its u_num from it)
#   reports/uncertainty/    emaref uq under mpirun (its u_num from the
#                           verification report; the paper-case report
#                           shows its V&V 20 table)
#   reports/paper-case/     emaref report
#   reports/operating-map/  scripts/reports/operating-map.sh (full settings only)
#   reports/conformance/    emaref through the conformance suite (full only)
# each records the command, the git revision (EMAREF_REVISION: HEAD, with
# "-dirty" when the source outside reports/ differs from it), the date and
# the machine.  With Chromium installed, also report.pdf, uq.pdf and
# verification.pdf (headless print-to-PDF, the print stylesheet).
# REPORTS_QUICK=1 runs the quick variants (CI), REPORTS_DIR another root,
# REPORTS_PDF=0 writes no PDF.
set -euo pipefail
cd "$(dirname "$0")/../.."
bin=${1:-build/emaref}
root=${REPORTS_DIR:-reports}
quick=()
[ "${REPORTS_QUICK:-0}" = 1 ] && quick=(--quick)

rev=$(git rev-parse HEAD 2>/dev/null || echo unknown)
if [ "$rev" != unknown ] && ! git diff --quiet HEAD -- . ':(exclude)reports' 2>/dev/null; then
	rev="$rev-dirty"
fi
export EMAREF_REVISION=$rev

status=0
"$bin" verify "${quick[@]}" --out "$root/verification" || status=$?
# verify exits 1 when one of its checks failed: the report says which; go on
[ "$status" -le 1 ] || exit "$status"
np=${EMAREF_NP:-$(nproc 2>/dev/null || echo 2)}
launch=()
if command -v mpirun >/dev/null 2>&1 && [ "$np" -gt 1 ]; then
	launch=(mpirun --bind-to none -np "$np")
	[ "$(id -u)" = 0 ] && launch+=(--allow-run-as-root)
fi
start=$(date +%s)
"${launch[@]}" "$bin" uq "${quick[@]}" --quiet --verification "$root/verification/verification.json" \
	--out "$root/uncertainty"
echo "reports: uncertainty study on $np rank(s): $(( $(date +%s) - start )) s"
"$bin" report "${quick[@]}" --quiet --out "$root/paper-case"
if [ "${REPORTS_QUICK:-0}" != 1 ] && [ "$root" = reports ]; then
	bash scripts/reports/operating-map.sh "$bin"
	# the unmutated emaref (radau5, the repository's adapter) through the
	# conformance suite; the candidate's own outputs stay uncommitted
	EMAREF=$(realpath "$bin") "$bin" conformance --quiet --suite reference/suite \
		--candidate-cmd 'sh reference/suite/adapters/emaref-adapter.sh {case} {out}' \
		--out "$root/conformance" --junit "$root/conformance/junit.xml" || status=$?
fi

chromium=$(command -v chromium || command -v chromium-browser || true)
[ "${REPORTS_PDF:-1}" = 0 ] && chromium=
if [ -n "$chromium" ]; then
	for f in "$root/paper-case/report" "$root/verification/verification" "$root/uncertainty/uq"; do
		ud=$(mktemp -d)
		timeout 300 "$chromium" --headless --no-sandbox --disable-gpu --disable-quic \
			--no-first-run --disable-background-networking --disable-component-update \
			--disable-sync --user-data-dir="$ud" --no-pdf-header-footer \
			--print-to-pdf="$f.pdf.tmp" "file://$(realpath "$f.html")" >/dev/null 2>&1 ||
			{ rm -rf "$ud"; echo "reports: Chromium failed on $f.html" >&2; exit 1; }
		rm -rf "$ud"
		mv "$f.pdf.tmp" "$f.pdf"
		echo "written: $f.pdf"
	done
elif [ "${REPORTS_PDF:-1}" != 0 ]; then
	echo "reports: Chromium not installed: no PDF (apt-get install chromium)" >&2
fi
exit "$status"
