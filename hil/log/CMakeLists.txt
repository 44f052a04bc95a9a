# hil_log: what the processes write and read back: the records' CSV, the log thread that drains
# the RT queue into it, the JSON summaries, and the join of a run's two logs into hil-sim's format.
find_package(nlohmann_json 3.10 REQUIRED)
add_library(hil_log STATIC
  csv.cpp
  record_log.cpp
  run_join.cpp
  summary.cpp)
target_include_directories(hil_log PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hil_log PUBLIC hil_node hil_loop sim nlohmann_json::nlohmann_json)
adrc_target_defaults(hil_log)
