#!/usr/bin/env bash
# SPDX-FileCopyrightText: 2026 The vpf authors
# SPDX-License-Identifier: Apache-2.0
#
# Installs the Debian 12 packages vpf needs, and only those that are missing (idempotent).
#   scripts/setup.sh            build + test dependencies
#   scripts/setup.sh --full     also the extra tools of the `full` CI mode (clang sanitizers, fuzzers)
set -euo pipefail

# why each package is here:
#   cmake ninja-build g++       the build
#   libeigen3-dev               core linear algebra (the only dependency of vpf::core)
#   libbox2d-dev                simulator world and ray casts
#   libfcl-dev libccd-dev       broad-phase and primitive clearance queries
#   libtomlplusplus-dev         scenario files (best diagnostics, strict about duplicate keys)
#   libcli11-dev                vpfsim command line
#   libssl-dev                  SHA-256 of outputs and of the executable (manifest.json, resume)
#                               and of map files (issue #22)
#   libpng-dev libxml2-dev      floor plans: PNG occupancy maps and SVG plans ([map], issue #22)
#   nlohmann-json3-dev          manifest.json and the per-seed metadata (ordered_json: stable bytes)
#   libzstd-dev zstd            vpfsim --compress zstd writes trajectories/*.csv.zst (libzstd);
#                               the app tests decompress them with the zstd CLI
#   libgtest-dev libgmock-dev   unit tests
#   libbenchmark-dev            benchmarks registered in ctest
#   clang-format                format check in CI
#   librsvg2-bin libxml2-utils  rsvg-convert: `vpfsim render/field --out x.png`; picture tests
#                               rasterize and parse the SVG we write
#   ffmpeg                      `vpfsim render --animate --out x.mp4|x.gif` joins rasterised
#                               frames; ffprobe counts them in the video test
#   bsdutils (script, essential) the progress test runs vpfsim on a pseudo-terminal
#   gcc-arm-none-eabi libstdc++-arm-none-eabi-newlib   the core links into a Cortex-M4F image
#   qemu-system-arm             the image runs on an emulated mps2-an386 (firmware.replay_*
#                               tests, vpfsim --firmware; issue #24)
#   slurm-wlm munge python3     the cluster test runs a real single-node Slurm; python3 (3.11,
#                               tomllib) also writes the hostile-scenario family of the app tests
#   time                        the soak test reads peak memory from GNU time
#   python3-dev pybind11-dev    the Python package vpf (issue #25): headers of /usr/bin/python3
#                               and pybind11's CMake package for the compiled module vpf._vpf
#   python3-numpy python3-pandas  vpf's scans are numpy arrays, its tables pandas DataFrames
#   python3-pytest              the Python API tests (ctest label python)
#   python3-mypy                stubgen writes the type stubs vpf/_vpf.pyi at build time
#   python3-matplotlib          docs/python_example.py plots success against a swept parameter
packages=(cmake ninja-build g++ pkg-config libeigen3-dev libbox2d-dev libfcl-dev libccd-dev
  libtomlplusplus-dev libcli11-dev libssl-dev libpng-dev libxml2-dev nlohmann-json3-dev libzstd-dev zstd libgtest-dev libgmock-dev libbenchmark-dev clang-format
  librsvg2-bin libxml2-utils ffmpeg gcc-arm-none-eabi libstdc++-arm-none-eabi-newlib qemu-system-arm
  slurm-wlm munge python3 time
  python3-dev pybind11-dev python3-numpy python3-pandas python3-pytest python3-mypy python3-matplotlib)
if [[ "${1:-}" == "--full" ]]; then
  # clang for sanitizers and fuzzing
  packages+=(clang libclang-rt-14-dev)
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done

if ((${#missing[@]} == 0)); then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi

as_root=()
if [[ $(id -u) -ne 0 ]]; then
  as_root=(sudo)
fi
echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${as_root[@]}" apt-get update -qq
"${as_root[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
