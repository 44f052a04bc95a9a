# hil-controller as a process with hil-plant on a vcan bus, candump observing (labels vcan,
# process); its usage without a bus (process).
add_executable(test_hil_controller test_hil_controller.cpp)
target_link_libraries(test_hil_controller PRIVATE adrc_hil_process_support GTest::gtest_main)
target_compile_definitions(test_hil_controller PRIVATE
  HIL_CONTROLLER_EXE="$<TARGET_FILE:hil-controller>" HIL_PLANT_EXE="$<TARGET_FILE:hil-plant>")
add_dependencies(test_hil_controller hil-controller hil-plant)
adrc_target_defaults(test_hil_controller)
adrc_gtest(test_hil_controller LABELS vcan process PROPERTIES RUN_SERIAL TRUE TIMEOUT 600)

# hil-controller with ESC-like DroneCAN nodes that start anonymous (labels vcan, process): its
# allocation server (an independent python-can allocatee, the table kept across runs, --no-dna)
# and the preflight (--require-escs) against dronecan_test_node processes.
find_package(nlohmann_json 3.10 REQUIRED)
add_executable(test_hil_controller_escs test_hil_controller_escs.cpp)
target_link_libraries(test_hil_controller_escs PRIVATE adrc_hil_process_support
                      nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(test_hil_controller_escs PRIVATE
  HIL_CONTROLLER_EXE="$<TARGET_FILE:hil-controller>" HIL_PLANT_EXE="$<TARGET_FILE:hil-plant>"
  DRONECAN_TEST_NODE="$<TARGET_FILE:dronecan_test_node>"
  ADRC_PYTHON3="/usr/bin/python3"
  PYTHON_ALLOCATEE="${PROJECT_SOURCE_DIR}/tests/apps/hil-can/python_allocatee.py")
add_dependencies(test_hil_controller_escs hil-controller hil-plant dronecan_test_node)
adrc_target_defaults(test_hil_controller_escs)
adrc_gtest(test_hil_controller_escs LABELS vcan process PROPERTIES RUN_SERIAL TRUE TIMEOUT 240)

# hil-controller's ESC side in esc actuation (labels vcan, dds, process): the preflight from the
# mixer against dronecan_test_node ESCs, lockstep with hil-plant's ESCs in both start orders, an
# ESC going silent while armed (event, failsafe), esc.csv and EscStatus over DDS (hil-telemetry).
add_executable(test_hil_controller_esc_telemetry test_hil_controller_esc_telemetry.cpp)
target_link_libraries(test_hil_controller_esc_telemetry PRIVATE adrc_hil_process_support
                      adrc_dds_test_support hil_log nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(test_hil_controller_esc_telemetry PRIVATE
  HIL_CONTROLLER_EXE="$<TARGET_FILE:hil-controller>" HIL_PLANT_EXE="$<TARGET_FILE:hil-plant>"
  HIL_TELEMETRY_EXE="$<TARGET_FILE:hil-telemetry>"
  DRONECAN_TEST_NODE="$<TARGET_FILE:dronecan_test_node>")
add_dependencies(test_hil_controller_esc_telemetry hil-controller hil-plant hil-telemetry
                 dronecan_test_node)
adrc_target_defaults(test_hil_controller_esc_telemetry)
adrc_gtest(test_hil_controller_esc_telemetry LABELS vcan dds process
           PROPERTIES RUN_SERIAL TRUE TIMEOUT 600)
