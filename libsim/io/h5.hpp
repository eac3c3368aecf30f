#pragma once
// A thin RAII layer over the HDF5 C API: handles that close themselves, typed
// attributes, and extendable datasets that grow along their first axis. Every
// failure becomes an exception naming the file and object.
#include <hdf5.h>

#include <cstdint>
#include <string>
#include <vector>

namespace granflow::sim::h5 {

class Handle {
 public:
  Handle() = default;
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = H5I_INVALID_HID; }
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = o.id_;
      close_ = o.close_;
      o.id_ = H5I_INVALID_HID;
    }
    return *this;
  }
  ~Handle() { reset(); }
  void reset() {
    if (id_ >= 0 && close_) close_(id_);
    id_ = H5I_INVALID_HID;
  }
  hid_t id() const { return id_; }
  operator hid_t() const { return id_; }
  bool valid() const { return id_ >= 0; }

 private:
  hid_t id_ = H5I_INVALID_HID;
  herr_t (*close_)(hid_t) = nullptr;
};

// HDF5 prints its own error stacks by default; granflow reports errors itself.
void silence_errors();

// swmr_format: the latest file format, which SWMR writing needs.
Handle create_file(const std::string& path, bool swmr_format = false);
// Read-only; a file still open by a writer, or left by a killed one, is opened
// in SWMR-read mode. Throws InputError if it is not HDF5 or is truncated.
Handle open_file(const std::string& path);
Handle open_file_rw(const std::string& path);
void start_swmr_write(hid_t file);
Handle create_group(hid_t loc, const std::string& name);
Handle open_group(hid_t loc, const std::string& name);  // throws InputError naming the group
bool exists(hid_t loc, const std::string& path);

void write_attr(hid_t obj, const std::string& name, double v);
void write_attr(hid_t obj, const std::string& name, std::int64_t v);
void write_attr(hid_t obj, const std::string& name, const std::string& v);
void write_attr(hid_t obj, const std::string& name, const std::vector<std::int64_t>& v);
void write_attr(hid_t obj, const std::string& name, const std::vector<std::string>& v);
bool has_attr(hid_t obj, const std::string& name);
double read_attr_double(hid_t obj, const std::string& name);
std::int64_t read_attr_int(hid_t obj, const std::string& name);
std::string read_attr_string(hid_t obj, const std::string& name);
std::vector<std::string> attr_names(hid_t obj);

// A whole dataset of fixed shape.
void write_dataset(hid_t loc, const std::string& name, const std::vector<double>& v, const std::vector<hsize_t>& dims = {});
void write_dataset(hid_t loc, const std::string& name, const std::vector<std::int64_t>& v,
                   const std::vector<hsize_t>& dims = {});

// A dataset that grows along axis 0; rows have the shape `row` (empty: scalars).
class Appendable {
 public:
  Appendable() = default;
  Appendable(hid_t loc, const std::string& name, hid_t mem_type, std::vector<hsize_t> row, hsize_t chunk_rows);
  // An existing one, to append after its current rows.
  Appendable(hid_t loc, const std::string& name, hid_t mem_type);
  void append(const void* data, hsize_t rows);
  hsize_t rows() const { return rows_; }

 private:
  Handle set_;
  hid_t type_ = H5I_INVALID_HID;
  std::vector<hsize_t> row_;
  hsize_t rows_ = 0;
};

std::vector<hsize_t> dims_of(hid_t loc, const std::string& name);

// What a reader expects of a dataset before it allocates for it: exactly the
// trailing dimensions `row` (empty: a list) and at most `max_rows` rows, as
// the scene the file carries allows. dims_of alone checks only against the
// file's size; a file of 20 KB can still claim a million disks' worth of a
// dataset it compresses.
struct Shape {
  std::vector<hsize_t> row;
  hsize_t max_rows;
};
// Throws InputError "dataset 'NAME' has shape [..] where at most [..] belongs".
std::vector<hsize_t> dims_of(hid_t loc, const std::string& name, const Shape& expect);
std::vector<double> read_doubles(hid_t loc, const std::string& name, const Shape& expect);
std::vector<std::int64_t> read_ints(hid_t loc, const std::string& name, const Shape& expect);
std::vector<double> read_doubles(hid_t loc, const std::string& name);
std::vector<std::int64_t> read_ints(hid_t loc, const std::string& name);
// Rows [first, first + count) of a dataset of doubles.
std::vector<double> read_double_rows(hid_t loc, const std::string& name, hsize_t first, hsize_t count);

}  // namespace granflow::sim::h5
