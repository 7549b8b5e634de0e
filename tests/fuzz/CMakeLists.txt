# Parsers of untrusted input under fuzzing (docs/benchmarks.md, "Fuzzing").
file(GLOB ULR_FUZZ_HARNESSES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
list(FILTER ULR_FUZZ_HARNESSES EXCLUDE REGEX "_test\\.cpp$")

# Every build with tests: the committed corpora replayed through the harnesses.
if(ULR_BUILD_TESTS)
  add_executable(ulr_fuzz_replay_test fuzz_replay_test.cpp ${ULR_FUZZ_HARNESSES})
  target_include_directories(ulr_fuzz_replay_test PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(ulr_fuzz_replay_test PRIVATE ulr_io GTest::gtest_main)
  target_compile_definitions(ulr_fuzz_replay_test PRIVATE ULR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  ulr_add_gtests(ulr_fuzz_replay_test)
endif()

# -DULR_FUZZ=ON with clang: one libFuzzer executable per harness (scripts/fuzz runs them).
if(ULR_FUZZ)
  foreach(source ${ULR_FUZZ_HARNESSES})
    get_filename_component(name ${source} NAME_WE)
    add_executable(${name} ${source})
    target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
    target_compile_definitions(${name} PRIVATE ULR_LIBFUZZER)
    target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_libraries(${name} PRIVATE ulr_io)
  endforeach()
endif()
