# hil-controller as a process with hil-plant on a vcan bus, candump observing (labels vcan,
# process); its usage without a bus (process).
add_executable(test_hil_controller test_hil_controller.cpp)
target_link_libraries(test_hil_controller PRIVATE adrc_hil_process_support GTest::gtest_main)
target_compile_definitions(test_hil_controller PRIVATE
  HIL_CONTROLLER_EXE="$<TARGET_FILE:hil-controller>" HIL_PLANT_EXE="$<TARGET_FILE:hil-plant>")
add_dependencies(test_hil_controller hil-controller hil-plant)
adrc_target_defaults(test_hil_controller)
adrc_gtest(test_hil_controller LABELS vcan process PROPERTIES RUN_SERIAL TRUE TIMEOUT 600)
