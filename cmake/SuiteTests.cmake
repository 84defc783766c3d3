# sp_add_suite_tests(<target> TIMEOUT <s> [ENVIRONMENT <VAR=value>]): one CTest test
# per GoogleTest suite of <target>, found after each build from
# `--gtest_list_tests`. A suite per process rather than a test per process:
# every binary that links LibTorch spends ~0.5 s of CPU (1.6 s under ASan) in
# LibTorch's static initialisers before its first test, and most tests take
# less than that.
set(SP_LIST_SUITES_SCRIPT ${CMAKE_CURRENT_LIST_DIR}/ListSuites.cmake)
function(sp_add_suite_tests target)
  cmake_parse_arguments(ARG "" "TIMEOUT;ENVIRONMENT" "" ${ARGN})
  set(ctest_file ${CMAKE_CURRENT_BINARY_DIR}/${target}_suites.cmake)
  add_custom_command(TARGET ${target} POST_BUILD
    COMMAND ${CMAKE_COMMAND} -D "TEST_EXECUTABLE=$<TARGET_FILE:${target}>" -D "CTEST_FILE=${ctest_file}"
            -D "WORKING_DIR=${CMAKE_CURRENT_BINARY_DIR}" -D "TIMEOUT=${ARG_TIMEOUT}"
            -D "ENVIRONMENT=${ARG_ENVIRONMENT}"
            -P ${SP_LIST_SUITES_SCRIPT}
    BYPRODUCTS ${ctest_file}
    VERBATIM)
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${ctest_file})
endfunction()
