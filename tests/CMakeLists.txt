# End-to-end tests: the `ulr` executable run as a user would, headless.
add_executable(ulr_cli_test cli_test.cpp)
target_include_directories(ulr_cli_test PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(ulr_cli_test PRIVATE ulr_io GTest::gtest_main)
target_compile_definitions(ulr_cli_test PRIVATE ULR_EXECUTABLE="$<TARGET_FILE:ulr>")
add_dependencies(ulr_cli_test ulr)
gtest_discover_tests(ulr_cli_test DISCOVERY_TIMEOUT 60)
