# Exports and the run file's viewer data (issue 12): unit tests, and the
# exports read by the programs they are for (ParaView's pvpython, ASE, LAMMPS),
# each compared with what granflow reads itself. A reader that is not
# installed makes its test skip (exit 77), never pass.
add_executable(test_export test_export.cpp)
target_link_libraries(test_export PRIVATE granflow::sim GTest::gtest_main)
if(TARGET granflow_report)  # granflow analyze reading LAMMPS dumps
  target_sources(test_export PRIVATE test_lammps_dump.cpp)
  target_link_libraries(test_export PRIVATE granflow::report)
endif()
target_include_directories(test_export PRIVATE ${PROJECT_SOURCE_DIR}/tests/sim)
target_compile_definitions(test_export PRIVATE GRANFLOW_BIN="$<TARGET_FILE:granflow>"
  GRANFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_export granflow)
gtest_discover_tests(test_export DISCOVERY_TIMEOUT 60)

add_executable(export_expected_frames expected_frames.cpp)
target_link_libraries(export_expected_frames PRIVATE granflow::sim)

# Debian's python3 (python3-ase lives there), not another python3 earlier on PATH.
find_program(GRANFLOW_DEBIAN_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT GRANFLOW_DEBIAN_PYTHON)
  set(GRANFLOW_DEBIAN_PYTHON python3)
endif()
foreach(check IN ITEMS "paraview;xdmf;pvpython" "ase;extxyz;${GRANFLOW_DEBIAN_PYTHON}" "lammps;lammps-dump;lmp")
  list(GET check 0 name)
  list(GET check 1 format)
  list(GET check 2 program)
  add_test(NAME export.reader.${name}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_reader.sh $<TARGET_FILE:granflow>
            $<TARGET_FILE:export_expected_frames> ${format} ${program})
  set_tests_properties(export.reader.${name} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)
endforeach()

# A run of Debian's LAMMPS (datasets/lammps/slope_dump.in, 2 s) analysed by
# granflow analyze from its dump: n, L and the last mean E against LAMMPS's own.
add_test(NAME export.reader.lammps_run_analyzed
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_lammps_run.sh $<TARGET_FILE:granflow>
          ${PROJECT_SOURCE_DIR}/datasets/lammps/slope_dump.in)
set_tests_properties(export.reader.lammps_run_analyzed PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)

# granflow snapshot and movie: the PNG, SVG and GIF decoded by Pillow.
add_test(NAME export.pictures
  COMMAND bash -c "command -v gnuplot >/dev/null && ${GRANFLOW_DEBIAN_PYTHON} -c 'import PIL' 2>/dev/null || { echo 'gnuplot or python3-pil missing (scripts/setup.sh installs them): not checked'; exit 77; }; w=$(mktemp -d) && ${GRANFLOW_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_pictures.py $<TARGET_FILE:granflow> $w; s=$?; rm -rf $w; exit $s")
set_tests_properties(export.pictures PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)

# granflow movie -o FILE.mp4: ffmpeg's H.264, read back by ffprobe (skipped without ffmpeg).
add_test(NAME export.movie_mp4
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_mp4.sh $<TARGET_FILE:granflow>)
set_tests_properties(export.movie_mp4 PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)
