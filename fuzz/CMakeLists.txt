# fuzz: libFuzzer targets (clang, ADRC_BUILD_FUZZERS=ON, as scripts/test does in its ASan + UBSan
# build; scripts/fuzz runs them at scale).
#   fuzz_reassembler      DroneCAN reception: any frame sequence -> reassembler -> decoders
#                         (messages, services for one node, anonymous frames)
#   fuzz_dronecan_codec   DSDL payload decoders (bench messages, uavcan.protocol types and
#                         services), float16, bit codec, transport and anonymous round trips
#   fuzz_dronecan_nodes   node-ID allocator, allocatee, service client and server: any events
#   fuzz_bench_frames     bench frame decoders (+ re-encode fixed point, IMU pairing)
#   fuzz_candump_parse    candump text parser (+ format/parse round trip)
#   fuzz_scenario_loader  scenario files (sim/scenario) with --set overrides, and their faults:
#   fuzz_fault_plan       fault plans (sim/fault_plan_yaml) and the injector (fault/) running them
#   fuzz_reference_gate   AttitudeReference validation (dds/reference_validation)
# Every build replays the committed findings (fuzz/regression/<target>/, one file per finding,
# kept forever) and the seeds: with the fuzzer itself where fuzzers are built (ctest
# fuzz_regression_<target>, label fuzz), else with a plain driver (fuzz_replay_<target>, label
# unit). Fuzz builds also run each target briefly from its seeds (ctest fuzz_<target>).
set(ADRC_FUZZ_TARGETS reassembler dronecan_codec dronecan_nodes bench_frames candump_parse)
set(ADRC_FUZZ_CONFIG_TARGETS scenario_loader fault_plan reference_gate)
set(ADRC_FUZZ_SMOKE_RUNS 20000 CACHE STRING "libFuzzer -runs of each ctest fuzz smoke test")

set(_seeds ${CMAKE_CURRENT_BINARY_DIR}/seeds)
set(_regression ${CMAKE_CURRENT_SOURCE_DIR}/regression)
if(ADRC_BUILD_FUZZERS)
  set(_label fuzz)
else()
  set(_label unit)
endif()

# Seeds: the protocol's reference frames (make_seeds) and the shipped configuration files and
# reference samples (make_config_seeds).
add_executable(fuzz_make_seeds make_seeds.cpp)
target_include_directories(fuzz_make_seeds PRIVATE ${PROJECT_SOURCE_DIR}/tests/can
                                                   ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fuzz_make_seeds PRIVATE can)
adrc_target_defaults(fuzz_make_seeds)
add_executable(fuzz_make_config_seeds make_config_seeds.cpp)
target_link_libraries(fuzz_make_config_seeds PRIVATE sim dds)
adrc_target_defaults(fuzz_make_config_seeds)
add_test(NAME fuzz_make_seeds COMMAND fuzz_make_seeds ${_seeds})
add_test(NAME fuzz_make_config_seeds
  COMMAND fuzz_make_config_seeds ${_seeds} ${PROJECT_SOURCE_DIR})
set_tests_properties(fuzz_make_seeds fuzz_make_config_seeds PROPERTIES
  LABELS "${_label}" FIXTURES_SETUP fuzz_seeds)

# The lines scripts/fuzz reads: "<target> <max_len> [dictionary]".
set(_target_list "")

# adrc_fuzz_target(<name> FUZZ_LIBS <libs> REPLAY_LIBS <libs> [SOURCES <extra>] [MAX_LEN n]
#                  [DICT file] [SMOKE_RUNS n])
function(adrc_fuzz_target name)
  cmake_parse_arguments(ARG "" "MAX_LEN;DICT;SMOKE_RUNS" "FUZZ_LIBS;REPLAY_LIBS;SOURCES" ${ARGN})
  if(NOT ARG_MAX_LEN)
    set(ARG_MAX_LEN 1024)
  endif()
  if(NOT ARG_SMOKE_RUNS)
    set(ARG_SMOKE_RUNS ${ADRC_FUZZ_SMOKE_RUNS})
  endif()
  set(_dict_arg "")
  if(ARG_DICT)
    set(_dict_arg -dict=${ARG_DICT})
  endif()
  file(MAKE_DIRECTORY ${_regression}/${name})
  if(ADRC_BUILD_FUZZERS)
    add_executable(fuzz_${name} fuzz_${name}.cpp ${ARG_SOURCES})
    target_include_directories(fuzz_${name} PRIVATE ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer-no-link)
    target_link_libraries(fuzz_${name} PRIVATE ${ARG_FUZZ_LIBS})
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    adrc_target_defaults(fuzz_${name})
    # New inputs go to a scratch corpus in the build tree; the seeds are only read.
    set(_corpus ${CMAKE_CURRENT_BINARY_DIR}/corpus-${name})
    file(MAKE_DIRECTORY ${_corpus})
    add_test(NAME fuzz_${name}
      COMMAND fuzz_${name} -runs=${ARG_SMOKE_RUNS} -seed=1 -max_len=${ARG_MAX_LEN} ${_dict_arg}
              ${_corpus} ${_seeds}/${name})
    set_tests_properties(fuzz_${name} PROPERTIES LABELS fuzz FIXTURES_REQUIRED fuzz_seeds
                                                 TIMEOUT 300)
    add_test(NAME fuzz_regression_${name}
      COMMAND fuzz_${name} -runs=0 ${_regression}/${name} ${_seeds}/${name})
  else()
    add_executable(fuzz_replay_${name} fuzz_${name}.cpp replay_main.cpp ${ARG_SOURCES})
    target_include_directories(fuzz_replay_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(fuzz_replay_${name} PRIVATE ${ARG_REPLAY_LIBS})
    adrc_target_defaults(fuzz_replay_${name})
    add_test(NAME fuzz_regression_${name}
      COMMAND fuzz_replay_${name} ${_regression}/${name} ${_seeds}/${name})
  endif()
  set_tests_properties(fuzz_regression_${name} PROPERTIES
    LABELS "${_label}" FIXTURES_REQUIRED fuzz_seeds TIMEOUT 300)
  set(_line "${name} ${ARG_MAX_LEN}")
  if(ARG_DICT)
    string(APPEND _line " ${ARG_DICT}")
  endif()
  set(_target_list "${_target_list}${_line}\n" PARENT_SCOPE)
endfunction()

if(ADRC_BUILD_FUZZERS)
  find_package(CycloneDDS REQUIRED)
  find_package(yaml-cpp REQUIRED)
  find_package(nlohmann_json 3 REQUIRED)
  # The code under test again, with coverage instrumentation for libFuzzer (the libraries
  # themselves stay as they are for the other tests).
  get_property(_protocol_sources GLOBAL PROPERTY ADRC_CAN_PROTOCOL_SOURCES)
  add_library(can_protocol_fuzz STATIC ${_protocol_sources})
  target_include_directories(can_protocol_fuzz PUBLIC ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(can_protocol_fuzz PUBLIC -fsanitize=fuzzer-no-link)
  target_link_libraries(can_protocol_fuzz PUBLIC adrc_common)  # ConfigError, require_range
  adrc_target_defaults(can_protocol_fuzz)

  get_property(_sim_sources GLOBAL PROPERTY ADRC_SIM_SOURCES)
  get_property(_fault_sources GLOBAL PROPERTY ADRC_FAULT_SOURCES)
  add_library(config_fuzz STATIC ${_sim_sources} ${_fault_sources})
  target_include_directories(config_fuzz PUBLIC ${PROJECT_SOURCE_DIR})
  target_compile_options(config_fuzz PUBLIC -fsanitize=fuzzer-no-link)
  target_link_libraries(config_fuzz PUBLIC can_protocol_fuzz control plant yaml-cpp
                                           nlohmann_json::nlohmann_json)
  adrc_target_defaults(config_fuzz)
endif()

foreach(_t ${ADRC_FUZZ_TARGETS})
  adrc_fuzz_target(${_t} FUZZ_LIBS can_protocol_fuzz REPLAY_LIBS can)
endforeach()
adrc_fuzz_target(scenario_loader FUZZ_LIBS config_fuzz REPLAY_LIBS sim
                 MAX_LEN 4096 DICT ${CMAKE_CURRENT_SOURCE_DIR}/yaml.dict SMOKE_RUNS 3000)
adrc_fuzz_target(fault_plan FUZZ_LIBS config_fuzz REPLAY_LIBS sim
                 MAX_LEN 4096 DICT ${CMAKE_CURRENT_SOURCE_DIR}/yaml.dict SMOKE_RUNS 3000)
# The gate's own source, instrumented, and the IDL types it reads (no DDS library code runs).
adrc_fuzz_target(reference_gate FUZZ_LIBS adrc_dds_idl adrc_common CycloneDDS::ddsc REPLAY_LIBS dds
                 SOURCES $<$<BOOL:${ADRC_BUILD_FUZZERS}>:${PROJECT_SOURCE_DIR}/dds/reference_validation.cpp>
                 MAX_LEN 512)
if(ADRC_BUILD_FUZZERS)
  target_include_directories(fuzz_reference_gate PRIVATE ${PROJECT_BINARY_DIR}/dds)
endif()
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/targets.txt "${_target_list}")
