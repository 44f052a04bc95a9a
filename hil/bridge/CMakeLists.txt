# hil_bridge: the DDS side of a process: the writer thread fed by the RT loop's telemetry tap,
# the reference / BenchStatus thread (Cyclone DDS).
add_library(hil_bridge STATIC dds_bridge.cpp)
target_include_directories(hil_bridge PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hil_bridge PUBLIC hil_node hil_loop dds)
adrc_target_defaults(hil_bridge)
