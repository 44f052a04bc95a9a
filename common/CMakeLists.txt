# common: what every layer shares and nothing else: the configuration error type (one type, one
# format), the text of a system error, where the data files are, and the monotonic clock. Standard
# C++ and POSIX clock_gettime only.
include(GNUInstallDirs)
add_library(adrc_common STATIC config_error.cpp data_files.cpp errno_text.cpp monotonic_clock.cpp)
target_include_directories(adrc_common PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                              $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/adrc_hil>)
set_source_files_properties(data_files.cpp PROPERTIES COMPILE_DEFINITIONS
  "ADRC_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\";ADRC_BINARY_DIR=\"${PROJECT_BINARY_DIR}\";ADRC_INSTALL_DATA_SUBDIR=\"${CMAKE_INSTALL_DATADIR}/adrc-hil\"")
set_target_properties(adrc_common PROPERTIES EXPORT_NAME common)
adrc_target_defaults(adrc_common)
