#!/usr/bin/env bash
# The README's promises, checked (make check):
#  1. every shell example of README.md runs as pasted, from a temporary
#     directory that sees the repository's top-level folders through links
#     (so its outputs land there, never in the tree); a command tagged
#     "# not run: REASON" is too long for CI and is checked without running:
#     the program or script exists, a make target exists (make -n), an emaref
#     command's options are all in its --help, and every file it names exists;
#  2. the numbers of "What it finds" are those of the reports of record;
#  3. no line of the README is longer than 100 characters and it has at most
#     350 lines.
# usage: tests/readme/check.sh [EMAREF]    (default build/emaref)
set -uo pipefail
cd "$(dirname "$0")/../.."
root=$PWD
bin=${1:-build/emaref}
[ -x "$bin" ] || { echo "readme: $bin not built" >&2; exit 2; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for e in "$root"/*; do ln -s "$e" "$tmp/${e##*/}"; done
mkdir -p "$tmp/out"
fail=0 ran=0 checked=0

note() { echo "readme: $*"; }
bad() { echo "readme: FAIL: $*"; fail=1; }

# check_emaref ARGS...: an emaref command checked without running it
check_emaref() {
	local cmd=$1 help tok prev=""
	shift
	help=$("$bin" "$cmd" --help 2>&1) || { bad "emaref $cmd --help fails"; return; }
	for tok in "$@"; do
		case $tok in
		--*)	tok=${tok%%=*}
			grep -q -- "$tok\b" <<<"$help" || bad "emaref $cmd: $tok is not in its --help" ;;
		*/*)	case $prev in --out) ;; *)
				[ -e "$root/$tok" ] || bad "emaref $cmd: no file $tok" ;;
			esac ;;
		esac
		prev=$tok
	done
}

# check_line LINE: a "not run" example
check_line() {
	local -a w
	read -r -a w <<<"$1"
	case ${w[0]} in
	bash)	[ -f "$root/${w[1]}" ] || { bad "no script ${w[1]}"; return; }
		if [ "${w[1]}" = scripts/run ]; then
			grep -q "^${w[2]})" "$root/scripts/run" || bad "scripts/run has no '${w[2]}'"
		fi ;;
	make)	make -C "$root" -n "${w[@]:1}" >/dev/null 2>&1 || bad "make ${w[*]:1}: no such target" ;;
	sbatch)	[ -f "$root/${w[1]}" ] || bad "no file ${w[1]}" ;;
	mpirun)	local i
		for ((i = 1; i < ${#w[@]}; i++)); do
			[ "${w[i]}" = build/emaref ] && break
		done
		[ $i -lt ${#w[@]} ] || { bad "mpirun line without build/emaref"; return; }
		command -v mpirun >/dev/null || bad "mpirun not installed"
		check_emaref "${w[@]:i+1}" ;;
	build/emaref) check_emaref "${w[@]:1}" ;;
	cc)	command -v cc >/dev/null || bad "no cc" ;;
	*)	bad "cannot check '${w[0]}'" ;;
	esac
	checked=$((checked + 1))
}

# the fenced sh blocks, continuation lines joined, one command per line
mapfile -t lines < <(awk '
	/^```sh$/ { on = 1; next }
	/^```/ { on = 0; next }
	on {
		sub(/^[ \t]+/, "")
		if (sub(/\\$/, "")) { acc = acc $0; next }
		print acc $0; acc = ""
	}' README.md)
for l in "${lines[@]}"; do
	[ -n "${l// }" ] || continue
	if [[ $l == *"# not run:"* ]]; then
		check_line "${l%%# not run:*}"
		continue
	fi
	l=${l%%  #*}
	out=$( cd "$tmp" && PATH="$root/build:$PATH" bash -c "$l" 2>&1 ) ||
		{ bad "exit $? from: $l"; tail -5 <<<"$out"; continue; }
	ran=$((ran + 1))
done

# the numbers of "What it finds", read from the reports of record
python3 - "$root" <<'PY' || fail=1
import json, re, sys
root = sys.argv[1]
text = open(f'{root}/README.md', encoding='utf-8').read()
sec = text.split('## What it finds', 1)[1].split('\n## ', 1)[0]
res = json.load(open(f'{root}/reports/paper-case/results.json'))
ver = json.load(open(f'{root}/reports/verification/verification.json'))
ex = res['cases']
held = sum(1 for c, n in ex['normal']['harmonics']['exact'].items()
           if (lambda f: f[0] < n[0] and f[1] < n[1] and f[2] > n[2])(
               ex['faulty']['harmonics']['exact'][c]))
want = {
    'exact FC(y_n)': '**%s**' % ('%.3f' % res['fc']['exact']['y_n']).replace('-', '−'),
    'f_b': '**%.3f Hz**' % res['fb']['model']['value'],
    "paper's FC(y_n)": '**%s**' % res['fc']['paper_simulated']['y_n'],
    'pattern': '**%d of %d**' % (held, len(ex['normal']['harmonics']['exact'])),
}
uq = json.load(open(f'{root}/reports/uncertainty/uq.json'))
cnt = res['summary']['counts']
want['comparisons'] = '**%d**' % sum(cnt.values())
for k in ('inconsistent', 'not discriminating', 'consistent'):
    want[k] = '**%d** %s' % (cnt[k], 'are inconsistent' if k == 'inconsistent' else k)
want['checks'] = 'all **%d** of its checks' % len(ver['checks'])
ext = uq['spall_scan']['extremes']['y_n']
want['scan min'] = '**%s**' % ('%.3f' % ext['min']).replace('-', '−')
want['scan max'] = '**%s**' % ('%.3f' % ext['max']).replace('-', '−')
chans = sorted({p['channel'][0] for p in uq['spall_scan']['pattern_regions']})
want['pattern channels'] = 'in the %s channels only' % ' and '.join(chans)
bad = 0
for what, s in want.items():
    if s not in sec:
        print(f'readme: FAIL: "What it finds" should state {what} as {s}')
        bad = 1
if ver["checks_failed"] != 0:
    print('readme: FAIL: the verification report of record has failed checks')
    bad = 1
if res['fc']['u_num_exact']['y_n'] >= 1e-6 and 'below 1e-6' in sec:
    print('readme: FAIL: u_num of FC(y_n) is not below 1e-6')
    bad = 1
sys.exit(bad)
PY

n=$(wc -l < README.md)
[ "$n" -le 350 ] || bad "README.md has $n lines (at most 350)"
long=$(awk 'length > 100 { printf "%d ", NR }' README.md)
[ -z "$long" ] || bad "README.md lines over 100 characters: $long"
[ $ran -gt 0 ] || bad "no example ran"
[ $fail = 0 ] && note "$ran examples ran, $checked checked without running, findings match the reports"
exit $fail
