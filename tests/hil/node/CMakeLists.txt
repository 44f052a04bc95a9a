# The nodes' logic (hil/node): failsafe, ESCs, IMU checks, controller and plant node, lockstep.
# Links hil_node alone: no sockets, DDS, YAML or JSON.
add_executable(test_hil_node
  test_controller_node.cpp
  test_esc_emulator.cpp
  test_failsafe.cpp
  test_imu_check.cpp
  test_plant_node.cpp)
target_link_libraries(test_hil_node PRIVATE hil_node adrc_hil_test_support adrc_alloc_counter
                                            GTest::gtest_main)
adrc_target_defaults(test_hil_node)
adrc_gtest(test_hil_node LABELS unit)
