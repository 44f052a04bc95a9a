# hil-run with the real hil-plant and hil-controller on a vcan bus (labels vcan, process), and its
# usage without a bus (process). Run the vcan ones through scripts/vcan-sandbox.
add_executable(test_hil_run test_hil_run.cpp)
target_link_libraries(test_hil_run PRIVATE adrc_hil_process_support GTest::gtest_main)
target_compile_definitions(test_hil_run PRIVATE HIL_RUN_EXE="$<TARGET_FILE:hil-run>"
                                                HIL_SIM_EXE="$<TARGET_FILE:hil-sim>"
                                                ADRC_BINARY_DIR="${PROJECT_BINARY_DIR}")
add_dependencies(test_hil_run hil-run hil-plant hil-controller hil-sim)
adrc_target_defaults(test_hil_run)
adrc_gtest(test_hil_run LABELS vcan process PROPERTIES RUN_SERIAL TRUE TIMEOUT 1800)

add_executable(test_hil_run_usage test_hil_run_usage.cpp)
target_link_libraries(test_hil_run_usage PRIVATE adrc_hil_process_support GTest::gtest_main)
target_compile_definitions(test_hil_run_usage PRIVATE HIL_RUN_EXE="$<TARGET_FILE:hil-run>"
                                                      ADRC_BINARY_DIR="${PROJECT_BINARY_DIR}")
add_dependencies(test_hil_run_usage hil-run hil-plant hil-controller)
adrc_target_defaults(test_hil_run_usage)
adrc_gtest(test_hil_run_usage LABELS process)

# The observer that knows the motors, over the bus: paper-esc-fast.yaml in lockstep against
# hil-sim and the torque-actuated bound (labels vcan, process).
add_executable(test_hil_run_motor_observer test_hil_run_motor_observer.cpp)
target_link_libraries(test_hil_run_motor_observer PRIVATE adrc_hil_process_support
                                                          GTest::gtest_main)
target_compile_definitions(test_hil_run_motor_observer PRIVATE HIL_RUN_EXE="$<TARGET_FILE:hil-run>"
                                                               HIL_SIM_EXE="$<TARGET_FILE:hil-sim>"
                                                               ADRC_BINARY_DIR="${PROJECT_BINARY_DIR}")
add_dependencies(test_hil_run_motor_observer hil-run hil-plant hil-controller hil-sim)
adrc_target_defaults(test_hil_run_motor_observer)
adrc_gtest(test_hil_run_motor_observer LABELS vcan process PROPERTIES RUN_SERIAL TRUE TIMEOUT 1200)

# hil-run with a scenario's bus faults: hil-fault between two vcan buses (ADRC_CAN_IFACES).
add_executable(test_hil_run_faults test_hil_run_faults.cpp)
target_link_libraries(test_hil_run_faults PRIVATE adrc_hil_process_support GTest::gtest_main)
target_compile_definitions(test_hil_run_faults PRIVATE HIL_RUN_EXE="$<TARGET_FILE:hil-run>")
add_dependencies(test_hil_run_faults hil-run hil-plant hil-controller hil-fault)
adrc_target_defaults(test_hil_run_faults)
adrc_gtest(test_hil_run_faults LABELS vcan process PROPERTIES RUN_SERIAL TRUE TIMEOUT 600)
