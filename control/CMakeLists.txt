# control: the paper's ADRC (quaternions, reference, ESO, bounded law, mixer). Pure: Eigen only,
# no sockets, clocks, threads, files or I/O. See docs/control.md.
add_library(control STATIC
  attitude_controller.cpp
  attitude_error.cpp
  bounded_law.cpp
  eso.cpp
  mixer.cpp
  param_checks.cpp
  reference_generator.cpp
)
include(GNUInstallDirs)
target_include_directories(control PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                          $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/adrc_hil>)
target_link_libraries(control PUBLIC adrc_common Eigen3::Eigen)
adrc_target_defaults(control)
