find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(test_analysis
  test_flux.cpp
  test_spectra.cpp
  test_detection.cpp
  test_onset.cpp
  test_lifetimes.cpp
  test_episodes.cpp
  test_clusters.cpp
  test_fits.cpp
  test_energy.cpp
  test_trend.cpp
  test_rng.cpp
  test_flow_classes.cpp
  test_tracking.cpp
)
target_link_libraries(test_analysis PRIVATE granflow::analysis GTest::gtest_main)
# The rates libanalysis/README.md quotes, on more realisations (not a test).
add_executable(calibrate_analysis EXCLUDE_FROM_ALL calibrate.cpp)
target_link_libraries(calibrate_analysis PRIVATE granflow::analysis)
# The statistical tests run 1000 realisations each; ~60 s in all on one core.
gtest_discover_tests(test_analysis PROPERTIES TIMEOUT 300)

# granflow analyze on run files the engine makes in the test (links the
# reader, libsim, and the report library). One ctest entry: the suite makes
# its two run files once (about 3 s), then every test reads them.
if(TARGET granflow_report)
  add_executable(test_analyze_run test_analyze_run.cpp)
  target_link_libraries(test_analyze_run PRIVATE granflow::report granflow::present granflow::sim GTest::gtest_main)
  target_compile_definitions(test_analyze_run PRIVATE GRANFLOW_BIN="$<TARGET_FILE:granflow>")
  add_dependencies(test_analyze_run granflow)
  add_test(NAME analysis.analyze_run COMMAND test_analyze_run)
  # What analyze refuses and flags, on run data built in the test (no files).
  add_executable(test_run_input test_run_input.cpp)
  target_link_libraries(test_run_input PRIVATE granflow::report granflow::sim GTest::gtest_main)
  gtest_discover_tests(test_run_input TEST_PREFIX "analysis." PROPERTIES TIMEOUT 60)
  set_tests_properties(analysis.analyze_run PROPERTIES TIMEOUT 120)
endif()
