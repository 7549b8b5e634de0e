# ulr_pipeline: the stages behind each subcommand, one sub-folder per concern
# (docs/architecture.md), and the `ulr` executable. Uses io and render.
file(GLOB_RECURSE ULR_PIPELINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER ULR_PIPELINE_SOURCES EXCLUDE REGEX "(_test|/main)\\.cpp$|/cli/")
# The web viewer's files (pipeline/web/site), embedded as the shaders are: `ulr export-web`
# writes them out, so the executable needs nothing beside it.
file(GLOB ULR_WEB_SITE CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/web/site/*)
set(ULR_WEB_SITE_CPP ${CMAKE_CURRENT_BINARY_DIR}/web_site_files.cpp)
string(REPLACE ";" "|" ULR_WEB_SITE_LIST "${ULR_WEB_SITE}")
add_custom_command(
  OUTPUT ${ULR_WEB_SITE_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${ULR_WEB_SITE_CPP} "-DSHADERS=${ULR_WEB_SITE_LIST}" -DFUNCTION=WebSiteFile
          -DHEADER=pipeline/web/web_site_files.h -P ${PROJECT_SOURCE_DIR}/render/embed_shaders.cmake
  DEPENDS ${ULR_WEB_SITE} ${PROJECT_SOURCE_DIR}/render/embed_shaders.cmake
  COMMENT "Embedding the web viewer"
  VERBATIM)
add_library(ulr_pipeline STATIC ${ULR_PIPELINE_SOURCES} ${ULR_WEB_SITE_CPP})
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
find_package(Ceres REQUIRED)
target_link_libraries(ulr_pipeline PUBLIC ulr_io ulr_render PRIVATE nlohmann_json::nlohmann_json ${OpenCV_LIBS}
                      Ceres::ceres)
target_include_directories(ulr_pipeline PRIVATE ${OpenCV_INCLUDE_DIRS})
# The proxy from visibility: CGAL's Delaunay triangulation (header-only, GMP/MPFR for its
# exact predicates) and Boost Graph's max-flow (header-only). CGAL's headers stay in the one
# file that needs them, compiled on its own.
find_package(CGAL REQUIRED)
find_package(Boost REQUIRED)
target_link_libraries(ulr_pipeline PRIVATE CGAL::CGAL Boost::boost)
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/proxy/visibility_cut.cpp
                            ${CMAKE_CURRENT_SOURCE_DIR}/eval/depth_agreement.cpp PROPERTIES
                            SKIP_UNITY_BUILD_INCLUSION ON SKIP_PRECOMPILE_HEADERS ON
                            # GCC 12 misreads Boost Graph's optional edge iterators (a false positive)
                            COMPILE_OPTIONS -Wno-maybe-uninitialized)
ulr_precompile_headers(ulr_pipeline <nlohmann/json.hpp>)

# The command line (main.cpp and its table of subcommands, cli/) is the executable's own:
# the library never sees CLI11.
file(GLOB ULR_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(ulr main.cpp ${ULR_CLI_SOURCES})
target_link_libraries(ulr PRIVATE ulr_pipeline CLI11::CLI11)
set_target_properties(ulr PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

if(ULR_BUILD_TESTS)
  file(GLOB_RECURSE ULR_PIPELINE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
  add_executable(ulr_pipeline_test ${ULR_PIPELINE_TESTS})
  target_link_libraries(ulr_pipeline_test PRIVATE ulr_pipeline nlohmann_json::nlohmann_json
                        GTest::gtest_main)
  target_compile_definitions(ulr_pipeline_test PRIVATE ULR_EXECUTABLE="$<TARGET_FILE:ulr>"
                             ULR_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             ULR_TEST_SCENE_DIR="${PROJECT_BINARY_DIR}/test-scenes")
  add_dependencies(ulr_pipeline_test ulr)
  ulr_precompile_headers(ulr_pipeline_test <nlohmann/json.hpp> <gtest/gtest.h>)
  ulr_add_gtests(ulr_pipeline_test)
endif()
