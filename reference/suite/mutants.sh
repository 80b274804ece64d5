#!/bin/sh
# mutants.sh EMAREF SRC OUT [CASES] - the mutation study of the conformance
# suite (issue 23 item 4): single-ingredient mutants of emaref's model run
# through the suite as candidates (reference/suite/adapters/emaref-adapter.sh
# with dop853 at rtol 1e-12), each expected to be caught by at least one
# case at the cases' own tolerances; the unmutated emaref, the same way,
# must pass every case.  Parameter mutants are --set overrides on top of
# each case; code mutants are a copy of SRC with one sed edit of
# reference/ema_model.c, built in OUT/build-<name>.  CASES: a comma list
# of case ids (default: every case).  Writes OUT/mutants.md (the table
# "ingredient -> cases that catch it") and exits 1 when a mutant is not
# caught or the unmutated emaref fails.  `make conformance-mutants`.
set -eu
E=$1
SRC=$2
OUT=$3
CASES=${4:-}
mkdir -p "$OUT"
start=$(date +%s)
only=${CASES:+--only $CASES}
k_n=$("$E" params | awk '$1 == "stiffness.hertz" { print $2 }')
k_mut=$(awk -v k="$k_n" 'BEGIN { printf "%.17g", k * (1 + 1e-4) }')
# name | kind | what | --set overrides or sed expression
cat > "$OUT/mutants.def" <<DEF
none|none|the unmutated model|
k_n|parameter|Hertz constant k_n x (1 + 1e-4)|--set stiffness.hertz=$k_mut
conformity|parameter|nut conformity f_n 0.55 -> 0.551|--set geometry.conformity_nut=0.551
return-tube|parameter|return-tube angle off by one ball spacing (+0.254 rad)|--set geometry.return_tube_angle=2.7672741228718345
damping|parameter|damping ratio 0.05 -> 0.049|--set stiffness.damping_ratio=0.049
impact-time|parameter|impact time t_f x 1.01|--set spall.impact_time=3.03e-05
depth-cap|parameter|spall depth cap removed (depth = inf)|--set spall.depth=inf
nut-mass|parameter|nut mass x 1.001|--set inertia.nut_mass=0.6611605
poisson|parameter|Poisson ratio 0.3 -> 0.301|--set material.poisson_ratio=0.301
gravity|code|gravity dropped from the equations of motion|s/const double g = m->p.g;/const double g = 0;/
sin-cos|code|the spall force's sin and cos of phi_f exchanged|s/m->ca \* sin(m->p.phi_f)/m->ca * cos_phi_f_/; s/m->ca \* cos(m->p.phi_f)/m->ca * sin(m->p.phi_f)/; s/cos_phi_f_/cos(m->p.phi_f)/
preload-sign|code|the preload deflection delta_p with the wrong sign in the contact|s/return m->d.delta_p + e/return -m->d.delta_p + e/; s/double del = m->d.delta_p + e/double del = -m->d.delta_p + e/
impact-axial|code|the spall force's axial component dropped|s/fz += m->d.F_f \* m->sa;/(void)0;/
DEF
{
	echo "| mutant | kind | ingredient | cases that catch it |"
	echo "|---|---|---|---|"
} > "$OUT/mutants.md"
fail=0
while IFS='|' read -r name kind what arg; do
	bin=$E
	set_args=""
	if [ "$kind" = code ]; then
		b="$OUT/build-$name"
		rm -rf "$b"
		mkdir -p "$b"
		(cd "$SRC" && tar cf - Makefile common reference solvers validation include) |
			(cd "$b" && tar xf -)
		sed -i "$arg" "$b/reference/ema_model.c"
		if cmp -s "$SRC/reference/ema_model.c" "$b/reference/ema_model.c"; then
			echo "mutants: $name: the edit changed nothing" >&2
			exit 2
		fi
		make -C "$b" -j2 build/emaref > "$b/build.log" 2>&1 || {
			tail -20 "$b/build.log" >&2; exit 2; }
		bin="$b/build/emaref"
	elif [ "$kind" = parameter ]; then
		set_args=$arg
	fi
	rc=0
	# shellcheck disable=SC2086
	EMAREF="$bin" ADAPTER_SOLVER=dop853 ADAPTER_SET="$set_args" "$E" conformance \
		--suite "$SRC/reference/suite" $only --quiet --out "$OUT/run-$name" \
		--candidate-cmd "sh '$SRC/reference/suite/adapters/emaref-adapter.sh' {case} {out}" ||
		rc=$?
	caught=$(python3 -c '
import json, sys
j = json.load(open(sys.argv[1]))
print(", ".join(c["id"] + " (" + "/".join(q["name"] for q in c["quantities"]
      if q["status"] in ("fail", "error")) + ")"
      for c in j["cases"] if c["status"] in ("fail", "error")))' "$OUT/run-$name/conformance.json")
	if [ "$name" = none ]; then
		[ "$rc" = 0 ] || { echo "mutants: the unmutated emaref fails: $caught" >&2; fail=1; }
		caught="(none: passes every case)"
	elif [ -z "$caught" ]; then
		echo "mutants: $name is caught by no case" >&2
		fail=1
		caught="**none**"
	fi
	echo "| $name | $kind | $what | $caught |" >> "$OUT/mutants.md"
	echo "mutants: $name: $caught"
done < "$OUT/mutants.def"
echo "mutants: $(($(date +%s) - start)) s wall" | tee -a "$OUT/mutants.md"
exit $fail
