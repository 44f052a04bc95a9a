# The processes (hil/process): the loopback of both nodes built from a scenario against hil-sim;
# stop signals and child processes; the support shared by the process tests in tests/apps/hil-*.
add_executable(test_hil_process test_arming.cpp test_loopback.cpp)
target_link_libraries(test_hil_process PRIVATE hil_process adrc_hil_test_support GTest::gtest_main)
target_compile_definitions(test_hil_process PRIVATE ADRC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
adrc_target_defaults(test_hil_process)
adrc_gtest(test_hil_process LABELS unit)

add_executable(test_hil_process_threads test_process_plumbing.cpp)
target_link_libraries(test_hil_process_threads PRIVATE hil_process GTest::gtest_main)
adrc_target_defaults(test_hil_process_threads)
adrc_gtest(test_hil_process_threads LABELS unit threads)

# Program arguments, candump observer, logs: for the process tests in tests/apps/hil-* and bridge/.
add_library(adrc_hil_process_support STATIC process_support.cpp)
target_include_directories(adrc_hil_process_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(adrc_hil_process_support PUBLIC hil_process adrc_can_test_support GTest::gtest)
target_compile_definitions(adrc_hil_process_support PRIVATE ADRC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
adrc_target_defaults(adrc_hil_process_support)
