# hil-campaign: a scenario over a grid and random draws of its values, offline on every core, in
# shards across machines (and merged), a subset on the bus through hil-run (docs/campaigns.md).
find_package(CLI11 CONFIG REQUIRED)
add_executable(hil-campaign main.cpp)
target_link_libraries(hil-campaign PRIVATE campaign verdict CLI11::CLI11)
# The bus runs use the hil-run of this build tree unless --hil-run says otherwise (it is built
# on its own: cmake --build build --target hil-run hil-plant hil-controller).
target_compile_definitions(hil-campaign PRIVATE ADRC_HIL_RUN_EXE="$<TARGET_FILE:hil-run>")
adrc_target_defaults(hil-campaign)
