# hil-can: decode candump logs of the bench's traffic, estimate its bus load, show an interface;
# on a bus: allocate node IDs (dna), list nodes, parameters, restart, motor test.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)

# The commands as a library so that tests can drive them without a process.
add_library(hil_can_cli STATIC decode_command.cpp busload_command.cpp message_json.cpp
                               status_command.cpp bus_command.cpp dna_command.cpp
                               nodes_command.cpp param_command.cpp restart_command.cpp)
target_include_directories(hil_can_cli PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hil_can_cli PUBLIC can CLI11::CLI11 nlohmann_json::nlohmann_json)
adrc_target_defaults(hil_can_cli)

add_executable(hil-can main.cpp)
target_link_libraries(hil-can PRIVATE hil_can_cli)
adrc_target_defaults(hil-can)
