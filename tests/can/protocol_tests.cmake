# protocol core tests (label unit)
add_executable(test_can_protocol
  ${CMAKE_CURRENT_LIST_DIR}/test_dronecan_codec.cpp
  ${CMAKE_CURRENT_LIST_DIR}/test_dronecan_transfer.cpp
  ${CMAKE_CURRENT_LIST_DIR}/test_dronecan_services.cpp
  ${CMAKE_CURRENT_LIST_DIR}/test_dronecan_service_client.cpp
  ${CMAKE_CURRENT_LIST_DIR}/test_dronecan_allocation.cpp
  ${CMAKE_CURRENT_LIST_DIR}/test_bench_frames.cpp
  ${CMAKE_CURRENT_LIST_DIR}/test_busload.cpp
  ${CMAKE_CURRENT_LIST_DIR}/test_candump_parse.cpp
)
target_include_directories(test_can_protocol PRIVATE ${CMAKE_CURRENT_LIST_DIR})
target_link_libraries(test_can_protocol PRIVATE can adrc_alloc_counter GTest::gtest_main)
adrc_target_defaults(test_can_protocol)
adrc_gtest(test_can_protocol LABELS unit)

# The DBC against the decoder, through an independent DBC reader (label process: it runs
# hil-can and a frame generator).
add_executable(bench_frame_log ${CMAKE_CURRENT_LIST_DIR}/bench_frame_log.cpp)
target_link_libraries(bench_frame_log PRIVATE can)
adrc_target_defaults(bench_frame_log)
add_test(NAME can_dbc_matches_decoder
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_LIST_DIR}/dbc_check.py
          ${PROJECT_SOURCE_DIR}/can/adrc-hil.dbc $<TARGET_FILE:hil-can> $<TARGET_FILE:bench_frame_log>)
set_tests_properties(can_dbc_matches_decoder PROPERTIES LABELS process)
