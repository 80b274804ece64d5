#!/bin/sh
# make-suite.sh EMAREF SUITE [REVISION] - the conformance suite from its
# definition SUITE/suite.def: every case file SUITE/cases/<id>.json, then
# the references SUITE/refs/<id>/ and SUITE/manifest.json (emaref
# conformance --make-reference).  Prints its wall time.  `make suite`.
set -eu
E=$1
D=$2
R=${3:-unknown}
start=$(date +%s)
mkdir -p "$D/cases"
rm -f "$D"/cases/*.json
grep -v '^[[:space:]]*#' "$D/suite.def" | grep -v '^[[:space:]]*$' |
while IFS='|' read -r id comp flags desc sets; do
	id=$(echo $id)
	comp=$(echo $comp)
	desc=$(echo "$desc" | sed 's/^ *//; s/ *$//')
	# flags and sets are words: split them (no value holds a blank)
	# shellcheck disable=SC2086
	"$E" conformance --make-case --no-reference --quiet --id "$id" --description "$desc" \
		${comp:+--companion "$comp"} $flags $sets --out "$D"
done
"$E" conformance --make-reference --relax-tolerances --suite "$D" --revision "$R"
echo "make-suite: $(($(date +%s) - start)) s wall"
