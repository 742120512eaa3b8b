"""Writers of the malformed inputs the hostile-input suite feeds the CLI (generated, never committed)."""
import math
import os
import struct

CSV_HEADER = "azimuth_rad,elevation_rad,range_m,intensity,row,col\n"
IDENTITY_POSE = (0.0, 0.0, 0.8, 1.0, 0.0, 0.0, 0.0)


def write(path, data):
    mode = "wb" if isinstance(data, (bytes, bytearray)) else "w"
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, mode) as f:
        f.write(data)
    return path


def csv_scan(rows_text, comments=""):
    return comments + CSV_HEADER + rows_text


def small_csv_scan(rows=10, cols=20):
    """An organized fan of returns on flat ground 0.8 m below the sensor, enough to mesh."""
    lines = []
    for r in range(rows):
        el = -0.3 - 0.03 * r
        for c in range(cols):
            lines.append(f"{0.02 * c},{el},{0.8 / math.sin(-el):.5f},0,{r},{c}\n")
    return csv_scan("".join(lines), f"# grid {rows} {cols}\n")


def binary_scan(samples, rows=0, cols=0, pose=IDENTITY_POSE, name=b"x", count=None):
    """The itmnav binary scan: samples are (azimuth, elevation, range, intensity, row, col)."""
    out = bytearray(b"ITMSCAN1")
    out += struct.pack("<II", 1, 0)
    out += struct.pack("<7d", *pose)
    out += struct.pack("<ii", rows, cols)
    out += struct.pack("<I", len(name)) + name
    out += struct.pack("<Q", len(samples) if count is None else count)
    for s in samples:
        out += struct.pack("<4f2i", *s)
    return bytes(out)


def grid_samples(rows, cols, el0=-0.3, del_=-0.05, daz=0.05):
    return [(c * daz, el0 + r * del_, 0.8 / abs(el0 + r * del_), 0.0, r, c) for r in range(rows) for c in range(cols)]


def scan_ply(samples, comments=("itmnav-scan 1",)):
    """An ascii PLY scan with azimuth/elevation/range properties."""
    head = ["ply", "format ascii 1.0"] + [f"comment {c}" for c in comments]
    head += [f"element vertex {len(samples)}"]
    head += [f"property float {p}" for p in ("x", "y", "z", "azimuth", "elevation", "range", "intensity")]
    head += ["property int row", "property int col", "end_header"]
    body = [f"0 0 0 {s[0]} {s[1]} {s[2]} {s[3]} {s[4]} {s[5]}" for s in samples]
    return "\n".join(head + body) + "\n"


def mesh_ply_ascii(vertices, faces, extra_header=""):
    head = f"ply\nformat ascii 1.0\n{extra_header}element vertex {len(vertices)}\nproperty float x\nproperty float y\nproperty float z\n"
    head += f"element face {len(faces)}\nproperty list uchar int vertex_indices\nend_header\n"
    body = "".join(" ".join(str(x) for x in v) + "\n" for v in vertices)
    body += "".join(f"{len(f)} " + " ".join(str(i) for i in f) + "\n" for f in faces)
    return head + body


def mesh_ply_binary(vertices, faces):
    head = f"ply\nformat binary_little_endian 1.0\nelement vertex {len(vertices)}\nproperty float x\nproperty float y\nproperty float z\n"
    head += f"element face {len(faces)}\nproperty list uchar int vertex_indices\nend_header\n"
    out = bytearray(head.encode())
    for v in vertices:
        out += struct.pack("<3f", *v)
    for f in faces:
        out += struct.pack("<B", len(f)) + struct.pack(f"<{len(f)}i", *f)
    return bytes(out)


def square_grid(n=6, step=1.0, z=lambda x, y: 0.0):
    """An n x n vertex grid of two triangles per cell."""
    vertices = [(c * step, r * step, z(c * step, r * step)) for r in range(n) for c in range(n)]
    faces = []
    for r in range(n - 1):
        for c in range(n - 1):
            a, b, d, e = r * n + c, r * n + c + 1, (r + 1) * n + c, (r + 1) * n + c + 1
            faces += [(a, b, e), (a, e, d)]
    return vertices, faces


def esri_grid(ncols, nrows, rows, cellsize=1.0, nodata=-9999):
    head = f"ncols {ncols}\nnrows {nrows}\nxllcorner 0\nyllcorner 0\ncellsize {cellsize}\nNODATA_value {nodata}\n"
    return head + "".join(" ".join(str(v) for v in row) + "\n" for row in rows)


def flat_esri(ncols, nrows, cellsize=1.0):
    return esri_grid(ncols, nrows, [[(r + c) * 0.01 for c in range(ncols)] for r in range(nrows)], cellsize)
