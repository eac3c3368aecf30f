// Writes the hand-made hostile run files and checkpoints of the run_file seed
// corpus: copies of a real (small) run file and checkpoint, each edited in one
// way a damaged, foreign or crafted file can differ. tests/fuzz/make_corpus.sh
// calls it; not part of the test suite.
//   fuzz_make_corpus RUN.h5 CHECKPOINT.ckpt OUTDIR
#include <hdf5.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "libsim/io/h5.hpp"

namespace fs = std::filesystem;
namespace h5 = granflow::sim::h5;

namespace {

void need(bool ok, const std::string& what) {
  if (!ok) throw std::runtime_error("make_corpus: " + what);
}

// A copy of `from` at OUTDIR/name, opened read-write and handed to `edit`.
void variant(const std::string& from, const fs::path& dir, const std::string& name,
             const std::function<void(hid_t)>& edit) {
  const fs::path to = dir / name;
  fs::copy_file(from, to, fs::copy_options::overwrite_existing);
  const hid_t f = H5Fopen(to.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  need(f >= 0, "cannot open " + to.string());
  edit(f);
  need(H5Fclose(f) >= 0, "cannot close " + to.string());
  std::printf("  %s\n", name.c_str());
}

void remove_link(hid_t f, const char* path) { need(H5Ldelete(f, path, H5P_DEFAULT) >= 0, std::string("delete ") + path); }
void remove_attr(hid_t obj, const char* name) { need(H5Adelete(obj, name) >= 0, std::string("delete attr ") + name); }

void set_rows(hid_t f, const char* path, hsize_t rows) {
  const hid_t d = H5Dopen2(f, path, H5P_DEFAULT);
  need(d >= 0, std::string("open ") + path);
  const hid_t space = H5Dget_space(d);
  std::vector<hsize_t> dims(static_cast<std::size_t>(H5Sget_simple_extent_ndims(space)));
  H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  H5Sclose(space);
  dims[0] = rows;
  need(H5Dset_extent(d, dims.data()) >= 0, std::string("extend ") + path);
  H5Dclose(d);
}

template <class T>
void replace_dataset(hid_t f, const char* path, hid_t type, const std::vector<T>& v, std::vector<hsize_t> dims = {}) {
  if (H5Lexists(f, path, H5P_DEFAULT) > 0) remove_link(f, path);
  if (dims.empty()) dims = {static_cast<hsize_t>(v.size())};
  const hid_t space = H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr);
  const hid_t d = H5Dcreate2(f, path, type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  need(d >= 0, std::string("create ") + path);
  if (!v.empty()) need(H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) >= 0, std::string("write ") + path);
  H5Dclose(d);
  H5Sclose(space);
}

void string_dataset(hid_t f, const char* path) {
  remove_link(f, path);
  const hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, 4);
  const hsize_t dims[1] = {2};
  const hid_t space = H5Screate_simple(1, dims, nullptr);
  const hid_t d = H5Dcreate2(f, path, t, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  need(d >= 0, std::string("create ") + path);
  need(H5Dwrite(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, "abcdefgh") >= 0, "write string dataset");
  H5Dclose(d);
  H5Sclose(space);
  H5Tclose(t);
}

void vlen_string_attr(hid_t obj, const char* name, const char* value) {
  if (H5Aexists(obj, name) > 0) remove_attr(obj, name);
  const hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, H5T_VARIABLE);
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t a = H5Acreate2(obj, name, t, space, H5P_DEFAULT, H5P_DEFAULT);
  need(a >= 0, std::string("create attr ") + name);
  need(H5Awrite(a, t, &value) >= 0, "write vlen attr");
  H5Aclose(a);
  H5Sclose(space);
  H5Tclose(t);
}

void int_array_attr(hid_t obj, const char* name, std::vector<std::int64_t> v) {
  if (H5Aexists(obj, name) > 0) remove_attr(obj, name);
  h5::write_attr(obj, name, v);
}

// A dataset of `rows` zeros, chunked and deflated: a few hundred bytes in the
// file, so that only the scene (not the file's size) can say it is too long.
void compressed_zeros(hid_t f, const char* path, hsize_t rows, std::vector<hsize_t> row = {}) {
  if (H5Lexists(f, path, H5P_DEFAULT) > 0) remove_link(f, path);
  std::vector<hsize_t> dims{rows}, chunk{std::min<hsize_t>(rows, 65536)};
  for (hsize_t r : row) {
    dims.push_back(r);
    chunk.push_back(r);
  }
  const hid_t space = H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr);
  const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
  H5Pset_chunk(dcpl, static_cast<int>(chunk.size()), chunk.data());
  H5Pset_deflate(dcpl, 9);
  const hid_t d = H5Dcreate2(f, path, H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
  need(d >= 0, std::string("create ") + path);
  hsize_t total = 1;
  for (hsize_t k : dims) total *= k;
  const std::vector<double> zeros(total, 0.0);
  need(H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, zeros.data()) >= 0, std::string("write ") + path);
  H5Dclose(d);
  H5Pclose(dcpl);
  H5Sclose(space);
}

// An attribute of `count` integers where one belongs: H5Aread would write
// them all into the one it is read into.
void int_attr_array(hid_t obj, const char* name, std::size_t count) {
  if (H5Aexists(obj, name) > 0) remove_attr(obj, name);
  h5::write_attr(obj, name, std::vector<std::int64_t>(count, 3));
}

// A scene_text with one line replaced (or added at the end of its section).
std::string edited_scene(hid_t f, const std::string& key, const std::string& line) {
  std::string text = h5::read_attr_string(f, "scene_text");
  const std::size_t at = text.find("\n" + key + " = ");
  need(at != std::string::npos, "no " + key + " in scene_text");
  const std::size_t end = text.find('\n', at + 1);
  text.replace(at + 1, end - at - 1, line);
  return text;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: %s RUN.h5 CHECKPOINT.ckpt OUTDIR\n", argv[0]);
    return 2;
  }
  h5::silence_errors();
  const std::string run = argv[1], ckpt = argv[2];
  const fs::path out = argv[3];
  fs::create_directories(out);
  try {
    // ---- run files ----
    variant(run, out, "run-version-2.h5", [](hid_t f) { h5::write_attr(f, "format_version", std::int64_t{2}); });
    variant(run, out, "run-version-text.h5", [](hid_t f) { h5::write_attr(f, "format_version", std::string("1")); });
    variant(run, out, "run-version-double.h5", [](hid_t f) { h5::write_attr(f, "format_version", 1.0); });
    variant(run, out, "run-no-version.h5", [](hid_t f) { remove_attr(f, "format_version"); });
    variant(run, out, "run-no-mean_E.h5", [](hid_t f) { remove_link(f, "observables/mean_E"); });
    variant(run, out, "run-no-observables.h5", [](hid_t f) { remove_link(f, "observables"); });
    variant(run, out, "run-no-crossings.h5", [](hid_t f) { remove_link(f, "crossings"); });
    variant(run, out, "run-no-position.h5", [](hid_t f) { remove_link(f, "particles/all/position"); });
    variant(run, out, "run-no-end.h5", [](hid_t f) { remove_attr(f, "end"); });
    variant(run, out, "run-no-scene-text.h5", [](hid_t f) { remove_attr(f, "scene_text"); });
    variant(run, out, "run-n-as-text.h5", [](hid_t f) { h5::write_attr(f, "scene.n", std::string("three")); });
    variant(run, out, "run-L-as-text.h5", [](hid_t f) { h5::write_attr(f, "L", std::string("five")); });
    variant(run, out, "run-scene-text-bad.h5",
            [](hid_t f) { h5::write_attr(f, "scene_text", std::string("[scene]\nn = -1\nrho = nan\n")); });
    variant(run, out, "run-scene-text-vlen.h5", [](hid_t f) { vlen_string_attr(f, "scene_text", "[scene]\nn = 3\n"); });
    variant(run, out, "run-end-vlen.h5", [](hid_t f) { vlen_string_attr(f, "end", "completed"); });
    variant(run, out, "run-mean_E-huge-extent.h5", [](hid_t f) { set_rows(f, "observables/mean_E/value", hsize_t{1} << 40); });
    variant(run, out, "run-crossings-huge-extent.h5", [](hid_t f) { set_rows(f, "crossings/step", hsize_t{1} << 61); });
    variant(run, out, "run-position-huge-extent.h5",
            [](hid_t f) { set_rows(f, "particles/all/position/value", hsize_t{1} << 50); });
    variant(run, out, "run-mean_E-longer.h5", [](hid_t f) { set_rows(f, "observables/mean_E/value", 3); });
    variant(run, out, "run-mean_E-empty.h5", [](hid_t f) {
      set_rows(f, "observables/mean_E/step", 0);
      set_rows(f, "observables/mean_E/time", 0);
      set_rows(f, "observables/mean_E/value", 0);
    });
    variant(run, out, "run-time-as-text.h5", [](hid_t f) { string_dataset(f, "observables/mean_E/time"); });
    variant(run, out, "run-final-x-2d.h5", [](hid_t f) {
      replace_dataset<double>(f, "final_state/x", H5T_NATIVE_DOUBLE, {1, 2, 3, 4, 5, 6}, {3, 2});
    });
    variant(run, out, "run-final-x-empty.h5",
            [](hid_t f) { replace_dataset<double>(f, "final_state/x", H5T_NATIVE_DOUBLE, {}); });
    variant(run, out, "run-tracked-text.h5", [](hid_t f) {
      const hid_t g = H5Gopen2(f, "observables/E_tracked", H5P_DEFAULT);
      h5::write_attr(g, "particles", std::string("one"));
      H5Gclose(g);
    });
    variant(run, out, "run-tracked-many.h5", [](hid_t f) {
      const hid_t g = H5Gopen2(f, "observables/E_tracked", H5P_DEFAULT);
      int_array_attr(g, "particles", std::vector<std::int64_t>(1000, 7));
      H5Gclose(g);
    });
    variant(run, out, "run-x_f-missing.h5", [](hid_t f) {
      const hid_t g = H5Gopen2(f, "crossings", H5P_DEFAULT);
      remove_attr(g, "x_f");
      H5Gclose(g);
    });
    // Sizes and attributes checked against the scene the file carries.
    variant(run, out, "run-n-huge.h5", [](hid_t f) { h5::write_attr(f, "scene.n", std::int64_t{4611686018427387904}); });
    variant(run, out, "run-scene-text-n-huge.h5", [](hid_t f) {
      h5::write_attr(f, "scene_text", edited_scene(f, "n", "n = 4611686018427387904"));
      h5::write_attr(f, "scene.n", std::int64_t{4611686018427387904});
    });
    variant(run, out, "run-n_s-contradicts.h5", [](hid_t f) { h5::write_attr(f, "scene.n_s", std::int64_t{7}); });
    variant(run, out, "run-L-contradicts.h5", [](hid_t f) { h5::write_attr(f, "L", 1e300); });
    variant(run, out, "run-dt-contradicts.h5", [](hid_t f) { h5::write_attr(f, "scene.dt", 1e-300); });
    variant(run, out, "run-epsilon-contradicts.h5", [](hid_t f) { h5::write_attr(f, "model.epsilon", 0.5); });
    variant(run, out, "run-n-array.h5", [](hid_t f) { int_attr_array(f, "scene.n", 1000); });
    variant(run, out, "run-format-version-array.h5", [](hid_t f) { int_attr_array(f, "format_version", 64); });
    variant(run, out, "run-steps-done-huge.h5", [](hid_t f) { h5::write_attr(f, "steps_done", std::int64_t{1} << 60); });
    variant(run, out, "run-mean_E-million-compressed.h5", [](hid_t f) {
      compressed_zeros(f, "observables/mean_E/value", 1000000);
    });
    variant(run, out, "run-position-wrong-n.h5", [](hid_t f) {
      compressed_zeros(f, "particles/all/position/value", 2, {100000, 2});
    });
    variant(run, out, "run-final-x-million.h5", [](hid_t f) { compressed_zeros(f, "final_state/x", 1000000); });
    variant(run, out, "run-crossing-particle-zero.h5", [](hid_t f) {  // one crossing, of a disk numbered 0 (they start at 1)
      replace_dataset<std::int64_t>(f, "crossings/step", H5T_NATIVE_INT64, {1});
      replace_dataset<double>(f, "crossings/time", H5T_NATIVE_DOUBLE, {1e-4});
      replace_dataset<std::int32_t>(f, "crossings/particle", H5T_NATIVE_INT32, {0});
      replace_dataset<std::int8_t>(f, "crossings/direction", H5T_NATIVE_INT8, {1});
    });
    variant(run, out, "run-energy-steps-reversed.h5", [](hid_t f) {
      auto steps = h5::read_ints(f, "observables/mean_E/step");
      std::reverse(steps.begin(), steps.end());
      replace_dataset<std::int64_t>(f, "observables/mean_E/step", H5T_NATIVE_INT64, steps);
    });
    // Links and storage that lead out of the file.
    variant(run, out, "run-external-link.h5", [](hid_t f) {
      remove_link(f, "observables");
      need(H5Lcreate_external("/dev/zero", "/observables", f, "observables", H5P_DEFAULT, H5P_DEFAULT) >= 0, "elink");
    });
    variant(run, out, "run-soft-link.h5", [](hid_t f) {
      remove_link(f, "crossings");
      need(H5Lcreate_soft("/observables/mean_E", f, "crossings", H5P_DEFAULT, H5P_DEFAULT) >= 0, "soft link");
    });
    variant(run, out, "run-external-storage.h5", [](hid_t f) {
      const char* path = "observables/mean_E/time";
      const hsize_t rows = h5::dims_of(f, path)[0];
      remove_link(f, path);
      const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
      need(H5Pset_external(dcpl, "/dev/zero", 0, rows * 8) >= 0, "external");
      const hid_t space = H5Screate_simple(1, &rows, nullptr);
      const hid_t d = H5Dcreate2(f, path, H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
      need(d >= 0, "create external");
      H5Dclose(d);
      H5Sclose(space);
      H5Pclose(dcpl);
    });
    // ---- checkpoints ----
    variant(ckpt, out, "ckpt-version-2.ckpt", [](hid_t f) { h5::write_attr(f, "format_version", std::int64_t{2}); });
    variant(ckpt, out, "ckpt-incomplete.ckpt", [](hid_t f) { remove_attr(f, "complete"); });
    variant(ckpt, out, "ckpt-no-step.ckpt", [](hid_t f) { remove_attr(f, "step"); });
    variant(ckpt, out, "ckpt-step-negative.ckpt", [](hid_t f) { h5::write_attr(f, "step", std::int64_t{-5}); });
    variant(ckpt, out, "ckpt-step-huge.ckpt",
            [](hid_t f) { h5::write_attr(f, "step", std::int64_t{4611686018427387904}); });
    variant(ckpt, out, "ckpt-frames-negative.ckpt", [](hid_t f) { h5::write_attr(f, "frames", std::int64_t{-1}); });
    variant(ckpt, out, "ckpt-scene-n-10.ckpt", [](hid_t f) {
      h5::write_attr(f, "scene_text", std::string("[scene]\nn_s = 5\nn = 10\nt_end = 1\n"));
    });
    variant(ckpt, out, "ckpt-scene-spin-off.ckpt", [](hid_t f) {
      h5::write_attr(f, "scene_text", std::string("[scene]\nn_s = 5\nn = 3\nt_end = 1\n[effects]\nspin = off\n"));
    });
    variant(ckpt, out, "ckpt-x-longer.ckpt",
            [](hid_t f) { replace_dataset<double>(f, "state/x", H5T_NATIVE_DOUBLE, {0.5, 1.5, 2.5, 3.5, 4.5}); });
    variant(ckpt, out, "ckpt-x-shorter.ckpt",
            [](hid_t f) { replace_dataset<double>(f, "state/x", H5T_NATIVE_DOUBLE, {0.5}); });
    variant(ckpt, out, "ckpt-x-nan.ckpt", [](hid_t f) {
      replace_dataset<double>(f, "state/x", H5T_NATIVE_DOUBLE, {0.5, __builtin_nan(""), 2.5});
    });
    variant(ckpt, out, "ckpt-integrator-short.ckpt",
            [](hid_t f) { replace_dataset<double>(f, "integrator/a0", H5T_NATIVE_DOUBLE, {0.0}); });
    variant(ckpt, out, "ckpt-pairs-bad-index.ckpt", [](hid_t f) {
      replace_dataset<std::uint32_t>(f, "pairs/row_start", H5T_NATIVE_UINT32, {0, 1, 1, 1});
      replace_dataset<std::uint32_t>(f, "pairs/neighbour", H5T_NATIVE_UINT32, {1000000});
      replace_dataset<std::uint32_t>(f, "pairs/owner", H5T_NATIVE_UINT32, {0});
      replace_dataset<double>(f, "pairs/u_t", H5T_NATIVE_DOUBLE, {0.0});
      replace_dataset<std::int64_t>(f, "pairs/last_touch", H5T_NATIVE_INT64, {0});
    });
    variant(ckpt, out, "ckpt-row-start-bad.ckpt",
            [](hid_t f) { replace_dataset<std::uint32_t>(f, "pairs/row_start", H5T_NATIVE_UINT32, {0, 9, 2, 100}); });
    variant(ckpt, out, "ckpt-base-key-bad.ckpt", [](hid_t f) {
      replace_dataset<std::int64_t>(f, "base/key", H5T_NATIVE_INT64, {-7, 1000000, 3, 4, 5, 6});
    });
    variant(ckpt, out, "ckpt-base-short.ckpt",
            [](hid_t f) { replace_dataset<std::int64_t>(f, "base/key", H5T_NATIVE_INT64, {0}); });
    variant(ckpt, out, "ckpt-no-state-x.ckpt", [](hid_t f) { remove_link(f, "state/x"); });
    variant(ckpt, out, "ckpt-energy-mismatch.ckpt",
            [](hid_t f) { replace_dataset<double>(f, "energy/mean_E", H5T_NATIVE_DOUBLE, {0.0, 1.0, 2.0}); });
    variant(ckpt, out, "ckpt-frames-huge.ckpt", [](hid_t f) { h5::write_attr(f, "frames", std::int64_t{1} << 40); });
    variant(ckpt, out, "ckpt-x-million-compressed.ckpt", [](hid_t f) { compressed_zeros(f, "state/x", 1000000); });
    variant(ckpt, out, "ckpt-step-array.ckpt", [](hid_t f) { int_attr_array(f, "step", 1000); });
    variant(ckpt, out, "ckpt-scene-text-n-huge.ckpt", [](hid_t f) {
      h5::write_attr(f, "scene_text", edited_scene(f, "n", "n = 4611686018427387904"));
    });
    variant(ckpt, out, "ckpt-x-as-int.ckpt",
            [](hid_t f) { replace_dataset<std::int64_t>(f, "state/x", H5T_NATIVE_INT64, {0, 1, 2}); });
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  return 0;
}
