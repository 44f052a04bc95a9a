# tests for control/ (all pure: label unit). One executable per class of control/.
foreach(name quaternion attitude_error reference_generator eso bounded_law mixer motor_model
             attitude_controller)
  set(exe test_control_${name})
  add_executable(${exe} test_${name}.cpp)
  target_include_directories(${exe} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${exe} PRIVATE control adrc_alloc_counter GTest::gtest_main)
  adrc_target_defaults(${exe})
  adrc_gtest(${exe} LABELS unit)
endforeach()
