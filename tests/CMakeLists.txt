# Unit tests mirror the solver's modules (tests/eos/... for solver/eos/...). One GoogleTest
# executable; CTest sees every test case with the label "unit".
file(GLOB_RECURSE INCHM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER INCHM_TEST_SOURCES EXCLUDE REGEX ".*/fuzz/.*")  # the fuzz targets (tests/fuzz, INCHM_FUZZ)
add_executable(inchm_tests ${INCHM_TEST_SOURCES})
target_link_libraries(inchm_tests PRIVATE inchm_core GTest::gtest GTest::gtest_main)
target_compile_definitions(inchm_tests PRIVATE INCHM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_include_directories(inchm_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
include(GoogleTest)
gtest_discover_tests(inchm_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# The V&V tiers as CTest labels (the same names as the pytest markers): `ctest -L "unit|quick"` runs the
# unit tests and the quick V&V tier (what CI runs), `ctest -L full` the published resolutions.
# Both go through scripts/vv, which keeps outputs and results under out/vv/<tier>/.
foreach(tier quick full)
  add_test(NAME vv_${tier} COMMAND ${CMAKE_SOURCE_DIR}/scripts/vv run --tier ${tier}
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(vv_${tier} PROPERTIES LABELS ${tier} TIMEOUT 14400
                       ENVIRONMENT "INCHM_BIN=$<TARGET_FILE:inchm>")
endforeach()
