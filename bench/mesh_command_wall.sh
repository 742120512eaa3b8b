#!/usr/bin/env bash
# Wall time of `itmnav mesh` as a user times it (from before the process starts to after it
# exits, by bash's $EPOCHREALTIME)
# against the pipeline total its report gives, per scan: medians of --runs runs (default 11).
#   bench/mesh_command_wall.sh ITMNAV SCAN... [--runs N]
# Issue 15's goal: wall within 1.5x of the pipeline total on the Ouster frames.
set -euo pipefail
itmnav=$1; shift
runs=11; scans=()
while (($#)); do
  if [[ $1 == --runs ]]; then runs=$2; shift 2; else scans+=("$1"); shift; fi
done
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
for scan in "${scans[@]}"; do
  "$itmnav" mesh "$scan" --out "$work/itm.ply" --report "$work/warm.json" >/dev/null  # page cache warm
  : > "$work/walls"
  for ((i = 0; i < runs; i++)); do
    start=$EPOCHREALTIME  # bash's own clock (microseconds): no process of its own in the timing
    "$itmnav" mesh "$scan" --out "$work/itm.ply" --report "$work/r$i.json" >/dev/null
    end=$EPOCHREALTIME
    echo "$start $end" >> "$work/walls"
  done
  /usr/bin/python3 - "$scan" "$work" "$runs" <<'PY'
import json, statistics, sys
scan, work, runs = sys.argv[1], sys.argv[2], int(sys.argv[3])
walls = [(float(l.split()[1]) - float(l.split()[0])) * 1e3 for l in open(f"{work}/walls")]
reports = [json.load(open(f"{work}/r{i}.json"))["timings_ms"] for i in range(runs)]
total = [r["total"] for r in reports]
ratio = [w / t for w, t in zip(walls, total)]
med = statistics.median
print(f"{scan}: {runs} runs, threads: TBB default ({__import__('os').cpu_count()} cores)")
print(f"  wall {med(walls):.1f} ms (min {min(walls):.1f}, max {max(walls):.1f}); pipeline total {med(total):.1f} ms; "
      f"read {med(r['read_scan'] for r in reports):.1f}, write {med(r['write_meshes'] for r in reports):.1f}, "
      f"command {med(r['command'] for r in reports):.1f} ms")
print(f"  wall / pipeline total: median {med(ratio):.2f} (min {min(ratio):.2f}, max {max(ratio):.2f}); goal <= 1.5")
PY
done
