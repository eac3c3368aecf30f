#pragma once
// "The same bits": every dataset of two HDF5 files, listed and compared byte
// for byte (attributes are not: `created` and `wall_seconds` differ between
// identical runs by design). Returns what differs, empty when nothing does.
#include <hdf5.h>

#include <map>
#include <string>
#include <vector>

namespace granflow::test {

inline std::map<std::string, std::vector<unsigned char>> dataset_bytes(const std::string& path) {
  std::map<std::string, std::vector<unsigned char>> out;
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return out;
  struct Ctx {
    hid_t f;
    std::map<std::string, std::vector<unsigned char>>* out;
  } ctx{f, &out};
  H5Ovisit2(
      f, H5_INDEX_NAME, H5_ITER_NATIVE,
      [](hid_t, const char* name, const H5O_info_t* info, void* p) -> herr_t {
        if (info->type != H5O_TYPE_DATASET) return 0;
        auto* c = static_cast<Ctx*>(p);
        const hid_t d = H5Dopen2(c->f, name, H5P_DEFAULT);
        const hid_t stored = H5Dget_type(d);
        const hid_t type = H5Tget_native_type(stored, H5T_DIR_ASCEND);
        const hid_t space = H5Dget_space(d);
        const auto count = static_cast<std::size_t>(H5Sget_simple_extent_npoints(space));
        std::vector<unsigned char> bytes(count * H5Tget_size(type));
        if (!bytes.empty()) H5Dread(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, bytes.data());
        (*c->out)[name] = std::move(bytes);
        H5Sclose(space);
        H5Tclose(type);
        H5Tclose(stored);
        H5Dclose(d);
        return 0;
      },
      &ctx, H5O_INFO_BASIC);
  H5Fclose(f);
  return out;
}

inline std::vector<std::string> differing_datasets(const std::string& a, const std::string& b) {
  const auto x = dataset_bytes(a), y = dataset_bytes(b);
  std::vector<std::string> diff;
  if (x.empty()) diff.push_back("no datasets in " + a);
  for (const auto& [name, bytes] : x) {
    const auto it = y.find(name);
    if (it == y.end()) diff.push_back(name + ": only in " + a);
    else if (it->second != bytes) diff.push_back(name + ": differs");
  }
  for (const auto& [name, bytes] : y)
    if (!x.count(name)) diff.push_back(name + ": only in " + b);
  return diff;
}

}  // namespace granflow::test
