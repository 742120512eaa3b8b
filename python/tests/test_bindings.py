"""itmnav's Python bindings under /usr/bin/python3: views, keyword options, errors, the GIL,
and results equal to the CLI's on the same input."""
import gc
import json
import threading

import numpy as np
import pytest

import itmnav
from conftest import cli, shared

OUSTER = "ouster-sdk-range-images/OS-0-128-U1_v2.3.0_1024x10.polar.csv"


def test_scan_columns_are_read_only_views_that_keep_the_scan_alive():
    scan = itmnav.read_scan(shared(OUSTER))
    assert scan.organized and scan.rows == 128 and scan.cols == 1024
    az = scan.azimuth
    assert az.shape == (len(scan),) and az.dtype == np.float64
    assert not az.flags.writeable and not az.flags.owndata  # a view of the scan's memory, not a copy
    assert np.shares_memory(az, scan.azimuth)
    assert scan.row.dtype == np.int32 and scan.row.max() < 128 and scan.col.max() < 1024
    assert np.all(scan.range > 0) and np.all(np.abs(scan.elevation) < np.pi / 2)
    expected = az.copy()
    del scan
    gc.collect()
    np.testing.assert_array_equal(az, expected)  # the view holds the scan
    with pytest.raises(ValueError):
        az[0] = 1.0


def test_mesh_gives_what_itmnav_mesh_gives(tmp_path):
    scan_path = shared(OUSTER)
    itm = itmnav.mesh(scan_path, max_error=0.02, target_ratio=0.9)
    report_path = tmp_path / "report.json"
    cli("mesh", scan_path, "--out", tmp_path / "itm.ply", "--report", report_path, "--max-error", 0.02, "--target-ratio", 0.9)
    report = json.loads(report_path.read_text())
    for key in ("input_points", "triangles_delaunay", "triangles_filtered", "vertices_out", "triangles_out", "max_error_m"):
        assert itm.report[key] == report[key], key
    assert itm.faces.shape == (report["triangles_out"], 3) and itm.vertices.shape == (report["vertices_out"], 3)
    assert itm.faces.max() < len(itm.vertices) and itm.faces.min() >= 0
    n = len(itm)
    assert itm.centroids.shape == (n, 3) and itm.normals.shape == (n, 3)
    np.testing.assert_allclose(np.linalg.norm(itm.normals, axis=1), 1, atol=1e-9)
    assert np.all(itm.normals[:, 2] >= 0) and np.all(itm.areas > 0)
    np.testing.assert_allclose(np.cos(itm.slopes), itm.normals[:, 2], atol=1e-9)
    v = itm.vertices[itm.faces]
    np.testing.assert_allclose(v.mean(axis=1), itm.centroids, atol=1e-9)
    np.testing.assert_allclose(0.5 * np.linalg.norm(np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0]), axis=1), itm.areas, rtol=1e-9)
    assert itm.report["max_error_m"] <= 0.02 + 1e-12


def test_every_option_is_a_keyword_and_an_unknown_one_is_an_error():
    scan = itmnav.read_scan(shared(OUSTER))
    a = itmnav.mesh(scan, max_error_m=0.03, decimation={"target_ratio": 0.5}, method="auto", max_perimeter=3.0, bound="points")
    assert a.report["max_error_bound_m"] == 0.03 and a.report["bound"] == "points"
    with pytest.raises(TypeError, match="max_eror.*max_error_m"):
        itmnav.mesh(scan, max_eror=0.01)
    with pytest.raises(itmnav.Error, match=r"decimation.max_error_m.*\(0, 10\], got -1"):
        itmnav.mesh(scan, max_error=-1)
    with pytest.raises(itmnav.Error, match="decimation.target_ratio.*a number"):
        itmnav.mesh(scan, target_ratio="most")
    with pytest.raises(TypeError, match="itmnav.Scan or a scan file"):
        itmnav.mesh(42)
    with pytest.raises(TypeError, match="unexpected keyword argument 'cost'"):
        itmnav.mesh(scan, cost="slope")


def test_library_errors_carry_the_cli_message(tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("not,a,scan\n1,2,3\n")
    with pytest.raises(itmnav.Error) as e:
        itmnav.read_scan(str(bad))
    out = cli("mesh", bad, "--out", tmp_path / "x.ply", check=False)
    assert out.returncode == 1
    assert f"itmnav: error: {e.value}" in out.stderr
    with pytest.raises(itmnav.Error, match="nowhere.csv"):
        itmnav.read_scan(str(tmp_path / "nowhere.csv"))


def test_plan_on_a_real_scan():
    itm = itmnav.mesh(shared(OUSTER))
    p = itmnav.plan(itm, (-13.2, 2.0), (-7.1, -1.8))
    assert p["status"] == "ok", p["message"]
    assert p["length_m"] > 5 and p["waypoints"].shape[1] == 3
    z = itm.centroids[p["cells"], 2]
    assert z.max() - z.min() < 1.0  # on the ground, not over the cars


def test_plan_on_a_real_dem():
    g = itmnav.dem_itm(shared("earth-dems/DEM-kootenai_37x50_1x1.asc"))
    p = itmnav.plan(g, (556443.2, 5394935.8), (556489.2, 5394958.8))
    assert p["status"] == "ok", p["message"]
    assert p["length_m"] >= p["euclidean_m"] > 50
    assert p["waypoints"].shape[1] == 3 and p["waypoints"].shape[0] >= 2
    assert p["spline"].shape[1] == 3 and p["cells"].dtype == np.int64 and p["cells"].max() < len(g)
    np.testing.assert_allclose(p["waypoints"][0, :2], (556443.2, 5394935.8), atol=1.0)
    d = itmnav.plan(g, (556443.2, 5394935.8), (556489.2, 5394958.8), cost="distance", algorithm="dijkstra")
    assert d["status"] == "ok" and d["length_m"] >= d["euclidean_m"]
    small = itmnav.plan(g, (556443.2, 5394935.8), (556489.2, 5394958.8), rover={"footprint_radius_m": 0.3})
    assert small["status"] == "ok"
    with pytest.raises(itmnav.Error, match="footprint_radius_m"):
        itmnav.plan(g, (556443.2, 5394935.8), (556489.2, 5394958.8), rover={"footprint_radius_m": -1})
    with pytest.raises(TypeError, match="unexpected keyword argument 'speed'"):
        itmnav.plan(g, (0, 0), (1, 1), speed=3)
    with pytest.raises(ValueError, match="goal: expected 2 or 3 numbers"):
        itmnav.plan(g, (0, 0), (1, 1, 1, 1))
    off = itmnav.plan(g, (0, 0), (1, 1))
    assert off["status"] == "start_outside_map" and off["length_m"] == 0


def test_long_calls_release_the_gil():
    scan = itmnav.read_scan(shared(OUSTER))
    ticks = 0
    running = True

    def count():
        nonlocal ticks
        while running:
            ticks += 1

    t = threading.Thread(target=count)
    t.start()
    before = ticks
    itmnav.mesh(scan, max_error=0.005)
    during = ticks - before
    running = False
    t.join()
    assert during > 0, "a Python thread made no progress while mesh() ran: the GIL was held"


def test_run_mission_gives_mission_json(world, tmp_path):
    out = tmp_path / "m"
    cli("mission", "--world", world, "--from", "8,3", "--to", "22,10", "--seed", 3, "--out", out, check=False)
    expected = json.loads((out / "mission.json").read_text())
    got = itmnav.run_mission(world, (8, 3), (22, 10), seed=3)
    for key in ("outcome", "reached", "n_scans", "final_error_m", "distance_travelled_m", "odometry_error_pct", "collisions"):
        assert got[key] == expected[key], key
    assert len(got["legs"]) == len(expected["legs"])
    assert set(expected) - set(got) <= {"legs_log", "map"}
    with pytest.raises(itmnav.Error, match="not a world directory"):
        itmnav.run_mission(str(tmp_path / "nowhere"), (8, 3), (22, 10))
    with pytest.raises(TypeError, match="unexpected keyword argument 'warp'"):
        itmnav.run_mission(world, (8, 3), (22, 10), warp=9)
