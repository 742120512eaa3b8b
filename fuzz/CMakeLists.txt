# libFuzzer harnesses, one per reader (issue 16). Configure with clang and -DITMNAV_FUZZ=ON:
# everything is then built with ASan + UBSan and fuzzer coverage. scripts/fuzz.sh runs them.
set(fuzz_flags -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
add_custom_target(fuzzers)
function(itmnav_fuzzer name source)
  cmake_parse_arguments(F "" "" "DEFINES;LIBS;SOURCES" ${ARGN})
  add_executable(${name} ${source} ${F_SOURCES})
  target_compile_definitions(${name} PRIVATE ${F_DEFINES})
  target_link_libraries(${name} PRIVATE ${F_LIBS})
  target_compile_options(${name} PRIVATE ${fuzz_flags})
  target_link_options(${name} PRIVATE ${fuzz_flags})
  add_dependencies(fuzzers ${name})
endfunction()

itmnav_fuzzer(fuzz_ply fuzz_ply.cpp LIBS itmnav::io)
itmnav_fuzzer(fuzz_scan_csv fuzz_scan.cpp LIBS itmnav::io DEFINES ITMNAV_FUZZ_PREFIX="")
itmnav_fuzzer(fuzz_scan_binary fuzz_scan.cpp LIBS itmnav::io DEFINES ITMNAV_FUZZ_PREFIX="ITMSCAN1")
itmnav_fuzzer(fuzz_scan_ply fuzz_scan.cpp LIBS itmnav::io DEFINES ITMNAV_FUZZ_PREFIX="ply\\n")
itmnav_fuzzer(fuzz_dem_esri fuzz_dem.cpp LIBS itmnav::io DEFINES ITMNAV_FUZZ_SUFFIX=".asc")
itmnav_fuzzer(fuzz_dem_geotiff fuzz_dem.cpp LIBS itmnav::io DEFINES ITMNAV_FUZZ_SUFFIX=".tif")
itmnav_fuzzer(fuzz_config fuzz_config.cpp SOURCES ${PROJECT_SOURCE_DIR}/apps/itmnav/config.cpp
              LIBS itmnav::itmnav yaml-cpp)
target_include_directories(fuzz_config PRIVATE ${PROJECT_SOURCE_DIR}/apps/itmnav)
