#!/usr/bin/env bash
# SPDX-FileCopyrightText: 2026 The vpf authors
# SPDX-License-Identifier: Apache-2.0
#
# Sets up, builds and runs the test suite (unit, property, package, firmware, app, cluster,
# benchmarks). The heavy suites labelled `full` (soak, 1,000 robots, repeated kill/resume)
# run only with VPF_FULL=1. Extra arguments go to ctest, e.g. scripts/test.sh -L core
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/scripts/build.sh"
select=(-LE full)
if [[ "${VPF_FULL:-0}" == "1" ]]; then
  select=()
fi
ctest --test-dir "${VPF_BUILD_DIR:-$root/build/release}" --output-on-failure -j "$(nproc)" \
  "${select[@]}" "$@"
