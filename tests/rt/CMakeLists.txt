# tests for rt/
#   test_rt_unit     pure logic: histogram, queue and mailbox on one thread, timer arithmetic
#   test_rt_threads  two-thread stress of the hand-offs, RtThread, stop signals (also under TSan)
#   test_rt_timing   real sleeps against the clock (not under sanitizers)
#   test_rt_refusal  a child process without privileges: the fallback and its report
function(adrc_rt_test name labels)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE rt adrc_alloc_counter GTest::gtest_main)
  adrc_target_defaults(${name})
  adrc_gtest(${name} LABELS ${labels})
endfunction()

adrc_rt_test(test_rt_unit unit
  test_latency_histogram.cpp test_mailbox.cpp test_setup_report.cpp test_spsc_queue.cpp
  test_timers.cpp)
adrc_rt_test(test_rt_threads threads test_handoff_stress.cpp test_rt_thread.cpp
  test_stop_signals.cpp)
adrc_rt_test(test_rt_timing nosan test_timer_timing.cpp)
adrc_rt_test(test_rt_refusal unit test_rt_refusal.cpp)

# The rt-latency program, run as a process.
add_executable(test_rt_latency_tool test_rt_latency_tool.cpp)
target_link_libraries(test_rt_latency_tool PRIVATE adrc_test_process GTest::gtest_main)
target_compile_definitions(test_rt_latency_tool
  PRIVATE ADRC_RT_LATENCY_PATH="$<TARGET_FILE:rt-latency>")
add_dependencies(test_rt_latency_tool rt-latency)
adrc_target_defaults(test_rt_latency_tool)
adrc_gtest(test_rt_latency_tool LABELS process)
