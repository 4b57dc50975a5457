#!/usr/bin/env bash
# SPDX-FileCopyrightText: 2026 The vpf authors
# SPDX-License-Identifier: Apache-2.0
#
# Installs what is missing, then configures and builds vpf (Release) in build/release.
# Warnings are errors when CI=true or VPF_WERROR=ON.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/scripts/setup.sh" >&2
werror=${VPF_WERROR:-OFF}
if [[ "${CI:-}" == "true" ]]; then
  werror=ON
fi
build=${VPF_BUILD_DIR:-$root/build/release}
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DVPF_WERROR="$werror" >&2
cmake --build "$build" -j "$(nproc)" >&2
