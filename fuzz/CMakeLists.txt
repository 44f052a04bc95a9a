# fuzz: libFuzzer targets for every decoder of the CAN protocol core (clang only, built when
# ADRC_BUILD_FUZZERS=ON, as scripts/test does in its ASan + UBSan build).
#   fuzz_reassembler      DroneCAN reception: any frame sequence -> reassembler -> decoders
#                         (messages, services for one node, anonymous frames)
#   fuzz_dronecan_codec   DSDL payload decoders (bench messages, uavcan.protocol types and
#                         services), float16, bit codec, transport and anonymous round trips
#   fuzz_dronecan_nodes   node-ID allocator, allocatee, service client and server: any events
#   fuzz_bench_frames     bench frame decoders (+ re-encode fixed point, IMU pairing)
#   fuzz_candump_parse    candump text parser (+ format/parse round trip)
# Each is registered as a short ctest smoke run (label fuzz) on seeds made from the reference
# frames (fuzz_make_seeds); scripts/fuzz [SECONDS] runs each for longer.
if(NOT ADRC_BUILD_FUZZERS)
  return()
endif()

set(ADRC_FUZZ_TARGETS reassembler dronecan_codec dronecan_nodes bench_frames candump_parse)
set(ADRC_FUZZ_SMOKE_RUNS 20000 CACHE STRING "libFuzzer -runs of each ctest fuzz smoke test")

# The protocol core again, with coverage instrumentation for libFuzzer (the `can` target itself
# stays as it is for the other tests).
get_property(_adrc_protocol_sources GLOBAL PROPERTY ADRC_CAN_PROTOCOL_SOURCES)
add_library(can_protocol_fuzz STATIC ${_adrc_protocol_sources})
target_include_directories(can_protocol_fuzz PUBLIC ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(can_protocol_fuzz PUBLIC -fsanitize=fuzzer-no-link)
target_link_libraries(can_protocol_fuzz PUBLIC adrc_common)  # ConfigError, require_range
adrc_target_defaults(can_protocol_fuzz)

add_executable(fuzz_make_seeds make_seeds.cpp)
target_include_directories(fuzz_make_seeds PRIVATE ${PROJECT_SOURCE_DIR}/tests/can
                                                   ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fuzz_make_seeds PRIVATE can)
adrc_target_defaults(fuzz_make_seeds)

set(_seeds ${CMAKE_CURRENT_BINARY_DIR}/seeds)
add_test(NAME fuzz_make_seeds COMMAND fuzz_make_seeds ${_seeds})
set_tests_properties(fuzz_make_seeds PROPERTIES LABELS fuzz FIXTURES_SETUP fuzz_seeds)

foreach(_t ${ADRC_FUZZ_TARGETS})
  add_executable(fuzz_${_t} fuzz_${_t}.cpp)
  target_link_libraries(fuzz_${_t} PRIVATE can_protocol_fuzz)
  target_link_options(fuzz_${_t} PRIVATE -fsanitize=fuzzer)
  adrc_target_defaults(fuzz_${_t})
  # New inputs go to a scratch corpus in the build tree; the seeds are only read.
  set(_corpus ${CMAKE_CURRENT_BINARY_DIR}/corpus-${_t})
  file(MAKE_DIRECTORY ${_corpus})
  add_test(NAME fuzz_${_t}
    COMMAND fuzz_${_t} -runs=${ADRC_FUZZ_SMOKE_RUNS} -seed=1 -max_len=1024 ${_corpus} ${_seeds}/${_t})
  set_tests_properties(fuzz_${_t} PROPERTIES LABELS fuzz FIXTURES_REQUIRED fuzz_seeds TIMEOUT 300)
endforeach()
