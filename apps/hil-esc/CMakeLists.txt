# hil-esc: one or more emulated DroneCAN ESC nodes on a SocketCAN bus (docs/real-escs.md).
add_executable(hil-esc main.cpp)
target_link_libraries(hil-esc PRIVATE hil_esc)
adrc_target_defaults(hil-esc)
