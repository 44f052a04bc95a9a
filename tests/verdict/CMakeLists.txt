# tests for verdict/: criteria of scenarios, their evaluation, bus metrics, JUnit XML (label unit).
add_executable(test_verdict test_verdict.cpp)
target_include_directories(test_verdict PRIVATE ${PROJECT_SOURCE_DIR}/tests/sim)
target_link_libraries(test_verdict PRIVATE verdict GTest::gmock GTest::gtest_main)
target_compile_definitions(test_verdict PRIVATE ADRC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
adrc_target_defaults(test_verdict)
adrc_gtest(test_verdict LABELS unit)
