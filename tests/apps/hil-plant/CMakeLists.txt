# hil-plant as a process with hil-controller on a vcan bus, candump observing (labels vcan,
# process).
add_executable(test_hil_plant test_hil_plant.cpp)
target_link_libraries(test_hil_plant PRIVATE adrc_hil_process_support GTest::gtest_main)
target_compile_definitions(test_hil_plant PRIVATE
  HIL_CONTROLLER_EXE="$<TARGET_FILE:hil-controller>" HIL_PLANT_EXE="$<TARGET_FILE:hil-plant>")
add_dependencies(test_hil_plant hil-controller hil-plant)
adrc_target_defaults(test_hil_plant)
adrc_gtest(test_hil_plant LABELS vcan process PROPERTIES RUN_SERIAL TRUE TIMEOUT 600)

# The plant's ESCs with real processes: ESC in the loop with four hil-esc nodes next to the
# emulated ESCs, an external ESC that stops, lockstep refused with external ones, emulated ones
# at 50 Hz of plant time in lockstep (labels vcan, process).
add_executable(test_hil_plant_escs test_hil_plant_escs.cpp)
target_link_libraries(test_hil_plant_escs PRIVATE adrc_hil_process_support GTest::gtest_main)
target_compile_definitions(test_hil_plant_escs PRIVATE
  HIL_CONTROLLER_EXE="$<TARGET_FILE:hil-controller>" HIL_PLANT_EXE="$<TARGET_FILE:hil-plant>"
  HIL_RUN_EXE="$<TARGET_FILE:hil-run>" HIL_ESC_EXE="$<TARGET_FILE:hil-esc>")
add_dependencies(test_hil_plant_escs hil-controller hil-plant hil-run hil-esc)
adrc_target_defaults(test_hil_plant_escs)
adrc_gtest(test_hil_plant_escs LABELS vcan process PROPERTIES RUN_SERIAL TRUE TIMEOUT 900)
