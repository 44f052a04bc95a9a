# hil-can run as a real process (label process): decode of candump logs in both formats,
# usage errors, busload.
find_package(nlohmann_json 3.10 REQUIRED)
add_executable(test_hil_can test_hil_can.cpp)
target_link_libraries(test_hil_can PRIVATE can nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(test_hil_can PRIVATE HIL_CAN_EXE="$<TARGET_FILE:hil-can>")
add_dependencies(test_hil_can hil-can)
adrc_target_defaults(test_hil_can)
adrc_gtest(test_hil_can LABELS process)
target_include_directories(test_hil_can PRIVATE ${PROJECT_SOURCE_DIR}/tests/can)

# hil-can status on a vcan bus (label vcan: through scripts/vcan-sandbox where the kernel has none).
add_executable(test_hil_can_status_vcan test_hil_can_status_vcan.cpp)
target_link_libraries(test_hil_can_status_vcan PRIVATE adrc_can_test_support
                      nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(test_hil_can_status_vcan PRIVATE HIL_CAN_EXE="$<TARGET_FILE:hil-can>")
add_dependencies(test_hil_can_status_vcan hil-can)
adrc_target_defaults(test_hil_can_status_vcan)
adrc_gtest(test_hil_can_status_vcan LABELS vcan process)

# An ESC-like DroneCAN node (anonymous then allocated, parameters, save, restart, esc.Status)
# for the bus tests of hil-can's DroneCAN commands.
add_executable(dronecan_test_node dronecan_test_node.cpp)
target_link_libraries(dronecan_test_node PRIVATE can)
adrc_target_defaults(dronecan_test_node)

# hil-can dna / nodes / param / restart / esc-test on a vcan bus, against allocatees driven by the
# test, independent python-can allocatees (python_allocatee.py) and dronecan_test_node processes
# (label vcan).
add_executable(test_hil_can_dronecan_vcan test_hil_can_dronecan_vcan.cpp)
target_link_libraries(test_hil_can_dronecan_vcan PRIVATE adrc_can_test_support adrc_test_process
                      nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(test_hil_can_dronecan_vcan PRIVATE
  HIL_CAN_EXE="$<TARGET_FILE:hil-can>"
  DRONECAN_TEST_NODE="$<TARGET_FILE:dronecan_test_node>"
  ADRC_PYTHON3="/usr/bin/python3"
  PYTHON_ALLOCATEE="${CMAKE_CURRENT_SOURCE_DIR}/python_allocatee.py")
add_dependencies(test_hil_can_dronecan_vcan hil-can dronecan_test_node)
adrc_target_defaults(test_hil_can_dronecan_vcan)
adrc_gtest(test_hil_can_dronecan_vcan LABELS vcan process PROPERTIES TIMEOUT 120)

# The pure parts of the DroneCAN commands (node table, parameter text, events; label unit).
add_executable(test_hil_can_commands test_hil_can_commands.cpp)
target_link_libraries(test_hil_can_commands PRIVATE hil_can_cli GTest::gtest_main)
adrc_target_defaults(test_hil_can_commands)
adrc_gtest(test_hil_can_commands LABELS unit)
