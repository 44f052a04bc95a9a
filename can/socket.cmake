# Adapter sources (I/O): target_sources(can PRIVATE ...)
# The CAN_RAW socket (socketcan.*), its frame codec (socketcan_codec.*), interface facts and
# controller control through libsocketcan (interface.*), a non-RT DroneCAN node on a socket
# (dronecan_node.*), a parameter server on such a node
# (param_server.*), the allocation server on such a node (dna_server.*) and the allocation table
# in a file (allocation_file.*).
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBSOCKETCAN REQUIRED IMPORTED_TARGET libsocketcan)
target_sources(can PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/socketcan.cpp
  ${CMAKE_CURRENT_LIST_DIR}/socketcan_codec.cpp
  ${CMAKE_CURRENT_LIST_DIR}/interface.cpp
  ${CMAKE_CURRENT_LIST_DIR}/dronecan_node.cpp
  ${CMAKE_CURRENT_LIST_DIR}/param_server.cpp
  ${CMAKE_CURRENT_LIST_DIR}/allocation_file.cpp
  ${CMAKE_CURRENT_LIST_DIR}/dna_server.cpp)
target_link_libraries(can PRIVATE PkgConfig::LIBSOCKETCAN)
