# ulr_render: GL contexts (context/: EGL headless, GLFW window), owned GL objects (gl/),
# the renderers (lumigraph/, synthetic/, preview/, overlay/) and their shaders.
# Uses io; never pipeline (docs/architecture.md).
file(GLOB ULR_SHADERS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/shaders/*)
set(ULR_SHADER_CPP ${CMAKE_CURRENT_BINARY_DIR}/shader_library.cpp)
string(REPLACE ";" "|" ULR_SHADER_LIST "${ULR_SHADERS}")  # a shell would split on ';' 
add_custom_command(
  OUTPUT ${ULR_SHADER_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${ULR_SHADER_CPP} "-DSHADERS=${ULR_SHADER_LIST}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_shaders.cmake
  DEPENDS ${ULR_SHADERS} ${CMAKE_CURRENT_SOURCE_DIR}/embed_shaders.cmake
  COMMENT "Embedding shaders"
  VERBATIM)

file(GLOB_RECURSE ULR_RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER ULR_RENDER_SOURCES EXCLUDE REGEX "_test\\.cpp$")
add_library(ulr_render STATIC ${ULR_RENDER_SOURCES} ${ULR_SHADER_CPP})
find_package(Freetype REQUIRED)
target_link_libraries(ulr_render PUBLIC ulr_io PRIVATE PkgConfig::EPOXY glfw Freetype::Freetype)
ulr_precompile_headers(ulr_render)

if(ULR_BUILD_TESTS)
  file(GLOB_RECURSE ULR_RENDER_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
  list(FILTER ULR_RENDER_TESTS EXCLUDE REGEX "_xvfb_test\\.cpp$")
  add_executable(ulr_render_test ${ULR_RENDER_TESTS})
  target_link_libraries(ulr_render_test PRIVATE ulr_render PkgConfig::EPOXY GTest::gtest_main)
  ulr_precompile_headers(ulr_render_test <gtest/gtest.h>)
  ulr_add_gtests(ulr_render_test)

  # Window tests need a display: ctest starts a virtual one with xvfb-run.
  add_executable(ulr_window_test context/window_context_xvfb_test.cpp)
  target_link_libraries(ulr_window_test PRIVATE ulr_render PkgConfig::EPOXY GTest::gtest_main)
  find_program(XVFB_RUN xvfb-run)
  if(XVFB_RUN)
    add_test(NAME WindowContext.UnderXvfb
             COMMAND ${XVFB_RUN} -a -s "-screen 0 640x480x24" $<TARGET_FILE:ulr_window_test>)
    set_tests_properties(WindowContext.UnderXvfb PROPERTIES LABELS gl TIMEOUT ${ULR_TIMEOUT_GL})
  else()
    message(WARNING "xvfb-run not found (package xvfb): the window test will not run")
  endif()
endif()
