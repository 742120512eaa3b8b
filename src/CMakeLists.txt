add_library(itmnav_lib
  core/errors.cpp
  core/geometry.cpp
  core/dem.cpp
  io/atomic_file.cpp
  io/text_parsing.cpp
  io/ply.cpp
  io/scan_io.cpp
  io/scan_csv.cpp
  io/scan_binary.cpp
  io/dem_io.cpp
  io/file_info.cpp
  io/top_down_map.cpp
  sim/random.cpp
  sim/terrain.cpp
  sim/world_io.cpp
  sim/ray_caster.cpp
  sim/lidar.cpp
  sim/rover_sim.cpp
)
add_library(itmnav::itmnav ALIAS itmnav_lib)
set_target_properties(itmnav_lib PROPERTIES OUTPUT_NAME itmnav)
target_include_directories(itmnav_lib PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(itmnav_lib
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE embree GDAL::GDAL TBB::tbb fmt::fmt)
target_compile_definitions(itmnav_lib PUBLIC ITMNAV_VERSION="${PROJECT_VERSION}")
itmnav_target_defaults(itmnav_lib)

target_sources(itmnav_lib PRIVATE
  terrain/delaunay_2d.cpp
  terrain/polar_mesh.cpp
  terrain/polar_triangulation.cpp
)
target_sources(itmnav_lib PRIVATE
  core/distance.cpp
  terrain/artifact_filters.cpp
  terrain/decimation.cpp
  terrain/azimuth_order.cpp
)
target_sources(itmnav_lib PRIVATE
  common/embree_scene.cpp
  terrain/mesh_distance.cpp
  terrain/itm.cpp
  terrain/dem_mesh.cpp
  terrain/scan_to_itm.cpp
)
target_sources(itmnav_lib PRIVATE
  experiments/decimation_table.cpp
  experiments/filter_quality.cpp
  experiments/grid_vs_itm.cpp
  experiments/planning_table.cpp
  experiments/cost_functions.cpp
  experiments/sim_mission.cpp
  experiments/navigation_experiments.cpp
)
target_sources(itmnav_lib PRIVATE
  planning/cell_locator.cpp
  planning/cost_models.cpp
  planning/footprint_grid.cpp
  planning/footprint_row_kernel.cpp
  planning/graph_search.cpp
  planning/clearance_map.cpp
  planning/corridor.cpp
  planning/planner.cpp
)
# Finite inputs, any summation order (see the file): the row loops then vectorize.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(planning/footprint_row_kernel.cpp PROPERTIES COMPILE_OPTIONS "-ffinite-math-only;-fno-signed-zeros;-fassociative-math;-fno-trapping-math")
endif()
target_sources(itmnav_lib PRIVATE
  estimation/odometry.cpp
  navigation/path_follower.cpp
  navigation/segmentation.cpp
  navigation/mission.cpp
)
