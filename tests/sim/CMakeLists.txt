# tests for sim/: scenario and fault plan loading, metrics, the CSV log and the offline loop (label unit), and
# the hil-sim program with scripts/plot_run.py as real processes (label process).
add_executable(test_sim test_fault_plan_yaml.cpp test_format_g9.cpp test_golden_runs.cpp test_log_row.cpp
                        test_metrics.cpp test_motor_observer.cpp test_scenario.cpp test_simulation.cpp)
target_link_libraries(test_sim PRIVATE sim adrc_alloc_counter GTest::gmock GTest::gtest_main)
target_compile_definitions(test_sim PRIVATE ADRC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
adrc_target_defaults(test_sim)
adrc_gtest(test_sim LABELS unit)

find_package(nlohmann_json 3 REQUIRED)
add_executable(test_hil_sim_process test_hil_sim_process.cpp)
target_link_libraries(test_hil_sim_process PRIVATE adrc_test_process nlohmann_json::nlohmann_json GTest::gmock
                                                   GTest::gtest_main)
target_compile_definitions(test_hil_sim_process PRIVATE
  ADRC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  ADRC_HIL_SIM_PATH="$<TARGET_FILE:hil-sim>"
  ADRC_PYTHON="/usr/bin/python3")
add_dependencies(test_hil_sim_process hil-sim)
adrc_target_defaults(test_hil_sim_process)
adrc_gtest(test_hil_sim_process LABELS process)
