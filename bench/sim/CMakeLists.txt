# bench_sim: one controller step, one plant step, the whole paper scenario (wall time and
# real-time factor). Figures: docs/results.md.
add_executable(bench_sim bench_sim.cpp)
target_link_libraries(bench_sim PRIVATE sim benchmark::benchmark_main)
target_compile_definitions(bench_sim PRIVATE ADRC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
adrc_target_defaults(bench_sim)
adrc_bench_smoke_test(bench_sim)
