# Run by sp_add_suite_tests after a test binary is built: writes CTEST_FILE,
# one add_test per suite that TEST_EXECUTABLE lists.
# The listing runs in the tests' environment (the leak checker's suppressions).
if(ENVIRONMENT MATCHES "^([A-Za-z_]+)=(.*)$")
  set(ENV{${CMAKE_MATCH_1}} "${CMAKE_MATCH_2}")
endif()
execute_process(COMMAND ${TEST_EXECUTABLE} --gtest_list_tests
                OUTPUT_VARIABLE listing ERROR_VARIABLE errors RESULT_VARIABLE rc TIMEOUT 60)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${TEST_EXECUTABLE} --gtest_list_tests failed (${rc}): ${errors}")
endif()
string(REPLACE "\n" ";" lines "${listing}")
set(properties "TIMEOUT ${TIMEOUT}")
if(ENVIRONMENT)
  string(APPEND properties " ENVIRONMENT [=[${ENVIRONMENT}]=]")
endif()
set(content "")
foreach(line IN LISTS lines)
  # A suite line is unindented and ends with '.' (a typed suite adds "  # TypeParam = ...").
  if(line MATCHES "^([A-Za-z0-9_/]+)\\.( .*)?$")
    set(suite ${CMAKE_MATCH_1})
    string(APPEND content
      "add_test([=[${suite}]=] [=[${TEST_EXECUTABLE}]=] [=[--gtest_filter=${suite}.*]=])\n"
      "set_tests_properties([=[${suite}]=] PROPERTIES WORKING_DIRECTORY [=[${WORKING_DIR}]=] ${properties})\n")
  endif()
endforeach()
file(WRITE ${CTEST_FILE} "${content}")
