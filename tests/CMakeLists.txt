# End-to-end tests: the `ulr` executable run as a user would, headless.
add_executable(ulr_cli_test cli_test.cpp bad_input_test.cpp)
target_include_directories(ulr_cli_test PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(ulr_cli_test PRIVATE ulr_io PkgConfig::LIBZIP GTest::gtest_main)
target_compile_definitions(ulr_cli_test PRIVATE ULR_EXECUTABLE="$<TARGET_FILE:ulr>")
add_dependencies(ulr_cli_test ulr)
ulr_precompile_headers(ulr_cli_test <gtest/gtest.h>)
ulr_add_gtests(ulr_cli_test)

# The one-way arrows between rooms (docs/architecture.md), read from the includes.
add_test(NAME Layering COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                               -P ${CMAKE_CURRENT_SOURCE_DIR}/check_layering.cmake)
set_tests_properties(Layering PROPERTIES LABELS unit TIMEOUT ${ULR_TIMEOUT_UNIT})

add_subdirectory(fuzz)
