#!/usr/bin/env bash
# Makes the million-point unorganized scans issue 19 measures on (no downloads): a sick360 scan
# of the MET preset (seed 1) at (30, 15) on three times finer steps (0.1667 x 0.11 deg: about
# 1.0 M returns), exported as terrestrial scanners export, a shuffled list of x, y, z (binary
# PLY, nothing else):
#   OUT/fixed_steps.ply  the directions on the scanner's fixed steps (its grid can be recovered)
#   OUT/jittered.ply     each direction jittered by up to +-0.03 deg (no grid: the general Delaunay)
# Usage: bench/million_point_scan.sh ITMNAV OUT [--seed S]
set -euo pipefail
itmnav=$1 out=$2; shift 2
seed=1
if (($#)) && [[ $1 == --seed ]]; then seed=$2; fi
mkdir -p "$out"
printf 'lidar:\n  azimuth_step_deg: 0.1667\n  elevation_step_deg: 0.11\n' > "$out/fine_steps.yaml"
[[ -d $out/world ]] || "$itmnav" -q terrain --out "$out/world" --seed "$seed" > /dev/null
"$itmnav" -q --config "$out/fine_steps.yaml" scan --world "$out/world" --at 30,15 --out "$out/organized.ply" > /dev/null
/usr/bin/python3 - "$out" <<'PY'
import sys
import numpy as np
out = sys.argv[1]
data = open(f"{out}/organized.ply", "rb").read()
end = data.index(b"end_header\n") + len(b"end_header\n")
header = data[:end].decode()
names, types = [], {"float": "<f4", "int": "<i4", "double": "<f8", "uchar": "u1"}
for line in header.splitlines():
    if line.startswith("element vertex"):
        n = int(line.split()[2])
    elif line.startswith("property") and "list" not in line and len(names) < 64:
        _, t, name = line.split()
        names.append((name, types[t]))
    elif line.startswith("element face"):
        break
v = np.frombuffer(data, dtype=np.dtype(names), count=n, offset=end)
rng = np.random.default_rng(7)
order = rng.permutation(n)
for label, jitter in (("fixed_steps", 0.0), ("jittered", 0.03)):
    az = v["azimuth"].astype(np.float64) + np.radians(rng.uniform(-jitter, jitter, n))
    el = v["elevation"].astype(np.float64) + np.radians(rng.uniform(-jitter, jitter, n))
    r = v["range"].astype(np.float64)
    xyz = np.stack([r * np.cos(el) * np.cos(az), r * np.cos(el) * np.sin(az), r * np.sin(el)], 1)[order].astype("<f4")
    with open(f"{out}/{label}.ply", "wb") as f:
        f.write(f"ply\nformat binary_little_endian 1.0\nelement vertex {n}\nproperty float x\nproperty float y\nproperty float z\nend_header\n".encode())
        f.write(xyz.tobytes())
    print(f"{out}/{label}.ply: {n} points (x, y, z, shuffled{', jittered by up to 0.03 deg' if jitter else ''})")
PY
