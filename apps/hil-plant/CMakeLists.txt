# hil-plant: the plant emulator node on a CAN bus (docs/hil.md). the RT loop counts the RT
# loop's heap allocations after its warm-up (reported at exit).
find_package(CLI11 REQUIRED)
add_executable(hil-plant main.cpp)
target_link_libraries(hil-plant PRIVATE hil_process CLI11::CLI11)
adrc_target_defaults(hil-plant)
