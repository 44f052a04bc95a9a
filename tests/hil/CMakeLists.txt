# Tests of hil/ and the HIL programs.
#   test_hil_unit      the nodes' logic, failsafe, ESCs, IMU checks, lockstep, CSV, loopback  unit
#   test_hil_threads   record drain across threads, signals, child processes       unit;threads
add_executable(test_hil_unit
  test_controller_node.cpp
  test_csv.cpp
  test_esc_emulator.cpp
  test_failsafe.cpp
  test_imu_check.cpp
  test_loopback.cpp
  test_plant_node.cpp)
target_link_libraries(test_hil_unit PRIVATE hil adrc_alloc_counter GTest::gtest_main)
target_compile_definitions(test_hil_unit PRIVATE ADRC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
adrc_target_defaults(test_hil_unit)
adrc_gtest(test_hil_unit LABELS unit)

add_executable(test_hil_threads test_process_plumbing.cpp)
target_link_libraries(test_hil_threads PRIVATE hil GTest::gtest_main)
adrc_target_defaults(test_hil_threads)
adrc_gtest(test_hil_threads LABELS unit threads)

#   test_hil_loops_vcan   the RT loops of both nodes over a vcan bus, in one process     vcan
add_executable(test_hil_loops_vcan test_loops_vcan.cpp)
target_link_libraries(test_hil_loops_vcan PRIVATE hil adrc_can_test_support GTest::gtest_main)
adrc_target_defaults(test_hil_loops_vcan)
adrc_gtest(test_hil_loops_vcan LABELS vcan PROPERTIES RUN_SERIAL TRUE)

# Shared by the process tests in tests/apps/hil-*: program arguments, candump observer, logs.
add_library(adrc_hil_process_support STATIC process_support.cpp)
target_include_directories(adrc_hil_process_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(adrc_hil_process_support PUBLIC hil adrc_can_test_support GTest::gtest)
target_compile_definitions(adrc_hil_process_support PRIVATE ADRC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
adrc_target_defaults(adrc_hil_process_support)

#   test_hil_dds_unit     the DDS bridge's conversions, health, options, telemetry tap     unit
#   test_hil_dds_node     the DDS threads in one process: telemetry, references, status,
#                         a stalled writer                                              dds;threads
add_executable(test_hil_dds_unit test_dds_bridge.cpp)
target_link_libraries(test_hil_dds_unit PRIVATE hil GTest::gtest_main)
adrc_target_defaults(test_hil_dds_unit)
adrc_gtest(test_hil_dds_unit LABELS unit)

add_executable(test_hil_dds_node test_dds_node.cpp)
target_link_libraries(test_hil_dds_node PRIVATE hil adrc_dds_test_support GTest::gtest_main)
adrc_target_defaults(test_hil_dds_node)
adrc_gtest(test_hil_dds_node LABELS dds threads)

#   test_hil_dds_processes  hil-controller / hil-plant with DDS on vcan: invalid references end
#                           to end, a stalled DDS thread, the 20 degree roll step     vcan;dds;process
add_executable(test_hil_dds_processes test_dds_processes.cpp)
target_link_libraries(test_hil_dds_processes PRIVATE adrc_hil_process_support adrc_dds_test_support
                                                     GTest::gtest_main)
target_compile_definitions(test_hil_dds_processes PRIVATE
  HIL_CONTROLLER_EXE="$<TARGET_FILE:hil-controller>" HIL_PLANT_EXE="$<TARGET_FILE:hil-plant>"
  HIL_REFERENCE_EXE="$<TARGET_FILE:hil-reference>" HIL_TELEMETRY_EXE="$<TARGET_FILE:hil-telemetry>")
add_dependencies(test_hil_dds_processes hil-controller hil-plant hil-reference hil-telemetry)
adrc_target_defaults(test_hil_dds_processes)
adrc_gtest(test_hil_dds_processes LABELS vcan dds process PROPERTIES RUN_SERIAL TRUE TIMEOUT 900)

#   test_hil_dds_usage    DDS start-up failure, --no-dds, bad DDS options, --help, no bus    dds;process
add_executable(test_hil_dds_usage test_dds_usage.cpp)
target_link_libraries(test_hil_dds_usage PRIVATE adrc_dds_test_support GTest::gtest_main)
target_compile_definitions(test_hil_dds_usage PRIVATE ADRC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  HIL_CONTROLLER_EXE="$<TARGET_FILE:hil-controller>" HIL_PLANT_EXE="$<TARGET_FILE:hil-plant>")
add_dependencies(test_hil_dds_usage hil-controller hil-plant)
adrc_target_defaults(test_hil_dds_usage)
adrc_gtest(test_hil_dds_usage LABELS dds process)
