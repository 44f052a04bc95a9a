# The RT loops of both nodes over a vcan bus, in one process (hil/loop).
add_executable(test_hil_loops_vcan test_loops_vcan.cpp)
target_link_libraries(test_hil_loops_vcan PRIVATE hil_loop adrc_hil_test_support
                                                  adrc_can_test_support GTest::gtest_main)
adrc_target_defaults(test_hil_loops_vcan)
adrc_gtest(test_hil_loops_vcan LABELS vcan PROPERTIES RUN_SERIAL TRUE)
