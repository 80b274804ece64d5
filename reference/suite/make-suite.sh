#!/bin/sh
# make-suite.sh EMAREF SUITE [REVISION] - the conformance suite from its
# definition SUITE/suite.def: every case file SUITE/cases/<id>.json, then
# the references SUITE/refs/<id>/ (emaref conformance --make-reference:
# two double integrators, serial, a few minutes), then their samples from
# the MPFR integrator (emaref conformance --mpfr-samples under $MPIRUN,
# default "mpirun --bind-to none --oversubscribe -np $SUITE_NP" (2), or one
# process without mpirun; MPIRUN= runs it in one process; the cases are
# shared among the ranks, the result does not depend on their number) and SUITE/manifest.json.  SUITE_ONLY=id,id,... makes only
# those cases (companions listed before their faulty cases).  Prints its
# wall time.  `make suite`, `make suite-quick`.
set -eu
E=$1
D=$2
R=${3:-unknown}
if [ -z "${MPIRUN+set}" ]; then
	MPIRUN=
	if command -v mpirun >/dev/null 2>&1; then
		MPIRUN="mpirun --bind-to none --oversubscribe -np ${SUITE_NP:-2}"
		[ "$(id -u)" = 0 ] && MPIRUN="$MPIRUN --allow-run-as-root"
	fi
fi
ONLY=${SUITE_ONLY:-}
start=$(date +%s)
mkdir -p "$D/cases"
rm -f "$D"/cases/*.json
grep -v '^[[:space:]]*#' "$D/suite.def" | grep -v '^[[:space:]]*$' |
while IFS='|' read -r id comp flags desc sets; do
	id=$(echo $id)
	comp=$(echo $comp)
	case ",$ONLY," in
	,,|*",$id,"*) ;;
	*) continue ;;
	esac
	desc=$(echo "$desc" | sed 's/^ *//; s/ *$//')
	# flags and sets are words: split them (no value holds a blank)
	# shellcheck disable=SC2086
	"$E" conformance --make-case --no-reference --quiet --id "$id" --description "$desc" \
		${comp:+--companion "$comp"} $flags $sets --out "$D"
done
if [ -z "$ONLY" ]; then
	"$E" conformance --make-reference --relax-tolerances --suite "$D" --revision "$R"
else
	for id in $(echo "$ONLY" | tr ',' ' '); do
		"$E" conformance --make-reference --relax-tolerances --suite "$D" --only "$id" \
			--revision "$R" --quiet
	done
fi
echo "make-suite: double references $(($(date +%s) - start)) s wall"
# shellcheck disable=SC2086
$MPIRUN "$E" conformance --mpfr-samples --suite "$D" ${ONLY:+--only "$ONLY"} --revision "$R"
echo "make-suite: $(($(date +%s) - start)) s wall"
