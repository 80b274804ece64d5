#!/usr/bin/env bash
# make layers: the dependency arrows of the layout (README, "Architecture").
#   common      <- nothing          (errors, atomic output, the system interface)
#   reference   <- common           (parameters and the two models)
#   solvers     <- common           (integrators know systems, not ball screws)
#   validation/ <- common, reference, solvers, in the ordered layers of
#                  order[] below: a folder includes from its own folder and
#                  from the lines above it, never from a peer on its own line
#                  nor from a line below; validation/cli is the last line
#                  (it also sees include/emaref/emaref.h).
# The public headers live in include/emaref/ (what make install installs);
# each belongs to the layer named in owner[] below, and a layer sees exactly
# the public headers of the layers it may use (a per-layer folder of links);
# each public header is compiled as a file of its owner.
# Every .c and .h of a folder is compiled (syntax only) with only the
# include paths its layer may use, so a wrong arrow is a missing header.
# A folder of validation/ with no line in order[], or a public header with
# no owner, fails too.  tests/layers/check.sh shows that an upward and a
# peer include fail.
# usage: check-layers.sh CC CFLAGS...   (CFLAGS without the project's -I)
set -uo pipefail
cd "$(dirname "$0")/../.."
cc=$1; shift
# validation/, lowest first; the folders on one line are peers
order=(
	"validation/analysis"		# FFT and harmonic kernels, compensated sums
	"validation/run"		# the case runner, steady state, quadrature
	"validation/output"		# writers that compute nothing
	"validation/spectral validation/compare validation/expdata"
	"validation/verify validation/report validation/sweep validation/conformance"
	"validation/uq"			# runs its points through sweep's engine
	"validation/cli"		# the program
)
declare -A layer=(
	[common]="common"
	[reference]="common reference"
	[solvers]="common solvers"
)
below="common reference solvers"
for line in "${order[@]}"; do
	for d in $line; do
		layer[$d]="$below $d"
	done
	below="$below $line"
done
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
for d in validation/*/; do
	d=${d%/}
	[ -n "${layer[$d]:-}" ] ||
		{ echo "layers: $d has no line in order[] of scripts/check-layers.sh"; fail=1; }
done
for h in include/emaref/*.h; do
	b=${h##*/}
	[ -n "${owner[$b]:-}" ] || { echo "layers: $h has no layer in scripts/check/check-layers.sh"; fail=1; }
done
for d in $below; do
	[ -d "$d" ] || continue
	inc=${layer[$d]}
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
	# a public header through its link: its own folder would show it
	# every other public header
	files=("$d"/*.c "$d"/*.h)
	for h in include/emaref/*.h; do
		[ "${owner[${h##*/}]:-}" = "$d" ] && files+=("$pub/$d/${h##*/}")
	done
	for f in "${files[@]}"; do
		[ -e "$f" ] || continue
		n=$((n + 1))
		if ! "$cc" "$@" "${flags[@]}" -fsyntax-only -x c "$f" 2>"$err"; then
			f=${f/#$pub\/$d/include/emaref}
			echo "layers: $f (layer $d may include only from: $inc)"
			grep -m3 'error' "$err"
			fail=1
		fi
	done
done
[ $fail = 0 ] && echo "layers: $n files, every folder includes only from the layers below it"
exit $fail
