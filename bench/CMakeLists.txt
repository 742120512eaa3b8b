find_package(benchmark REQUIRED)

add_executable(bench_lidar bench_lidar.cpp)
target_link_libraries(bench_lidar PRIVATE itmnav_lib benchmark::benchmark)
itmnav_target_defaults(bench_lidar)
