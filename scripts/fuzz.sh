#!/usr/bin/env bash
# Runs the libFuzzer targets of fuzz/ (docs/hardening.md), built by
# scripts/test_sanitize.sh into build-asan/bin/fuzz_<target>.
#   ./scripts/fuzz.sh [--time SECONDS] [--jobs N] [TARGET...]
# Each target runs SECONDS (default 5: the CI run) starting from its kept
# corpus fuzz/corpus/<target>/ (read only); inputs it finds interesting go to
# build-asan/fuzz-corpus/<target>/ (kept between runs), a crashing input to
# build-asan/fuzz-artifacts/. A crash fails the script: minimise it with
# `build-asan/bin/fuzz_<target> -minimize_crash=1 FILE`, fix the bug, and keep
# the input in fuzz/corpus/<target>/ so that the replay test covers it.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=5
jobs=1
targets=()
while [ $# -gt 0 ]; do
  case "$1" in
    --time) seconds="$2"; shift 2 ;;
    --jobs) jobs="$2"; shift 2 ;;
    -h|--help) sed -n '2,11p' "$0"; exit 0 ;;
    *) targets+=("$1"); shift ;;
  esac
done
explicit=1
if [ ${#targets[@]} -eq 0 ]; then
  explicit=0  # every corpus folder whose target is built (json_scan needs import/)
  for d in fuzz/corpus/*/; do targets+=("$(basename "$d")"); done
fi
# shellcheck source=scripts/sanitizer_env.sh
source ./scripts/sanitizer_env.sh
mkdir -p build-asan/fuzz-artifacts
for t in "${targets[@]}"; do
  exe="build-asan/bin/fuzz_$t"
  if [ ! -x "$exe" ]; then
    if [ "$explicit" -eq 0 ] && [ -x build-asan/bin/fuzz_pcd ]; then
      echo "fuzz: $t skipped (fuzz_$t is not part of this build)"
      continue
    fi
    echo "fuzz: $exe missing (build it with ./scripts/test_sanitize.sh)" >&2
    exit 2
  fi
  work="build-asan/fuzz-corpus/$t"
  mkdir -p "$work"
  echo "fuzz: $t for ${seconds}s ($jobs job(s))"
  extra=()
  if [ "$jobs" -gt 1 ]; then extra=(-jobs="$jobs" -workers="$jobs"); fi
  if ! "$exe" -max_total_time="$seconds" -timeout=20 -rss_limit_mb=2048 -print_final_stats=1 \
      -artifact_prefix="build-asan/fuzz-artifacts/$t-" "${extra[@]}" \
      "$work" "fuzz/corpus/$t" > "build-asan/fuzz-$t.log" 2>&1; then
    tail -n 60 "build-asan/fuzz-$t.log" >&2
    echo "fuzz: $t FAILED (log build-asan/fuzz-$t.log, input in build-asan/fuzz-artifacts/)" >&2
    exit 1
  fi
  grep -E '^stat::(number_of_executed_units|new_units_added|peak_rss_mb)' "build-asan/fuzz-$t.log" \
    | tr '\n' ' ' || true
  echo
done
