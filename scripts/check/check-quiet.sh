#!/usr/bin/env bash
# Library code never prints or exits (STYLE.md; only validation/cli talks to
# the user): no object of the library archive may reference stdout or
# stderr, a function that writes to them (printf, puts, putchar, vprintf,
# perror; gcc turns printf("x\n") into puts) or exit.  Messages go through
# the callbacks the caller sets (e.g. ema_uq_opts.message).  Read from the
# symbols the objects need, so a comment or a string cannot hide a call.
# (_exit in the child of a fork that failed to exec gnuplot prints nothing.)
# usage: check-quiet.sh LIBRARY.a
set -uo pipefail
lib=$1
bad=$(nm -u "$lib" | awk '
	/:$/ { obj = substr($0, 1, length($0) - 1); next }
	NF == 2 && $2 ~ /^(stdout|stderr|printf|puts|putchar|vprintf|perror|exit)$/ {
		print "quiet: " obj " uses " $2
	}')
if [ -n "$bad" ]; then
	echo "$bad"
	echo "quiet: library code prints only through a callback (validation/cli prints)"
	exit 1
fi
echo "quiet: no object of $lib writes to stdout or stderr or exits"
