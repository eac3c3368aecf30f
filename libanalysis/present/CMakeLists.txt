# granflow_present: the one JSON writer, text table and gnuplot driver that the
# analyze report (libanalysis/report) and every study (studies/) write with.
# Plain C++ with no engine and no libanalysis: both sides link it without
# pulling in the other.
add_library(granflow_present STATIC
  json.cpp
  table.cpp
  figure.cpp)
add_library(granflow::present ALIAS granflow_present)
set_target_properties(granflow_present PROPERTIES EXPORT_NAME present OUTPUT_NAME granflow_present)
target_include_directories(granflow_present PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/granflow>)
target_compile_features(granflow_present PUBLIC cxx_std_20)
