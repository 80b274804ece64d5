#!/usr/bin/env bash
# make layers: the dependency arrows of the layout (README, "Architecture").
#   common      <- nothing          (errors, atomic output, the system interface)
#   reference   <- common           (parameters and the two models)
#   solvers     <- common           (integrators know systems, not ball screws)
#   validation/<job>/ <- common, reference, solvers, validation/<job>/
#   validation/cli    <- all of the above and include/
# Every .c and .h of a folder is compiled (syntax only) with only the
# include paths its layer may use, so a wrong arrow is a missing header.
# usage: check-layers.sh CC CFLAGS...   (CFLAGS without the project's -I)
set -uo pipefail
cd "$(dirname "$0")/.."
cc=$1; shift
jobs=$(find validation -mindepth 1 -maxdepth 1 -type d ! -name cli | sort)
declare -A layer=(
	[common]="common"
	[reference]="common reference"
	[solvers]="common solvers"
)
validation="common reference solvers $jobs"
fail=0 n=0
err=$(mktemp); trap 'rm -f "$err"' EXIT
for d in common reference solvers $jobs validation/cli; do
	case $d in
	validation/cli) inc="$validation validation/cli include" ;;
	validation/*) inc=$validation ;;
	*) inc=${layer[$d]} ;;
	esac
	flags=()
	for i in $inc; do flags+=("-I$i"); done
	for f in "$d"/*.c "$d"/*.h; do
		[ -e "$f" ] || continue
		n=$((n + 1))
		if ! "$cc" "$@" "${flags[@]}" -fsyntax-only -x c "$f" 2>"$err"; then
			echo "layers: $f (layer $d may include only from: $inc)"
			grep -m3 'error' "$err"
			fail=1
		fi
	done
done
[ $fail = 0 ] && echo "layers: $n files, every folder includes only from the layers below it"
exit $fail
