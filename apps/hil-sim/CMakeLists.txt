# hil-sim: a scenario file run offline (controller and plant in one process, fixed steps, no CAN,
# no threads), judged against its criteria, into DIR/log.csv, metrics.json, junit.xml, scenario.yaml
# and report.html.
find_package(CLI11 CONFIG REQUIRED)
add_executable(hil-sim main.cpp)
target_link_libraries(hil-sim PRIVATE sim verdict CLI11::CLI11)
adrc_target_defaults(hil-sim)
