# Protocol core sources (no I/O): DroneCAN transport and messages, bench frames, bus load,
# candump text parser. The list is also published as a global property so that fuzz/ can
# compile an instrumented copy (-fsanitize=fuzzer-no-link) without touching this target.
set(_adrc_can_protocol_sources
  ${CMAKE_CURRENT_LIST_DIR}/dronecan/crc.cpp
  ${CMAKE_CURRENT_LIST_DIR}/dronecan/float16.cpp
  ${CMAKE_CURRENT_LIST_DIR}/dronecan/bit_codec.cpp
  ${CMAKE_CURRENT_LIST_DIR}/dronecan/transport.cpp
  ${CMAKE_CURRENT_LIST_DIR}/dronecan/reassembler.cpp
  ${CMAKE_CURRENT_LIST_DIR}/dronecan/messages.cpp
  ${CMAKE_CURRENT_LIST_DIR}/bench_frames.cpp
  ${CMAKE_CURRENT_LIST_DIR}/busload.cpp
  ${CMAKE_CURRENT_LIST_DIR}/candump_parse.cpp
)
target_sources(can_codec PRIVATE ${_adrc_can_protocol_sources})
set_property(GLOBAL PROPERTY ADRC_CAN_PROTOCOL_SOURCES
  ${_adrc_can_protocol_sources} ${CMAKE_CURRENT_LIST_DIR}/frame.cpp)
