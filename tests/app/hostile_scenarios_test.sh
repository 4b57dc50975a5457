#!/usr/bin/env bash
# SPDX-FileCopyrightText: 2026 The vpf authors
# SPDX-License-Identifier: Apache-2.0
#
# The red-team family (issue #16): scripts/gen_hostile_scenarios.py writes broken and extreme
# scenarios; each must either be refused (exit 2, `file.toml:line:col` in the message, nothing
# written) or run one seed (`--jobs 1 --no-trajectories`) to an outcome within 60 s under
# `ulimit -v 3000000`: no crash (exit 3), no hang, no out-of-memory, no negative time.
#   hostile_scenarios_test.sh VPFSIM SOURCE_DIR [COUNT [MEMORY_KB [SECONDS]]]
#     COUNT files (default 400), each under `ulimit -v MEMORY_KB` (default 3000000; 0: none, for
#     sanitizer builds, whose shadow memory no such limit admits) and SECONDS (default 60)
set -euo pipefail
vpfsim=$1
src=$2
count=${3:-400}
memory_kb=${4:-3000000}
seconds=${5:-60}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
python3 "$src/scripts/gen_hostile_scenarios.py" "$src/data/scenarios" "$work/in" --count "$count"

# one file: prints "ok <why>" or "FAIL <why>"
check_one() {
  local f=$1 name out rc err
  name=$(basename "$f" .toml)
  out="$work/out/$name"
  err="$work/err/$name"
  set +e
  (if [[ "$memory_kb" != 0 ]]; then ulimit -v "$memory_kb"; fi
    exec timeout -k 5 "$seconds" "$vpfsim" --scenario "$f" --seeds 0 --jobs 1 \
      --no-trajectories --no-pictures -q --out "$out") 2>"$err" >/dev/null
  rc=$?
  set -e
  case $rc in
    2)
      if ! grep -qE "$(basename "$f"):[0-9]+:[0-9]+|--set |needs about" "$err"; then
        echo "FAIL $name: exit 2 without file:line:col: $(head -c 300 "$err")"
      elif [[ -e "$out" ]]; then
        echo "FAIL $name: exit 2 but $out was written"
      else
        echo "ok refused"
      fi
      ;;
    0)
      # time_s (column 3) and waiting_time_s (15) of the summary row: never negative
      if awk -F, 'NR == 2 && ($3 < 0 || $15 < 0) { bad = 1 } END { exit bad ? 0 : 1 }' \
        "$out/summary.csv"; then
        echo "FAIL $name: negative time in $(sed -n 2p "$out/summary.csv")"
      elif [[ ! -s "$out/summary.csv" ]]; then
        echo "FAIL $name: exit 0 without summary.csv"
      else
        echo "ok ran"
      fi
      rm -rf "$out"
      ;;
    124 | 137) echo "FAIL $name: no outcome within $seconds s" ;;
    *) echo "FAIL $name: exit $rc: $(tail -c 300 "$err")" ;;
  esac
}
export -f check_one
export vpfsim work memory_kb seconds
mkdir -p "$work/out" "$work/err"
find "$work/in" -name '*.toml' -print0 | sort -z |
  xargs -0 -n 1 -P "$(nproc)" bash -c 'check_one "$0"' >"$work/results.txt"
refused=$(grep -c '^ok refused' "$work/results.txt" || true)
ran=$(grep -c '^ok ran' "$work/results.txt" || true)
failed=$(grep -c '^FAIL' "$work/results.txt" || true)
grep '^FAIL' "$work/results.txt" || true
echo "hostile scenarios: $refused refused with a location, $ran ran to an outcome, $failed failed"
[[ "$failed" -eq 0 ]]
