#!/usr/bin/python3
"""Seed corpora for the fuzzers: real captures from ../shared/data (cut to 16 KB at a line end),
the project's own outputs (a world's GeoTIFF, an ITM, scans in every format written by the
CLI) and the hostile suite's generated files.

Usage: make_corpus.py OUT_DIR --itmnav BIN [--data DIR]
"""
import argparse
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "hostile"))
import hostile_files as hf  # noqa: E402

MAX_SEED_BYTES = 16384
HARNESSES = ("ply", "scan_csv", "scan_binary", "scan_ply", "dem_esri", "dem_geotiff", "config")


def cut(data, limit=MAX_SEED_BYTES):
    if len(data) <= limit:
        return data
    end = data.rfind(b"\n", 0, limit)
    return data[: end + 1 if end > 0 else limit]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("out")
    ap.add_argument("--itmnav", required=True, type=os.path.abspath)
    ap.add_argument("--data", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "shared", "data"))
    args = ap.parse_args()
    dirs = {h: os.path.join(args.out, h) for h in HARNESSES}
    for d in dirs.values():
        os.makedirs(d, exist_ok=True)

    def seed(harness, name, data, strip=b""):
        if isinstance(data, str):
            data = data.encode()
        if strip and data.startswith(strip):
            data = data[len(strip):]  # the harness puts the format's magic back
        with open(os.path.join(dirs[harness], name), "wb") as f:
            f.write(cut(data))

    real = 0
    if os.path.isdir(args.data):
        for d, _, files in os.walk(args.data):
            for name in files:
                path = os.path.join(d, name)
                with open(path, "rb") as f:
                    data = f.read(1 << 20)
                kind = {".csv": "scan_csv", ".asc": "dem_esri", ".tif": "dem_geotiff", ".ply": "ply"}.get(os.path.splitext(name)[1])
                if kind:
                    seed(kind, "real_" + name, data)
                    real += 1
    else:
        print(f"make_corpus: {args.data} absent: no real captures in the corpus")
    with tempfile.TemporaryDirectory() as tmp:
        def run(*a):
            subprocess.run([args.itmnav] + list(a), check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, cwd=tmp)

        run("terrain", "--preset", "met", "--seed", "1", "--out", "W")
        with open(os.path.join(tmp, "W", "global_dem.tif"), "rb") as f:
            seed("dem_geotiff", "world_global_dem.tif", f.read())
        for ext in ("csv", "pscan", "ply"):
            run("scan", "--world", "W", "--at", "10,15", "--out", "s." + ext)
        with open(os.path.join(tmp, "s.csv"), "rb") as f:
            seed("scan_csv", "itmnav.csv", f.read())
        with open(os.path.join(tmp, "s.pscan"), "rb") as f:
            seed("scan_binary", "itmnav.pscan", f.read(), strip=b"ITMSCAN1")
        with open(os.path.join(tmp, "s.ply"), "rb") as f:
            seed("scan_ply", "itmnav_scan.ply", f.read(), strip=b"ply\n")
    v, faces = hf.square_grid(4)
    seed("ply", "grid_ascii.ply", hf.mesh_ply_ascii(v, faces))
    seed("ply", "grid_binary.ply", hf.mesh_ply_binary(v, faces))
    seed("scan_csv", "small.csv", hf.small_csv_scan(4, 5))
    seed("scan_csv", "ouster_layout.csv", "# rows=2 cols=2\nrow,col,azimuth_deg,elevation_deg,range_m,reflectivity\n0,0,0,-5,3,1\n0,1,1,-5,3,1\n1,0,0,-6,3,1\n1,1,1,-6,3,1\n")
    seed("scan_csv", "velodyne_layout.csv", "packet,block,firing_seq,laser_id,elevation_deg,azimuth_deg,range_m,intensity\n0,0,0,0,-15,0,3,1\n0,0,0,1,-13,0,3,1\n0,0,1,0,-15,0.2,3,1\n")
    seed("scan_binary", "grid.pscan", hf.binary_scan(hf.grid_samples(3, 3), 3, 3), strip=b"ITMSCAN1")
    seed("scan_ply", "grid_scan.ply", hf.scan_ply(hf.grid_samples(3, 3), ("itmnav-scan 1", "grid 3 3", "sensor_pose 0 0 1 1 0 0 0")), strip=b"ply\n")
    seed("dem_esri", "flat.asc", hf.flat_esri(5, 4))
    seed("dem_esri", "nodata.asc", hf.esri_grid(3, 2, [[1, -9999, 3], [4, 5, 6]]))
    seed("config", "sections.yaml", "terrain:\n  cell_m: 0.1\nlidar:\n  mast_height_m: 1.0\ndecimation:\n  max_error_m: 0.02\n"
                                    "rover:\n  footprint_radius_m: 0.4\nplanner:\n  smoothing: greedy\nmission:\n  max_drive_m: 4\n")
    seed("config", "rover.yaml", "footprint_radius_m: 0.4\nwidth_m: 0.6\ntheta_max_deg: 20\nka: 1\n")
    for h, d in dirs.items():
        print(f"corpus {h}: {len(os.listdir(d))} seeds")
    print(f"make_corpus: {real} real captures from {args.data}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
