add_executable(test_sim test_contact.cpp test_dynamics.cpp test_periodic.cpp test_effects.cpp test_scene.cpp
  test_cli.cpp test_probe.cpp test_run_file.cpp test_lammps.cpp test_resume.cpp test_random.cpp
  test_stability.cpp test_free_flight.cpp test_thermo.cpp test_base_lanes.cpp
  test_active_step.cpp)
target_link_libraries(test_sim PRIVATE granflow::sim GTest::gtest_main)
target_sources(test_sim PRIVATE test_hard_cases.cpp)
target_compile_definitions(test_sim PRIVATE GRANFLOW_BIN="$<TARGET_FILE:granflow>"
  GRANFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_sim granflow)
gtest_discover_tests(test_sim DISCOVERY_TIMEOUT 60)

# The physics suites again with every test scene stepped (free_flight = step;
# the default is jump, tests/sim/scenes.hpp): hard cases must hold in both modes.
add_test(NAME sim.step.physics COMMAND test_sim
  "--gtest_filter=HardCases*:*FastImpact*:*LongContact*:*Grazing*:*Dynamics*:*Periodic*:*Effects*:*Contact*:*Coincident*:*AtTheBound*:Lammps*:Random*:Stability*:DtCheck*")
set_tests_properties(sim.step.physics PROPERTIES ENVIRONMENT "GRANFLOW_TEST_FREE_FLIGHT=step")
