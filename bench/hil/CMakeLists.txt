# HIL bench benchmark tools (docs/benchmarks.md, scripts/bench-hil). Built with or without Google
# Benchmark: they are plain programs.
#   can_echo       the baseline responder: plain C and SocketCAN, no project code
#   can_rtt        stimulus and measurement: IMU pairs out, answers timed by kernel timestamps
#   bench_hil      what can_rtt is made of that tests can reach (response matching)
add_executable(can_echo can_echo.c)
adrc_target_defaults(can_echo)

add_library(bench_hil STATIC response_matcher.cpp)
target_include_directories(bench_hil PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(bench_hil PUBLIC adrc_common)
adrc_target_defaults(bench_hil)

add_executable(can_rtt can_rtt.cpp)
target_link_libraries(can_rtt PRIVATE bench_hil can rt)
adrc_target_defaults(can_rtt)
