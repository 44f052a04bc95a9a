# verdict: judging a run against its scenario's criteria (sim/criteria.hpp): the evaluation, the
# verdict table and JSON, JUnit XML, the bus metrics of a hil-run folder, the verdict files of a
# run folder. Used by hil-sim, hil-campaign and hil-verdict (and hil-run: docs/scenarios.md).
add_library(verdict STATIC
  bus_metrics.cpp
  evaluate.cpp
  junit.cpp
  report.cpp
  run_dir.cpp)
target_include_directories(verdict PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(verdict PUBLIC sim)
adrc_target_defaults(verdict)
