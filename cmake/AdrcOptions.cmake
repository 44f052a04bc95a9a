# Project-wide build options: warnings, sanitizers, fuzzers.
option(ADRC_WERROR "Treat warnings as errors" ON)
set(ADRC_SANITIZE "" CACHE STRING "Sanitizers: empty, 'address,undefined' or 'thread'")
option(ADRC_BUILD_BENCHMARKS "Build Google Benchmark programs" ON)
option(ADRC_BUILD_FUZZERS "Build libFuzzer targets (clang only)" OFF)

# Every project target calls adrc_target_defaults(<target>).
function(adrc_target_defaults target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  if(ADRC_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

if(ADRC_SANITIZE)
  add_compile_options(-fsanitize=${ADRC_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${ADRC_SANITIZE})
endif()

if(ADRC_BUILD_FUZZERS AND NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "ADRC_BUILD_FUZZERS needs clang (libFuzzer): configure with CXX=clang++ CC=clang")
endif()

# adrc_add_subdirectories(): add_subdirectory() for every folder below the current one that has a
# CMakeLists.txt, in name order (apps/<program>/, tests/apps/<program>/, bench/<folder>/), but
# those named after EXCEPT.
function(adrc_add_subdirectories)
  cmake_parse_arguments(_arg "" "" "EXCEPT" ${ARGN})
  file(GLOB _dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
  list(SORT _dirs)
  foreach(_dir IN LISTS _dirs)
    get_filename_component(_name ${_dir} NAME)
    if(_name IN_LIST _arg_EXCEPT)
      continue()
    endif()
    if(IS_DIRECTORY ${_dir} AND EXISTS ${_dir}/CMakeLists.txt)
      add_subdirectory(${_dir})
    endif()
  endforeach()
endfunction()
