# Tests of dds/, hil-telemetry and hil-reference.
#   test_dds_unit             pure helpers, validation table                   unit
#   test_dds_entities         RAII wrappers with real participants              dds
#   test_dds_threads          waitset + guard condition across threads          dds;threads
#   test_dds_alloc            no operator new in write/take                     dds;nosan
#   test_dds_process          programs as processes (record, liveliness, ...)   dds;process
#   test_dds_idl_only         a subscriber built only from the IDL              dds;process
#   test_dds_security         DDS Security: roles, bad credentials, capture     dds;process
# Every DDS test uses dds/config/cyclonedds-loopback.xml (set in dds_test_support.cpp) and its
# own domain + topic prefix, so they run in parallel and on hosts without multicast on lo.

add_library(adrc_dds_test_support STATIC dds_test_support.cpp)
target_link_libraries(adrc_dds_test_support PUBLIC dds GTest::gtest)
target_include_directories(adrc_dds_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(adrc_dds_test_support
                           PRIVATE ADRC_DDS_LOOPBACK_CONFIG="${ADRC_DDS_LOOPBACK_CONFIG}")
adrc_target_defaults(adrc_dds_test_support)

# The stand-in for the controller: publishes Telemetry (+ PlantTruth, BenchStatus) at a rate.
add_executable(adrc-test-publisher telemetry_publisher.cpp)
target_link_libraries(adrc-test-publisher PRIVATE dds)
adrc_target_defaults(adrc-test-publisher)

function(adrc_dds_test name labels)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE adrc_dds_test_support adrc_alloc_counter control
                                        GTest::gtest_main)
  adrc_target_defaults(${name})
  adrc_gtest(${name} LABELS ${labels})
endfunction()

adrc_dds_test(test_dds_unit unit test_reference_validation.cpp test_tool_helpers.cpp)
adrc_dds_test(test_dds_entities dds test_entities.cpp)
adrc_dds_test(test_dds_threads "dds;threads" test_entities_threads.cpp)
adrc_dds_test(test_dds_alloc "dds;nosan" test_entities_alloc.cpp)

adrc_dds_test(test_dds_process "dds;process" test_dds_process.cpp)
add_dependencies(test_dds_process hil-telemetry hil-reference adrc-test-publisher)
target_compile_definitions(test_dds_process PRIVATE
  ADRC_TEST_PUBLISHER="$<TARGET_FILE:adrc-test-publisher>"
  ADRC_HIL_TELEMETRY="$<TARGET_FILE:hil-telemetry>"
  ADRC_HIL_REFERENCE="$<TARGET_FILE:hil-reference>")

# DDS Security: the credentials are made once per build tree, at build time on the host
# (openssl takes seconds here and minutes inside User-Mode Linux, where every exec is slow), and
# remade when the scripts change; every case of test_dds_security(_vcan) uses them.
set(_security_dir ${CMAKE_CURRENT_BINARY_DIR}/security_credentials)
add_custom_command(
  OUTPUT ${_security_dir}/stamp
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/make_test_credentials.sh
          ${PROJECT_SOURCE_DIR}/scripts/dds-security ${_security_dir}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/make_test_credentials.sh
          ${PROJECT_SOURCE_DIR}/scripts/dds-security
  COMMENT "DDS Security test credentials (scripts/dds-security)" VERBATIM)
add_custom_target(adrc_security_credentials DEPENDS ${_security_dir}/stamp)

# The IDL-only subscriber is a separate CMake project: the fixture test configures and builds
# it with nothing but Cyclone DDS and dds/idl, then test_dds_idl_only runs it.
set(_idl_only_bin ${CMAKE_CURRENT_BINARY_DIR}/idl_only_subscriber)
add_test(NAME dds.idl_only_subscriber.build
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/idl_only_subscriber
                 -DBINARY_DIR=${_idl_only_bin} -DIDL_DIR=${ADRC_DDS_IDL_DIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/build_idl_only_subscriber.cmake)
set_tests_properties(dds.idl_only_subscriber.build PROPERTIES
                     LABELS "dds" FIXTURES_SETUP adrc_idl_only_subscriber TIMEOUT 300)
add_executable(test_dds_idl_only test_idl_only_subscriber.cpp)
target_link_libraries(test_dds_idl_only PRIVATE adrc_dds_test_support GTest::gtest_main)
target_compile_definitions(test_dds_idl_only PRIVATE
  ADRC_TEST_PUBLISHER="$<TARGET_FILE:adrc-test-publisher>"
  ADRC_IDL_ONLY_SUBSCRIBER="${_idl_only_bin}/telemetry_subscriber"
  ADRC_TEST_SECURITY_DIR="${_security_dir}" ADRC_DDS_SECURE_CONFIG="${ADRC_DDS_SECURE_CONFIG}")
add_dependencies(test_dds_idl_only adrc-test-publisher adrc_security_credentials)
adrc_target_defaults(test_dds_idl_only)
adrc_gtest(test_dds_idl_only LABELS dds process
           PROPERTIES FIXTURES_REQUIRED adrc_idl_only_subscriber)

add_executable(test_dds_security test_security.cpp)
target_link_libraries(test_dds_security PRIVATE adrc_dds_test_support GTest::gtest_main)
adrc_target_defaults(test_dds_security)
add_dependencies(test_dds_security adrc_security_credentials)
adrc_gtest(test_dds_security LABELS dds process)
add_dependencies(test_dds_security hil-telemetry hil-reference adrc-test-publisher
                 adrc-bridge-publisher)
target_compile_definitions(test_dds_security PRIVATE
  ADRC_TEST_SECURITY_DIR="${_security_dir}"
  ADRC_DDS_SECURITY_SCRIPT="${PROJECT_SOURCE_DIR}/scripts/dds-security"
  ADRC_BRIDGE_PUBLISHER="$<TARGET_FILE:adrc-bridge-publisher>"
  ADRC_TEST_PUBLISHER="$<TARGET_FILE:adrc-test-publisher>"
  ADRC_HIL_TELEMETRY="$<TARGET_FILE:hil-telemetry>"
  ADRC_HIL_REFERENCE="$<TARGET_FILE:hil-reference>")

# The same with the real bench on vcan (hil-run --dds-security): in the sandbox's vcan run.
find_package(nlohmann_json 3.10 REQUIRED)
add_executable(test_dds_security_vcan test_security_vcan.cpp)
target_link_libraries(test_dds_security_vcan PRIVATE adrc_dds_test_support adrc_can_test_support
                                                     nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(test_dds_security_vcan PRIVATE
  ADRC_TEST_SECURITY_DIR="${_security_dir}" ADRC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  HIL_RUN_EXE="$<TARGET_FILE:hil-run>" HIL_REFERENCE_EXE="$<TARGET_FILE:hil-reference>")
add_dependencies(test_dds_security_vcan hil-run hil-controller hil-plant hil-reference)
adrc_target_defaults(test_dds_security_vcan)
add_dependencies(test_dds_security_vcan adrc_security_credentials)
adrc_gtest(test_dds_security_vcan LABELS vcan dds process PROPERTIES RUN_SERIAL TRUE TIMEOUT 300)
