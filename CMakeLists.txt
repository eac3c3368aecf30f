cmake_minimum_required(VERSION 3.25)
project(granflow VERSION 0.1.0 LANGUAGES C CXX)

# Release by default: every figure granflow reports is measured on optimised code.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
# ISO mode: GCC then does not contract a*b+c into FMA behind our back, which
# would make a seed give different bits on machines with and without FMA.
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(GRANFLOW_NATIVE "Tune for this CPU (-march=native); results stay bit-identical because FP contraction is off" ON)
option(GRANFLOW_TESTS "Build the test suite" ON)
option(GRANFLOW_BENCHMARKS "Build the Google Benchmark micro-benchmarks" ON)
option(GRANFLOW_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(GRANFLOW_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only; scripts/fuzz.sh)" OFF)

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -ffp-contract=off)
if(GRANFLOW_NATIVE)
  add_compile_options(-march=native)
endif()
if(GRANFLOW_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(Boost 1.74 REQUIRED COMPONENTS program_options)
find_package(GSL REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)

# The commit a run file records; "unknown" outside a git checkout.
execute_process(COMMAND git rev-parse --short=12 HEAD
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
  OUTPUT_VARIABLE GRANFLOW_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT GRANFLOW_GIT_COMMIT)
  set(GRANFLOW_GIT_COMMIT "unknown")
endif()
# Configure again when HEAD moves (a commit, a checkout), so that a rebuild
# records the commit it was built from and not the one of the first configure.
execute_process(COMMAND git symbolic-ref -q HEAD
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
  OUTPUT_VARIABLE head_ref OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
foreach(ref HEAD packed-refs ${head_ref})
  execute_process(COMMAND git rev-parse --git-path ${ref}
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
    OUTPUT_VARIABLE git_path OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  list(APPEND granflow_git_files ${git_path})
endforeach()
foreach(f ${granflow_git_files})
  if(NOT IS_ABSOLUTE "${f}")
    set(f "${CMAKE_CURRENT_SOURCE_DIR}/${f}")
  endif()
  if(EXISTS "${f}")
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${f}")
  endif()
endforeach()

include(GNUInstallDirs)
add_subdirectory(libsim)
option(GRANFLOW_ANALYSIS "Build libanalysis" ON)
if(GRANFLOW_ANALYSIS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/libanalysis/CMakeLists.txt)
  add_subdirectory(libanalysis)
endif()
# The studies need libanalysis (and its presentation module, libanalysis/present).
if(TARGET granflow_analysis AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/studies/CMakeLists.txt)
  add_subdirectory(studies)
endif()
add_subdirectory(cli)

if(GRANFLOW_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GRANFLOW_FUZZ AND NOT GRANFLOW_TESTS)
  add_subdirectory(tests/fuzz)
endif()

# ---- install: program, the engine, libanalysis and its presentation module, headers, CMake package ----
include(CMakePackageConfigHelpers)
set(GRANFLOW_LIBS granflow_sim)
if(TARGET granflow_analysis)
  list(APPEND GRANFLOW_LIBS granflow_analysis granflow_present)
endif()
install(TARGETS ${GRANFLOW_LIBS} EXPORT granflowTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/granflow)
install(TARGETS granflow RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY libsim libanalysis DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/granflow
  FILES_MATCHING PATTERN "*.hpp")
install(EXPORT granflowTargets NAMESPACE granflow:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/granflow)
configure_package_config_file(cmake/granflowConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/granflowConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/granflow)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/granflowConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/granflowConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/granflowConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/granflow)
