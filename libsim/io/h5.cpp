#include "libsim/io/h5.hpp"

#include <algorithm>
#include <array>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "libsim/core/errors.hpp"
#include "libsim/io/regular_file.hpp"

namespace granflow::sim::h5 {

namespace {
[[noreturn]] void fail(const std::string& what) { throw std::runtime_error("HDF5: " + what); }
hid_t check(hid_t id, const std::string& what) {
  if (id < 0) fail(what);
  return id;
}
void check(herr_t e, const std::string& what) {
  if (e < 0) fail(what);
}
Handle scalar_space() { return Handle(check(H5Screate(H5S_SCALAR), "scalar space"), H5Sclose); }
Handle simple_space(const std::vector<hsize_t>& d) {
  return Handle(check(H5Screate_simple(static_cast<int>(d.size()), d.data(), nullptr), "space"), H5Sclose);
}
Handle string_type(std::size_t len) {
  Handle t(check(H5Tcopy(H5T_C_S1), "string type"), H5Tclose);
  check(H5Tset_size(t, len > 0 ? len : 1), "string size");
  check(H5Tset_strpad(t, H5T_STR_NULLTERM), "string pad");
  return t;
}
Handle open_attr(hid_t obj, const std::string& name) {
  const hid_t a = H5Aopen(obj, name.c_str(), H5P_DEFAULT);
  if (a < 0) throw InputError("missing attribute '" + name + "'");
  return Handle(a, H5Aclose);
}
// H5Aread writes every element of the attribute: one that is not a single
// value would be written past the scalar it is read into.
Handle open_scalar_attr(hid_t obj, const std::string& name) {
  Handle a = open_attr(obj, name);
  Handle space(H5Aget_space(a), H5Sclose);
  if (!space.valid() || H5Sget_simple_extent_npoints(space) != 1)
    throw InputError("attribute '" + name + "' is not a single value");
  return a;
}
void write_attr_raw(hid_t obj, const std::string& name, hid_t type, hid_t space, const void* data) {
  if (H5Aexists(obj, name.c_str()) > 0) H5Adelete(obj, name.c_str());
  Handle a(check(H5Acreate2(obj, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), "attribute " + name), H5Aclose);
  if (H5Sget_simple_extent_npoints(space) > 0) check(H5Awrite(a, type, data), "write attribute " + name);  // [] has no data
}
// The size of the file `obj` lives in: no value read from it can be larger.
hsize_t size_of_file(hid_t obj) {
  Handle file(H5Iget_file_id(obj), H5Fclose);
  hsize_t size = 0;
  if (!file.valid() || H5Fget_filesize(file, &size) < 0) throw InputError("cannot tell the size of the file");
  return size;
}
// The version of the file's superblock, or -1 where no signature is found. The
// signature sits at 0 or at a power of two from 512 on (after a user block).
int superblock_version(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return -1;
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  static constexpr std::array<unsigned char, 8> kSignature{0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
  for (std::streamoff at = 0; at + 9 <= size; at = at == 0 ? 512 : 2 * at) {
    std::array<unsigned char, 9> head{};
    in.seekg(at);
    if (!in.read(reinterpret_cast<char*>(head.data()), head.size())) return -1;
    if (std::equal(kSignature.begin(), kSignature.end(), head.begin())) return head[8];
  }
  return -1;
}
Handle open_dataset(hid_t loc, const std::string& name) {
  if (!exists(loc, name)) throw InputError("missing dataset '" + name + "'");
  const hid_t d = H5Dopen2(loc, name.c_str(), H5P_DEFAULT);
  if (d < 0) throw InputError("missing dataset '" + name + "'");
  return Handle(d, H5Dclose);
}
}  // namespace

void silence_errors() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

Handle create_file(const std::string& path, bool swmr_format) {
  silence_errors();
  Handle fapl(check(H5Pcreate(H5P_FILE_ACCESS), "fapl"), H5Pclose);
  if (swmr_format) check(H5Pset_libver_bounds(fapl, H5F_LIBVER_LATEST, H5F_LIBVER_LATEST), "libver");
  const hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
  if (f < 0) throw InputError("cannot create '" + path + "'");
  return Handle(f, H5Fclose);
}

Handle open_file(const std::string& path) {
  silence_errors();
  require_regular_file(path);
  if (H5Fis_hdf5(path.c_str()) <= 0) throw InputError("'" + path + "' is not an HDF5 file, or it is truncated or unreadable");
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  // Only a file of superblock version 3 or later can be written in SWMR mode
  // (granflow's run files are): for an older one the SWMR-read open has no
  // purpose, and HDF5 1.10.8 can loop in it for ever on a crafted file
  // (docs/reliability.md, R3), so such a file is refused at once.
  if (f < 0 && superblock_version(path) >= 3) {  // being written, or killed
    // In SWMR-read mode HDF5 re-reads metadata whose checksum fails (a writer may
    // be mid-flush), sleeping 1, 2, 4, ... ns in between: with its default of 100
    // attempts a damaged file never gets an answer. 27 attempts wait <= 0.14 s.
    Handle fapl(check(H5Pcreate(H5P_FILE_ACCESS), "fapl"), H5Pclose);
    check(H5Pset_metadata_read_attempts(fapl, 27), "metadata read attempts");
    f = H5Fopen(path.c_str(), H5F_ACC_RDONLY | H5F_ACC_SWMR_READ, fapl);
  }
  if (f < 0) throw InputError("cannot open '" + path + "' (truncated or damaged HDF5 file)");
  return Handle(f, H5Fclose);
}

Handle open_file_rw(const std::string& path) {
  silence_errors();
  Handle fapl(check(H5Pcreate(H5P_FILE_ACCESS), "fapl"), H5Pclose);
  check(H5Pset_libver_bounds(fapl, H5F_LIBVER_LATEST, H5F_LIBVER_LATEST), "libver");
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, fapl);
  if (f < 0) throw std::runtime_error("cannot reopen '" + path + "' for writing");
  return Handle(f, H5Fclose);
}

void start_swmr_write(hid_t file) { check(H5Fstart_swmr_write(file), "start SWMR writing"); }

Handle create_group(hid_t loc, const std::string& name) {
  return Handle(check(H5Gcreate2(loc, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "group " + name), H5Gclose);
}

Handle open_group(hid_t loc, const std::string& name) {
  if (!exists(loc, name)) throw InputError("missing group '" + name + "'");
  const hid_t g = H5Gopen2(loc, name.c_str(), H5P_DEFAULT);
  if (g < 0) throw InputError("cannot open group '" + name + "'");
  return Handle(g, H5Gclose);
}

bool exists(hid_t loc, const std::string& path) {
  // Each component in turn: H5Lexists fails on a missing intermediate link,
  // and follows whatever link it passes through. granflow writes hard links
  // only; a soft, external or user-defined one in a file it reads would lead
  // to another object or another file (an external link can name any path on
  // the machine, a FIFO among them), so it is refused before it is followed.
  std::size_t pos = 0;
  while (true) {
    pos = path.find('/', pos + 1);
    const std::string part = path.substr(0, pos);
    if (!part.empty() && part != "/") {
      if (H5Lexists(loc, part.c_str(), H5P_DEFAULT) <= 0) return false;
      H5L_info_t info;
      if (H5Lget_info(loc, part.c_str(), &info, H5P_DEFAULT) < 0) return false;
      if (info.type != H5L_TYPE_HARD)
        throw InputError("'" + part + "' is " +
                         (info.type == H5L_TYPE_SOFT       ? "a soft"
                          : info.type == H5L_TYPE_EXTERNAL ? "an external"
                                                           : "a user-defined") +
                         " link; granflow's files hold none");
    }
    if (pos == std::string::npos) return true;
  }
}

void write_attr(hid_t obj, const std::string& name, double v) {
  write_attr_raw(obj, name, H5T_NATIVE_DOUBLE, scalar_space(), &v);
}
void write_attr(hid_t obj, const std::string& name, std::int64_t v) {
  write_attr_raw(obj, name, H5T_NATIVE_INT64, scalar_space(), &v);
}
void write_attr(hid_t obj, const std::string& name, const std::string& v) {
  Handle t = string_type(v.size() + 1);
  write_attr_raw(obj, name, t, scalar_space(), v.c_str());
}
void write_attr(hid_t obj, const std::string& name, const std::vector<std::int64_t>& v) {
  write_attr_raw(obj, name, H5T_NATIVE_INT64, simple_space({static_cast<hsize_t>(v.size())}), v.data());
}
void write_attr(hid_t obj, const std::string& name, const std::vector<std::string>& v) {
  std::size_t len = 1;
  for (const auto& s : v) len = std::max(len, s.size() + 1);
  std::vector<char> buf(len * v.size(), '\0');
  for (std::size_t k = 0; k < v.size(); ++k) v[k].copy(buf.data() + k * len, v[k].size());
  Handle t = string_type(len);
  write_attr_raw(obj, name, t, simple_space({static_cast<hsize_t>(v.size())}), buf.data());
}

bool has_attr(hid_t obj, const std::string& name) { return H5Aexists(obj, name.c_str()) > 0; }

double read_attr_double(hid_t obj, const std::string& name) {
  Handle a = open_scalar_attr(obj, name);
  double v = 0.0;
  if (H5Aread(a, H5T_NATIVE_DOUBLE, &v) < 0) throw InputError("attribute '" + name + "' is not a number");
  return v;
}
std::int64_t read_attr_int(hid_t obj, const std::string& name) {
  Handle a = open_scalar_attr(obj, name);
  Handle t(H5Aget_type(a), H5Tclose);
  if (H5Tget_class(t) != H5T_INTEGER) throw InputError("attribute '" + name + "' is not an integer");
  std::int64_t v = 0;
  if (H5Aread(a, H5T_NATIVE_INT64, &v) < 0) throw InputError("attribute '" + name + "' is not an integer");
  return v;
}
std::string read_attr_string(hid_t obj, const std::string& name) {
  Handle a = open_scalar_attr(obj, name);
  Handle t(H5Aget_type(a), H5Tclose);
  if (H5Tget_class(t) != H5T_STRING || H5Tis_variable_str(t) > 0)
    throw InputError("attribute '" + name + "' is not a fixed-length string");
  const std::size_t len = H5Tget_size(t);
  if (len > size_of_file(a)) throw InputError("attribute '" + name + "' claims more bytes than the file holds");
  std::string s(len, '\0');
  if (H5Aread(a, t, s.data()) < 0) throw InputError("cannot read attribute '" + name + "'");
  s.resize(s.find('\0') == std::string::npos ? len : s.find('\0'));
  return s;
}
std::vector<std::string> attr_names(hid_t obj) {
  std::vector<std::string> out;
  H5O_info_t info;
  if (H5Oget_info2(obj, &info, H5O_INFO_NUM_ATTRS) < 0) return out;
  for (hsize_t k = 0; k < info.num_attrs; ++k) {
    char buf[512];
    const ssize_t len = H5Aget_name_by_idx(obj, ".", H5_INDEX_CRT_ORDER, H5_ITER_INC, k, buf, sizeof buf, H5P_DEFAULT);
    if (len < 0) {
      if (H5Aget_name_by_idx(obj, ".", H5_INDEX_NAME, H5_ITER_INC, k, buf, sizeof buf, H5P_DEFAULT) < 0) continue;
    }
    out.emplace_back(buf);
  }
  return out;
}

template <class T>
static void write_whole(hid_t loc, const std::string& name, hid_t type, const std::vector<T>& v,
                        std::vector<hsize_t> dims) {
  if (dims.empty()) dims = {static_cast<hsize_t>(v.size())};
  Handle space = simple_space(dims);
  Handle d(check(H5Dcreate2(loc, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "dataset " + name),
           H5Dclose);
  if (!v.empty()) check(H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), "write " + name);
}
void write_dataset(hid_t loc, const std::string& name, const std::vector<double>& v, const std::vector<hsize_t>& dims) {
  write_whole(loc, name, H5T_NATIVE_DOUBLE, v, dims);
}
void write_dataset(hid_t loc, const std::string& name, const std::vector<std::int64_t>& v,
                   const std::vector<hsize_t>& dims) {
  write_whole(loc, name, H5T_NATIVE_INT64, v, dims);
}

Appendable::Appendable(hid_t loc, const std::string& name, hid_t mem_type, std::vector<hsize_t> row,
                       hsize_t chunk_rows)
    : type_(mem_type), row_(std::move(row)) {
  std::vector<hsize_t> dims{0}, max{H5S_UNLIMITED}, chunk{chunk_rows};
  for (hsize_t r : row_) {
    dims.push_back(r);
    max.push_back(r > 0 ? r : H5S_UNLIMITED);  // an empty row ([S, 0]: no tracked particle) still needs a chunk >= 1
    chunk.push_back(r > 0 ? r : 1);
  }
  Handle space(check(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), max.data()), "space " + name),
               H5Sclose);
  Handle dcpl(check(H5Pcreate(H5P_DATASET_CREATE), "dcpl"), H5Pclose);
  check(H5Pset_chunk(dcpl, static_cast<int>(chunk.size()), chunk.data()), "chunk " + name);
  set_ = Handle(check(H5Dcreate2(loc, name.c_str(), mem_type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT), "dataset " + name),
                H5Dclose);
}

Appendable::Appendable(hid_t loc, const std::string& name, hid_t mem_type) : type_(mem_type) {
  set_ = Handle(check(H5Dopen2(loc, name.c_str(), H5P_DEFAULT), "open " + name), H5Dclose);
  Handle space(check(H5Dget_space(set_), "space " + name), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space);
  std::vector<hsize_t> dims(static_cast<std::size_t>(std::max(rank, 1)));
  H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  rows_ = dims[0];
  row_.assign(dims.begin() + 1, dims.end());
}

void Appendable::append(const void* data, hsize_t rows) {
  if (rows == 0) return;
  std::vector<hsize_t> dims{rows_ + rows}, start{rows_}, count{rows};
  for (hsize_t r : row_) {
    dims.push_back(r);
    start.push_back(0);
    count.push_back(r);
  }
  check(H5Dset_extent(set_, dims.data()), "extend");
  Handle file_space(check(H5Dget_space(set_), "space"), H5Sclose);
  check(H5Sselect_hyperslab(file_space, H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr), "select");
  Handle mem_space = simple_space(count);
  check(H5Dwrite(set_, type_, mem_space, file_space, H5P_DEFAULT, data), "append");
  rows_ += rows;
}

std::vector<hsize_t> dims_of(hid_t loc, const std::string& name) {
  Handle d = open_dataset(loc, name);
  Handle space(H5Dget_space(d), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space);
  if (rank < 0) throw InputError("dataset '" + name + "' has no shape");
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  // A damaged or crafted file can claim any shape: refuse one whose values the
  // file cannot hold before anything is allocated for them. granflow writes no
  // filters, so each value it reads is stored; a filtered (compressed) dataset
  // may expand at most 1024-fold.
  Handle type(H5Dget_type(d), H5Tclose);
  Handle dcpl(H5Dget_create_plist(d), H5Pclose);
  const std::size_t value_size = type.valid() ? H5Tget_size(type) : 0;
  if (value_size == 0 || !dcpl.valid()) throw InputError("dataset '" + name + "' is unreadable");
  const hsize_t file_size = size_of_file(d);
  // Raw data kept outside the file (external storage, a virtual dataset's
  // sources) is not the file's to vouch for: granflow writes neither.
  const H5D_layout_t layout = H5Pget_layout(dcpl);
  if ((layout != H5D_CONTIGUOUS && layout != H5D_CHUNKED && layout != H5D_COMPACT) || H5Pget_external_count(dcpl) != 0)
    throw InputError("dataset '" + name + "' keeps its values outside the file; granflow's files do not");
  const bool filtered = H5Pget_nfilters(dcpl) != 0;
  hsize_t bytes = value_size;
  for (hsize_t k : dims) {
    if (k != 0 && bytes > ~hsize_t{0} / 1024 / k) throw InputError("dataset '" + name + "' claims an impossible shape");
    bytes *= k;
  }
  if (bytes > 0 && (filtered ? bytes / 1024 > file_size : bytes > H5Dget_storage_size(d) || bytes > file_size))
    throw InputError("dataset '" + name + "' claims " + std::to_string(bytes) + " bytes, more than the file holds (damaged file)");
  return dims;
}

namespace {
std::string shape_text(const std::vector<hsize_t>& dims) {
  std::string s = "[";
  for (std::size_t k = 0; k < dims.size(); ++k) s += (k ? ", " : "") + std::to_string(dims[k]);
  return s + "]";
}
}  // namespace

std::vector<hsize_t> dims_of(hid_t loc, const std::string& name, const Shape& expect) {
  auto dims = dims_of(loc, name);
  auto full_name = [&] {  // "final_state/x" rather than "x"
    char buf[256];
    const ssize_t len = H5Iget_name(loc, buf, sizeof buf);
    const std::string group = len > 0 && static_cast<std::size_t>(len) < sizeof buf ? std::string(buf, static_cast<std::size_t>(len)) : "";
    return group.empty() || group == "/" ? name : group.substr(1) + "/" + name;
  };
  const bool rows_ok = !dims.empty() && dims[0] <= expect.max_rows;
  const bool row_ok = dims.size() == expect.row.size() + 1 && std::equal(expect.row.begin(), expect.row.end(), dims.begin() + 1);
  if (!rows_ok || !row_ok) {
    std::vector<hsize_t> want{expect.max_rows};
    want.insert(want.end(), expect.row.begin(), expect.row.end());
    throw InputError("dataset '" + full_name() + "' has shape " + shape_text(dims) + " where at most " +
                     shape_text(want) + " belongs");
  }
  return dims;
}

template <class T>
static std::vector<T> read_all(hid_t loc, const std::string& name, hid_t type, const std::vector<hsize_t>& dims) {
  hsize_t total = 1;
  for (hsize_t d : dims) total *= d;
  std::vector<T> v(total);
  Handle d = open_dataset(loc, name);
  if (total > 0 && H5Dread(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
    throw InputError("cannot read dataset '" + name + "' (truncated file?)");
  return v;
}
std::vector<double> read_doubles(hid_t loc, const std::string& name) {
  return read_all<double>(loc, name, H5T_NATIVE_DOUBLE, dims_of(loc, name));
}
std::vector<std::int64_t> read_ints(hid_t loc, const std::string& name) {
  return read_all<std::int64_t>(loc, name, H5T_NATIVE_INT64, dims_of(loc, name));
}
std::vector<double> read_doubles(hid_t loc, const std::string& name, const Shape& expect) {
  return read_all<double>(loc, name, H5T_NATIVE_DOUBLE, dims_of(loc, name, expect));
}
std::vector<std::int64_t> read_ints(hid_t loc, const std::string& name, const Shape& expect) {
  return read_all<std::int64_t>(loc, name, H5T_NATIVE_INT64, dims_of(loc, name, expect));
}

std::vector<double> read_double_rows(hid_t loc, const std::string& name, hsize_t first, hsize_t count) {
  auto dims = dims_of(loc, name);
  if (dims.empty() || first > dims[0] || count > dims[0] - first) throw InputError("dataset '" + name + "': rows out of range");
  std::vector<hsize_t> start(dims.size(), 0), cnt = dims;
  start[0] = first;
  cnt[0] = count;
  hsize_t total = 1;
  for (hsize_t c : cnt) total *= c;
  std::vector<double> v(total);
  Handle d = open_dataset(loc, name);
  Handle fs(H5Dget_space(d), H5Sclose);
  H5Sselect_hyperslab(fs, H5S_SELECT_SET, start.data(), nullptr, cnt.data(), nullptr);
  Handle ms = simple_space(cnt);
  if (total > 0 && H5Dread(d, H5T_NATIVE_DOUBLE, ms, fs, H5P_DEFAULT, v.data()) < 0)
    throw InputError("cannot read rows of '" + name + "' (truncated file?)");
  return v;
}

}  // namespace granflow::sim::h5
