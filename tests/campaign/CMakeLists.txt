# tests for campaign/ (label unit) and hil-campaign as a process with GNU parallel (label process).
add_executable(test_campaign test_campaign.cpp)
target_include_directories(test_campaign PRIVATE ${PROJECT_SOURCE_DIR}/tests/sim)
target_link_libraries(test_campaign PRIVATE campaign GTest::gmock GTest::gtest_main)
target_compile_definitions(test_campaign PRIVATE ADRC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
adrc_target_defaults(test_campaign)
adrc_gtest(test_campaign LABELS unit)

add_executable(test_hil_campaign_process test_hil_campaign_process.cpp)
target_include_directories(test_hil_campaign_process PRIVATE ${PROJECT_SOURCE_DIR}/tests/sim)
target_link_libraries(test_hil_campaign_process PRIVATE adrc_test_process GTest::gmock
                                                        GTest::gtest_main)
target_compile_definitions(test_hil_campaign_process PRIVATE
  ADRC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  ADRC_HIL_CAMPAIGN_PATH="$<TARGET_FILE:hil-campaign>")
add_dependencies(test_hil_campaign_process hil-campaign)
adrc_target_defaults(test_hil_campaign_process)
adrc_gtest(test_hil_campaign_process LABELS process)
