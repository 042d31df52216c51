#!/usr/bin/env bash
# Held-out accuracy: scan2edge on freshly generated tree-row datasets (seeds
# no default was tuned on), one line per dataset and the means, so a change
# can be judged beyond the benchmark suite (docs/perception.md).
#
# Usage: scripts/heldout.sh [options] WORK_DIR
#   --seeds "41 42 43"   seeds to generate (default: 41 42 43 44 45)
#   --worlds "W ..."     worlds (default: the six 2D row worlds)
#   --length M           metres per dataset (default: 40)
#   --config FILE        perception YAML passed to scan2edge
#   --method M           edgetrack | poly2 | line (default: edgetrack)
#   --jobs N             datasets in parallel (default: nproc)
#   --bin PATH           the edgetrack binary (default: build/bin/edgetrack)
# Datasets go to WORK_DIR/data/WORLD-SEED (kept: delete them after a
# generator change), results to WORK_DIR/out/TAG, where TAG is the config's
# file name (or "default") and the method.
set -euo pipefail
cd "$(dirname "$0")/.."
seeds="41 42 43 44 45"
worlds="rows-straight rows-arc rows-scurve rows-noisy rows-gaps rows-end"
length=40
config=""
method=edgetrack
jobs=$(nproc)
bin=./build/bin/edgetrack
usage() { sed -n '2,17p' "$0" | sed 's/^# \{0,1\}//'; }
while [ $# -gt 0 ]; do
  case "$1" in
    --seeds) seeds=$2; shift 2 ;;
    --worlds) worlds=$2; shift 2 ;;
    --length) length=$2; shift 2 ;;
    --config) config=$2; shift 2 ;;
    --method) method=$2; shift 2 ;;
    --jobs) jobs=$2; shift 2 ;;
    --bin) bin=$2; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    -*) echo "unknown option $1" >&2; usage >&2; exit 2 ;;
    *) break ;;
  esac
done
[ $# -eq 1 ] || { usage >&2; exit 2; }
work=$1
[ -x "$bin" ] || { echo "no binary at $bin: build first (./scripts/build.sh)" >&2; exit 1; }
[ -z "$config" ] || [ -f "$config" ] || { echo "no config file $config" >&2; exit 1; }
tag="$( [ -n "$config" ] && basename "$config" .yaml || echo default)-$method"
out="$work/out/$tag"
mkdir -p "$work/data" "$out"

wait_for_slot() { while [ "$(jobs -rp | wc -l)" -ge "$jobs" ]; do sleep 0.2; done; }
names=()
for w in $worlds; do
  for s in $seeds; do
    names+=("$w-$s")
    d="$work/data/$w-$s"
    [ -f "$d/meta.yaml" ] && continue
    wait_for_slot
    "$bin" generate --world "$w" --seed "$s" --length "$length" --out "$d" >/dev/null 2>"$d.log" &
  done
done
wait
for n in "${names[@]}"; do
  [ -f "$work/data/$n/meta.yaml" ] || { echo "generate failed for $n: $work/data/$n.log" >&2; exit 1; }
done
echo "scan2edge --method $method${config:+ --config $config} on ${#names[@]} datasets ($jobs at a time) ..." >&2
for n in "${names[@]}"; do
  wait_for_slot
  rm -f "$out/${n}_summary.csv"  # a stale one would pass for this run's
  "$bin" scan2edge "$work/data/$n" --out "$out/$n.csv" --method "$method" ${config:+--config "$config"} \
    >"$out/$n.log" 2>&1 &
done
wait
# Every run must have left its summary before any table is printed: a
# partial table would read as a result.
for n in "${names[@]}"; do
  [ -f "$out/${n}_summary.csv" ] || { echo "scan2edge failed for $n: $out/$n.log" >&2; exit 1; }
done
echo "| dataset | valid % | y RMS [cm] | y max [cm] | θ̃ RMS [deg] |"
echo "|---|---|---|---|---|"
# scan2edge's summary: one header and one row per method (here one),
# columns read by their header names. A dataset without a scored or a valid
# scan is listed, not averaged.
for n in "${names[@]}"; do
  awk -v n="$n" 'NR == 1 { print "dataset," $0; next } { print n "," $0 }' "$out/${n}_summary.csv"
done | awk -F, '
  $1 == "dataset" {
    if (!h) { for (i = 1; i <= NF; i++) c[$i] = i; h = 1 }
    split("valid_pct y_rms_cm y_max_cm theta_rms_deg", need, " ")
    for (j in need) if (!(need[j] in c)) { print "summary without column " need[j] > "/dev/stderr"; exit 1 }
    next
  }
  $c["valid_pct"] == "" { printf "| %s | (no score) | | | |\n", $1; next }
  $c["y_rms_cm"] == "" { printf "| %s | %s | (no valid scan) | | |\n", $1, $c["valid_pct"]; next }
  {
    v1 = $c["valid_pct"]; y1 = $c["y_rms_cm"]; m1 = $c["y_max_cm"]; t1 = $c["theta_rms_deg"]
    printf "| %s | %s | %s | %s | %s |\n", $1, v1, y1, m1, t1; v += v1; y += y1; m += m1; t += t1; k++
  }
  END { if (k) printf "| **mean of %d** | %.2f | %.3f | %.2f | %.3f |\n", k, v / k, y / k, m / k, t / k }'
echo "per-scan CSVs and reports: $out" >&2
