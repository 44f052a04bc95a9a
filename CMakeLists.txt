# adrc-hil: hardware-in-the-loop bench for multirotor attitude ADRC.
#
# One library target per folder; the dependency graph is one-way:
#   control  <- plant  <- sim
#   control, plant     <- sim <- verdict <- campaign <- apps
#   can, rt, dds       <- apps
#   can <- fault       <- sim (its YAML reader), apps/hil-fault
# Tests, benchmarks and fuzzers depend on everything; nothing depends on them.
cmake_minimum_required(VERSION 3.22)
project(adrc_hil VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 11)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(AdrcOptions)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)

enable_testing()

add_subdirectory(common)
add_subdirectory(control)
add_subdirectory(plant)
add_subdirectory(can)
add_subdirectory(fault)
add_subdirectory(rt)
add_subdirectory(dds)
add_subdirectory(sim)
add_subdirectory(verdict)
add_subdirectory(campaign)
add_subdirectory(hil)
add_subdirectory(apps)
add_subdirectory(tests)
add_subdirectory(bench)
add_subdirectory(fuzz)

include(AdrcInstall)
