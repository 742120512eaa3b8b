// Scan -> ITM against the peers, same scan, same process (median of N runs each):
//   triangulation: ours (polar grid / Delaunay) vs vtkDelaunay2D on (az, el) vs CGAL Delaunay_triangulation_2
//   decimation to the target: ours (bounded) vs vtkDecimatePro vs meshoptimizer vs OpenMesh (Hausdorff)
// Every decimation's error is measured the same way (spatial::measureBound, both directions).
// Usage: bench_terrain_peers [SCAN] [--runs N] [--target R] [--json FILE] [--ours-only]
//   --ours-only: skip the peers (our stages timed alone, e.g. for profiling)
//        (no SCAN: a sick360 scan of the MET preset at (30, 15), seed 1)
// GPL peers (CGAL) are linked here only, never into the library or the CLI.
// The heap is the CLI's (one arena, large blocks advised for huge pages: apps/itmnav/heap.h), for
// ours and the peers alike.
#include <cmath>
#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModHausdorffT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>
#include <meshoptimizer.h>
#include <vtkCellArray.h>
#include <vtkDecimatePro.h>
#include <vtkDelaunay2D.h>
#include <vtkIdList.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>

#include "bench_timing.h"
#include "heap.h"
#include <string>

#include <tbb/global_control.h>

#include "itmnav/io/scan_io.h"
#include "itmnav/terrain/delaunay_2d.h"
#include "itmnav/sim/lidar.h"
#include "itmnav/sim/terrain.h"
#include "itmnav/terrain/artifact_filters.h"
#include "itmnav/terrain/decimation.h"
#include "itmnav/spatial/mesh_distance.h"
#include "itmnav/terrain/polar_triangulation.h"
#include "itmnav/terrain/itm.h"
#include "itmnav/terrain/scan_to_itm.h"

using namespace itmnav;

namespace {

using bench::medianMs;

vtkNew<vtkPolyData> toVtk(const TriangleMesh& m) {
  vtkNew<vtkPoints> pts;
  for (const auto& v : m.vertices) pts->InsertNextPoint(v.x(), v.y(), v.z());
  vtkNew<vtkCellArray> cells;
  for (const auto& t : m.triangles) {
    const vtkIdType ids[3] = {t[0], t[1], t[2]};
    cells->InsertNextCell(3, ids);
  }
  vtkNew<vtkPolyData> poly;
  poly->SetPoints(pts);
  poly->SetPolys(cells);
  return poly;
}

TriangleMesh fromVtk(vtkPolyData* p) {
  TriangleMesh m;
  for (vtkIdType i = 0; i < p->GetNumberOfPoints(); ++i) {
    double x[3];
    p->GetPoint(i, x);
    m.vertices.emplace_back(x[0], x[1], x[2]);
  }
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < p->GetNumberOfCells(); ++c) {
    p->GetCellPoints(c, ids);
    if (ids->GetNumberOfIds() == 3) m.triangles.emplace_back(int(ids->GetId(0)), int(ids->GetId(1)), int(ids->GetId(2)));
  }
  return m;
}

using OMesh = OpenMesh::TriMesh_ArrayKernelT<>;

OMesh toOpenMesh(const TriangleMesh& m) {
  OMesh om;
  std::vector<OMesh::VertexHandle> vh;
  for (const auto& v : m.vertices) vh.push_back(om.add_vertex(OMesh::Point(float(v.x()), float(v.y()), float(v.z()))));
  for (const auto& t : m.triangles) om.add_face(vh[t[0]], vh[t[1]], vh[t[2]]);
  return om;
}

TriangleMesh fromOpenMesh(OMesh& om) {
  om.garbage_collection();
  TriangleMesh m;
  for (auto v : om.vertices()) {
    const auto p = om.point(v);
    m.vertices.emplace_back(p[0], p[1], p[2]);
  }
  for (auto f : om.faces()) {
    std::array<int, 3> ids{};
    int k = 0;
    for (auto v : om.fv_range(f)) ids[k++] = v.idx();
    m.triangles.emplace_back(ids[0], ids[1], ids[2]);
  }
  return m;
}

constexpr const char* kUsage = "usage: bench_terrain_peers [SCAN] [--runs N] [--target R] [--json FILE] [--ours-only]\n";

int run(int argc, char** argv) {
  std::string scan_path, json_path;
  int runs = 5;
  bool ours_only = false;
  double target = 0.95;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--runs" && i + 1 < argc) runs = std::stoi(argv[++i]);
    else if (a == "--target" && i + 1 < argc) target = std::stod(argv[++i]);
    else if (a == "--json" && i + 1 < argc) json_path = argv[++i];
    else if (a == "--ours-only") ours_only = true;
    else if (a == "--help" || a == "-h") {
      std::printf("%s", kUsage);
      return 0;
    } else if (!a.empty() && a[0] == '-') {
      std::fprintf(stderr, "bench_terrain_peers: unknown option or missing value: %s\n%s", a.c_str(), kUsage);
      return 2;
    } else scan_path = a;
  }
  PolarScan scan;
  if (scan_path.empty()) {
    const sim::World w = sim::makeMetWorld(1);
    const spatial::RayCaster caster(w.mesh);
    scan = sim::simulateScan(caster, sim::sensorPoseAt(caster, 30, 15, 0, 0.8), sim::sensorPreset("sick360"));
    scan_path = "sick360 on MET seed 1 at (30,15)";
  } else {
    scan = io::readScan(scan_path);
  }
  const int threads = static_cast<int>(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
  std::printf("scan: %s, %zu returns, median of %d runs\n"
              "threads: ours on %d (TBB's default here) and on 1 (rows marked 1 thread); the peers run on 1 (their own code is serial)\n\n",
              scan_path.c_str(), scan.samples.size(), runs, threads);
  nlohmann::json out = {{"scan", scan_path}, {"returns", scan.samples.size()}, {"runs", runs}, {"target_ratio", target},
                        {"threads_default", threads}};
  auto onOneThread = [](const std::function<void()>& f) {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    f();
  };

  // --- Triangulation (+ filters for ours) ---
  terrain::PolarMesh full, filtered;
  const double ours_tri = medianMs(runs, [&] { full = terrain::triangulatePolar(scan); });
  const double ours_filter = medianMs(runs, [&] { filtered = terrain::filterArtifacts(full); });
  terrain::TriangulationOptions dopt;
  dopt.method = "delaunay";
  std::size_t ours_general_tris = 0;
  const double ours_general = medianMs(runs, [&] { ours_general_tris = terrain::triangulatePolar(scan, dopt).triangleCount(); });
  std::size_t vtk_tris = 0, cgal_tris = 0;
  auto peerMs = [&](int n, const std::function<void()>& f) { return ours_only ? NAN : medianMs(n, f); };
  const double vtk_tri = peerMs(runs, [&] {
    vtkNew<vtkPoints> pts;
    for (std::size_t i = 0; i < full.vertexCount(); ++i) pts->InsertNextPoint(full.azimuth[i], full.elevation[i], 0);
    vtkNew<vtkPolyData> in;
    in->SetPoints(pts);
    vtkNew<vtkDelaunay2D> del;
    del->SetInputData(in);
    del->Update();
    vtk_tris = static_cast<std::size_t>(del->GetOutput()->GetNumberOfCells());
  });
  const double cgal_tri = peerMs(runs, [&] {
    using K = CGAL::Exact_predicates_inexact_constructions_kernel;
    std::vector<K::Point_2> pts;
    pts.reserve(full.vertexCount());
    for (std::size_t i = 0; i < full.vertexCount(); ++i) pts.emplace_back(full.azimuth[i], full.elevation[i]);
    CGAL::Delaunay_triangulation_2<K> dt(pts.begin(), pts.end());
    cgal_tris = dt.number_of_faces();
  });
  std::printf("%-34s %10s %10s %8s\n", "triangulation", "ms", "triangles", "vs ours");
  auto row = [&](const char* name, double ms, std::size_t tris, double ref) {
    std::printf("%-34s %10.1f %10zu %7.1fx\n", name, ms, tris, ms / ref);
  };
  const double ours_tf = ours_tri + ours_filter;
  double ours_tf_1 = 0;
  onOneThread([&] {
    ours_tf_1 = medianMs(runs, [&] { full = terrain::triangulatePolar(scan); }) + medianMs(runs, [&] { filtered = terrain::filterArtifacts(full); });
  });
  row("ours: polar triangulation+filters", ours_tf, filtered.triangleCount(), ours_tf);
  row("ours, 1 thread", ours_tf_1, filtered.triangleCount(), ours_tf);
  row("ours: general Delaunay (no grid)", ours_general, ours_general_tris, ours_tf);
  row("vtkDelaunay2D on (az, el)", vtk_tri, vtk_tris, ours_tf);
  row("CGAL Delaunay_triangulation_2", cgal_tri, cgal_tris, ours_tf);
  std::printf("%-34s %10s %10s %7.1fx %7.1fx  (vtkDelaunay2D, CGAL over ours at 1 thread)\n", "", "", "", vtk_tri / ours_tf_1, cgal_tri / ours_tf_1);
  // The Delaunay alone on CGAL's input (the same (az, el) points, snapped to the product's
  // 1 µrad lattice): the goal's ratio (issue 19: ours at least 2x faster). Serial, as CGAL's.
  std::vector<Eigen::Vector2d> directions(full.vertexCount());
  for (std::size_t i = 0; i < full.vertexCount(); ++i) directions[i] = {full.azimuth[i], full.elevation[i]};
  std::size_t delaunay_tris = 0;
  const double delaunay_ms = medianMs(runs, [&] {
    delaunay_tris = terrain::delaunay2d(directions, terrain::TriangulationOptions{}.direction_quantum_rad).triangles.size();
  });
  row("ours: delaunay2d on CGAL's points", delaunay_ms, delaunay_tris, ours_tf);
  std::printf("goal: CGAL / ours on the same points %.2fx (goal >= 2x; both serial)\n", cgal_tri / delaunay_ms);
  out["triangulation"] = {{"ours_ms", ours_tf}, {"ours_1_thread_ms", ours_tf_1}, {"ours_general_ms", ours_general},
                          {"ours_delaunay2d_ms", delaunay_ms}, {"cgal_over_ours_delaunay2d", cgal_tri / delaunay_ms}, {"vtk_ms", vtk_tri},
                          {"cgal_ms", cgal_tri}, {"vtk_over_ours", vtk_tri / ours_tf}, {"cgal_over_ours", cgal_tri / ours_tf},
                          {"vtk_over_ours_1_thread", vtk_tri / ours_tf_1}, {"cgal_over_ours_1_thread", cgal_tri / ours_tf_1}};

  // --- Decimation of the filtered mesh to the target ---
  const TriangleMesh& ref = filtered.mesh;
  const auto target_tris = static_cast<std::size_t>((1 - target) * double(ref.triangles.size()));
  std::printf("\n%-34s %10s %10s %12s %12s %8s %8s\n", "decimation (bound 0.015 m)", "ms", "triangles", "max err m", "reverse m", "vs ours",
              "vs ours@1");
  nlohmann::json dec = nlohmann::json::object();
  double ours_dec_ms = 0, ours_dec_1 = 0;
  auto report = [&](const char* name, double ms, const TriangleMesh& m) {
    if (ours_dec_ms == 0) ours_dec_ms = ms;
    const spatial::BoundCheck b = spatial::measureBound(ref, m, 0.05);
    const double vs_one = ours_dec_1 > 0 ? ms / ours_dec_1 : NAN;
    std::printf("%-34s %10.1f %10zu %12.4f %12.4f %7.1fx %7.1fx\n", name, ms, m.triangles.size(), b.forward_max_m, b.reverse_max_m,
                ms / ours_dec_ms, vs_one);
    dec[name] = {{"ms", ms}, {"triangles", m.triangles.size()}, {"max_error_m", b.forward_max_m}, {"max_error_reverse_m", b.reverse_max_m},
                 {"over_ours", ms / ours_dec_ms}, {"over_ours_1_thread", vs_one}};
  };
  terrain::PolarMesh ours;
  terrain::DecimationOptions o;
  o.target_ratio = target;
  const double ours_default = medianMs(runs, [&] { ours = terrain::decimate(filtered, o); });
  double ours_1 = 0;
  onOneThread([&] { ours_1 = medianMs(runs, [&] { ours = terrain::decimate(filtered, o); }); });
  ours_dec_1 = ours_1;
  report("ours (Euclidean bound both ways)", ours_default, ours.mesh);
  report("ours (Euclidean both ways), 1 thread", ours_1, ours.mesh);
  terrain::PolarMesh ours_sight;
  terrain::DecimationOptions os = o;
  os.bound = terrain::DecimationBound::line_of_sight;
  report("ours (line-of-sight bound)", medianMs(runs, [&] { ours_sight = terrain::decimate(filtered, os); }), ours_sight.mesh);
  terrain::PolarMesh ours_points;
  terrain::DecimationOptions op = o;
  op.bound = terrain::DecimationBound::points;
  report("ours (points-to-mesh bound)", medianMs(runs, [&] { ours_points = terrain::decimate(filtered, op); }), ours_points.mesh);
  // vtkDecimatePro twice: to the target alone, and the paper's way (§4: "ensuring that the
  // distance from the original points to the resulting mesh never exceeds a selected
  // threshold"), with its absolute error bound at ours, accumulated over the collapses.
  for (const bool bounded : {false, true}) {
    if (ours_only) break;
    TriangleMesh vtk_out;
    report(bounded ? "vtkDecimatePro, its 0.015 bound" : "vtkDecimatePro", medianMs(runs, [&] {
             auto poly = toVtk(ref);
             vtkNew<vtkDecimatePro> d;
             d->SetInputData(poly);
             d->SetTargetReduction(target);
             d->PreserveTopologyOn();
             if (bounded) {
               d->SetErrorIsAbsolute(1);
               d->SetAbsoluteError(o.max_error_m);
               d->AccumulateErrorOn();
             }
             d->Update();
             vtk_out = fromVtk(d->GetOutput());
           }), vtk_out);
  }
  TriangleMesh mo_out;
  if (!ours_only) report("meshoptimizer simplify", medianMs(runs, [&] {
           std::vector<unsigned> idx;
           for (const auto& t : ref.triangles) idx.insert(idx.end(), {unsigned(t[0]), unsigned(t[1]), unsigned(t[2])});
           std::vector<float> pos;
           for (const auto& v : ref.vertices) pos.insert(pos.end(), {float(v.x()), float(v.y()), float(v.z())});
           std::vector<unsigned> dst(idx.size());
           const std::size_t n = meshopt_simplify(dst.data(), idx.data(), idx.size(), pos.data(), ref.vertices.size(),
                                                  3 * sizeof(float), 3 * target_tris, 1.0f, 0, nullptr);
           mo_out.vertices = ref.vertices;
           mo_out.triangles.clear();
           for (std::size_t i = 0; i + 2 < n; i += 3) mo_out.triangles.emplace_back(int(dst[i]), int(dst[i + 1]), int(dst[i + 2]));
         }), mo_out);
  TriangleMesh om_out;
  if (!ours_only) report("OpenMesh Hausdorff (0.015) + quadric", medianMs(std::min(runs, 3), [&] {
           OMesh om = toOpenMesh(ref);
           OpenMesh::Decimater::DecimaterT<OMesh> d(om);
           OpenMesh::Decimater::ModQuadricT<OMesh>::Handle quadric;
           OpenMesh::Decimater::ModHausdorffT<OMesh>::Handle hausdorff;
           d.add(quadric);
           d.add(hausdorff);
           d.module(quadric).unset_max_err();
           d.module(hausdorff).set_tolerance(0.015f);
           d.initialize();
           d.decimate_to_faces(0, target_tris);
           om_out = fromOpenMesh(om);
         }), om_out);
  if (!ours_only) {
    const double vtk = dec["vtkDecimatePro"]["ms"].get<double>();
    std::printf("goals: triangles both ways / OpenMesh's one way %.2fx (goal <= 1.5x); vtkDecimatePro / ours %.1fx at the default, "
                "%.1fx at 1 thread (goal >= 3x)\n",
                double(ours.mesh.triangles.size()) / double(std::max<std::size_t>(1, om_out.triangles.size())), vtk / ours_default, vtk / ours_1);
  }
  out["decimation"] = dec;
  // The whole pipeline as `itmnav mesh` and the missions run it: triangulation, filters,
  // decimation to the target under the bound both ways, and the Itm the planner reads.
  terrain::ItmPipelineOptions pipeline;
  pipeline.decimation.target_ratio = target;
  std::size_t itm_cells = 0;
  const double scan_to_itm = medianMs(runs, [&] {
    const auto r = terrain::buildItmFromScan(scan, pipeline);
    itm_cells = terrain::buildItm(r.decimated.mesh).cellCount();
  });
  std::printf("\nscan -> ITM (triangulate, filter, decimate, Itm): %.1f ms median, %zu cells (goals: <= 100 ms for a sick360 scan, "
              "<= 1,500 ms for a million-point scan)\n",
              scan_to_itm, itm_cells);
  out["scan_to_itm_ms"] = scan_to_itm;
  if (!json_path.empty()) std::ofstream(json_path) << out.dump(2) << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  itmnav::cli::tuneHeap();  // the CLI's heap (apps/itmnav/heap.h), so that ours and the peers run as `itmnav mesh` would
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_terrain_peers: %s\n%s", e.what(), kUsage);
    return 1;
  }
}
