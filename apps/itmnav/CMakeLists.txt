# The configuration reader (YAML onto the Options structs), shared by the CLI and the Python
# bindings: one binder, one set of checks and messages.
add_library(itmnav_cli_config STATIC config.cpp)
set_target_properties(itmnav_cli_config PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(itmnav_cli_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(itmnav_cli_config PUBLIC itmnav::itmnav yaml-cpp)
itmnav_target_defaults(itmnav_cli_config)

# The console backend's data side (meshes for the page, cells' cost terms), tested on its own.
add_library(itmnav_console_data STATIC console/console_data.cpp)
target_include_directories(itmnav_console_data PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(itmnav_console_data PUBLIC itmnav::itmnav)
itmnav_target_defaults(itmnav_console_data)

# The CLI's heap (one arena, huge pages for large blocks), shared with the benchmarks so that
# they time what the CLI does.
add_library(itmnav_cli_heap STATIC heap.cpp)
target_include_directories(itmnav_cli_heap PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
itmnav_target_defaults(itmnav_cli_heap)

add_executable(itmnav
  main.cpp
  interrupts.cpp
  cli_util.cpp
  cmd_terrain.cpp
  cmd_scan.cpp
  cmd_info.cpp
  cmd_demo.cpp
  cmd_mesh.cpp
  cmd_experiment.cpp
  cmd_plan.cpp
  cmd_mission.cpp
  cmd_atlas.cpp
  cmd_atlas_merge.cpp
  cmd_register.cpp
  mission_output.cpp
  cmd_experiment_planning.cpp
  cmd_experiment_navigation.cpp
  split_experiments.cpp
  progress.cpp
  cmd_campaign.cpp
  campaign.cpp
  slurm_scripts.cpp
  cmd_view.cpp
  console/console_server.cpp
  console/http_module.cpp
)
target_link_libraries(itmnav PRIVATE itmnav_cli_heap itmnav_cli_config itmnav_console_data itmnav::itmnav CLI11::CLI11 fmt::fmt TBB::tbb ${CMAKE_DL_LIBS})
# SQLite and yaml-cpp linked statically into the executable where Debian ships their archives:
# two shared libraries fewer to load and relocate at every start (0.6 ms of a 40 ms `itmnav mesh`,
# measured with an empty program linked either way). Placed after the modules on the link line,
# the archives resolve their symbols, and --as-needed drops the shared libraries.
find_library(ITMNAV_SQLITE_ARCHIVE NAMES libsqlite3.a)
find_library(ITMNAV_YAML_ARCHIVE NAMES libyaml-cpp.a)
if(ITMNAV_SQLITE_ARCHIVE AND ITMNAV_YAML_ARCHIVE AND NOT ITMNAV_SANITIZE AND NOT ITMNAV_FUZZ)
  # The modules named again so that they come first: an archive only resolves what precedes it.
  target_link_libraries(itmnav PRIVATE ${ITMNAV_MODULES} ${ITMNAV_SQLITE_ARCHIVE} ${ITMNAV_YAML_ARCHIVE} m)
  target_link_options(itmnav PRIVATE -Wl,--as-needed)
endif()

# The console's HTTP transport (cpp-httplib and, through Debian's build of it, OpenSSL, zlib and
# brotli) as a module that `itmnav view` loads on first use, so that no other command pays their
# start-up. It sits beside the executable in the build tree and in <libdir>/itmnav when installed.
add_library(itmnav_http MODULE console/http_server_httplib.cpp)
target_link_libraries(itmnav_http PRIVATE PkgConfig::HTTPLIB)
set_target_properties(itmnav_http PROPERTIES PREFIX "lib" OUTPUT_NAME itmnav_http
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} CXX_VISIBILITY_PRESET hidden)
itmnav_target_defaults(itmnav_http)
add_dependencies(itmnav itmnav_http)
# Where the installed executable finds it: relative to its own folder, so that an install moved
# elsewhere (or staged under DESTDIR) still does.
file(RELATIVE_PATH itmnav_http_from_bin ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBDIR}/itmnav)
target_compile_definitions(itmnav PRIVATE ITMNAV_HTTP_FROM_BIN="${itmnav_http_from_bin}")
install(TARGETS itmnav_http LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/itmnav)
# The console's page, bundled by esbuild from npm at build time (web/); served by `itmnav view`.
if(ITMNAV_WEB_DIST)
  target_compile_definitions(itmnav PRIVATE ITMNAV_WEB_DIST="${ITMNAV_WEB_DIST}")
  add_dependencies(itmnav itmnav_web)
endif()
itmnav_target_defaults(itmnav)
