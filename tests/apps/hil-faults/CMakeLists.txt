# Issue 12's faults against the real programs on vcan (labels vcan, process): replayed stale IMU
# frames, a second node with the controller's ID and a second bench, a SIGKILLed controller's
# log, a log on a full file system.
add_executable(test_hil_faults test_hil_faults.cpp)
target_link_libraries(test_hil_faults PRIVATE adrc_hil_process_support GTest::gtest_main)
target_compile_definitions(test_hil_faults PRIVATE
  HIL_CONTROLLER_EXE="$<TARGET_FILE:hil-controller>" HIL_PLANT_EXE="$<TARGET_FILE:hil-plant>"
  HIL_RUN_EXE="$<TARGET_FILE:hil-run>")
add_dependencies(test_hil_faults hil-controller hil-plant hil-run)
adrc_target_defaults(test_hil_faults)
adrc_gtest(test_hil_faults LABELS vcan process PROPERTIES RUN_SERIAL TRUE TIMEOUT 600)
