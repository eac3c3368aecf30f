#pragma once
// A crafted HDF5 file can crash HDF5 1.10.8 itself (docs/reliability.md, H1
// and H2): no check in granflow runs before the library's own parsing. So the
// programs read a file they were handed in a forked child first: if HDF5
// dies there, the child dies, and granflow refuses the file with a message
// instead of crashing. The libraries' readers stay in-process (the fuzz
// targets need the crash to be seen); this is the process boundary around
// them.
#include <functional>
#include <string>

namespace granflow::sim {

/// Runs `read` in a forked child with its stderr closed and waits for it.
/// Returns when the child finished normally (whether `read` returned or threw:
/// the caller's own read then gives the same result or the same message).
/// Throws InputError naming `path` when the child was killed by a signal or
/// ended in any other way (a sanitizer's report, an abort). Costs one extra
/// read of the file; the page cache makes the second one cheap.
void probe_read(const std::string& path, const std::function<void()>& read);

}  // namespace granflow::sim
