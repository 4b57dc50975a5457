#!/usr/bin/env bash
# SPDX-FileCopyrightText: 2026 The vpf authors
# SPDX-License-Identifier: Apache-2.0
#
# Runs every benchmark (tests/bench/*_bench) once, in one go on this machine, and writes the
# reference results that are committed (Box2D style) to tests/bench/results/<machine>/:
#   <unit>.json   Google Benchmark's JSON (medians of 3 repetitions)
#   machine.txt   CPU, cores, compiler, commit, load average before the run
#   ratios.md     the ratios issue #9 sets goals for, read off these files
# Usage: scripts/bench.sh [machine-name]   (default: <cpu-model>-<cores>cpu, lower case)
# Run it on an idle machine: the ratios are meant to compare like with like in one run.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${VPF_BUILD_DIR:-$root/build/release}
VPF_BUILD_DIR=$build "$root/scripts/build.sh"
cpu=$(lscpu | sed -n 's/^Model name: *//p' | head -1)
cores=$(nproc)
machine=${1:-$(echo "${cpu}-${cores}cpu" | tr 'A-Z ' 'a-z-' | tr -cd 'a-z0-9.-')}
out="$root/tests/bench/results/$machine"
mkdir -p "$out"
{
  echo "cpu:       $cpu"
  echo "cores:     $cores"
  echo "memory:    $(free -g | awk '/^Mem:/ {print $2 " GiB"}')"
  echo "os:        $(. /etc/os-release && echo "$PRETTY_NAME")"
  echo "compiler:  $(sed -n 's/^CMAKE_CXX_COMPILER:[A-Z]*=//p' "$build/CMakeCache.txt") $(c++ -dumpfullversion)"
  echo "build:     $(sed -n 's/^CMAKE_BUILD_TYPE:[A-Z]*=//p' "$build/CMakeCache.txt")"
  echo "commit:    $(git -C "$root" rev-parse HEAD)$(git -C "$root" diff --quiet HEAD -- . || echo ' (with local changes)')"
  echo "date:      $(date -u +%Y-%m-%dT%H:%M:%SZ)"
  echo "load:      $(cut -d' ' -f1-3 /proc/loadavg) (1, 5, 15 min, before the run)"
} > "$out/machine.txt.tmp"
for exe in "$build"/tests/bench/*_bench; do
  unit=$(basename "$exe" _bench)
  echo "== $unit" >&2
  "$exe" --benchmark_repetitions=3 --benchmark_report_aggregates_only=true \
    --benchmark_out="$out/$unit.json.tmp" --benchmark_out_format=json >&2
  mv "$out/$unit.json.tmp" "$out/$unit.json"
done
if [[ -d "$build/python/vpf" ]]; then
  # the Python step API against vpfsim (issue #25), when the package was built
  echo "== python_overhead" >&2
  PYTHONPATH="$build/python" /usr/bin/python3 "$root/tests/bench/python_overhead.py" \
    --vpfsim "$build/vpfsim" --repeat 5 --out "$out/python_overhead.json" >&2 || true
fi
mv "$out/machine.txt.tmp" "$out/machine.txt"
python3 "$root/scripts/bench_ratios.py" "$out" > "$out/ratios.md.tmp"
mv "$out/ratios.md.tmp" "$out/ratios.md"
cat "$out/ratios.md"
