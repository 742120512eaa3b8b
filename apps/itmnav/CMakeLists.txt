add_executable(itmnav
  main.cpp
  config.cpp
  cli_util.cpp
  cmd_terrain.cpp
  cmd_scan.cpp
  cmd_info.cpp
  cmd_demo.cpp
  cmd_mesh.cpp
  cmd_experiment.cpp
  cmd_plan.cpp
  cmd_mission.cpp
  mission_output.cpp
  cmd_experiment_planning.cpp
  cmd_experiment_navigation.cpp
)
target_link_libraries(itmnav PRIVATE itmnav::itmnav CLI11::CLI11 yaml-cpp fmt::fmt)
itmnav_target_defaults(itmnav)
