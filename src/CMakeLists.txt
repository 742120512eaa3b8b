# One static library per module (DESIGN.md, "Module map"); each links only what it uses, so a
# program built against itmnav::planning pulls in neither GDAL nor Embree. The include check
# (tests/check_module_includes.py) holds the sources to the same table.
include(GNUInstallDirs)

set(ITMNAV_MODULES "" CACHE INTERNAL "")
function(itmnav_module name)
  cmake_parse_arguments(M "" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  set(target itmnav_${name})
  add_library(${target} ${M_SOURCES})
  add_library(itmnav::${name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES OUTPUT_NAME itmnav_${name} EXPORT_NAME ${name}
                                             POSITION_INDEPENDENT_CODE ON)
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${target} PUBLIC ${M_PUBLIC} PRIVATE ${M_PRIVATE})
  itmnav_target_defaults(${target})
  set(ITMNAV_MODULES ${ITMNAV_MODULES} ${target} CACHE INTERNAL "")
endfunction()

# The SONAME of an imported library (read from the file CMake found), for the dependencies that
# are opened with dlopen on first use (include/itmnav/core/shared_library.h).
find_program(ITMNAV_OBJDUMP NAMES objdump)
function(itmnav_soname target out)
  get_target_property(library ${target} IMPORTED_LOCATION)
  if(NOT library)
    get_target_property(library ${target} IMPORTED_LOCATION_RELEASE)
  endif()
  if(NOT library)
    get_target_property(library ${target} LOCATION)
  endif()
  set(soname "")
  if(library AND ITMNAV_OBJDUMP)
    execute_process(COMMAND ${ITMNAV_OBJDUMP} -p ${library} OUTPUT_VARIABLE dynamic ERROR_QUIET)
    string(REGEX MATCH "SONAME +([^\n ]+)" match "${dynamic}")
    set(soname "${CMAKE_MATCH_1}")
  endif()
  if(NOT soname)
    message(FATAL_ERROR "cannot read the SONAME of ${target}'s library (${library}); is binutils' objdump installed?")
  endif()
  set(${out} "${soname}" PARENT_SCOPE)
endfunction()

itmnav_module(core
  SOURCES core/errors.cpp core/geometry.cpp core/dem.cpp core/distance.cpp core/se3.cpp core/shared_library.cpp
  PUBLIC Eigen3::Eigen
  PRIVATE ${CMAKE_DL_LIBS})
target_compile_definitions(itmnav_core PUBLIC ITMNAV_VERSION="${PROJECT_VERSION}")

itmnav_module(io
  SOURCES io/atomic_file.cpp io/text_parsing.cpp io/ply.cpp io/scan_io.cpp io/scan_csv.cpp
          io/scan_binary.cpp io/dem_io.cpp io/gdal_runtime.cpp io/file_info.cpp io/top_down_map.cpp io/bitmap_font.cpp
          io/plain_threads.cpp
  PUBLIC itmnav::core nlohmann_json::nlohmann_json
  PRIVATE fmt::fmt TBB::tbb ${CMAKE_DL_LIBS})
# GDAL is opened with dlopen on first use (src/io/gdal_runtime.h): only its headers are used here,
# and its SONAME, read from the library found at configure time.
target_include_directories(itmnav_io PRIVATE $<TARGET_PROPERTY:GDAL::GDAL,INTERFACE_INCLUDE_DIRECTORIES>)
itmnav_soname(GDAL::GDAL itmnav_gdal_soname)
message(STATUS "GDAL is loaded at run time as ${itmnav_gdal_soname}")
target_compile_definitions(itmnav_io PRIVATE ITMNAV_GDAL_SONAME="${itmnav_gdal_soname}")

# Embree-backed queries on triangle meshes: ray casts and closest points.
itmnav_module(spatial
  SOURCES spatial/embree_scene.cpp spatial/embree_runtime.cpp spatial/ray_caster.cpp spatial/mesh_distance.cpp
  PUBLIC itmnav::core
  PRIVATE TBB::tbb ${CMAKE_DL_LIBS})
# Embree is opened with dlopen when the first scene is built (src/spatial/embree_runtime.h):
# only its headers are used here, and its SONAME.
target_include_directories(itmnav_spatial PRIVATE $<TARGET_PROPERTY:embree,INTERFACE_INCLUDE_DIRECTORIES>)
itmnav_soname(embree itmnav_embree_soname)
message(STATUS "Embree is loaded at run time as ${itmnav_embree_soname}")
target_compile_definitions(itmnav_spatial PRIVATE ITMNAV_EMBREE_SONAME="${itmnav_embree_soname}")

itmnav_module(terrain
  SOURCES terrain/delaunay_2d.cpp terrain/polar_mesh.cpp terrain/polar_triangulation.cpp terrain/grid_recovery.cpp
          terrain/artifact_filters.cpp terrain/decimation.cpp terrain/collapse_topology.cpp terrain/collapse_error.cpp
          terrain/azimuth_order.cpp
          terrain/itm.cpp terrain/dem_mesh.cpp terrain/scan_to_itm.cpp terrain/xy_coverage.cpp terrain/scan_merge.cpp
  PUBLIC itmnav::core
  PRIVATE TBB::tbb)

itmnav_module(planning
  SOURCES planning/cell_locator.cpp planning/cost_models.cpp planning/footprint_grid.cpp
          planning/footprint_row_kernel.cpp planning/graph_search.cpp planning/clearance_map.cpp
          planning/corridor.cpp planning/planner.cpp planning/rover.cpp
  PUBLIC itmnav::core itmnav::terrain
  PRIVATE fmt::fmt)
# Finite inputs, any summation order (see the file): the row loops then vectorize.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(planning/footprint_row_kernel.cpp PROPERTIES COMPILE_OPTIONS "-ffinite-math-only;-fno-signed-zeros;-fassociative-math;-fno-trapping-math")
endif()

itmnav_module(estimation
  SOURCES estimation/odometry.cpp
  PUBLIC itmnav::core)

itmnav_module(atlas
  SOURCES atlas/atlas_open.cpp atlas/atlas_maps.cpp atlas/atlas_relations.cpp atlas/footprint.cpp
          atlas/relation_graph.cpp atlas/sha256.cpp
  PUBLIC itmnav::core
  PRIVATE SQLite::SQLite3)

# Scan matching: point-to-plane ICP over a nanoflann kd-tree, point-to-triangle through Embree (spatial).
itmnav_module(registration
  SOURCES registration/icp.cpp
  PUBLIC itmnav::core
  PRIVATE itmnav::spatial TBB::tbb)

itmnav_module(navigation
  SOURCES navigation/path_follower.cpp navigation/segmentation.cpp navigation/map_store.cpp navigation/scan_localizer.cpp navigation/attitude_anchor.cpp
          navigation/mission.cpp navigation/resolved_drive.cpp
  PUBLIC itmnav::core itmnav::terrain itmnav::planning itmnav::estimation itmnav::atlas itmnav::registration
  PRIVATE itmnav::io TBB::tbb)

itmnav_module(sim
  SOURCES sim/random.cpp sim/terrain.cpp sim/world_io.cpp sim/lidar.cpp sim/rover_sim.cpp
  PUBLIC itmnav::core itmnav::io itmnav::spatial nlohmann_json::nlohmann_json
  PRIVATE TBB::tbb)

# JSON forms of the typed results of terrain, planning and navigation.
itmnav_module(report
  SOURCES report/json.cpp
  PUBLIC itmnav::core itmnav::terrain itmnav::planning itmnav::spatial nlohmann_json::nlohmann_json)

itmnav_module(experiments
  SOURCES experiments/decimation_table.cpp experiments/filter_quality.cpp experiments/grid_vs_itm.cpp
          experiments/planning_table.cpp experiments/cost_functions.cpp experiments/sim_mission.cpp
          experiments/navigation_experiments.cpp experiments/split_experiment.cpp
          experiments/registration_experiment.cpp experiments/merging_experiment.cpp experiments/scan_pairs.cpp
  PUBLIC itmnav::core itmnav::io itmnav::spatial itmnav::sim itmnav::terrain itmnav::planning
         itmnav::estimation itmnav::navigation itmnav::registration itmnav::report nlohmann_json::nlohmann_json
  PRIVATE TBB::tbb fmt::fmt)

# The Atlas: maps, relations between them, poses derived through chains (SQLite, R*Tree).
# Everything, for programs that use the whole library (the CLI, the tests).
add_library(itmnav_all INTERFACE)
add_library(itmnav::itmnav ALIAS itmnav_all)
set_target_properties(itmnav_all PROPERTIES EXPORT_NAME itmnav)
target_link_libraries(itmnav_all INTERFACE itmnav::experiments itmnav::atlas itmnav::registration)
