# The studies (studies/, granflow_studies): physics on short decisive runs,
# the runner (threads, resume after SIGKILL, MPI), the comparison with
# datasets/reference. About a minute on two cores.
add_executable(test_studies test_restitution.cpp test_regimes.cpp test_phase_diagram.cpp test_scaling.cpp
  test_runner.cpp test_reference.cpp test_accuracy.cpp test_json_keys.cpp)
target_link_libraries(test_studies PRIVATE granflow::studies GTest::gtest_main)
if(GRANFLOW_MPI AND MPIEXEC_EXECUTABLE)
  set(STUDIES_MPIEXEC "${MPIEXEC_EXECUTABLE}")
else()
  set(STUDIES_MPIEXEC "")
endif()
target_compile_definitions(test_studies PRIVATE GRANFLOW_BIN="$<TARGET_FILE:granflow>"
  GRANFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}" GRANFLOW_MPIEXEC="${STUDIES_MPIEXEC}")
add_dependencies(test_studies granflow)
gtest_discover_tests(test_studies TEST_PREFIX "studies." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
