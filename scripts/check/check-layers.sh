#!/usr/bin/env bash
# make layers: the dependency arrows of the layout (README, "Architecture").
#   common      <- nothing          (errors, atomic output, the system interface)
#   reference   <- common           (parameters and the two models)
#   solvers     <- common           (integrators know systems, not ball screws)
#   validation/<job>/ <- common, reference, solvers, validation/<job>/
#   validation/cli    <- all of the above and include/emaref/emaref.h
# The public headers live in include/emaref/ (what make install installs);
# each belongs to the layer named in owner[] below, and a layer sees exactly
# the public headers of the layers it may use (a per-layer folder of links).
# Every .c and .h of a folder is compiled (syntax only) with only the
# include paths its layer may use, so a wrong arrow is a missing header.
# usage: check-layers.sh CC CFLAGS...   (CFLAGS without the project's -I)
set -uo pipefail
cd "$(dirname "$0")/../.."
cc=$1; shift
jobs=$(find validation -mindepth 1 -maxdepth 1 -type d ! -name cli | sort)
declare -A layer=(
	[common]="common"
	[reference]="common reference"
	[solvers]="common solvers"
)
validation="common reference solvers $jobs"
declare -A owner=(
	[ema_error.h]=common [ema_system.h]=common [ema_mp_system.h]=common
	[ema_params.h]=reference [ema_model.h]=reference [ema_mp_model.h]=reference
	[ema_ode.h]=solvers [ema_rk45.h]=solvers [ema_radau5.h]=solvers
	[ema_mp_ode.h]=solvers [ema_mp_gbs.h]=solvers
	[ema_spec.h]=validation/analysis [ema_harm.h]=validation/analysis
	[ema_run.h]=validation/run [ema_case_results.h]=validation/run
	[ema_results.h]=validation/output [ema_record.h]=validation/spectral
	[ema_compare.h]=validation/compare [emaref.h]=validation/cli
	[ema_export.h]=common [ema_dop853.h]=solvers
)
fail=0 n=0
err=$(mktemp); pub=$(mktemp -d); trap 'rm -rf "$err" "$pub"' EXIT
for h in include/emaref/*.h; do
	b=${h##*/}
	[ -n "${owner[$b]:-}" ] || { echo "layers: $h has no layer in scripts/check/check-layers.sh"; fail=1; }
done
for d in common reference solvers $jobs validation/cli include/emaref; do
	case $d in
	validation/cli) inc="$validation validation/cli" ;;
	validation/*) inc=$validation ;;
	include/emaref) inc="$validation validation/cli" ;;
	*) inc=${layer[$d]} ;;
	esac
	flags=()
	mkdir -p "$pub/$d"
	for h in include/emaref/*.h; do
		b=${h##*/}
		for i in $inc; do
			[ "${owner[$b]:-}" = "$i" ] && ln -sf "$PWD/$h" "$pub/$d/$b"
		done
	done
	for i in $inc; do flags+=("-I$i"); done
	flags+=("-I$pub/$d")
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
