# can: DroneCAN and bench-frame protocol core (no I/O) plus the SocketCAN adapter.
# Sources are listed in protocol.cmake (core) and socket.cmake (adapter) so that the two halves
# can be changed independently.
add_library(can STATIC frame.cpp)
target_include_directories(can PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(can PUBLIC adrc_common)
adrc_target_defaults(can)
include(${CMAKE_CURRENT_SOURCE_DIR}/protocol.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/socket.cmake)
