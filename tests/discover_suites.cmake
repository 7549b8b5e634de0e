# Run after a test binary is built: lists its GoogleTest suites (those FILTER selects)
# and writes OUTPUT, a CTest file with one test per suite. Used for the unit tests, whose
# cost is mostly process start-up (the libraries' relocations), not the tests.
# Inputs: BINARY, FILTER (positive patterns), EXCLUDE (negative patterns), LABELS,
# TIMEOUT, OUTPUT.
execute_process(COMMAND "${BINARY}" --gtest_list_tests "--gtest_filter=${FILTER}-${EXCLUDE}"
                OUTPUT_VARIABLE listing RESULT_VARIABLE result TIMEOUT 60)
if(NOT result EQUAL 0)
  message(FATAL_ERROR "${BINARY} --gtest_list_tests failed (${result}):\n${listing}")
endif()
string(REPLACE "\n" ";" lines "${listing}")
set(content "")
foreach(line IN LISTS lines)
  # Suite lines are flush left ("Suite." or "Prefix/Suite.  # TypeParam ..."); tests are indented.
  if(line MATCHES "^([^ #][^ ]*)\\.")
    set(suite "${CMAKE_MATCH_1}")
    string(APPEND content "add_test([=[${suite}]=] [=[${BINARY}]=] [=[--gtest_filter=${suite}.*-${EXCLUDE}]=])\n"
                          "set_tests_properties([=[${suite}]=] PROPERTIES LABELS [=[${LABELS}]=] TIMEOUT ${TIMEOUT})\n")
  endif()
endforeach()
file(WRITE "${OUTPUT}" "${content}")
