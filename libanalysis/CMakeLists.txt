# libanalysis: functions of plain arrays (no engine, no HDF5). See README.md.
add_library(granflow_analysis
  common/rng.cpp
  flux/flux.cpp
  flux/flux_spectrum.cpp
  flux/crossing_spectrum.cpp
  spectra/fft.cpp
  spectra/detrend.cpp
  spectra/window.cpp
  spectra/welch.cpp
  spectra/peak.cpp
  spectra/significance.cpp
  spectra/periodicity.cpp
  spectra/autocorrelation.cpp
  onset/onset.cpp
  lifetimes/kaplan_meier.cpp
  lifetimes/exponential.cpp
  lifetimes/episodes.cpp
  clusters/density.cpp
  clusters/cluster.cpp
  clusters/spacetime.cpp
  clusters/bodies.cpp
  clusters/tracking.cpp
  fits/power_law.cpp
  classify/flow_class.cpp
  classify/flow_analysis.cpp
  energy/restitution.cpp
  energy/series_stats.cpp
  energy/trend.cpp
)
add_library(granflow::analysis ALIAS granflow_analysis)
target_include_directories(granflow_analysis PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:include/granflow>)
target_compile_features(granflow_analysis PUBLIC cxx_std_20)
target_link_libraries(granflow_analysis PUBLIC GSL::gsl PkgConfig::FFTW3 Eigen3::Eigen)

# The presentation module (JSON, tables, gnuplot) and the report of `granflow
# analyze` built on it; the report also links the engine for its readers.
add_subdirectory(present)
add_subdirectory(report)
