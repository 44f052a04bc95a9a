# adrc-bridge-publisher: the controller's DDS path without a CAN bus, for scripts/bench-dds: a
# periodic thread stands in for the RT loop and offers records to hil::DdsNode (tap -> queue ->
# doorbell -> writer thread -> Telemetry, source time = the push), so `hil-telemetry stats`
# measures RT push -> subscriber.
find_package(CLI11 REQUIRED)
add_executable(adrc-bridge-publisher bridge_publisher.cpp)
target_link_libraries(adrc-bridge-publisher PRIVATE hil_bridge CLI11::CLI11)
adrc_target_defaults(adrc-bridge-publisher)
