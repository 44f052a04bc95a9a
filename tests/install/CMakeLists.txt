# The installed project (cmake/AdrcInstall.cmake): a prefix install with a consumer project, and
# the Debian package (test_install.sh says what each checks). Labels process;nosan (they install
# and run the whole build tree; the programs are covered under the sanitizers by their own tests).
foreach(_what prefix deb)
  if(_what STREQUAL "prefix")
    set(_name Install.PrefixHasTheLayoutAConsumerProjectBuildsAndTheProgramsRunWithoutTheSourceTree)
  else()
    set(_name Install.DebianPackageHasTheFilesAndDependenciesAndItsProgramsRun)
  endif()
  add_test(NAME ${_name}
           COMMAND /bin/bash ${CMAKE_CURRENT_SOURCE_DIR}/test_install.sh ${PROJECT_BINARY_DIR}
                   ${PROJECT_SOURCE_DIR} ${_what})
  set_tests_properties(${_name} PROPERTIES LABELS "process;nosan" TIMEOUT 600 RUN_SERIAL ON)
endforeach()
