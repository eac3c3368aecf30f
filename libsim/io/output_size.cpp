#include "libsim/io/output_size.hpp"

#include <sys/statvfs.h>

#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "libsim/core/errors.hpp"

namespace granflow::sim {

namespace {

// Measured on granflow's own files (docs/run-file.md): the header, groups and
// base disks take about 120 kB; each frame's chunks about 64 B of index.
constexpr std::uint64_t kFixed = 128 * 1024, kPerFrameIndex = 64, kEnginePerDisk = 200;

}  // namespace

ProjectedSize projected_size(const Scene& sc) {
  ProjectedSize p;
  const auto steps = static_cast<std::uint64_t>(sc.total_steps());
  const auto n = static_cast<std::uint64_t>(sc.n), k = sc.track.size();
  const bool spin = sc.effects.spin_active();
  p.n = sc.n;
  p.frames = sc.snapshot_every > 0 ? steps / static_cast<std::uint64_t>(sc.every_steps(sc.snapshot_every)) + 1 : 0;
  p.samples = steps / static_cast<std::uint64_t>(sc.every_steps(sc.energy_every)) + 2;
  // A frame: position and velocity (2 doubles), image (2 int32), angle and omega (1 double each, with spin),
  // and a step and a time per group.
  const std::uint64_t groups = spin ? 5 : 3;
  const std::uint64_t frame = n * (16 + 8 + 16 + (spin ? 16 : 0)) + groups * 16 + kPerFrameIndex;
  // A sample: mean_E and E_tracked (step, time, values), once in the series and once in final_state/engine.
  const std::uint64_t sample = (24 + 16 + 8 * k) + (24 + 8 * k);
  p.thermo_rows = sc.thermo_every > 0 ? steps / static_cast<std::uint64_t>(sc.every_steps(sc.thermo_every)) + 1 : 0;
  p.bytes = kFixed + p.frames * frame + p.samples * sample + n * kEnginePerDisk + p.thermo_rows * 7 * 8;
  return p;
}

std::string ProjectedSize::summary() const {
  return "about " + bytes_text(bytes) + " (" + std::to_string(frames) + " frames of " + std::to_string(n) +
         " disks, " + std::to_string(samples) + " mean-E samples; + " + std::to_string(kBytesPerCrossing) +
         " B per crossing of x_f)";
}

std::uint64_t free_bytes(const std::string& folder) {
  if (const char* env = std::getenv("GRANFLOW_FREE_BYTES")) {
    std::uint64_t v = 0;
    const char* end = env + std::strlen(env);
    const auto r = std::from_chars(env, end, v);
    if (r.ec != std::errc() || r.ptr != end || env == end)
      throw InputError(std::string("GRANFLOW_FREE_BYTES = '") + env + "' is not a whole number of bytes >= 0");
    return v;
  }
  struct statvfs fs {};
  if (::statvfs(folder.c_str(), &fs) != 0)
    throw InputError("cannot ask the file system of '" + folder + "' for its free space: " + std::strerror(errno));
  return static_cast<std::uint64_t>(fs.f_bavail) * static_cast<std::uint64_t>(fs.f_frsize);
}

void require_room(const ProjectedSize& size, const std::string& path) {
  const std::string parent = std::filesystem::path(path).parent_path().string();
  const std::string folder = parent.empty() ? "." : parent;
  const std::uint64_t free = free_bytes(folder);
  if (size.bytes > free)
    throw InputError("the run would write " + size.summary() + " into '" + folder + "', but only " + bytes_text(free) +
                     " are free there; raise output.snapshot_every or make room");
}

std::string bytes_text(std::uint64_t bytes) {
  const char* units[] = {"B", "kB", "MB", "GB", "TB", "PB"};
  double v = static_cast<double>(bytes);
  int u = 0;
  while (v >= 1000.0 && u < 5) {
    v /= 1000.0;
    ++u;
  }
  char buf[32];
  if (u == 0) std::snprintf(buf, sizeof buf, "%llu B", static_cast<unsigned long long>(bytes));
  else std::snprintf(buf, sizeof buf, "%.3g %s", v, units[u]);
  return buf;
}

}  // namespace granflow::sim
