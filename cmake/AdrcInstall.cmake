# Installation and packaging (docs/install.md).
#
# `cmake --install build --prefix P` puts, by GNUInstallDirs:
#   P/bin                         the programs (hil-sim, hil-run, hil-controller, ...) and
#                                 hil-dds-security (scripts/dds-security)
#   P/share/adrc-hil/             scenarios/, dds/config/, can/adrc-hil.dbc, dds/idl/, scripts/
#                                 (plot and report scripts): the programs find them there
#                                 (common/data_files.hpp), so no source tree is needed
#   P/share/doc/adrc-hil/         README and docs/
#   P/include/adrc_hil/, P/lib/   the libraries other projects may link, and the CMake package
#                                 adrc_hil (find_package(adrc_hil) -> adrc_hil::control, the ADRC
#                                 alone on Eigen; adrc_hil::can_codec, the DroneCAN and bench-frame
#                                 codec; adrc_hil::common, their configuration error)
# `cpack -G DEB` (in the build folder) makes the Debian package of the same tree.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(ADRC_INSTALL_DATA ${CMAKE_INSTALL_DATADIR}/adrc-hil)
set(ADRC_INSTALL_CMAKE ${CMAKE_INSTALL_LIBDIR}/cmake/adrc_hil)
set(ADRC_INSTALL_DOC ${CMAKE_INSTALL_DATAROOTDIR}/doc/adrc-hil)

# Programs: every folder of apps/ (a program is one folder there) and the fault injector when built.
set(_adrc_programs hil-campaign hil-can hil-controller hil-plant hil-reference hil-run hil-sim
                   hil-telemetry hil-verdict rt-latency hil-fault)
foreach(_p IN LISTS _adrc_programs)
  if(TARGET ${_p})
    install(TARGETS ${_p} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT programs)
  endif()
endforeach()
install(PROGRAMS scripts/dds-security DESTINATION ${CMAKE_INSTALL_BINDIR}
        RENAME hil-dds-security COMPONENT programs)

# Data the programs read.
install(DIRECTORY scenarios/ DESTINATION ${ADRC_INSTALL_DATA}/scenarios COMPONENT programs
        FILES_MATCHING PATTERN "*.yaml")
install(DIRECTORY dds/config/ DESTINATION ${ADRC_INSTALL_DATA}/dds/config COMPONENT programs)
install(FILES dds/idl/adrc_hil.idl DESTINATION ${ADRC_INSTALL_DATA}/dds/idl COMPONENT programs)
install(FILES can/adrc-hil.dbc DESTINATION ${ADRC_INSTALL_DATA}/can COMPONENT programs)
install(PROGRAMS scripts/report.py scripts/plot_run.py scripts/plot_campaign.py
        DESTINATION ${ADRC_INSTALL_DATA}/scripts COMPONENT programs)
install(FILES README.md DESTINATION ${ADRC_INSTALL_DOC} COMPONENT programs)
install(DIRECTORY docs/ DESTINATION ${ADRC_INSTALL_DOC}/docs COMPONENT programs)

# Libraries for other projects, with their headers and the CMake package.
install(TARGETS adrc_common control can_codec EXPORT adrc_hilTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT development)
foreach(_dir common control can)
  install(DIRECTORY ${_dir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/adrc_hil/${_dir}
          COMPONENT development FILES_MATCHING PATTERN "*.hpp"
          PATTERN "socketcan*" EXCLUDE PATTERN "interface.hpp" EXCLUDE)
endforeach()
install(EXPORT adrc_hilTargets NAMESPACE adrc_hil:: DESTINATION ${ADRC_INSTALL_CMAKE}
        COMPONENT development)
configure_package_config_file(cmake/adrc_hilConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/adrc_hilConfig.cmake INSTALL_DESTINATION ${ADRC_INSTALL_CMAKE})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/adrc_hilConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/adrc_hilConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/adrc_hilConfigVersion.cmake
        DESTINATION ${ADRC_INSTALL_CMAKE} COMPONENT development)

# The Debian package: one package with everything; its dependencies are the Debian packages of
# the shared libraries the programs link (dpkg-shlibdeps) and what the scripts import.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME adrc-hil)
set(CPACK_PACKAGE_VENDOR "adrc-hil")
set(CPACK_PACKAGE_CONTACT "adrc-hil developers <adrc-hil@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "Hardware-in-the-loop bench for multirotor attitude ADRC over CAN (SocketCAN, DroneCAN, DDS)")
set(CPACK_PACKAGE_INSTALL_DIRECTORY adrc-hil)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "python3, python3-matplotlib, python3-numpy, openssl")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "can-utils, cyclonedds-tools")
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "libeigen3-dev, chromium")
set(CPACK_STRIP_FILES ON)
include(CPack)
