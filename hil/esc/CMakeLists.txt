# hil_esc: emulated DroneCAN ESC nodes on a SocketCAN bus (hil-esc): the ESC node (allocation,
# parameters, restart, the plant's ESC logic and motor model, esc.Status) and the bench of
# several in one poll loop. Links the SocketCAN adapter (can), the plant's ESC logic (hil_node),
# the motor model (plant) and the scenario loader (sim, for the vehicle's motor).
find_package(CLI11 REQUIRED)
add_library(hil_esc STATIC esc_node.cpp esc_bench.cpp)
target_include_directories(hil_esc PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hil_esc PUBLIC can hil_node plant sim rt CLI11::CLI11)
adrc_target_defaults(hil_esc)
