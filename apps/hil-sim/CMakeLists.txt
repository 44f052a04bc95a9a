# hil-sim: a scenario file run offline (controller and plant in one process, fixed steps, no CAN,
# no threads) into DIR/log.csv, DIR/metrics.json and DIR/scenario.yaml.
find_package(CLI11 CONFIG REQUIRED)
add_executable(hil-sim main.cpp)
target_link_libraries(hil-sim PRIVATE sim CLI11::CLI11)
adrc_target_defaults(hil-sim)
