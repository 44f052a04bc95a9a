# plant: the simulated multirotor (eq 4 dynamics, actuators, disturbance models, IMU).
# Pure computation: links control (for its quaternion and vehicle headers) and Eigen only.
add_library(plant STATIC
  cable_load.cpp
  disturbance.cpp
  disturbances.cpp
  faults.cpp
  gust.cpp
  imu.cpp
  plant.cpp
  validate.cpp
  vehicle_config.cpp)
target_include_directories(plant PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(plant PUBLIC control Eigen3::Eigen)
adrc_target_defaults(plant)
