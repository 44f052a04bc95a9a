# tests for bench/hil (the HIL bench's measurement tools)
#   test_bench_hil_unit   response matching (label unit;bench)
#   test_bench_hil_cli    can_echo / can_rtt command lines, no bus (label process;bench)
#   test_bench_hil_tools  can_echo and can_rtt on a vcan bus, short runs (label vcan;bench;nosan)
#   bench_report_parsing  bench/hil/bench_report.py on synthetic outputs (label unit;bench)
find_package(nlohmann_json 3.10 REQUIRED)
set(_adrc_bench_tools
  ADRC_CAN_ECHO_PATH="$<TARGET_FILE:can_echo>" ADRC_CAN_RTT_PATH="$<TARGET_FILE:can_rtt>")

add_executable(test_bench_hil_unit test_response_matcher.cpp)
target_link_libraries(test_bench_hil_unit PRIVATE bench_hil adrc_alloc_counter GTest::gtest_main)
adrc_target_defaults(test_bench_hil_unit)
adrc_gtest(test_bench_hil_unit LABELS unit bench)

add_executable(test_bench_hil_cli test_hil_bench_cli.cpp)
target_link_libraries(test_bench_hil_cli PRIVATE adrc_can_test_support GTest::gtest_main)
target_compile_definitions(test_bench_hil_cli PRIVATE ${_adrc_bench_tools})
add_dependencies(test_bench_hil_cli can_echo can_rtt)
adrc_target_defaults(test_bench_hil_cli)
adrc_gtest(test_bench_hil_cli LABELS process bench)

add_executable(test_bench_hil_tools test_hil_bench_tools.cpp)
target_link_libraries(test_bench_hil_tools PRIVATE adrc_can_test_support nlohmann_json::nlohmann_json
  GTest::gtest_main)
target_compile_definitions(test_bench_hil_tools PRIVATE ${_adrc_bench_tools})
add_dependencies(test_bench_hil_tools can_echo can_rtt)
adrc_target_defaults(test_bench_hil_tools)
adrc_gtest(test_bench_hil_tools LABELS vcan bench nosan)

# bench/hil/bench_report.py (what scripts/bench-hil reports) on synthetic raw outputs.
add_test(NAME bench_report_parsing
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_bench_report.py
          ${PROJECT_SOURCE_DIR}/bench/hil/bench_report.py)
set_tests_properties(bench_report_parsing PROPERTIES LABELS "unit;bench")
