#include "libsim/io/h5_rows.hpp"

#include "libsim/core/errors.hpp"
#include "libsim/io/h5.hpp"

namespace granflow::sim::h5 {

std::vector<unsigned char> read_rows(hid_t loc, const std::string& name, hid_t mem_type, hsize_t first, hsize_t count) {
  const auto dims = dims_of(loc, name);  // refuses shapes the file cannot hold
  if (dims.empty() || first > dims[0] || count > dims[0] - first)
    throw InputError("dataset '" + name + "': rows out of range");
  std::vector<hsize_t> start(dims.size(), 0), cnt = dims;
  start[0] = first;
  cnt[0] = count;
  hsize_t values = 1;
  for (hsize_t c : cnt) values *= c;
  std::vector<unsigned char> out(values * H5Tget_size(mem_type));
  if (values == 0) return out;
  Handle d(H5Dopen2(loc, name.c_str(), H5P_DEFAULT), H5Dclose);
  if (!d.valid()) throw InputError("missing dataset '" + name + "'");
  Handle fs(H5Dget_space(d), H5Sclose);
  Handle ms(H5Screate_simple(static_cast<int>(cnt.size()), cnt.data(), nullptr), H5Sclose);
  if (!fs.valid() || !ms.valid() ||
      H5Sselect_hyperslab(fs, H5S_SELECT_SET, start.data(), nullptr, cnt.data(), nullptr) < 0 ||
      H5Dread(d, mem_type, ms, fs, H5P_DEFAULT, out.data()) < 0)
    throw InputError("cannot read rows of '" + name + "' (truncated file?)");
  return out;
}

}  // namespace granflow::sim::h5
