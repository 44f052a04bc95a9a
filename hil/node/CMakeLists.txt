# hil_node: the controller and plant nodes' logic with no I/O (frames and their receive times in,
# frames to send and one record per cycle out), the failsafe, IMU checks, the emulated ESCs,
# lockstep bookkeeping and the in-process loopback. Pure: no sockets, clocks, DDS, files or JSON.
add_library(hil_node STATIC
  controller_node.cpp
  esc_emulator.cpp
  failsafe.cpp
  frame_io.cpp
  imu_check.cpp
  loopback.cpp
  plant_node.cpp
  reference_input.cpp)
target_include_directories(hil_node PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hil_node PUBLIC control plant can_codec rt)
adrc_target_defaults(hil_node)
