add_executable(granflow main.cpp cmd_run.cpp stop_signal.cpp cmd_bench.cpp cmd_info.cpp cmd_energy.cpp cmd_export.cpp cmd_picture.cpp picture.cpp mp4.cpp safe_read.cpp)
# cmd_run.cpp shows its progress with studies/progress.hpp (header only: no link to granflow_studies).
target_link_libraries(granflow PRIVATE granflow::sim Boost::program_options)
# Stored states the bench starts from (datasets/states/README.md).
target_compile_definitions(granflow PRIVATE
  GRANFLOW_STATES_SOURCE="${PROJECT_SOURCE_DIR}/datasets/states"
  GRANFLOW_STATES_INSTALLED="${CMAKE_INSTALL_FULL_DATADIR}/granflow/states")
install(DIRECTORY ${PROJECT_SOURCE_DIR}/datasets/states/ DESTINATION ${CMAKE_INSTALL_DATADIR}/granflow/states)
# granflow analyze: the report library of libanalysis/report.
if(TARGET granflow_report)
  target_sources(granflow PRIVATE cmd_analyze.cpp)
  target_link_libraries(granflow PRIVATE granflow::report)
  target_compile_definitions(granflow PRIVATE GRANFLOW_WITH_ANALYZE=1)
endif()
# The studies (restitution, regimes, phase-diagram, scaling-study, accuracy): their logic is the
# granflow_studies library in studies/ (tests/studies links it too).
if(TARGET granflow_studies)
  target_sources(granflow PRIVATE cmd_studies.cpp cmd_accuracy.cpp)
  target_link_libraries(granflow PRIVATE granflow::studies)
  target_compile_definitions(granflow PRIVATE GRANFLOW_WITH_STUDIES=1)
endif()
