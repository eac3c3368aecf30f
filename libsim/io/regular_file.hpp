#pragma once
// What a path names, before anything opens it: opening a FIFO blocks until a
// writer comes, and a device such as /dev/zero never ends, so every reader of
// a file it was handed (scene files, run files, checkpoints, LAMMPS dumps)
// refuses all but a regular file first, with this one message.
#include <filesystem>
#include <string>

#include "libsim/core/errors.hpp"

namespace granflow::sim {

/// Throws InputError "PREFIX'PATH' does not exist" or "PREFIX'PATH' is not a
/// regular file (a folder, a FIFO or a device)"; PREFIX is e.g. "scene file ".
inline void require_regular_file(const std::string& path, const std::string& prefix = "") {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(status)) throw InputError(prefix + "'" + path + "' does not exist");
  if (!std::filesystem::is_regular_file(status))
    throw InputError(prefix + "'" + path + "' is not a regular file (a folder, a FIFO or a device)");
}

}  // namespace granflow::sim
