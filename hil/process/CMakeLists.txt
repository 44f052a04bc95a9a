# hil_process: a HIL process as a whole: the launcher (hil-run) and its child processes, signals,
# the RT thread's configuration and end, the scenario's translation into node configurations, and
# the options the mains share; the controller's non-RT DroneCAN services (allocation server,
# preflight).
find_package(CLI11 REQUIRED)
add_library(hil_process STATIC
  bus_services.cpp
  child_process.cpp
  fault_stage.cpp
  launcher.cpp
  options.cpp
  program.cpp
  programs.cpp
  scenario_nodes.cpp)
target_include_directories(hil_process PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hil_process PUBLIC hil_node hil_loop hil_log hil_bridge sim rt verdict CLI11::CLI11)
adrc_target_defaults(hil_process)
