# bench/hil: the HIL bench's measurement programs (can_echo, can_rtt; scripts/bench-hil), and
# bench/dds: adrc-bridge-publisher (scripts/bench-dds; the DDS Security tests use it as the
# controller's DDS side). Plain programs, always built: tests use them.
add_subdirectory(hil)
add_subdirectory(dds)

# Google Benchmark programs, one folder per library (bench/<folder>/), each with a smoke test.
# Off with -DADRC_BUILD_BENCHMARKS=OFF (the sanitizer builds do that).
if(ADRC_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  # A ctest entry (label `bench`) that runs every benchmark of <target> once, briefly: it proves
  # they build and run, not how fast (the figures come from a real run, docs/results.md).
  function(adrc_bench_smoke_test target)
    add_test(NAME ${target}.smoke COMMAND ${target} --benchmark_min_time=0.001)
    set_tests_properties(${target}.smoke PROPERTIES LABELS bench)
  endfunction()
  adrc_add_subdirectories(EXCEPT hil dds)
  if(TARGET bench_rt)
    adrc_bench_smoke_test(bench_rt)
  endif()
endif()
