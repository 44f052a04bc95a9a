# can: two targets.
#   can_codec  the DroneCAN and bench-frame protocol core (no I/O; sources in protocol.cmake),
#              installed and exported as adrc_hil::can_codec for other projects;
#   can        the SocketCAN adapter on top of it (sources in socket.cmake).
# The two halves are listed separately so that they can be changed independently.
include(GNUInstallDirs)
add_library(can_codec STATIC frame.cpp)
target_include_directories(can_codec PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                            $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/adrc_hil>)
target_link_libraries(can_codec PUBLIC adrc_common)
set_target_properties(can_codec PROPERTIES EXPORT_NAME can_codec)
adrc_target_defaults(can_codec)
include(${CMAKE_CURRENT_SOURCE_DIR}/protocol.cmake)

add_library(can STATIC)
target_link_libraries(can PUBLIC can_codec)
adrc_target_defaults(can)
include(${CMAKE_CURRENT_SOURCE_DIR}/socket.cmake)
