# bench/hil: the HIL bench's measurement programs (can_echo, can_rtt; scripts/bench-hil). Plain
# programs, always built: their smoke tests are part of the test suite.
add_subdirectory(hil)

# Google Benchmark programs, one folder per library (bench/<folder>/). Off with
# -DADRC_BUILD_BENCHMARKS=OFF (the sanitizer builds do that).
if(ADRC_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  file(GLOB _adrc_bench_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
  list(SORT _adrc_bench_dirs)
  list(REMOVE_ITEM _adrc_bench_dirs ${CMAKE_CURRENT_SOURCE_DIR}/hil)
  foreach(_dir ${_adrc_bench_dirs})
    if(IS_DIRECTORY ${_dir} AND EXISTS ${_dir}/CMakeLists.txt)
      add_subdirectory(${_dir})
    endif()
  endforeach()
endif()
