#pragma once
// The disks a pipeline stage acts on: all of them (0 .. count-1, the plain loop
// that vectorises), or an ordered list of indices (the disks that are stepped
// while the others are in free flight). The branch between the two is taken
// once per call, outside the loop.
#include <cstddef>
#include <cstdint>
#include <span>

namespace granflow::sim {

struct DiskRange {
  const std::uint32_t* index = nullptr;  // null: every disk 0 .. count-1
  std::size_t count = 0;

  static constexpr std::size_t kFew = 8;
  static constexpr std::uint32_t kFirst[kFew] = {0, 1, 2, 3, 4, 5, 6, 7};

  static DiskRange all(std::size_t n) { return {nullptr, n}; }
  static DiskRange of(std::span<const std::uint32_t> list) { return {list.data(), list.size()}; }
  bool is_all() const { return index == nullptr; }

  // The disks as an index list (true, in `out`), or a plain range of many
  // disks for a vectorised loop (false). A plain range of fewer than kFew
  // disks (a lone disk's scene) is listed as 0 .. count-1: the vectorised
  // loop's set-up and remainder would cost more than the work, and the index
  // loop, which GCC leaves scalar, does the same arithmetic (same bits).
  bool listed(DiskRange& out) const {
    if (index == nullptr && count >= kFew) return false;
    out = index ? *this : DiskRange{kFirst, count};
    return true;
  }

  template <class F>
  void for_each(F&& f) const {
    if (DiskRange list; listed(list)) {
      for (std::size_t k = 0; k < list.count; ++k) f(static_cast<std::size_t>(list.index[k]));
    } else {
      for (std::size_t i = 0; i < count; ++i) f(i);
    }
  }
};

}  // namespace granflow::sim
