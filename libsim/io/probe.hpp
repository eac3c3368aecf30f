#pragma once
// A crafted HDF5 file can crash HDF5 1.10.8 itself (docs/reliability.md, H1
// and H2), or make it loop or allocate without end (R3): no check in granflow
// runs before the library's own parsing. So the programs read a file they
// were handed in a forked child first, under a memory and a wall-time limit:
// if HDF5 dies, hangs or grows there, the child is ended and granflow refuses
// the file with a one-line message instead. The libraries' readers stay
// in-process (the fuzz targets need the fault to be seen); this is the process
// boundary around them.
#include <cstdint>
#include <functional>
#include <string>

namespace granflow::sim {

/// What a read of one file may take. Defaults (read_limits_for) follow from the
/// file's size: a reader holds at most a few times what the file stores (int8
/// directions become int64: 8x), plus HDF5's caches and the program itself.
struct ReadLimits {
  double seconds;       // wall time of the child
  std::uint64_t bytes;  // memory the child may add to what it inherited
  int poll_ms = 10;     // the parent's watch: how long it waits on the pipe between looks at the child
};
/// 10 s + 1 s per 16 MiB of file, and 512 MiB + 16 x the file's size;
/// GRANFLOW_READ_SECONDS and GRANFLOW_READ_MB override them (InputError naming
/// the variable for a value that is not a positive number).
ReadLimits read_limits_for(const std::string& path);

/// Runs `read` in a forked child with its stderr closed, under `limits`
/// (RLIMIT_AS, and the parent's watch of the child's resident size and time),
/// and waits for it.
/// - `read` returned: returns; the caller's own read then does the same work.
/// - `read` threw InputError: throws InputError with the same message (the
///   caller's read would give it too; it is not repeated in-process).
/// - `read` threw another std::exception: throws std::runtime_error with it.
/// - the child ran out of its memory or time, was killed by a signal or ended
///   any other way (a sanitizer's report, an abort): throws InputError naming
///   `path` and what happened, "...: a damaged or crafted file; refused,
///   nothing was changed".
void probe_read(const std::string& path, const std::function<void()>& read, const ReadLimits& limits);
void probe_read(const std::string& path, const std::function<void()>& read);  // read_limits_for(path)

}  // namespace granflow::sim
