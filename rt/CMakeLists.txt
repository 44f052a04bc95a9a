# rt: real-time support (threads, periodic and event timers, latency statistics, lock-free
# hand-offs). Linux only (pthread, clock_nanosleep, mlockall). See docs/rt.md.
add_library(rt STATIC
  deadline.cpp
  event_timer.cpp
  latency_histogram.cpp
  memory_lock.cpp
  periodic_timer.cpp
  rt_setup_report.cpp
  rt_thread.cpp
  stop_signals.cpp)
target_include_directories(rt PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rt PUBLIC Threads::Threads adrc_common)
adrc_target_defaults(rt)
# Not "librt.a": that name belongs to the C library's librt, which -lrt would pick up.
set_target_properties(rt PROPERTIES OUTPUT_NAME adrc_rt)

# Allocation counting (replaces global operator new/delete): linked only into the programs and
# tests that count allocations, never implied by `rt`.
add_library(rt_alloc_counter STATIC alloc_counter.cpp)
target_include_directories(rt_alloc_counter PUBLIC ${PROJECT_SOURCE_DIR})
adrc_target_defaults(rt_alloc_counter)
if(ADRC_SANITIZE MATCHES "thread")
  target_compile_definitions(rt_alloc_counter PRIVATE ADRC_ALLOC_COUNTER_SANITIZER_HOOKS
                                                      ADRC_ALLOC_COUNTER_TSAN)
elseif(ADRC_SANITIZE)
  target_compile_definitions(rt_alloc_counter PRIVATE ADRC_ALLOC_COUNTER_SANITIZER_HOOKS)
endif()
