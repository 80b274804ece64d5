#!/bin/sh
# mutants.sh EMAREF SRC OUT - the mutation study of the conformance suite
# (issue 23 item 4): single-ingredient mutants of emaref's model run through
# every case of the suite as candidates (reference/suite/adapters/
# emaref-adapter.sh) at the cases' own tolerances.  Each mutant must be
# caught by at least one case; the unmutated model must pass every case,
# both with the mutants' solver (so that what catches a mutant is the
# mutation, not the solver) and with radau5, an integrator neither
# reference run uses.
#
# Parameter mutants are --set overrides on top of each case; code mutants
# are a copy of SRC with one sed edit of reference/ema_model.c, built in
# OUT/build-<name> from a copy of EMAREF's build tree (only ema_model.o and
# the links are redone).  The runs are independent jobs, MUTANT_JOBS (2) at
# a time (xargs -P).  Writes OUT/mutants.json (schema emaref-mutants/1: per
# mutant the cases that catch it, each with its failing quantities and
# their margins |d| / limit, "first" being the one of the largest margin:
# the quantity that would still catch a smaller mutation) and, for the whole
# study (no subset), copies it to SRC/reference/suite/mutants.json (the
# runner's diagnosis reads it) and regenerates the study's tables in
# SRC/reference/suite/README.md between its markers.  Exit 1 when a mutant
# is caught by no case or the unmutated model fails a case, 2 when a run
# could not be made.  `make conformance-mutants`.
#
# Environment:
#   MUTANT_CASES   comma list of case ids (default: every case)
#   MUTANT_NAMES   comma list of mutants, "none" the unmutated (default: all)
#   MUTANT_SUITE   the suite (default: SRC/reference/suite)
#   MUTANT_SOLVER, MUTANT_RTOL   the mutants' integrator (dop853, 5e-12: the
#                  cheapest measured that passes every case unmutated;
#                  dop853 at 1e-11 fails one, faulty-preload-low's FFT FC)
#   MUTANT_CHECK_SOLVER, MUTANT_CHECK_RTOL   the unmutated run with another
#                  integrator than the references' (radau5, 1e-12; "" none)
#   MUTANT_JOBS    parallel jobs (2)
#   MUTANT_REVISION  the revision recorded (default: git describe of SRC)
set -eu
if [ "${1:-}" = --job ]; then
	# one job: MUTANT_* exported by the parent; $2 the mutant's name
	name=$2
	line=$(grep "^$name|" "$OUT/mutants.def")
	kind=$(echo "$line" | cut -d'|' -f2)
	arg=$(echo "$line" | cut -d'|' -f4-)
	bin=$E
	set_args=""
	solver=$MUTANT_SOLVER
	rtol=$MUTANT_RTOL
	if [ "$kind" = code ]; then
		b="$OUT/build-$name"
		rm -rf "$b"
		mkdir -p "$b/build"
		(cd "$SRC" && tar cf - Makefile common reference/*.c reference/*.h solvers validation \
			include) | (cd "$b" && tar xf -)
		(cd "$(dirname "$E")" && tar cf - common reference solvers validation libemaref.a) |
			(cd "$b/build" && tar xf -)
		# EMAREF's objects are of these sources (make builds it first): newer
		# than any of them, so that only the edited ema_model.c is compiled
		find "$b/build" -type f -exec touch {} +
		sed -i "$arg" "$b/reference/ema_model.c"
		if cmp -s "$SRC/reference/ema_model.c" "$b/reference/ema_model.c"; then
			echo "mutants: $name: the edit changed nothing" > "$OUT/error-$name"
			exit 0
		fi
		make -C "$b" build/emaref > "$b/build.log" 2>&1 || {
			echo "mutants: $name: the build failed ($b/build.log)" > "$OUT/error-$name"
			exit 0; }
		bin="$b/build/emaref"
	elif [ "$kind" = parameter ]; then
		set_args=$arg
	elif [ "$kind" = check ]; then
		solver=$MUTANT_CHECK_SOLVER
		rtol=$MUTANT_CHECK_RTOL
	fi
	t0=$(date +%s)
	rc=0
	# shellcheck disable=SC2086
	EMAREF="$bin" ADAPTER_SOLVER=$solver ADAPTER_RTOL=$rtol ADAPTER_SET="$set_args" \
		"$E" conformance --suite "$MUTANT_SUITE" ${MUTANT_CASES:+--only $MUTANT_CASES} --quiet \
		--out "$OUT/run-$name" --timeout 1200 \
		--candidate-cmd "sh '$SRC/reference/suite/adapters/emaref-adapter.sh' {case} {out}" \
		> "$OUT/run-$name.log" 2>&1 || rc=$?
	printf '%s %s %s %s\n' "$rc" "$(($(date +%s) - t0))" "$solver" "$rtol" > "$OUT/rc-$name"
	echo "mutants: $name done (exit $rc, $(($(date +%s) - t0)) s)"
	exit 0
fi

E=$1
SRC=$2
OUT=$3
MUTANT_CASES=${MUTANT_CASES:-}
MUTANT_NAMES=${MUTANT_NAMES:-}
MUTANT_SUITE=${MUTANT_SUITE:-$SRC/reference/suite}
MUTANT_SOLVER=${MUTANT_SOLVER:-dop853}
MUTANT_RTOL=${MUTANT_RTOL:-5e-12}
MUTANT_CHECK_SOLVER=${MUTANT_CHECK_SOLVER-radau5}
MUTANT_CHECK_RTOL=${MUTANT_CHECK_RTOL:-1e-12}
MUTANT_JOBS=${MUTANT_JOBS:-2}
export E SRC OUT MUTANT_CASES MUTANT_SUITE MUTANT_SOLVER MUTANT_RTOL MUTANT_CHECK_SOLVER \
	MUTANT_CHECK_RTOL
rm -rf "$OUT"
mkdir -p "$OUT"
start=$(date +%s)
cut -d' ' -f1 /proc/loadavg > "$OUT/load-start" 2>/dev/null || :
k_n=$("$E" params | awk '$1 == "stiffness.hertz" { print $2 }')
k_mut=$(awk -v k="$k_n" 'BEGIN { printf "%.17g", k * (1 + 1e-4) }')
# name | kind | ingredient | --set overrides or sed expression
# (kind none: the unmutated model with the mutants' solver; check: with
# MUTANT_CHECK_SOLVER)
cat > "$OUT/mutants.def" <<DEF
none-check|check|the unmutated model, another integrator than the references'|
none|none|the unmutated model, the mutants' integrator|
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
# the jobs, the longest (the check integrator, the code mutants) first
: > "$OUT/jobs"
for kind in check code none parameter; do
	while IFS='|' read -r name k _; do
		[ "$k" = "$kind" ] || continue
		[ "$k" = check ] && [ -z "$MUTANT_CHECK_SOLVER" ] && continue
		if [ -n "$MUTANT_NAMES" ]; then
			case ",$MUTANT_NAMES," in
			*",$name,"*) ;;
			*",none,"*) [ "$k" = check ] || continue ;;
			*) continue ;;
			esac
		fi
		echo "$name" >> "$OUT/jobs"
	done < "$OUT/mutants.def"
done
xargs -P "$MUTANT_JOBS" -n 1 sh "$0" --job < "$OUT/jobs" || true
wall=$(($(date +%s) - start))
full=0
[ -z "$MUTANT_CASES$MUTANT_NAMES" ] && [ "$MUTANT_SUITE" = "$SRC/reference/suite" ] && full=1
rc=0
python3 "$SRC/reference/suite/mutants.py" "$OUT" "$wall" "$MUTANT_JOBS" \
	"${MUTANT_REVISION:-$(cd "$SRC" && git describe --always --dirty 2>/dev/null ||
		echo unknown)}" || rc=$?
if [ "$full" = 1 ] && [ "$rc" != 2 ]; then
	cp "$OUT/mutants.json" "$MUTANT_SUITE/mutants.json"
	python3 "$SRC/reference/suite/mutants.py" --readme "$OUT/mutants.json" \
		"$SRC/reference/suite/README.md"
	echo "mutants: wrote $MUTANT_SUITE/mutants.json and the tables of" \
		"$SRC/reference/suite/README.md"
fi
echo "mutants: $wall s wall, $MUTANT_JOBS jobs"
exit $rc
