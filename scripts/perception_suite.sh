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
echo "| scenario | method | valid % | y RMS [cm] | θ̃ RMS [deg] | c RMS [1/m] | past end [m] | median / p95 time [ms] |"
echo "|---|---|---|---|---|---|---|---|"
for dir in "$work"/suite/*/; do
  name=$(basename "$dir")
  "$bin" scan2edge "$dir" --out "$work/out/$name/out.csv" --method all 2>&1 | sed 's/.*\] //' |
    awk -v name="$name" '
      /per-scan time/ { m=$1; sub(":", "", m); t[m]=sprintf("%.1f / %.1f", $(NF-7), $(NF-4)) }
      /scored/ { m=$1; sub(":", "", m);
                 printf "| %s | %s | %s | %s | %s | %s | %s | %s |\n", (m=="edgetrack" ? name : ""), m, $5, $9, $16, $20,
                        (NF >= 23 ? $23 : "—"), t[m] }'
done
