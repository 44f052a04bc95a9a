# hil-run: the launcher of a HIL run (hil-plant + hil-controller on one bus); scripts/hil wraps it.
find_package(CLI11 REQUIRED)
add_executable(hil-run main.cpp)
target_link_libraries(hil-run PRIVATE hil_process CLI11::CLI11)
target_compile_definitions(hil-run PRIVATE HIL_PLANT_EXE="$<TARGET_FILE:hil-plant>"
                                           HIL_CONTROLLER_EXE="$<TARGET_FILE:hil-controller>"
                                           HIL_FAULT_EXE="$<TARGET_FILE:hil-fault>")
add_dependencies(hil-run hil-plant hil-controller hil-fault)
adrc_target_defaults(hil-run)
