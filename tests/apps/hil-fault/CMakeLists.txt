# hil-fault as a real process.
#   test_hil_fault_usage  --help, bad options and plans (exit 2, one clear line), --check's plan
#                         reads back (label process: no bus)
#   test_hil_fault_vcan   between two vcan buses (ADRC_CAN_IFACES, default "vcan0 vcan1"): every
#                         fault class seen end to end by real sockets on both sides, the summary's
#                         counters against what arrived, shutdown on signals and on a bus going
#                         down (labels vcan, process; scripts/test boots the sandbox with both)
find_package(nlohmann_json 3.10 REQUIRED)

add_executable(test_hil_fault_usage test_hil_fault_usage.cpp)
target_link_libraries(test_hil_fault_usage PRIVATE adrc_test_process sim nlohmann_json::nlohmann_json
                                                   GTest::gmock GTest::gtest_main)
target_compile_definitions(test_hil_fault_usage PRIVATE HIL_FAULT_EXE="$<TARGET_FILE:hil-fault>"
                           ADRC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_hil_fault_usage hil-fault)
adrc_target_defaults(test_hil_fault_usage)
adrc_gtest(test_hil_fault_usage LABELS process)

add_executable(test_hil_fault_vcan test_hil_fault_vcan.cpp)
target_link_libraries(test_hil_fault_vcan PRIVATE adrc_can_test_support rt nlohmann_json::nlohmann_json
                                                  GTest::gtest_main)
target_compile_definitions(test_hil_fault_vcan PRIVATE HIL_FAULT_EXE="$<TARGET_FILE:hil-fault>")
add_dependencies(test_hil_fault_vcan hil-fault)
adrc_target_defaults(test_hil_fault_vcan)
adrc_gtest(test_hil_fault_vcan LABELS vcan process PROPERTIES RUN_SERIAL TRUE TIMEOUT 120)
