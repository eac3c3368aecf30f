#pragma once
// Reading rows of a dataset that grows along axis 0, in any native type: the
// run file's frames are doubles (positions, velocities) and int32 (image
// counts). Kept apart from h5.hpp so that h5.hpp's readers stay as they are.
#include <hdf5.h>

#include <string>
#include <vector>

namespace granflow::sim::h5 {

// Rows [first, first + count) of dataset `name` under `loc`, converted to
// `mem_type`, as raw bytes (H5Tget_size(mem_type) per value). Throws
// InputError naming the dataset for rows out of range or a damaged file.
std::vector<unsigned char> read_rows(hid_t loc, const std::string& name, hid_t mem_type, hsize_t first, hsize_t count);

}  // namespace granflow::sim::h5
