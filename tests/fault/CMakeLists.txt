# tests for fault/ (pure: label unit)
#   test_fault_unit   plan validation, matching, corruption, the injector's faults one by one and
#                     together: statistics within bounds, order, windows, conservation of frames,
#                     determinism, no allocation on the RT path
add_executable(test_fault_unit test_plan.cpp test_corrupt.cpp test_injector.cpp
                               test_injector_statistics.cpp)
target_link_libraries(test_fault_unit PRIVATE fault adrc_alloc_counter GTest::gtest_main)
adrc_target_defaults(test_fault_unit)
adrc_gtest(test_fault_unit LABELS unit)
