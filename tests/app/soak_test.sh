#!/bin/bash
# SPDX-FileCopyrightText: 2026 The vpf authors
# SPDX-License-Identifier: Apache-2.0
#
# Soak (issue #10, `full` mode): 1,000 and then 10,000 seeds of narrow_passage without
# trajectories; the peak resident memory (of vpfsim and its workers) must stay flat: at
# 10,000 seeds at most 1.25x that at 1,000 plus 4 MiB. Prints both.
# usage: soak_test.sh VPFSIM_EXE
set -euo pipefail
VPFSIM=${1:?usage: soak_test.sh VPFSIM_EXE}
S=$(mktemp -d /tmp/vpfsim-soak.XXXXXX)
trap 'rm -rf "$S"' EXIT
peak_kib() {  # seeds -> peak RSS [KiB]
  /usr/bin/time -v "$VPFSIM" --scenario narrow_passage --seeds "0:$1" --no-trajectories --quiet \
    --out "$S/run_$1" 2> "$S/time_$1.txt" >/dev/null
  awk -F': ' '/Maximum resident set size/ {print $2}' "$S/time_$1.txt"
}
small=$(peak_kib 1000)
large=$(peak_kib 10000)
lines=$(($(wc -l < "$S/run_10000/summary.csv") - 1))
echo "soak: peak RSS ${small} KiB at 1,000 seeds, ${large} KiB at 10,000 seeds (${lines} rows)"
[ "$lines" -eq 10000 ] || { echo "FAIL: summary has $lines rows" >&2; exit 1; }
limit=$((small * 5 / 4 + 4096))
[ "$large" -le "$limit" ] || { echo "FAIL: memory grew: $large KiB > $limit KiB" >&2; exit 1; }
