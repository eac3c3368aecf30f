# granflow_studies: every study of granflow (restitution, regimes, phase
# diagram, scaling, and the work-precision study behind `granflow accuracy`),
# the one ensemble runner behind them (threads, optional MPI) and their progress
# lines. Tables, JSON and figures go through libanalysis/present.
# The granflow program's study commands and tests/studies link it.
find_package(Threads REQUIRED)
find_package(MPI QUIET COMPONENTS C)
# On by default when an MPI (Debian: libopenmpi-dev) is found; -DGRANFLOW_MPI=OFF builds threads only.
option(GRANFLOW_MPI "Studies also run over MPI ranks under mpirun" ${MPI_C_FOUND})
if(GRANFLOW_MPI AND NOT MPI_C_FOUND)
  message(FATAL_ERROR "GRANFLOW_MPI is ON but no MPI was found (apt-get install libopenmpi-dev openmpi-bin)")
endif()

add_library(granflow_studies STATIC
  record.cpp
  runner.cpp
  mpi.cpp
  grid.cpp
  reference.cpp
  common.cpp
  restitution.cpp
  regimes.cpp
  phase_diagram.cpp
  scaling.cpp
  accuracy.cpp)
add_library(granflow::studies ALIAS granflow_studies)
target_link_libraries(granflow_studies PUBLIC granflow::sim granflow::analysis granflow::report granflow::present Threads::Threads)
set(GRANFLOW_REFERENCE_FILE ${PROJECT_SOURCE_DIR}/datasets/reference/paper.ini)
target_compile_definitions(granflow_studies PRIVATE
  GRANFLOW_REFERENCE_SOURCE="${GRANFLOW_REFERENCE_FILE}"
  GRANFLOW_REFERENCE_INSTALLED="${CMAKE_INSTALL_FULL_DATADIR}/granflow/reference/paper.ini")
if(GRANFLOW_MPI)
  target_link_libraries(granflow_studies PRIVATE MPI::MPI_C)
  target_compile_definitions(granflow_studies PRIVATE GRANFLOW_WITH_MPI=1)
  message(STATUS "granflow studies: MPI on (${MPI_C_LIBRARIES}); mpiexec ${MPIEXEC_EXECUTABLE}")
else()
  message(STATUS "granflow studies: MPI off (threads only)")
endif()
install(FILES ${GRANFLOW_REFERENCE_FILE} ${PROJECT_SOURCE_DIR}/datasets/reference/README.md
  DESTINATION ${CMAKE_INSTALL_DATADIR}/granflow/reference)
