#pragma once
// What a run will write, before it starts: the projected size of its run
// file from the scene alone, and the free space where it goes, so that a
// scene that would fill the disk (output.snapshot_every = 0.001 on a long
// box) is refused up front instead of failing hours in.
#include <cstdint>
#include <string>

#include "libsim/scene/scene.hpp"

namespace granflow::sim {

struct ProjectedSize {
  std::uint64_t frames = 0, samples = 0, thermo_rows = 0;
  std::uint64_t bytes = 0;  // everything but the crossings, which depend on the flow
  static constexpr std::uint64_t kBytesPerCrossing = 21;  // step, time, particle, direction
  std::string summary() const;  // "about 12.3 MB (401 frames of 20 disks, 102 mean-E samples; + 21 B per crossing)"
  std::int64_t n = 0;
};
ProjectedSize projected_size(const Scene& sc);

// Bytes free to an unprivileged writer in the file system holding `folder`
// (statvfs). GRANFLOW_FREE_BYTES overrides it (tests); an override that is not
// a whole number >= 0 is an InputError naming the variable.
std::uint64_t free_bytes(const std::string& folder);

// Throws InputError with the projection and the free space when a run file
// of `size` does not fit beside `path`.
void require_room(const ProjectedSize& size, const std::string& path);

// "12.3 MB", "640 kB", "17 B": decimal units, 3 significant digits.
std::string bytes_text(std::uint64_t bytes);

}  // namespace granflow::sim
