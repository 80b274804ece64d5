#!/bin/sh
# emaref-adapter.sh - emaref itself as a conformance candidate: what the
# author of another implementation writes around their own program.
#   usage: emaref-adapter.sh CASE OUT
#   emaref conformance --candidate-cmd 'sh reference/suite/adapters/emaref-adapter.sh {case} {out}'
# It runs `emaref simulate --case CASE` with another integrator than the
# references' (ADAPTER_SOLVER, default radau5; ADAPTER_RTOL, default 1e-12;
# a case with method_required keeps its own solver), then writes the
# protocol's files into OUT: samples.csv (simulate's, absolute frame),
# harmonics.json and harmonics_fft.json (bare {"<channel>": [P1, P2, P3]}),
# for a faulty case fc.json and fc_fft.json from its companion's outputs
# beside OUT (the runner runs normal cases first), and status.json
# {"outcome": "diverged"} when the run fails (exit 1).
# EMAREF: the emaref program (default: emaref on PATH).
# ADAPTER_SET='--set k=v ...' adds overrides to simulate (the mutation study's
# parameter mutants, reference/suite/mutants.sh).
# ADAPTER_PERTURB=ID:CHANNEL:H:K multiplies harmonic H of CHANNEL of case ID
# by (1 + K tol_rel) - the test of the runner's power to find one wrong number.
set -eu
case_file=$1
out=$2
EMAREF=${EMAREF:-emaref}
solver=${ADAPTER_SOLVER:-radau5}
rtol=${ADAPTER_RTOL:-1e-12}
mkdir -p "$out"
required=$(python3 -c 'import json,sys; print(1 if json.load(open(sys.argv[1])).get("method_required") else 0)' "$case_file")
# shellcheck disable=SC2086
if [ "$required" = 1 ]; then
	set -- simulate --case "$case_file" ${ADAPTER_SET:-} --quiet --out "$out/run"
else
	set -- simulate --case "$case_file" --solver "$solver" --rtol "$rtol" ${ADAPTER_SET:-} \
		--quiet --out "$out/run"
fi
rc=0
"$EMAREF" "$@" || rc=$?
if [ "$rc" = 1 ]; then
	echo '{"outcome": "diverged"}' > "$out/status.json"
	exit 0
fi
[ "$rc" = 0 ] || exit "$rc"
cp "$out/run/samples.csv" "$out/samples.csv"
python3 - "$case_file" "$out" "${ADAPTER_PERTURB:-}" <<'PY'
import json, os, sys
case_file, out, perturb = sys.argv[1], sys.argv[2], sys.argv[3]
case = json.load(open(case_file))
run = json.load(open(os.path.join(out, "run", "run.json")))
h = {"harmonics": run["harmonics"]["exact"], "harmonics_fft": run["harmonics"]["fft_rect"]}
if perturb:
    pid, ch, k, mult = perturb.split(":")
    if pid == case["id"]:
        tol = case["tolerances"]["harmonics"]["rel"]
        h["harmonics"][ch][int(k) - 1] *= 1 + float(mult) * tol
for name, table in h.items():
    with open(os.path.join(out, name + ".json"), "w") as f:
        json.dump(table, f)
comp = case.get("companion")
if comp:
    base = os.path.join(os.path.dirname(os.path.abspath(out)), comp)
    for name, fcname in (("harmonics", "fc"), ("harmonics_fft", "fc_fft")):
        p = os.path.join(base, name + ".json")
        if not os.path.exists(p):
            continue          # the companion was not run: FC not attempted
        n, f = json.load(open(p)), h[name]
        # MODEL_SPEC 10: FC = (Pn1-Pf1)/Pn1 + (Pn2-Pf2)/Pn2 + (Pf3-Pn3)/Pn3
        fc = {c: (n[c][0] - f[c][0]) / n[c][0] + (n[c][1] - f[c][1]) / n[c][1]
                 + (f[c][2] - n[c][2]) / n[c][2] for c in f}
        with open(os.path.join(out, fcname + ".json"), "w") as fo:
            json.dump(fc, fo)
PY
rm -rf "$out/run"
