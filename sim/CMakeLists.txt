# sim: scenario files (yaml-cpp) -> ScenarioConfig, the fixed-step offline simulation (controller
# and plant in one process) and the run metrics. Used by apps/hil-sim and the HIL processes.
# Fault plans (fault/) from YAML too: a file of their own or a scenario's `faults:` section.
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
set(_adrc_sim_sources
  ${CMAKE_CURRENT_SOURCE_DIR}/criteria.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/fault_plan_yaml.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/format_g9.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/log_row.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/metrics.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/scenario.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/simulation.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/yaml_reader.cpp)
add_library(sim STATIC ${_adrc_sim_sources})
# For fuzz/, which compiles an instrumented copy.
set_property(GLOBAL PROPERTY ADRC_SIM_SOURCES ${_adrc_sim_sources})
target_include_directories(sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sim PUBLIC control plant fault yaml-cpp nlohmann_json::nlohmann_json)
adrc_target_defaults(sim)
