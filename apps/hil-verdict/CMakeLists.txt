# hil-verdict: judges run folders already on disk (hil-sim's, hil-run's) against the criteria of
# their scenario.yaml; writes the verdict into metrics.json and junit.xml; prints the verdicts
# side by side (scripts/run: the offline and the bus run).
find_package(CLI11 CONFIG REQUIRED)
add_executable(hil-verdict main.cpp)
target_link_libraries(hil-verdict PRIVATE verdict CLI11::CLI11)
adrc_target_defaults(hil-verdict)
