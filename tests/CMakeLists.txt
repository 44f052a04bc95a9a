# GoogleTest suites, one folder per library. Labels used by scripts/test:
#   unit    pure logic, runs anywhere
#   vcan    needs a SocketCAN vcan bus (run through scripts/vcan-sandbox when the kernel has none)
#   dds     starts Cyclone DDS participants
#   process starts the project's programs as real processes
find_package(GTest REQUIRED)
include(AdrcTesting)
add_subdirectory(support)
add_subdirectory(control)
add_subdirectory(plant)
add_subdirectory(can)
add_subdirectory(fault)
add_subdirectory(rt)
add_subdirectory(dds)
add_subdirectory(sim)
add_subdirectory(verdict)
add_subdirectory(campaign)
add_subdirectory(report)
add_subdirectory(install)
add_subdirectory(hil)
add_subdirectory(apps)
add_subdirectory(bench)

adrc_label_targets(unit vcan dds process threads nosan bench)
