# The report behind `granflow analyze`: summary, JSON, gnuplot figures.
# A library of its own so tests and other programs call it without a shell.
# It links the engine only for its reader modules (read_run.cpp, run_memory.cpp); the rest
# works on RunInput (plain arrays), and granflow_analysis stays engine-free.
add_library(granflow_report STATIC
  read_run.cpp
  run_memory.cpp
  read_dump.cpp
  analyze.cpp
  text.cpp
  json.cpp
  plots.cpp
)
add_library(granflow::report ALIAS granflow_report)
target_link_libraries(granflow_report PUBLIC granflow::analysis PRIVATE granflow::sim granflow::present)
