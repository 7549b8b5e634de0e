# How the GoogleTest suites become CTest tests: every test gets labels and a timeout.
#
# Labels (`ctest -L NAME`):
#   unit   - no GL, no COLMAP, seconds: `ctest -L unit` is the quick check while editing
#   gl     - renders through EGL (Mesa llvmpipe here)
#   colmap - runs the colmap tool (real or a stand-in script)
#   slow   - a minute or more: end-to-end reconstructions
# A test is `unit` unless a pattern below claims it; a pattern is a GoogleTest filter.
set(ULR_TESTS_GL
  "LumigraphTest.*" "BlendWeights.*OnTheGpu" "HeadlessContext.*" "Projection.*" "SynthTest.*"
  "ImportColmapTest.*" "ImportPszTest.*" "WebExport.*" "ImportPszTriangulation.*" "ImportPszRealData.C4040z*" "EvalTest.*" "Cli.*" "BadInput.*" "ProxyChoice.*")
set(ULR_TESTS_COLMAP "ColmapCli.*" "CameraModelSelection.*" "DenseStereo.*"
  "Reconstruct.*" "Cli.Reconstruct*" "ImportPszRealData.C4040z*" "ImportPszTriangulation.*" "PoissonMeshing.*")
set(ULR_TESTS_SLOW "Reconstruct.LensCapture*" "Reconstruct.CollarVisibilitySurfaceAgainstPoisson"
    "Reconstruct.MiddleburyTempleRingAgainstItsMeasuredCameras")
# Slow tests that start from what another one made (CTest fixtures: ctest runs the first
# before the others, which it then runs side by side): "FIXTURE SETUP USER...".
set(ULR_TESTS_SLOW_FIXTURES
  "lens_workspace Reconstruct.LensCaptureCamerasProxyAndHeldOutViews Reconstruct.LensCaptureWithMasksAsPeopleDrawThem Reconstruct.LensCaptureWithoutMasks")

set(ULR_TIMEOUT_UNIT 60)
set(ULR_TIMEOUT_GL 300)
set(ULR_TIMEOUT_COLMAP 300)
set(ULR_TIMEOUT_SLOW 900)

function(ulr_join_filter out)
  list(JOIN ARGN ":" joined)
  set(${out} "${joined}" PARENT_SCOPE)
endfunction()

# Registers TARGET's tests with CTest, each in exactly one group below, so that the
# filters never overlap and a new suite falls into `unit` by default. gl, colmap and
# slow tests get a CTest test each (they are seconds to minutes long, and a failure
# names itself); unit tests one per suite, since starting a test process (the libraries'
# relocations, ~0.4 s) costs more than most unit tests.
function(ulr_add_gtests target)
  ulr_join_filter(slow ${ULR_TESTS_SLOW})
  ulr_join_filter(colmap ${ULR_TESTS_COLMAP})
  ulr_join_filter(gl ${ULR_TESTS_GL})
  set(common DISCOVERY_TIMEOUT 60 DISCOVERY_MODE PRE_TEST)
  # The slow tests first (a high COST): with the rest of the suite beside them, not after.
  gtest_discover_tests(${target} ${common} TEST_FILTER "${slow}" TEST_LIST ${target}_slow_tests
                       PROPERTIES LABELS "slow;colmap;gl" TIMEOUT ${ULR_TIMEOUT_SLOW} COST 1000)
  gtest_discover_tests(${target} ${common} TEST_FILTER "${colmap}-${slow}"
                       PROPERTIES LABELS "colmap" TIMEOUT ${ULR_TIMEOUT_COLMAP})
  gtest_discover_tests(${target} ${common} TEST_FILTER "${gl}-${slow}:${colmap}"
                       PROPERTIES LABELS "gl" TIMEOUT ${ULR_TIMEOUT_GL})

  set(suites ${CMAKE_CURRENT_BINARY_DIR}/${target}_unit_suites.cmake)
  add_custom_command(TARGET ${target} POST_BUILD
                     COMMAND ${CMAKE_COMMAND} -DBINARY=$<TARGET_FILE:${target}> "-DFILTER=*"
                             "-DEXCLUDE=${slow}:${colmap}:${gl}" -DLABELS=unit -DTIMEOUT=${ULR_TIMEOUT_UNIT}
                             -DOUTPUT=${suites} -P ${PROJECT_SOURCE_DIR}/tests/discover_suites.cmake
                     BYPRODUCTS ${suites} VERBATIM)
  # Read by ctest; a binary that has not been built yet shows as a failing test.
  set(loader ${CMAKE_CURRENT_BINARY_DIR}/${target}_unit_suites_loader.cmake)
  file(WRITE ${loader} "if(EXISTS [=[${suites}]=])\n  include([=[${suites}]=])\nelse()\n"
                       "  add_test(${target}_NOT_BUILT ${target}_NOT_BUILT)\nendif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${loader})

  # Read by ctest after the discovery above has listed the slow tests.
  set(fixtures ${CMAKE_CURRENT_BINARY_DIR}/${target}_fixtures.cmake)
  file(WRITE ${fixtures} "")
  foreach(entry ${ULR_TESTS_SLOW_FIXTURES})
    string(REPLACE " " ";" words "${entry}")
    list(POP_FRONT words fixture setup)
    # list(FIND), not IN_LIST: ctest reads this file without the project's policies.
    file(APPEND ${fixtures} "list(FIND ${target}_slow_tests [=[${setup}]=] ulr_setup_index)\n"
                            "if(NOT ulr_setup_index EQUAL -1)\n"
                            "  set_tests_properties([=[${setup}]=] PROPERTIES FIXTURES_SETUP ${fixture})\n")
    foreach(user ${words})
      file(APPEND ${fixtures} "  set_tests_properties([=[${user}]=] PROPERTIES FIXTURES_REQUIRED ${fixture})\n")
    endforeach()
    file(APPEND ${fixtures} "endif()\n")
  endforeach()
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${fixtures})
endfunction()
