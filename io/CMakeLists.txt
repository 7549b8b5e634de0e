# ulr_io: file formats and plain data. One sub-folder per concern (docs/architecture.md):
# core (errors, atomic files, JSON, zip), geometry, image, ply, bundle, colmap, agisoft.
# Links neither render nor pipeline.
file(GLOB_RECURSE ULR_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER ULR_IO_SOURCES EXCLUDE REGEX "_test\\.cpp$")
add_library(ulr_io STATIC ${ULR_IO_SOURCES})
target_include_directories(ulr_io PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ulr_io
  PUBLIC Eigen3::Eigen
  PRIVATE nlohmann_json::nlohmann_json OpenImageIO::OpenImageIO pugixml::pugixml PkgConfig::LIBZIP
          PkgConfig::SQLITE3 ZLIB::ZLIB meshoptimizer::meshoptimizer)
target_compile_definitions(ulr_io PUBLIC ULR_VERSION="${PROJECT_VERSION}")
ulr_precompile_headers(ulr_io <nlohmann/json.hpp>)

if(ULR_BUILD_TESTS)
  file(GLOB_RECURSE ULR_IO_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
  add_executable(ulr_io_test ${ULR_IO_TESTS})
  target_link_libraries(ulr_io_test PRIVATE ulr_io nlohmann_json::nlohmann_json
                        OpenImageIO::OpenImageIO PkgConfig::LIBZIP PkgConfig::SQLITE3 ZLIB::ZLIB GTest::gtest_main)
  target_compile_definitions(ulr_io_test PRIVATE ULR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  ulr_precompile_headers(ulr_io_test <nlohmann/json.hpp> <gtest/gtest.h>)
  ulr_add_gtests(ulr_io_test)
endif()
