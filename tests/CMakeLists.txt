find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(itmnav_tests
  test_main.cpp
  test_util.cpp
  core_geometry_test.cpp
  core_se3_test.cpp
  io_ply_test.cpp
  io_scan_test.cpp
  io_real_scans_test.cpp
  io_dem_test.cpp
  io_info_test.cpp
  sim_terrain_test.cpp
  sim_lidar_test.cpp
  cli_test.cpp
  mesh_checks.cpp
  terrain_triangulation_test.cpp
  terrain_filters_decimation_test.cpp
  terrain_decimation_refusals_test.cpp
  terrain_merge_test.cpp
  experiments_test.cpp
  planning_mesh.cpp
  planning_test.cpp
  planning_shortcuts_test.cpp
  planning_cli_test.cpp
  navigation_test.cpp
  navigation_executive_test.cpp
  navigation_attitude_test.cpp
  navigation_resolved_drive_test.cpp
  hostile_input_test.cpp
  io_staged_output_test.cpp
  atlas_test.cpp
  atlas_more_test.cpp
  atlas_cli_test.cpp
  atlas_merge_cli_test.cpp
  atlas_reliability_test.cpp
  registration_test.cpp
  estimation_odometry_test.cpp
  campaign_test.cpp
  planning_terms_test.cpp
  console_data_test.cpp
)
target_link_libraries(itmnav_tests PRIVATE itmnav::itmnav itmnav_console_data GTest::gtest TBB::tbb SQLite::SQLite3)
target_compile_definitions(itmnav_tests PRIVATE
  ITMNAV_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data"
  ITMNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  ITMNAV_CLI="$<TARGET_FILE:itmnav>")
if(ITMNAV_SANITIZE)
  target_compile_definitions(itmnav_tests PRIVATE ITMNAV_SANITIZED_BUILD=1)
endif()
add_dependencies(itmnav_tests itmnav)
itmnav_target_defaults(itmnav_tests)
# Its oracles measure whole scans by brute force: under the sanitizers' -O1 (cmake/ItmnavWarnings.cmake)
# one test took 382 s against 121 s at -O2, so this file keeps -O2 there.
if(ITMNAV_SANITIZE AND ITMNAV_SANITIZER_FAST_BUILD)
  set_source_files_properties(terrain_filters_decimation_test.cpp PROPERTIES COMPILE_OPTIONS -O2)
endif()
gtest_discover_tests(itmnav_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# The module map, enforced (DESIGN.md): includes and target links against the table, and a
# program using planning alone carries neither GDAL nor Embree.
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME ModuleIncludes COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_module_includes.py ${PROJECT_SOURCE_DIR})
add_executable(planning_only_probe linkage/planning_only.cpp)
target_link_libraries(planning_only_probe PRIVATE itmnav::planning)
itmnav_target_defaults(planning_only_probe)
add_test(NAME ModuleLinkage COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/linkage/check_linkage.sh $<TARGET_FILE:planning_only_probe>)

# Hostile input (issue 16): ~100 generated malformed files and option values against the CLI,
# each with its exit code and message, under 1 GB and 5 s (scaled for sanitizer builds).
set(ITMNAV_HOSTILE_FLAGS "")
if(ITMNAV_SANITIZE)
  set(ITMNAV_HOSTILE_FLAGS "--sanitized")
endif()
add_test(NAME HostileInputSuite COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/hostile/run_hostile.py
         $<TARGET_FILE:itmnav> ${ITMNAV_HOSTILE_FLAGS})
set_tests_properties(HostileInputSuite PROPERTIES TIMEOUT 900)
# terrain, mesh and mission killed with SIGKILL and SIGINT at random moments, 20 times each: the
# output is the old one or a complete new one, and SIGINT leaves no temporary. Release builds
# only (under the sanitizers it takes ten times as long and proves nothing more).
if(NOT ITMNAV_SANITIZE)
  add_test(NAME KillTest COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/hostile/kill_test.py $<TARGET_FILE:itmnav> --runs 20)
  set_tests_properties(KillTest PROPERTIES TIMEOUT 900)
  # The console stops on SIGTERM however soon after it began serving (a lost stop hung CI once).
  add_test(NAME ViewStopsOnSigterm COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/hostile/view_stop_test.py $<TARGET_FILE:itmnav> --runs 200)
  set_tests_properties(ViewStopsOnSigterm PROPERTIES TIMEOUT 600)
  # Issue 21: a single-node Slurm on localhost runs a missions campaign as a job array and a
  # dependent merge; the result equals the local run's. Skipped (exit 77, reason printed) only
  # where Slurm is not installed or the test is not root; CI installs it and runs as root.
  add_test(NAME SlurmCampaign COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm/slurm_campaign_test.sh $<TARGET_FILE:itmnav>)
  set_tests_properties(SlurmCampaign PROPERTIES TIMEOUT 900 SKIP_RETURN_CODE 77)
  # Issue 20: the console in Debian's chromium driven by playwright-core (from the page's npm
  # install): layers, colouring, a cell's cost terms against the planner's, a goal picked on a
  # world, bad requests, path traversal, screenshot. Skipped (77, reason printed) only without
  # chromium or the built page; CI installs both.
  if(ITMNAV_WEB_DIST)
    add_test(NAME ConsoleBrowser COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/web/console_test.sh $<TARGET_FILE:itmnav> ${CMAKE_BINARY_DIR}/web/node_modules)
    set_tests_properties(ConsoleBrowser PROPERTIES TIMEOUT 900 SKIP_RETURN_CODE 77)
  endif()
endif()

# Oracles from CGAL (GPL): a test program of their own, so nothing GPL reaches the library,
# the CLI or the main test program. Without CGAL the tests are built and skip, saying why.
set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)
find_package(CGAL QUIET)
add_executable(itmnav_oracle_tests test_main.cpp test_util.cpp oracle_cgal_test.cpp)
target_link_libraries(itmnav_oracle_tests PRIVATE itmnav::itmnav GTest::gtest TBB::tbb)
if(CGAL_FOUND)
  target_link_libraries(itmnav_oracle_tests PRIVATE CGAL::CGAL)
  target_compile_definitions(itmnav_oracle_tests PRIVATE ITMNAV_HAVE_CGAL=1)
endif()
target_compile_definitions(itmnav_oracle_tests PRIVATE ITMNAV_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data"
                                                       ITMNAV_CLI="$<TARGET_FILE:itmnav>")
itmnav_target_defaults(itmnav_oracle_tests)
gtest_discover_tests(itmnav_oracle_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
