# The DDS bridge (hil/bridge): conversions and options; its threads in one process; the real
# processes with DDS on vcan; start-up and options without a bus.
add_executable(test_hil_bridge test_dds_bridge.cpp)
target_link_libraries(test_hil_bridge PRIVATE hil_bridge GTest::gtest_main)
adrc_target_defaults(test_hil_bridge)
adrc_gtest(test_hil_bridge LABELS unit)

add_executable(test_hil_bridge_threads test_dds_node.cpp)
target_link_libraries(test_hil_bridge_threads PRIVATE hil_bridge adrc_dds_test_support
                                                      GTest::gtest_main)
adrc_target_defaults(test_hil_bridge_threads)
adrc_gtest(test_hil_bridge_threads LABELS dds threads)

# hil-controller with a test seam that stalls its DDS writer once (the shipped program has none).
add_executable(hil-controller-stalling stalling_controller.cpp)
target_link_libraries(hil-controller-stalling PRIVATE hil_process)
adrc_target_defaults(hil-controller-stalling)

add_executable(test_hil_dds_processes test_dds_processes.cpp)
target_link_libraries(test_hil_dds_processes PRIVATE adrc_hil_process_support adrc_dds_test_support
                                                     GTest::gtest_main)
target_compile_definitions(test_hil_dds_processes PRIVATE
  HIL_CONTROLLER_EXE="$<TARGET_FILE:hil-controller>" HIL_PLANT_EXE="$<TARGET_FILE:hil-plant>"
  HIL_REFERENCE_EXE="$<TARGET_FILE:hil-reference>" HIL_TELEMETRY_EXE="$<TARGET_FILE:hil-telemetry>"
  HIL_CONTROLLER_STALLING_EXE="$<TARGET_FILE:hil-controller-stalling>")
add_dependencies(test_hil_dds_processes hil-controller hil-plant hil-reference hil-telemetry
                 hil-controller-stalling)
adrc_target_defaults(test_hil_dds_processes)
adrc_gtest(test_hil_dds_processes LABELS vcan dds process PROPERTIES RUN_SERIAL TRUE TIMEOUT 900)

add_executable(test_hil_dds_usage test_dds_usage.cpp)
target_link_libraries(test_hil_dds_usage PRIVATE adrc_dds_test_support GTest::gtest_main)
target_compile_definitions(test_hil_dds_usage PRIVATE ADRC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  HIL_CONTROLLER_EXE="$<TARGET_FILE:hil-controller>" HIL_PLANT_EXE="$<TARGET_FILE:hil-plant>")
add_dependencies(test_hil_dds_usage hil-controller hil-plant)
adrc_target_defaults(test_hil_dds_usage)
adrc_gtest(test_hil_dds_usage LABELS dds process)
