# tests for plant/: physics checks, models, IMU, lumped disturbance, allocation guard.
add_executable(plant_tests
  test_alloc.cpp
  test_cable_load.cpp
  test_config.cpp
  test_disturbances.cpp
  test_esc.cpp
  test_faults.cpp
  test_gust.cpp
  test_imu.cpp
  test_lumped.cpp
  test_model_declarations.cpp
  test_random.cpp
  test_rigid_body.cpp)
target_link_libraries(plant_tests PRIVATE plant adrc_alloc_counter GTest::gmock GTest::gtest_main)
adrc_target_defaults(plant_tests)
adrc_gtest(plant_tests LABELS unit)
