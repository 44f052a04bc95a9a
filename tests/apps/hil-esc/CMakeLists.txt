# hil-esc on a vcan bus, as real processes (label vcan: through scripts/vcan-sandbox): four ESCs
# allocated by `hil-can dna`, commanded and reporting; `hil-can nodes`, `param`, `--save`,
# `restart` against them; the command timeout and disarm.
find_package(nlohmann_json 3.10 REQUIRED)
add_executable(test_hil_esc_vcan test_hil_esc_vcan.cpp)
target_link_libraries(test_hil_esc_vcan PRIVATE adrc_can_test_support adrc_test_process
                      nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(test_hil_esc_vcan PRIVATE
  HIL_CAN_EXE="$<TARGET_FILE:hil-can>"
  HIL_ESC_EXE="$<TARGET_FILE:hil-esc>")
add_dependencies(test_hil_esc_vcan hil-can hil-esc)
adrc_target_defaults(test_hil_esc_vcan)
adrc_gtest(test_hil_esc_vcan LABELS vcan process PROPERTIES TIMEOUT 180)

# The ESC node's motor model and parameter table without a bus (label unit).
add_executable(test_hil_esc test_hil_esc.cpp)
target_link_libraries(test_hil_esc PRIVATE hil_esc GTest::gtest_main)
target_compile_definitions(test_hil_esc PRIVATE ADRC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
adrc_target_defaults(test_hil_esc)
adrc_gtest(test_hil_esc LABELS unit)
