configure_file(core/version.hpp.in ${PROJECT_BINARY_DIR}/generated/libsim/core/version.hpp @ONLY)

add_library(granflow_sim
  scene/scene.cpp
  scene/initial.cpp
  neighbor/close_pairs.cpp
  neighbor/pair_list.cpp
  integrate/gear3.cpp
  integrate/gear6.cpp
  integrate/stability.cpp
  integrate/velocity_verlet.cpp
  integrate/registry.cpp
  run/compose.cpp
  run/free_flight.cpp
  run/flight_bounds.cpp
  run/run.cpp
  run/throughput.cpp
  observe/thermo.cpp
  io/h5.cpp
  io/h5_rows.cpp
  io/lammps_dump.cpp
  io/xdmf.cpp
  io/lammps_dump_writer.cpp
  io/extxyz.cpp
  io/atomic_file.cpp
  io/frames.cpp
  io/run_file.cpp
  io/checkpoint.cpp
  io/continuation.cpp
  io/initial_from.cpp
  io/output_size.cpp
  io/probe.cpp)
add_library(granflow::sim ALIAS granflow_sim)
set_target_properties(granflow_sim PROPERTIES EXPORT_NAME sim OUTPUT_NAME granflow_sim)
target_include_directories(granflow_sim PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/granflow>)
target_include_directories(granflow_sim PRIVATE ${HDF5_C_INCLUDE_DIRS} ${HDF5_INCLUDE_DIRS})
target_link_libraries(granflow_sim PUBLIC HDF5::HDF5 PRIVATE Boost::program_options)
target_link_libraries(granflow_sim PRIVATE Eigen3::Eigen)
target_compile_definitions(granflow_sim PUBLIC ${HDF5_C_DEFINITIONS})
install(FILES ${PROJECT_BINARY_DIR}/generated/libsim/core/version.hpp
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/granflow/libsim/core)
