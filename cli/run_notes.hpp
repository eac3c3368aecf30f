#pragma once
// What every command that reads a run says about a run that did not finish
// normally: its numbers are then not those of a completed run.
#include <cstdio>
#include <string>

namespace granflow::cli {

inline void note_run_state(std::FILE* to, const char* command, const std::string& path, const std::string& end) {
  if (end == "failed")
    std::fprintf(to, "granflow %s: note: '%s' is a failed run (see its attribute failure); its last frames may be bad\n",
                 command, path.c_str());
  else if (end == "running")
    std::fprintf(to, "granflow %s: note: '%s' is incomplete (still running, or killed)\n", command, path.c_str());
}

}  // namespace granflow::cli
