#!/usr/bin/env bash
# SPDX-FileCopyrightText: 2026 The vpf authors
# SPDX-License-Identifier: Apache-2.0
#
# Sets up, builds and runs the whole test suite (unit, property, package, firmware, app,
# benchmarks). Extra arguments go to ctest, e.g. scripts/test.sh -L core
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/scripts/build.sh"
ctest --test-dir "${VPF_BUILD_DIR:-$root/build/release}" --output-on-failure -j "$(nproc)" "$@"
