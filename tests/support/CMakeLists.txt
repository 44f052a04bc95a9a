# Shared test helpers.
# adrc_alloc_counter: counts heap allocations per thread (rt/alloc_counter.hpp), plus the
# ADRC_SKIP_WITHOUT_ALLOC_COUNTING() macro for GoogleTest bodies.
add_library(adrc_alloc_counter INTERFACE)
target_include_directories(adrc_alloc_counter INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(adrc_alloc_counter INTERFACE rt_alloc_counter)

# A self-test, so that a counter that counts nothing cannot hide a real allocation.
add_executable(test_alloc_counter test_alloc_counter.cpp)
target_link_libraries(test_alloc_counter PRIVATE adrc_alloc_counter GTest::gtest_main)
adrc_target_defaults(test_alloc_counter)
adrc_gtest(test_alloc_counter LABELS unit threads)

# adrc_test_process: run_process() for the tests that start programs (label `process`).
add_library(adrc_test_process INTERFACE)
target_include_directories(adrc_test_process INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
