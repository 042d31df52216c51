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
  # scan2edge's summary: a header, then one row per method (edgetrack
  # first); columns are read by their header names.
  # As written (θ̃ to 3 decimals: rounding it again would round twice).
  # Empty fields (no scored or no valid scan) print as "—", never as 0.
  awk -F, -v name="$name" '
    function f(v) { return v == "" ? "—" : v }
    NR == 1 {
      for (i = 1; i <= NF; i++) c[$i] = i
      split("method valid_pct y_rms_cm theta_rms_deg c_rms_per_m past_end_m past_end_at_data_end time_median_ms time_p95_ms", need, " ")
      for (j in need) if (!(need[j] in c)) { print "summary without column " need[j] ": " FILENAME > "/dev/stderr"; exit 1 }
      next
    }
    {
      past = $c["past_end_m"] == "" ? "—" : ($c["past_end_at_data_end"] == 1 ? ">" : "") $c["past_end_m"]
      printf "| %s | %s | %s | %s | %s | %s | %s | %.1f / %.1f |\n", (NR == 2 ? name : ""), $c["method"],
             f($c["valid_pct"]), f($c["y_rms_cm"]), f($c["theta_rms_deg"]), f($c["c_rms_per_m"]), past,
             $c["time_median_ms"], $c["time_p95_ms"]
    }' "$work/out/$name/out_summary.csv"
done
