#include "libsim/io/frames.hpp"

#include <algorithm>
#include <cmath>

#include "libsim/core/errors.hpp"
#include "libsim/core/units.hpp"
#include "libsim/core/version.hpp"
#include "libsim/io/run_file.hpp"

namespace granflow::sim {

namespace {

const char* const kPos = "particles/all/position";
const char* const kVel = "particles/all/velocity";
const char* const kImage = "particles/all/image";
const char* const kAngle = "particles/all/angle";
const char* const kOmega = "particles/all/angular_velocity";

// Every per-frame dataset must be [F, n] or [F, n, 2], or a frame would be
// read past its end. Returns its F.
std::size_t frames_in(hid_t f, const std::string& group, std::size_t n, std::size_t dim) {
  const auto dims = h5::dims_of(f, group + "/value");
  const bool ok = dim == 1 ? dims.size() == 2 : dims.size() == 3 && dims[2] == dim;
  if (!ok || dims[1] != n)
    throw InputError(group + "/value is not [frames, " + std::to_string(n) + (dim == 1 ? "]" : ", 2]"));
  return static_cast<std::size_t>(dims[0]);
}

h5::Handle open_values(hid_t file, const char* group);

}  // namespace

FrameReader::FrameReader(const std::string& path) : path_(path) {
  // The run file's own checks first (its attributes against its scene_text,
  // every declared shape against the scene): the sizes below are then trusted.
  (void)read_run_file(path);
  file_ = h5::open_file(path);
  try {
    if (!h5::has_attr(file_, "format_version")) throw InputError("not a granflow run file (no format_version attribute)");
    const std::int64_t version = h5::read_attr_int(file_, "format_version");
    if (version != kRunFileFormat)
      throw InputError("run-file format " + std::to_string(version) + ", but this granflow reads format " +
                       std::to_string(kRunFileFormat));
    if (h5::has_attr(file_, "format_minor")) format_minor_ = h5::read_attr_int(file_, "format_minor");
    L_ = h5::read_attr_double(file_, "L");
    dt_ = h5::read_attr_double(file_, "scene.dt");
    sin_theta_ = h5::read_attr_double(file_, "scene.sin_theta");
    end_ = h5::read_attr_string(file_, "end");
    const std::int64_t n = h5::read_attr_int(file_, "scene.n");
    if (!(L_ > 0.0) || !std::isfinite(L_) || n < 0) throw InputError("attributes L or scene.n out of range");
    n_ = static_cast<std::size_t>(n);

    h5::Handle p = h5::open_group(file_, kPos);
    step_ = h5::read_ints(p, "step");
    time_ = h5::read_doubles(p, "time");
    if (time_.size() != step_.size()) throw InputError(std::string(kPos) + ": step and time differ in length");
    // A writer appends group after group: a kill mid-flush can leave one
    // ahead of the others, so the frames are those that every group holds.
    std::size_t frames = std::min(step_.size(), frames_in(file_, kPos, n_, 2));
    frames = std::min(frames, frames_in(file_, kVel, n_, 2));
    has_image_ = h5::exists(file_, kImage);
    if (has_image_) frames = std::min(frames, frames_in(file_, kImage, n_, 2));
    has_omega_ = h5::exists(file_, kOmega);
    if (has_omega_) frames = std::min(frames, frames_in(file_, kOmega, n_, 1));
    has_angle_ = h5::exists(file_, kAngle);
    if (has_angle_) frames = std::min(frames, frames_in(file_, kAngle, n_, 1));
    step_.resize(frames);
    time_.resize(frames);
    position_ = open_values(file_, kPos);
    velocity_ = open_values(file_, kVel);
    if (has_image_) image_ = open_values(file_, kImage);
    if (has_omega_) omega_ = open_values(file_, kOmega);
    if (has_angle_) angle_ = open_values(file_, kAngle);

    if (h5::exists(file_, "particles/base/position")) {
      h5::Handle b = h5::open_group(file_, "particles/base");
      const auto dims = h5::dims_of(b, "position");
      if (dims.size() != 2 || dims[1] != 2) throw InputError("particles/base/position is not [n_s, 2]");
      const auto xy = h5::read_doubles(b, "position");
      for (std::size_t k = 0; k + 1 < xy.size(); k += 2) {
        base_.x.push_back(xy[k]);
        base_.y.push_back(xy[k + 1]);
      }
    } else if (h5::has_attr(file_, "effects.base") && h5::read_attr_string(file_, "effects.base") == "on") {
      // Format 1.0 did not store the base: it is the scene's, at x_k = k (1 + 2 eps) d.
      const std::int64_t n_s = h5::read_attr_int(file_, "scene.n_s");
      if (n_s <= 0 || n_s > (1 << 24)) throw InputError("attribute scene.n_s out of range");
      for (std::int64_t k = 0; k < n_s; ++k) {
        base_.x.push_back(L_ * static_cast<double>(k) / static_cast<double>(n_s));
        base_.y.push_back(0.0);
      }
    }
    base_.radius = kRadius;
    radius_ = kRadius;
  } catch (const InputError& e) {
    throw InputError("'" + path + "': " + e.what());
  } catch (const std::runtime_error& e) {
    throw InputError("'" + path + "': damaged run file (" + std::string(e.what()) + ")");
  }
}

std::size_t FrameReader::frame_at(double t) const {
  std::size_t best = 0;
  for (std::size_t k = 1; k < time_.size(); ++k)
    if (std::abs(time_[k] - t) < std::abs(time_[best] - t)) best = k;
  return best;
}

namespace {

h5::Handle open_values(hid_t file, const char* group) {
  const std::string name = std::string(group) + "/value";
  h5::Handle d(H5Dopen2(file, name.c_str(), H5P_DEFAULT), H5Dclose);
  if (!d.valid()) throw InputError("cannot open dataset '" + name + "'");
  return d;
}

// Row k of a [F, n(, c)] dataset whose shape was checked: `values` per row.
template <class T>
std::vector<T> row(const h5::Handle& set, hid_t type, std::size_t k, std::size_t n, std::size_t c) {
  std::vector<T> v(n * c);
  if (v.empty()) return v;
  const int rank = c > 1 ? 3 : 2;
  const hsize_t start[3] = {k, 0, 0}, count[3] = {1, n, c};
  h5::Handle fs(H5Dget_space(set), H5Sclose);
  h5::Handle ms(H5Screate_simple(rank, count, nullptr), H5Sclose);
  if (!fs.valid() || !ms.valid() || H5Sselect_hyperslab(fs, H5S_SELECT_SET, start, nullptr, count, nullptr) < 0 ||
      H5Dread(set, type, ms, fs, H5P_DEFAULT, v.data()) < 0)
    throw InputError("cannot read frame " + std::to_string(k) + " (truncated or damaged file?)");
  return v;
}

}  // namespace

Frame FrameReader::frame(std::size_t k) const {
  if (k >= frames())
    throw InputError("'" + path_ + "': frame " + std::to_string(k) + " asked, the file holds " + std::to_string(frames()));
  Frame fr;
  fr.step = step_[k];
  fr.time = time_[k];
  try {
    const auto xy = row<double>(position_, H5T_NATIVE_DOUBLE, k, n_, 2);
    const auto v = row<double>(velocity_, H5T_NATIVE_DOUBLE, k, n_, 2);
    fr.x.resize(n_);
    fr.y.resize(n_);
    fr.vx.resize(n_);
    fr.vy.resize(n_);
    for (std::size_t i = 0; i < n_; ++i) {
      fr.x[i] = xy[2 * i];
      fr.y[i] = xy[2 * i + 1];
      fr.vx[i] = v[2 * i];
      fr.vy[i] = v[2 * i + 1];
    }
    if (has_image_) {
      const auto im = row<std::int32_t>(image_, H5T_NATIVE_INT32, k, n_, 2);
      fr.image.resize(n_);
      for (std::size_t i = 0; i < n_; ++i) fr.image[i] = im[2 * i];
    }
    if (has_omega_) fr.omega = row<double>(omega_, H5T_NATIVE_DOUBLE, k, n_, 1);
    if (has_angle_) fr.phi = row<double>(angle_, H5T_NATIVE_DOUBLE, k, n_, 1);
  } catch (const InputError& e) {
    throw InputError("'" + path_ + "': " + e.what());
  }
  return fr;
}

std::pair<double, double> y_extent(const Frame& f, const BaseDisks& base, double radius) {
  if (f.y.empty() && base.y.empty()) return {0.0, 1.0};
  double lo = INFINITY, hi = -INFINITY;
  for (double y : f.y) lo = std::min(lo, y - radius), hi = std::max(hi, y + radius);
  for (double y : base.y) lo = std::min(lo, y - base.radius), hi = std::max(hi, y + base.radius);
  return {lo, hi};
}

}  // namespace granflow::sim
