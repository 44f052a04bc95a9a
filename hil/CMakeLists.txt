# hil: the HIL processes' logic (controller node, plant node, ESC emulation, failsafe, bus glue,
# log threads, shutdown signals, run join, the DDS threads of the processes). Testable classes; the mains in apps/hil-* only wire
# them. See docs/hil.md.
add_library(hil STATIC
  bus.cpp
  child_process.cpp
  controller_loop.cpp
  controller_node.cpp
  csv.cpp
  dds_bridge.cpp
  esc_emulator.cpp
  failsafe.cpp
  frame_io.cpp
  imu_check.cpp
  launcher.cpp
  loopback.cpp
  plant_loop.cpp
  plant_node.cpp
  program.cpp
  record_log.cpp
  reference_input.cpp
  run_join.cpp
  scenario_nodes.cpp
  shutdown.cpp
  summary.cpp
  telemetry_tap.cpp)
find_package(nlohmann_json 3.10 REQUIRED)
target_include_directories(hil PUBLIC ${PROJECT_SOURCE_DIR})
# The RT loops count their own heap allocations after the warm-up (rt/alloc_counter.hpp), so
# whatever links hil links the counting operator new as well.
target_link_libraries(hil PUBLIC control plant can rt sim dds rt_alloc_counter
                                  nlohmann_json::nlohmann_json)
adrc_target_defaults(hil)
