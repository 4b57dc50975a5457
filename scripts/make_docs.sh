#!/usr/bin/env bash
# SPDX-FileCopyrightText: 2026 The vpf authors
# SPDX-License-Identifier: Apache-2.0
#
# Regenerates the pictures the README shows (docs/*.svg) from a fresh build:
#   scripts/make_docs.sh
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/scripts/build.sh"
vpfsim=${VPF_BUILD_DIR:-$root/build/release}/vpfsim
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$vpfsim" --scenario narrow_passage --seeds 0 --out "$tmp/np" --quiet
"$vpfsim" render --run "$tmp/np" --seed 0 --out "$root/docs/narrow_passage_seed0.svg" >/dev/null
"$vpfsim" field --scenario narrow_passage --out "$root/docs/field_narrow_passage.svg" >/dev/null
"$vpfsim" --scenario u_trap --seeds 0 --out "$tmp/u" --quiet
"$vpfsim" render --run "$tmp/u" --seed 0 --out "$root/docs/u_trap_seed0.svg" >/dev/null
"$vpfsim" field --flow uniform+source+sink --out "$root/docs/flow_rankine_oval.svg" >/dev/null
echo "docs/: narrow_passage_seed0.svg field_narrow_passage.svg u_trap_seed0.svg flow_rankine_oval.svg"
