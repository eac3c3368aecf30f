# Fuzz targets (docs/reliability.md). Two builds use this file:
#  - the normal one (any compiler, GRANFLOW_TESTS): replay_<target> runs the
#    target's entry point on every file of corpus/<target>, as ctest tests
#    fuzz.replay.<target>; no libFuzzer needed;
#  - GRANFLOW_FUZZ=ON with clang (scripts/fuzz.sh, build-fuzz/): fuzz_<target>,
#    the libFuzzer binaries.
set(GRANFLOW_FUZZ_TARGETS scene run_file lammps_dump)
foreach(target IN LISTS GRANFLOW_FUZZ_TARGETS)
  if(GRANFLOW_FUZZ)
    add_executable(fuzz_${target} fuzz_${target}.cpp)
    target_link_libraries(fuzz_${target} PRIVATE granflow::sim)
    target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  endif()
  if(GRANFLOW_TESTS)
    add_executable(replay_${target} replay.cpp fuzz_${target}.cpp)
    target_link_libraries(replay_${target} PRIVATE granflow::sim)
    add_test(NAME fuzz.replay.${target}
      COMMAND replay_${target} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target})
    # Under GRANFLOW_SANITIZE: HDF5's own leaks on damaged files only (lsan.supp).
    set_tests_properties(fuzz.replay.${target} PROPERTIES TIMEOUT 600
      ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0")
  endif()
endforeach()
# The hand-made hostile run files of the seed corpus (tests/fuzz/make_corpus.sh).
if(GRANFLOW_TESTS)
  add_executable(fuzz_make_corpus EXCLUDE_FROM_ALL make_corpus.cpp)
  target_link_libraries(fuzz_make_corpus PRIVATE granflow::sim)
endif()
# Every finding through every command that reads it, with the exit code and the
# one-line message it must give, in bounded time and memory
# (findings/expected.tsv; ctest fuzz.replay.finding.ID).
if(GRANFLOW_TESTS)
  add_executable(replay_finding replay_finding.cpp)
  set(GRANFLOW_FINDINGS_TABLE ${CMAKE_CURRENT_SOURCE_DIR}/findings/expected.tsv)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${GRANFLOW_FINDINGS_TABLE})
  file(READ ${GRANFLOW_FINDINGS_TABLE} findings_text)
  # Only the IDs are taken here: the messages hold ';', CMake's list separator.
  string(REGEX MATCHALL "\n[A-Za-z0-9_.-]+\t" finding_ids "\n${findings_text}")  # (MATCHALL re-anchors ^ at each match)
  foreach(id IN LISTS finding_ids)
    string(STRIP "${id}" id)
    add_test(NAME fuzz.replay.finding.${id}
      COMMAND replay_finding $<TARGET_FILE:granflow> ${GRANFLOW_FINDINGS_TABLE} ${id})
    set_tests_properties(fuzz.replay.finding.${id} PROPERTIES TIMEOUT 120)
  endforeach()
endif()
