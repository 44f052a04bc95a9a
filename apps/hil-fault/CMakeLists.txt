# hil-fault: the bus fault injector between the controller's CAN interface and the plant's
# (docs/faults.md). The core is fault/, the plan reader sim/fault_plan_yaml; here: the SocketCAN
# loop, the JSON summary, the options.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)

add_library(hil_fault_app STATIC bus_forwarder.cpp summary.cpp)
target_include_directories(hil_fault_app PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hil_fault_app PUBLIC fault sim can rt nlohmann_json::nlohmann_json)
adrc_target_defaults(hil_fault_app)

add_executable(hil-fault main.cpp)
target_link_libraries(hil-fault PRIVATE hil_fault_app sim rt_alloc_counter CLI11::CLI11)
adrc_target_defaults(hil-fault)
