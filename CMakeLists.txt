cmake_minimum_required(VERSION 3.22)
project(itmnav VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(ITMNAV_WERROR "Treat warnings as errors" OFF)
option(ITMNAV_BUILD_TESTS "Build the GoogleTest suite" ON)
option(ITMNAV_BUILD_BENCH "Build the Google Benchmark suite (peers optional)" OFF)
option(ITMNAV_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(ITMNAV_BUILD_PYTHON "Build the Python bindings (pybind11, for /usr/bin/python3); off under the sanitizers" ON)
option(ITMNAV_FUZZ "Build the libFuzzer harnesses (fuzz/); needs clang" OFF)
option(ITMNAV_SANITIZER_FAST_BUILD "Sanitizer and fuzzer builds: line tables only and, under the sanitizers, -O1 (OFF: the build type's flags)" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  message(STATUS "No build type given; using RelWithDebInfo")
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(embree 3 REQUIRED)
find_package(GDAL 3.6 REQUIRED)
find_package(TBB REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(yaml-cpp 0.7 REQUIRED)
find_package(CLI11 2.1 REQUIRED)
find_package(fmt 9 REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

include(cmake/ItmnavWarnings.cmake)

include(cmake/ItmnavWeb.cmake)

include(GNUInstallDirs)
add_subdirectory(src)
add_subdirectory(apps/itmnav)

if(ITMNAV_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
# An ASan-instrumented extension cannot load into an uninstrumented interpreter: the sanitizer
# build leaves the bindings out (the release build builds and tests them).
if(ITMNAV_BUILD_PYTHON AND NOT ITMNAV_SANITIZE AND NOT ITMNAV_FUZZ)
  add_subdirectory(python)
endif()
if(ITMNAV_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(ITMNAV_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "ITMNAV_FUZZ needs clang (CXX=clang++): libFuzzer is part of clang")
  endif()
  add_subdirectory(fuzz)
endif()

install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS ${ITMNAV_MODULES} itmnav_all itmnav EXPORT itmnavTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT itmnavTargets NAMESPACE itmnav:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/itmnav)
