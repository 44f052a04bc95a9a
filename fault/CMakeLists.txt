# fault: the bus fault injector's core (fault plan, per-direction injector, corruption, seeded
# random numbers). Pure: no I/O, no clock, no thread; apps/hil-fault is its SocketCAN program and
# sim/fault_plan_yaml reads plans from YAML. The sources are published for the fuzz build.
set(_adrc_fault_sources
  ${CMAKE_CURRENT_SOURCE_DIR}/corrupt.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/injector.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/plan.cpp)
add_library(fault STATIC ${_adrc_fault_sources})
target_include_directories(fault PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fault PUBLIC can)
adrc_target_defaults(fault)
set_property(GLOBAL PROPERTY ADRC_FAULT_SOURCES ${_adrc_fault_sources})
