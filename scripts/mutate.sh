#!/usr/bin/env bash
# SPDX-FileCopyrightText: 2026 The vpf authors
# SPDX-License-Identifier: Apache-2.0
#
# Mutation check (issue #17): applies each mutation of scripts/mutations.txt to the source
# tree, one at a time, rebuilds the test binaries of its labels, runs those tests and reports
# whether they caught it ("killed") or not ("SURVIVED"). Exit status 0 when every mutation
# was killed, 1 when one survived, did not apply (its `from` text is gone: update the list)
# or did not compile.
#
#   scripts/mutate.sh [NAME...]        all mutations, or only those named
#   VPF_BUILD_DIR=build/rel            the build directory (default build/release, as test.sh)
#   VPF_MUTATE_JOBS=2                  build and ctest parallelism (default nproc)
#
# The source is restored after each mutation, also when the script is interrupted (SIGINT,
# SIGTERM, SIGHUP) or fails; after a kill -9 the next run restores it first (the original is
# kept beside the build until restored). The restored file gets a new mtime, so the next build
# recompiles what the mutant compiled. Tests labelled outcome run without OutcomeScale (the
# 100 s warehouse run), which no mutation here needs.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${VPF_BUILD_DIR:-$root/build/release}
[[ "$build" = /* ]] || build=$root/$build
jobs=${VPF_MUTATE_JOBS:-$(nproc)}
list=$root/scripts/mutations.txt
state=$build/mutate.state  # "<file relative to root>" while a mutant is in the tree
saved=$build/mutate.orig   # the original of that file

if [[ ! -f "$build/CMakeCache.txt" ]]; then
  echo "mutate.sh: no configured build in $build (run scripts/build.sh or cmake first)" >&2
  exit 2
fi

restore() {
  if [[ -f "$state" ]]; then
    local f
    f=$(cat "$state")
    cp "$saved" "$root/$f"  # no -p: a new mtime makes the next build recompile it
    rm -f "$state" "$saved"
  fi
}
trap restore EXIT
trap 'restore; trap - EXIT; exit 130' INT
trap 'restore; trap - EXIT; exit 143' TERM
trap 'restore; trap - EXIT; exit 129' HUP
if [[ -f "$state" ]]; then
  echo "mutate.sh: restoring $(cat "$state") from an interrupted run"
  restore
fi

# name, file, labels of every block (or of the named ones), tab-separated
parse() {
  python3 - "$list" "$@" <<'EOF'
import sys
path, wanted = sys.argv[1], set(sys.argv[2:])
blocks, cur = [], None
for n, line in enumerate(open(path), 1):
    s = line.rstrip("\n")
    if not s.strip() or s.lstrip().startswith("#"):
        continue
    if s.startswith("[") and s.endswith("]"):
        cur = {"name": s[1:-1], "line": n}
        blocks.append(cur)
        continue
    key, sep, value = s.partition(" = ")
    if cur is None or not sep or key not in ("file", "from", "to", "labels", "why"):
        sys.exit(f"{path}:{n}: expected '[name]' or 'key = value' (file, from, to, labels, why)")
    cur[key] = value
for b in blocks:
    missing = {"file", "from", "to", "labels", "why"} - b.keys()
    if missing:
        sys.exit(f"{path}:{b['line']}: [{b['name']}] lacks {', '.join(sorted(missing))}")
unknown = wanted - {b["name"] for b in blocks}
if unknown:
    sys.exit(f"{path}: no mutation named {', '.join(sorted(unknown))}")
for b in blocks:
    if not wanted or b["name"] in wanted:
        print(f"{b['name']}\t{b['file']}\t{b['labels']}\t{b['why']}")
EOF
}

# applies mutation NAME to its file; exit 3 when `from` does not occur exactly once
apply() {
  python3 - "$list" "$1" "$root" <<'EOF'
import sys
path, name, root = sys.argv[1:]
cur, blocks = None, {}
for line in open(path):
    s = line.rstrip("\n")
    if s.startswith("[") and s.endswith("]"):
        cur = blocks.setdefault(s[1:-1], {})
    elif cur is not None and " = " in s and not s.lstrip().startswith("#"):
        k, _, v = s.partition(" = ")
        cur[k] = v
b = blocks[name]
src = f"{root}/{b['file']}"
text = open(src).read()
old, new = (b[k].replace("\\n", "\n") for k in ("from", "to"))
if text.count(old) != 1:
    print(f"'{b['from']}' occurs {text.count(old)} times in {b['file']}", file=sys.stderr)
    sys.exit(3)
open(src, "w").write(text.replace(old, new))
EOF
}

targets_of() {
  local labels=$1 t=()
  [[ "$labels" == *core* ]] && t+=(core_tests)
  [[ "$labels" == *sim* ]] && t+=(sim_tests)
  [[ "$labels" == *outcome* ]] && t+=(outcome_tests)
  echo "${t[@]}"
}

mapfile -t rows < <(parse "$@")
logs=$build/mutate
mkdir -p "$logs"
start=$(date +%s)
results=()
all_targets=()
bad=0
for row in "${rows[@]}"; do
  IFS=$'\t' read -r name file labels why <<<"$row"
  read -r -a targets <<<"$(targets_of "$labels")"
  all_targets+=("${targets[@]}")
  log=$logs/$name.log
  t0=$(date +%s)
  cp "$root/$file" "$saved"
  echo "$file" >"$state"
  if ! apply "$name" 2>"$log"; then
    result="STALE (the text is not in $file once: update scripts/mutations.txt)"
    bad=1
  elif ! cmake --build "$build" -j "$jobs" --target "${targets[@]}" >>"$log" 2>&1; then
    result="NOBUILD (the mutant does not compile: fix the list)"
    bad=1
  elif ctest --test-dir "$build" -j "$jobs" -L "^(${labels})\$" -E OutcomeScale \
    --stop-on-failure --timeout 900 >>"$log" 2>&1; then
    result="SURVIVED"
    bad=1
  else
    result="killed by $(grep -m1 -E 'Test +#[0-9]+: .*\*\*\*' "$log" |
      sed -E 's/.*Test +#[0-9]+: //; s/(  #|<| \.\.).*//' || true)"
  fi
  restore
  line=$(printf '%-32s %-10s %4ds  %s' "$name" "$labels" "$(($(date +%s) - t0))" "$result")
  echo "$line"
  results+=("$line")
done

# leave binaries built from the real sources behind
mapfile -t uniq_targets < <(printf '%s\n' "${all_targets[@]}" | sort -u)
if ((${#uniq_targets[@]})); then
  cmake --build "$build" -j "$jobs" --target "${uniq_targets[@]}" >"$logs/rebuild.log" 2>&1
fi
echo "== mutate.sh: ${#results[@]} mutations in $(($(date +%s) - start)) s (logs: $logs)"
printf '%s\n' "${results[@]}"
exit "$bad"
