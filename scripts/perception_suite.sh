#!/usr/bin/env bash
# Regenerates the README's perception table: writes the benchmark suite,
# runs scan2edge --method all on every scenario and prints a Markdown table.
# Usage: scripts/perception_suite.sh [WORK_DIR]   (default: /tmp/edgetrack-suite)
set -euo pipefail
cd "$(dirname "$0")/.."
work=${1:-/tmp/edgetrack-suite}
bin=./build/bin/edgetrack
[ -x "$bin" ] || { echo "build first: ./scripts/build.sh" >&2; exit 1; }
[ -d "$work/suite" ] || "$bin" generate --suite --out "$work/suite" >/dev/null
mkdir -p "$work/out"
echo "| scenario | method | valid % | y RMS [cm] | θ̃ RMS [deg] | c RMS [1/m] | past end [m] | median / p95 time [ms] |"
echo "|---|---|---|---|---|---|---|---|"
for dir in "$work"/suite/*/; do
  name=$(basename "$dir")
  rm -f "$work/out/$name/out_summary.csv"
  "$bin" scan2edge "$dir" --out "$work/out/$name/out.csv" --method all >"$work/out/$name.log" 2>&1 ||
    { echo "scan2edge failed on $name: $work/out/$name.log" >&2; exit 1; }
  # scan2edge's summary: one row per method (edgetrack first).
  # As written (θ̃ to 3 decimals: rounding it again would round twice).
  # Empty fields (no scored or no valid scan) print as "—", never as 0.
  tail -n +2 "$work/out/$name/out_summary.csv" | awk -F, -v name="$name" '
    function f(v) { return v == "" ? "—" : v }
    {
      past = $10 == "" ? "—" : ($11 == 1 ? ">" : "") $10
      printf "| %s | %s | %s | %s | %s | %s | %s | %.1f / %.1f |\n", (NR == 1 ? name : ""), $1, f($5), f($6),
             f($8), f($9), past, $12, $13
    }'
done
