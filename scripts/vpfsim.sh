#!/usr/bin/env bash
# SPDX-FileCopyrightText: 2026 The vpf authors
# SPDX-License-Identifier: Apache-2.0
#
# Sets up and builds vpf if needed, then runs vpfsim with the given arguments, e.g.
#   scripts/vpfsim.sh --scenario narrow_passage
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/scripts/build.sh"
exec "${VPF_BUILD_DIR:-$root/build/release}/vpfsim" "$@"
