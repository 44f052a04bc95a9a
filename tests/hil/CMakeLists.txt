# Tests of hil/, one folder per layer (hil/CMakeLists.txt), each linking only its layer:
#   node/     test_hil_node                pure node logic                                unit
#   loop/     test_hil_loops_vcan          both RT loops over a vcan bus                  vcan
#   log/      test_hil_log(_threads)       CSV round trip; the log thread                 unit(;threads)
#   bridge/   test_hil_bridge(_threads)    DDS conversions; DDS threads in one process    unit / dds;threads
#             test_hil_dds_processes       the DDS bridge in the real processes on vcan   vcan;dds;process
#             test_hil_dds_usage           DDS start-up, options, no bus                  dds;process
#   process/  test_hil_process(_threads)   loopback against hil-sim; signals, children   unit(;threads)
# The test support shared by them: hil_test_support.hpp (frames and node configs for tests).
add_library(adrc_hil_test_support INTERFACE)
target_include_directories(adrc_hil_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(adrc_hil_test_support INTERFACE hil_node)

add_subdirectory(node)
add_subdirectory(loop)
add_subdirectory(log)
add_subdirectory(bridge)
add_subdirectory(process)
