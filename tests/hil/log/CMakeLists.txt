# The logs (hil/log): CSV round trip of random records; the log thread across threads.
add_executable(test_hil_log test_csv.cpp)
target_link_libraries(test_hil_log PRIVATE hil_log GTest::gtest_main)
adrc_target_defaults(test_hil_log)
adrc_gtest(test_hil_log LABELS unit)

add_executable(test_hil_log_threads test_record_log.cpp)
target_link_libraries(test_hil_log_threads PRIVATE hil_log GTest::gtest_main)
adrc_target_defaults(test_hil_log_threads)
adrc_gtest(test_hil_log_threads LABELS unit threads)
