"""The hostile-input cases: each a command line, the files it is fed, its exit code and message words.

Exit codes (README): 0 success, 1 bad input, 2 bad command line, 4 planning/mission outcome not
success, 130 interrupted.
"""
import base64
import math
import os
import sqlite3
import subprocess
from dataclasses import dataclass, field
from typing import Callable, List, Optional

import hostile_files as hf

NAN = float("nan")
INF = float("inf")


@dataclass
class Case:
    name: str
    args: List[str]
    rc: int
    words: List[str] = field(default_factory=list)
    files: dict = field(default_factory=dict)  # path -> content, written before the run
    may_change: set = field(default_factory=set)  # files the run may create or replace
    check: Optional[Callable] = None

    def prepare(self):
        for path, content in self.files.items():
            hf.write(path, content)


def build_cases(root, itmnav):
    def p(name):
        return os.path.join(root, name)

    def fixture(*args):
        subprocess.run([itmnav] + list(args), cwd=root, check=True, stdout=subprocess.DEVNULL)

    fixture("terrain", "--preset", "met", "--seed", "1", "--out", p("W"))
    fixture("scan", "--world", p("W"), "--at", "10,15", "--out", p("good.pscan"))
    hf.write(p("good.csv"), hf.small_csv_scan())
    fixture("mesh", p("good.pscan"), "--out", p("good.ply"))
    hf.write(p("old_output.ply"), "an output a user had before\n")
    grid_v, grid_f = hf.square_grid()
    cases = []

    def case(name, args, rc, words=(), files=None, may_change=(), check=None):
        cases.append(Case(name, [a if not a.startswith("@") else p(a[1:]) for a in args], rc, list(words),
                          {p(k): v for k, v in (files or {}).items()}, {p(m) for m in may_change}, check))

    mesh_out = ["--out", "@out.ply"]
    # ---- crashes once
    case("plan: binary PLY with a NaN vertex", ["plan", "@nan.ply", "--from", "1,1", "--to", "4,4", "--out", "@p.json"], 1,
         ["nan.ply", "a finite number", "byte"], {"nan.ply": hf.mesh_ply_binary([(0, 0, 0), (1, 0, 0), (0, 1, NAN)], [(0, 1, 2)])})
    for flag in ("inf", "nan", "-1", "0", "1e400"):
        case(f"mesh: --max-error {flag}", ["mesh", "@good.csv", "--max-error", flag] + mesh_out, 2, ["--max-error"])
    case("mesh: --target-ratio 1", ["mesh", "@good.csv", "--target-ratio", "1"] + mesh_out, 2, ["--target-ratio"])
    case("terrain: DEM cell of 1e30", ["terrain", "--dem", "@huge.asc", "--out", "@w_huge"], 1, ["huge.asc", "row 1, column 1"],
         {"huge.asc": hf.esri_grid(3, 3, [[1, 2, 3], [4, 1e30, 6], [7, 8, 9]])})
    for value in ("nan", "inf", "-1", "1e9"):
        case(f"scan: --mast-height {value}", ["scan", "--world", "@W", "--at", "10,10", "--mast-height", value, "--out", "@s.pscan"], 2,
             ["--mast-height"])
    for value in ("nan,1", "1,inf", "1e308,5", "1,2,nan"):
        case(f"scan: --at {value}", ["scan", "--world", "@W", "--at", value, "--out", "@s.pscan"], 2, ["--at"])
    # ---- tiny files, huge work
    case("mesh: binary scan declaring a 30000x30000 grid for 9 returns",
         ["mesh", "@grid.pscan"] + mesh_out, 0, [],
         {"grid.pscan": hf.binary_scan(hf.grid_samples(3, 3), rows=30000, cols=30000)}, may_change=["out.ply"])
    case("mesh: CSV with a row index of 2e9", ["mesh", "@bigrow.csv"] + mesh_out, 1, ["bigrow.csv", "row"],
         {"bigrow.csv": hf.csv_scan("0,-0.3,2,0,0,0\n0.1,-0.3,2,0,0,1\n0,-0.4,2,0,2000000000,0\n")})
    case("mesh: binary scan with a negative grid", ["mesh", "@neg.pscan"] + mesh_out, 1, ["neg.pscan", "rows"],
         {"neg.pscan": hf.binary_scan(hf.grid_samples(3, 3), rows=-3, cols=3)})
    case("info: PLY header with 10^12 vertices", ["info", "@big.ply"], 1, ["big.ply", "at most"],
         {"big.ply": "ply\nformat ascii 1.0\nelement vertex 1000000000000\nproperty float x\nproperty float y\nproperty float z\nend_header\n0 0 0\n"})
    case("info: PLY element with no properties, count 10^15", ["info", "@spin.ply"], 1, ["spin.ply", "element junk"],
         {"spin.ply": "ply\nformat binary_little_endian 1.0\nelement junk 1000000000000000\nelement vertex 0\nproperty float x\n"
                      "property float y\nproperty float z\nend_header\n"})
    case("info: PLY count beyond 64 bits", ["info", "@c.ply"], 1, ["c.ply:3", "element count"],
         {"c.ply": "ply\nformat ascii 1.0\nelement vertex 99999999999999999999999\nproperty float x\nend_header\n"})
    case("info: binary scan with 2^64-1 samples", ["info", "@count.pscan"], 1, ["count.pscan", "samples"],
         {"count.pscan": hf.binary_scan(hf.grid_samples(2, 2), count=2**64 - 1)})
    case("terrain: 15 KB DEM with 30 m cells", ["terrain", "--dem", "@wide.asc", "--out", "@w_wide"], 1,
         ["wide.asc", "max_area_m2"], {"wide.asc": hf.flat_esri(50, 37, cellsize=30)})
    case("mesh: degrees in the radians columns", ["mesh", "@deg.csv"] + mesh_out, 1, ["deg.csv:2", "elevation_rad"],
         {"deg.csv": hf.csv_scan("".join(f"{a},{e},5,0,-1,-1\n" for a in (0, 10, 20) for e in (-10, -20)))})
    case("mesh: degrees in a binary scan's azimuth", ["mesh", "@deg.pscan"] + mesh_out, 1, ["deg.pscan", "azimuth"],
         {"deg.pscan": hf.binary_scan([(a * 10.0, -0.3 - 0.05 * e, 3, 0, -1, -1) for a in range(3) for e in range(3)])})
    case("mesh: /dev/zero", ["mesh", "/dev/zero"] + mesh_out, 1, ["/dev/zero", "not a regular file"])
    case("info: /dev/zero", ["info", "/dev/zero"], 1, ["/dev/zero", "not a regular file"])
    case("terrain: --dem /dev/zero", ["terrain", "--dem", "/dev/zero", "--out", "@w_zero"], 1, ["/dev/zero"])
    case("mesh: a directory as the scan", ["mesh", "@W"] + mesh_out, 1, ["W", "directory"])
    # ---- lost or mixed data
    case("mesh: --out equal to the input", ["mesh", "@good.csv", "--out", "@good.csv"], 2, ["refusing to overwrite"])
    case("mesh: --out a hard link to the input", ["mesh", "@good.csv", "--out", "@link.csv"], 2, ["refusing to overwrite"],
         check=None)
    case("plan: --out equal to the ITM", ["plan", "@good.ply", "--from", "10,15", "--to", "12,15", "--out", "@good.ply"], 2,
         ["refusing to overwrite"])
    case("scan: --out inside the world", ["scan", "--world", "@W", "--at", "10,10", "--out", "@W/world.ply"], 2,
         ["refusing to overwrite"])
    case("mesh: bad input keeps the old output", ["mesh", "@deg.csv", "--out", "@old_output.ply"], 1, ["deg.csv"])
    case("mesh: output in a missing folder", ["mesh", "@good.csv", "--out", "@no/such/dir/m.ply"], 1,
         ["no/such/dir", "folder"])
    case("mesh: an empty output path", ["mesh", "@good.csv", "--out", ""], 1, ["--out", "empty path"])
    case("terrain: an empty output path", ["terrain", "--preset", "met", "--out", ""], 1, ["--out", "empty path"])
    case("mesh: a CSV scan with a UTF-8 byte-order mark reads", ["mesh", "@bom.csv", "--out", "@bom.ply"], 0, [],
         {"bom.csv": "\ufeff" + hf.small_csv_scan()}, may_change=["bom.ply"])
    case("mesh: output is a directory", ["mesh", "@good.csv", "--out", "@W"], 1, ["W", "directory"])
    case("mesh: report in a read-only place", ["mesh", "@good.csv", "--out", "@out2.ply", "--report", "/proc/version"], 1,
         ["/proc/version"])
    case("terrain: --out is a file", ["terrain", "--preset", "met", "--seed", "2", "--out", "@good.csv"], 1,
         ["good.csv", "not a folder"])
    case("mission: --out is a file", ["mission", "--world", "@W", "--from", "5,5", "--to", "8,5", "--out", "@good.csv"], 1,
         ["good.csv", "not a folder"])
    # ---- silent acceptance
    case("mesh: binary scan with elevation past 90 degrees", ["mesh", "@el.pscan"] + mesh_out, 1, ["el.pscan", "elevation"],
         {"el.pscan": hf.binary_scan([(0.1 * i, 1.7, 3, 0, -1, -1) for i in range(5)])})
    case("mesh: PLY scan with elevation past 90 degrees", ["mesh", "@el.ply"] + mesh_out, 1, ["el.ply", "elevation"],
         {"el.ply": hf.scan_ply([(0.1 * i, -1.9, 3, 0, -1, -1) for i in range(5)])})
    case("mesh: binary scan with a row outside its grid", ["mesh", "@row.pscan"] + mesh_out, 1, ["row.pscan", "row/col"],
         {"row.pscan": hf.binary_scan(hf.grid_samples(3, 3)[:-1] + [(0.1, -0.4, 2, 0, 7, 0)], rows=3, cols=3)})
    case("mesh: PLY scan with a column outside its grid", ["mesh", "@col.ply"] + mesh_out, 1, ["col.ply", "row/col"],
         {"col.ply": hf.scan_ply(hf.grid_samples(3, 3)[:-1] + [(0.1, -0.4, 2, 0, 1, 9)], comments=("itmnav-scan 1", "grid 3 3"))})
    case("mesh: binary scan with a NaN sensor pose", ["mesh", "@pose.pscan"] + mesh_out, 1, ["pose.pscan", "sensor_pose"],
         {"pose.pscan": hf.binary_scan(hf.grid_samples(3, 3), 3, 3, pose=(NAN, 0, 0, 1, 0, 0, 0))})
    case("mesh: binary scan with a zero quaternion", ["mesh", "@q.pscan"] + mesh_out, 1, ["q.pscan", "sensor_pose"],
         {"q.pscan": hf.binary_scan(hf.grid_samples(3, 3), 3, 3, pose=(0, 0, 0, 0, 0, 0, 0))})
    case("mesh: PLY scan with a NaN sensor pose", ["mesh", "@pose.ply"] + mesh_out, 1, ["pose.ply", "sensor_pose"],
         {"pose.ply": hf.scan_ply(hf.grid_samples(3, 3), comments=("itmnav-scan 1", "sensor_pose nan 0 0 1 0 0 0"))})
    case("mesh: CSV scan with a NaN sensor pose", ["mesh", "@pose.csv"] + mesh_out, 1, ["pose.csv:1", "sensor_pose"],
         {"pose.csv": hf.csv_scan("0,-0.3,2,0,-1,-1\n0.1,-0.3,2,0,-1,-1\n0,-0.4,2,0,-1,-1\n", "# sensor_pose 0 0 nan 1 0 0 0\n")})
    case("mesh: CSV scan with a NaN intensity", ["mesh", "@int.csv"] + mesh_out, 1, ["int.csv:3", "intensity"],
         {"int.csv": hf.csv_scan("0,-0.3,2,0,-1,-1\n0.1,-0.3,2,nan,-1,-1\n0,-0.4,2,0,-1,-1\n")})
    case("mesh: binary scan with an infinite range", ["mesh", "@inf.pscan"] + mesh_out, 1, ["inf.pscan", "range"],
         {"inf.pscan": hf.binary_scan([(0.1 * i, -0.3, INF if i == 2 else 3, 0, -1, -1) for i in range(5)])})
    case("mesh: a range of 10^7 m", ["mesh", "@far.csv"] + mesh_out, 1, ["far.csv:4", "range_m"],
         {"far.csv": hf.csv_scan("0,-0.3,2,0,-1,-1\n0.1,-0.3,2,0,-1,-1\n0,-0.4,1e7,0,-1,-1\n")})
    case("mesh: every triangle filtered out (empty ITM)", ["mesh", "@shadow.csv"] + mesh_out, 1, ["shadow.csv", "no triangle"],
         {"shadow.csv": hf.csv_scan("0,-0.3,2,0,-1,-1\n0.1,-0.3,2,0,-1,-1\n0,-0.4,40,0,-1,-1\n")})
    case("mesh: three collinear returns", ["mesh", "@line.csv"] + mesh_out, 1, ["line.csv"],
         {"line.csv": hf.csv_scan("0,-0.3,2,0,-1,-1\n0.1,-0.3,2,0,-1,-1\n0.2,-0.3,2,0,-1,-1\n")})
    case("terrain: ESRI grid with a short row", ["terrain", "--dem", "@short.asc", "--out", "@w_short"], 1,
         ["short.asc:8", "3 values"], {"short.asc": hf.esri_grid(3, 3, [[1, 2, 3], [4, 5], [7, 8, 9, 6]])})
    case("terrain: ESRI grid with a missing row", ["terrain", "--dem", "@rows.asc", "--out", "@w_rows"], 1,
         ["rows.asc", "3 rows"], {"rows.asc": hf.esri_grid(3, 3, [[1, 2, 3], [4, 5, 6]])})
    case("terrain: ESRI grid with a word for a value", ["terrain", "--dem", "@word.asc", "--out", "@w_word"], 1,
         ["word.asc:8", "a number"], {"word.asc": hf.esri_grid(3, 3, [[1, 2, 3], [4, "five", 6], [7, 8, 9]])})
    case("terrain: ESRI grid of 10^6 x 10^6 cells declared", ["terrain", "--dem", "@decl.asc", "--out", "@w_decl"], 1,
         ["decl.asc"], {"decl.asc": hf.esri_grid(1000000, 1000000, [[1, 2], [3, 4]])})
    case("terrain: seed 2^64", ["terrain", "--preset", "met", "--seed", "18446744073709551616", "--out", "@w_seed"], 2, ["--seed"])
    case("terrain: seed 1.5", ["terrain", "--preset", "met", "--seed", "1.5", "--out", "@w_seed"], 2, ["--seed"])
    case("terrain: seed -1", ["terrain", "--preset", "met", "--seed", "-1", "--out", "@w_seed"], 2, ["--seed"])
    case("mission: seed 1e20", ["mission", "--world", "@W", "--from", "5,5", "--to", "8,5", "--seed", "100000000000000000000",
                                "--out", "@m_seed"], 2, ["--seed"])
    for value in ("-1", "nan", "inf"):
        case(f"plan: --snap-radius {value}", ["plan", "@good.ply", "--from", "10,15", "--to", "12,15", "--snap-radius", value,
                                              "--out", "@p.json"], 2, ["--snap-radius"])
    for key, value in (("footprint_radius_m", "-0.5"), ("width_m", ".nan"), ("phi_max_deg", "400"), ("ka", ".inf"),
                       ("delta_max_m", "-1"), ("theta_max_deg", "[1, 2]")):
        case(f"plan: rover {key} {value}", ["plan", "@good.ply", "--from", "10,15", "--to", "12,15", "--rover", f"@rover_{key}.yaml",
                                           "--out", "@p.json"], 1, [f"rover_{key}.yaml", key],
             {f"rover_{key}.yaml": f"{key}: {value}\n"})
    case("plan: rover YAML that is not YAML", ["plan", "@good.ply", "--from", "10,15", "--to", "12,15", "--rover", "@broken.yaml",
                                              "--out", "@p.json"], 1, ["broken.yaml", "ka"], {"broken.yaml": "ka: 1\n  - [\n"})
    # Values that once hung a mission (a control step of 0, a negative gain) or ran it
    # with nonsense (a slip of 500 %), refused where they enter with the file and key named.
    for section, key, value in (("mission", "control_dt_s", "0"), ("controller", "k_rho", "-1"), ("mission", "max_legs", "-5"),
                                ("mission", "goal_tolerance_m", "-1"), ("rover_sim", "slip_straight", "5"),
                                ("segmentation", "open_range_m", "-3"), ("odometry_noise", "sigma_along", "-1"),
                                ("planner", "start_snap_radius_m", "-1"), ("decimation", "target_ratio", "5"),
                                ("lidar", "azimuth_step_deg", "0"), ("terrain", "cell_m", "0"), ("mission", "max_leg_time_s", "1e300")):
        case(f"config: {section}.{key} {value}", ["--config", f"@range_{key}.yaml", "mission", "--world", "@W", "--from", "5,5",
                                                   "--to", "8,5", "--out", "@m_range"], 1, [f"range_{key}.yaml", f"{section}.{key}"],
             {f"range_{key}.yaml": f"{section}:\n  {key}: {value}\n"})
    case("config: unknown key", ["--config", "@unk.yaml", "mesh", "@good.csv"] + mesh_out, 1, ["unk.yaml", "max_eror_m"],
         {"unk.yaml": "decimation:\n  max_eror_m: 0.02\n"})
    case("config: YAML syntax error", ["--config", "@syn.yaml", "mesh", "@good.csv"] + mesh_out, 1, ["syn.yaml:", "valid YAML"],
         {"syn.yaml": "decimation:\n  max_error_m: [0.02\n"})
    case("config: a list for a number", ["--config", "@list.yaml", "mesh", "@good.csv"] + mesh_out, 1, ["list.yaml", "max_error_m"],
         {"list.yaml": "decimation:\n  max_error_m: [1, 2]\n"})
    case("config: a binary file", ["--config", "@cfg.bin", "mesh", "@good.csv"] + mesh_out, 1, ["cfg.bin"],
         {"cfg.bin": bytes(range(256)) * 4})
    case("plan: a goal off the map", ["plan", "@good.ply", "--from", "2,0", "--to", "900,900", "--out", "@p_off.json"], 4,
         ["goal"], may_change=["p_off.json"])
    case("plan: mesh with an index out of range", ["plan", "@idx.ply", "--from", "1,1", "--to", "4,4", "--out", "@p.json"], 1,
         ["idx.ply", "vertex index"], {"idx.ply": hf.mesh_ply_ascii(grid_v, grid_f[:-1] + [(0, 1, 99)])})
    case("plan: binary mesh with a negative index", ["plan", "@neg.ply", "--from", "1,1", "--to", "4,4", "--out", "@p.json"], 1,
         ["neg.ply", "vertex index"], {"neg.ply": hf.mesh_ply_binary(grid_v, grid_f[:-1] + [(0, 1, -5)])})
    case("plan: mesh with coordinates of 1e30", ["plan", "@far.ply", "--from", "1,1", "--to", "4,4", "--out", "@p.json"], 1,
         ["far.ply", "coordinate"], {"far.ply": hf.mesh_ply_ascii([(0, 0, 0), (1e30, 0, 0), (0, 1, 0)], [(0, 1, 2)])})
    case("plan: mesh with no faces", ["plan", "@nofaces.ply", "--from", "1,1", "--to", "4,4", "--out", "@p.json"], 1,
         ["nofaces.ply", "triangle"], {"nofaces.ply": hf.mesh_ply_ascii(grid_v, [])})
    case("plan: truncated binary mesh", ["plan", "@trunc.ply", "--from", "1,1", "--to", "4,4", "--out", "@p.json"], 1,
         ["trunc.ply", "truncated"], {"trunc.ply": hf.mesh_ply_binary(grid_v, grid_f)[:-7]})
    # ---- errors that do not help
    case("mesh: random bytes named .csv", ["mesh", "@noise.csv"] + mesh_out, 1, ["noise.csv", "not a scan"],
         {"noise.csv": bytes((i * 37 + 11) % 256 for i in range(4096))})
    case("mesh: a JPEG-like file", ["mesh", "@photo.pscan"] + mesh_out, 1, ["photo.pscan", "not a scan"],
         {"photo.pscan": b"\xff\xd8\xff\xe0\x00\x10JFIF\x00" + bytes(200)})
    case("mesh: a truncated binary scan", ["mesh", "@cut.pscan"] + mesh_out, 1, ["cut.pscan", "truncated"],
         {"cut.pscan": hf.binary_scan(hf.grid_samples(3, 3), 3, 3)[:-10]})
    case("mesh: a scan with a 10^9-character line", ["mesh", "@long.csv"] + mesh_out, 1, ["long.csv:2"],
         {"long.csv": hf.CSV_HEADER + "1" * 2_000_000 + ",0,0,0,0,0\n"})
    case("info: a GeoTIFF that is not one", ["info", "@fake.tif"], 1, ["fake.tif"],
         {"fake.tif": b"II*\x00" + bytes(64)})
    case("terrain: a GeoTIFF that is not one", ["terrain", "--dem", "@fake.tif", "--out", "@w_fake"], 1, ["fake.tif"])
    case("mission: a world folder with a missing mesh", ["mission", "--world", "@Wbroken", "--from", "5,5", "--to", "8,5",
                                                         "--out", "@m_broken"], 1, ["Wbroken", "world.ply"],
         {"Wbroken/world.json": open(p("W/world.json")).read()})
    fixture("terrain", "--preset", "met", "--seed", "2", "--out", p("W2"))
    case("mission: a world folder mixing two worlds", ["mission", "--world", "@Wmixed", "--from", "5,5", "--to", "8,5",
                                                       "--out", "@m_mixed"], 1, ["Wmixed", "world_id"],
         {"Wmixed/world.json": open(p("W/world.json")).read(),
          "Wmixed/world.ply": open(p("W2/world.ply"), "rb").read(),
          "Wmixed/global_dem.tif": open(p("W/global_dem.tif"), "rb").read()})
    case("terrain: --out a folder of someone else's files", ["terrain", "--preset", "met", "--seed", "3", "--out", "@mine"], 1,
         ["mine", "notes.txt", "refusing"], {"mine/notes.txt": "my thesis\n"})
    case("mission: --out a folder of someone else's files", ["mission", "--world", "@W", "--from", "5,5", "--to", "8,5",
                                                            "--out", "@mine"], 1, ["mine", "notes.txt", "refusing"])
    # ---- found by the fuzzers (scripts/fuzz.sh), kept as regressions
    case("fuzz: Velodyne header without its block column", ["mesh", "@noblock.csv"] + mesh_out, 1, ["noblock.csv:1", "header"],
         {"noblock.csv": "packet,gridblock,firing_seq,laser_id,elevation_deg,azimuth_deg,range_m,intensity\n"
                         "0,0,0,0,-15,0,3,1\n0,0,0,1,-13,0,3,1\n0,0,1,0,-15,0.2,3,1\n"})
    case("fuzz: a config key that is a mapping", ["--config", "@mapkey.yaml", "mesh", "@good.csv"] + mesh_out, 1,
         ["mapkey.yaml:", "a mapping of names"], {"mapkey.yaml": "planner:\n? {a: 1}\n: 2\n"})
    case("fuzz: a rover key that is a list", ["plan", "@good.ply", "--from", "2,0", "--to", "3,0", "--rover", "@listkey.yaml",
                                             "--out", "@p.json"], 1, ["listkey.yaml"], {"listkey.yaml": "? [a, b]\n: 1\n"})
    case("fuzz: PLY face index of 1e100", ["info", "@idx100.ply"], 1, ["idx100.ply:", "vertex index"],
         {"idx100.ply": hf.mesh_ply_ascii(grid_v, grid_f).replace("3 0 1 7\n", "3 0 1 1.8e100\n", 1)})
    case("fuzz: PLY list length of 1e100", ["info", "@len100.ply"], 1, ["len100.ply:", "a list length"],
         {"len100.ply": hf.mesh_ply_ascii(grid_v, grid_f).replace("3 0 1 7\n", "1e100 0 1 7\n", 1)})
    case("fuzz: an XYZ point list given as a DEM", ["terrain", "--dem", "@points.xyz", "--out", "@w_xyz"], 1, ["points.xyz", "a DEM"],
         {"points.xyz": "0.01 0.02 5\n0.12 0 0.006\n0.03 0.04 0.05\n90050 0.8 0.06\n"})
    case("fuzz: a Velodyne packet number of 5.6e18", ["mesh", "@packet.csv"] + mesh_out, 1, ["packet.csv:2", "packet"],
         {"packet.csv": "packet,block,firing_seq,laser_id,elevation_deg,azimuth_deg,range_m,intensity\n"
                        "5555555555555555555,0,0,0,-15,0,3,1\n0,0,0,1,-13,0,3,1\n0,0,1,0,-15,0.2,3,1\n"})
    # 570 bytes of TIFF declaring 27,502 pixel-interleaved bands: GDAL asked for 38 GB reading band 1.
    many_bands = base64.b64decode("SUkqAAgAAAAQAAABAwABAAAAPC0AAAEBAwABAAAAHgAAAAIBAwABAAAAIAAAAAMBAwABAAAACAAAAAYBAwABAAAAAQAAABEBBAABAAAAhgEAABUBAwABAAAAbmtub3duIGZpZWxkHgAAABcBBAABAAAAPRpJSSoACAAAABAAAAEDAAEAAAA8AAAAAQEDAAEAAAAeAAAAAgEDAAEAAAAgAAAAAwEDAAEAAAAIAAAABgEDAAEAAAABAAAAEQEEAAEAAACGAQAAFQEDAAEAAAABAAAAFgEDAAEAAAAeAAAAFwEEAAEAAAA9GgAAHAEDAAEAAAABAAAAPQEDAAEAAAABAAAAUwEDAAEAAAADAAAADoMMAAMAAAAmAQAAgoQMAAYAAAA+AQAAgKQCAFcAAADOAAAAgaQCABgAAABuAQAAAAAAADxHREFMTWV0YWRhdGE+CiAgPEl0ZW0gbmFtZT0iSVRNTkFWX1dPAAAcAQMAAQAAAAEAAAA9AQMAAQAAAAEAAABTAQMAAQAAAAMAAAAOgwwAA/7//9kBcHwZ4EwtcHg8FGz7VzCDkZHM9E83m+jylvUYxLLWGTtZxv0ETk5hPUXPKSA4f4ZcLK5SL7tLc1uKqMXgMV0+M0iw+qYoLDccLpzYNljojGik/gaPKWTTWfK8NJvKtvbFacp1fvsajl+s9zT9tGO4/lN7a+5+5EKuO66dVNi+edls1WRlOKezDLxyDgdcUkxEX0lEIj4zZjSHZMU3NmMyNjlm")
    case("fuzz: a GeoTIFF of 27,502 bands", ["info", "@bands.tif"], 1, ["bands.tif", "bands"], {"bands.tif": many_bands})
    case("fuzz: a GeoTIFF of 27,502 bands as a DEM", ["terrain", "--dem", "@bands.tif", "--out", "@w_bands"], 1, ["bands.tif", "bands"])
    # ---- Atlas files that are not what they claim: refused, named, untouched
    fixture("atlas", "init", p("A.db"))
    fixture("atlas", "add", p("A.db"), p("good.csv"), "--kind", "scan")
    fixture("atlas", "add", p("A.db"), p("good.ply"), "--kind", "itm")
    with open(p("A.db"), "rb") as f:
        atlas_bytes = f.read()
    foreign, newer = p("foreign.db"), p("newer.db")
    con = sqlite3.connect(foreign)
    con.execute("CREATE TABLE notes(text)")
    con.commit()
    con.close()
    hf.write(newer, atlas_bytes)
    con = sqlite3.connect(newer)
    con.execute("PRAGMA user_version = 99")
    con.commit()
    con.close()
    for verb in (["show"], ["pose", "2"], ["add", "@good.csv", "--kind", "scan"]):
        case(f"atlas {verb[0]}: a truncated database", ["atlas", verb[0], "@cut.db"] + verb[1:], 1, ["cut.db", "truncated"],
             {"cut.db": atlas_bytes[:len(atlas_bytes) // 2]})
        case(f"atlas {verb[0]}: a foreign SQLite file", ["atlas", verb[0], "@foreign.db"] + verb[1:], 1, ["foreign.db", "not an itmnav Atlas"])
        case(f"atlas {verb[0]}: a newer schema", ["atlas", verb[0], "@newer.db"] + verb[1:], 1, ["newer.db", "schema version 99"])
    case("mission --atlas: a foreign SQLite file", ["mission", "--world", "@W", "--from", "5,5", "--to", "8,5", "--out", "@m_foreign",
                                                   "--atlas", "@foreign.db"], 1, ["foreign.db", "not an itmnav Atlas"],
         may_change=["m_foreign"])
    case("atlas relate: a covariance of NaN", ["atlas", "relate", "@A.db", "1", "2", "--pose", "0,0,0,0,0,0", "--cov", "nan",
                                              "--source", "icp"], 2, ["--cov"])
    # ---- a good run still works, and a re-run replaces the whole folder
    case("mesh: the good scan", ["mesh", "@good.csv", "--out", "@ok.ply"], 0, [], may_change=["ok.ply"])

    def only_new_mission(root_):
        names = sorted(os.listdir(os.path.join(root_, "m_rerun")))
        stale = [n for n in names if n == "itm_007.ply" or n == "stale.ply"]
        return [f"stale files kept in the re-used mission folder: {stale}"] if stale else []
    case("mission: re-run into a used folder keeps no stale ITM", ["mission", "--world", "@W", "--from", "5,5", "--to", "8,5",
                                                                  "--out", "@m_rerun"], 0, [],
         {"m_rerun/mission.json": "{}\n", "m_rerun/itm_007.ply": "old\n", "m_rerun/map.png": "old"},
         may_change=["m_rerun/mission.json", "m_rerun/itm_007.ply", "m_rerun/map.png", "m_rerun/itm_000.ply", "m_rerun/legs.jsonl"],
         check=only_new_mission)
    os.link(p("good.csv"), p("link.csv"))
    return cases
