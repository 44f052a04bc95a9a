# hil_loop: the RT loops of both processes (hil/loop/controller_loop.hpp, plant_loop.hpp) and their
# bus (a SocketCAN socket per role) and hand-offs (telemetry tap, doorbell).
add_library(hil_loop STATIC
  can_bus.cpp
  controller_loop.cpp
  plant_loop.cpp
  telemetry_tap.cpp)
target_include_directories(hil_loop PUBLIC ${PROJECT_SOURCE_DIR})
# The RT loops count their own heap allocations after the warm-up (rt/alloc_counter.hpp), so
# whatever links the loops links the counting operator new as well.
target_link_libraries(hil_loop PUBLIC hil_node rt can rt_alloc_counter)
adrc_target_defaults(hil_loop)
