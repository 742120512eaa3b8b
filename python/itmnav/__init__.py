"""itmnav: LIDAR scans to irregular triangular meshes (ITMs), rover path planning on them and
over-the-horizon navigation in simulation.

    import itmnav
    scan = itmnav.read_scan("scan.csv")          # azimuth, elevation, range, row, col: NumPy views
    itm = itmnav.mesh(scan, max_error=0.015)     # vertices, faces, centroids, normals, slopes, areas
    p = itmnav.plan(itm, (0, 0), (8, 3))         # status, cells, waypoints, spline, length_m, ...
"""
from ._itmnav import Error, Itm, Scan, __version__, dem_itm, mesh, plan, read_scan, run_mission

__all__ = ["Error", "Itm", "Scan", "__version__", "dem_itm", "mesh", "plan", "read_scan", "run_mission"]
