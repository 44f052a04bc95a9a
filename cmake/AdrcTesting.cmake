# adrc_gtest(<target> LABELS <label>... [PROPERTIES <prop> <value>...])
#
# Registers every GoogleTest case of <target> with ctest (discovered from the binary, so TEST_P and
# typed tests are included) and gives each the full list of labels. gtest_discover_tests alone
# cannot do the latter: it flattens its PROPERTIES, so "unit;threads" would become LABELS=unit.
# Here the labels are applied by a small ctest include file that runs after discovery.
include(GoogleTest)

function(adrc_gtest target)
  cmake_parse_arguments(ARG "" "" "LABELS;PROPERTIES" ${ARGN})
  if(NOT ARG_LABELS)
    message(FATAL_ERROR "adrc_gtest(${target}): LABELS is required (unit, vcan, dds, process, ...)")
  endif()
  # A sanitizer tree runs neither the vcan tests (they run in the main tree, in the sandbox) nor
  # the nosan ones: it does not build or register them, which saves their compile and link.
  if(ADRC_SANITIZE AND ("vcan" IN_LIST ARG_LABELS OR "nosan" IN_LIST ARG_LABELS))
    set_target_properties(${target} PROPERTIES EXCLUDE_FROM_ALL TRUE)
    return()
  endif()
  gtest_discover_tests(${target} TEST_LIST ${target}_TESTS DISCOVERY_TIMEOUT 30
                       PROPERTIES ${ARG_PROPERTIES})
  string(REPLACE ";" "\\;" _labels "${ARG_LABELS}")
  set(_file ${CMAKE_CURRENT_BINARY_DIR}/${target}_labels.cmake)
  file(WRITE ${_file}
    "foreach(_t IN LISTS ${target}_TESTS)\n"
    "  set_tests_properties(\"\${_t}\" PROPERTIES LABELS \"${_labels}\")\n"
    "endforeach()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${_file})
  foreach(_label IN LISTS ARG_LABELS)
    set_property(GLOBAL APPEND PROPERTY ADRC_TEST_TARGETS_${_label} ${target})
  endforeach()
endfunction()

# adrc_label_targets(<label>...): a target `tests_<label>` that builds every test program with
# that label, so that a build can make only what it runs (the TSan stage builds tests_threads).
function(adrc_label_targets)
  foreach(_label IN LISTS ARGN)
    get_property(_targets GLOBAL PROPERTY ADRC_TEST_TARGETS_${_label})
    add_custom_target(tests_${_label})
    if(_targets)
      add_dependencies(tests_${_label} ${_targets})
    endif()
  endforeach()
endfunction()
