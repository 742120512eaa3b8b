find_package(benchmark REQUIRED)

add_executable(bench_lidar bench_lidar.cpp)
target_link_libraries(bench_lidar PRIVATE itmnav::itmnav benchmark::benchmark)
itmnav_target_defaults(bench_lidar)

add_executable(bench_planning bench_planning.cpp)
target_link_libraries(bench_planning PRIVATE itmnav::itmnav)
itmnav_target_defaults(bench_planning)

add_executable(bench_atlas bench_atlas.cpp)
target_link_libraries(bench_atlas PRIVATE itmnav::itmnav)
itmnav_target_defaults(bench_atlas)

# Scenario benchmark against the peers (GPL CGAL is linked into this executable only).
find_package(VTK 9 COMPONENTS CommonCore CommonDataModel FiltersCore FiltersGeneral QUIET)
set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)
find_package(CGAL QUIET)
find_package(OpenMesh QUIET)
find_package(meshoptimizer QUIET)
if(VTK_FOUND AND CGAL_FOUND AND TARGET OpenMeshCore AND meshoptimizer_FOUND)
  add_executable(bench_terrain_peers bench_terrain_peers.cpp)
  target_link_libraries(bench_terrain_peers PRIVATE itmnav::itmnav ${VTK_LIBRARIES} CGAL::CGAL OpenMeshTools OpenMeshCore meshoptimizer::meshoptimizer)
  target_compile_definitions(bench_terrain_peers PRIVATE _USE_MATH_DEFINES)
  itmnav_target_defaults(bench_terrain_peers)
  target_compile_options(bench_terrain_peers PRIVATE -Wno-pedantic -Wno-unused-parameter -Wno-deprecated-copy)
else()
  message(STATUS "bench_terrain_peers skipped: needs VTK 9, CGAL, OpenMesh and meshoptimizer (scripts/install-deps.sh)")
endif()
