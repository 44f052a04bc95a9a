# sim: scenario files (yaml-cpp) -> ScenarioConfig, the fixed-step offline simulation (controller
# and plant in one process) and the run metrics. Used by apps/hil-sim and the HIL processes.
# Fault plans (fault/) from YAML too: a file of their own or a scenario's `faults:` section.
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
add_library(sim STATIC
  fault_plan_yaml.cpp
  log_row.cpp
  metrics.cpp
  scenario.cpp
  simulation.cpp
  yaml_reader.cpp)
target_include_directories(sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sim PUBLIC control plant fault yaml-cpp nlohmann_json::nlohmann_json)
adrc_target_defaults(sim)
