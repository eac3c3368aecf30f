// granflow export: a run's frames in the formats the field's viewers read.
#include <boost/program_options.hpp>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "cli/commands.hpp"
#include "libsim/core/did_you_mean.hpp"
#include "cli/options.hpp"
#include "cli/run_notes.hpp"
#include "libsim/core/errors.hpp"
#include "libsim/io/atomic_file.hpp"
#include "libsim/io/extxyz.hpp"
#include "libsim/io/frames.hpp"
#include "libsim/io/lammps_dump_writer.hpp"
#include "libsim/io/probe.hpp"
#include "libsim/io/xdmf.hpp"

namespace po = boost::program_options;
namespace fs = std::filesystem;

namespace granflow::cli {

namespace {

// The run file as seen from the XDMF file's folder: the pair can then be
// moved together.
std::string reference_from(const std::string& xdmf_path, const std::string& run_path) {
  std::error_code ec;
  const fs::path run = fs::weakly_canonical(fs::absolute(run_path), ec);
  const fs::path dir = fs::weakly_canonical(fs::absolute(xdmf_path).parent_path(), ec);
  const fs::path rel = run.lexically_relative(dir);
  return rel.empty() ? run.string() : rel.string();
}

}  // namespace

int cmd_export(const std::vector<std::string>& args) {
  po::options_description opts(
      "granflow export RUN.h5 --format xdmf|lammps-dump|extxyz -o PATH [options]\n\n"
      "The run's snapshot frames (moving disks and base disks, with radius, velocity, omega, angle and\n"
      "image counts) for other programs: xdmf (ParaView opens the run file through it; keep it beside\n"
      "the run file), lammps-dump (OVITO, VMD, LAMMPS read_dump), extxyz (OVITO, ASE).\n\nOptions");
  std::string run_path, format, out;
  opts.add_options()("help,h", "this help")("format", po::value(&format), "xdmf | lammps-dump | extxyz")(
      "output,o", po::value(&out), "file to write")("force", "replace an existing output file");
  const auto parsed = parse_run_command(args, opts, run_path);
  if (!parsed) return 0;  // --help
  const po::variables_map& vm = *parsed;
  if (run_path.empty()) throw sim::InputError("no run file given (granflow export RUN.h5 --format ... -o PATH)");
  if (format.empty()) throw sim::InputError("missing --format (xdmf, lammps-dump or extxyz)");
  if (format != "xdmf" && format != "lammps-dump" && format != "extxyz")
    throw sim::InputError("--format '" + format + "': not one of xdmf, lammps-dump, extxyz" + suggestion(format, {"xdmf", "lammps-dump", "extxyz"}));
  if (out.empty()) throw sim::InputError("missing -o PATH (the file to write)");
  const bool force = vm.count("force") > 0;
  sim::check_output_path(out, force);  // before reading anything

  sim::probe_read(run_path, [&] {
    const sim::FrameReader r(run_path);
    if (r.frames() > 0) {
      (void)r.frame(0);
      (void)r.frame(r.frames() - 1);
    }
  });
  const sim::FrameReader run(run_path);
  if (run.frames() == 0)
    throw sim::InputError("'" + run_path + "' holds no snapshot frames (the scene's output.snapshot_every was 0)");
  note_run_state(stderr, "export", run_path, run.end());

  sim::AtomicFile file(out, force);
  if (format == "xdmf") {
    if (run_path.size() > 8 && run_path.ends_with(".partial"))
      std::fprintf(stderr, "granflow export: note: the XDMF names '%s', which is renamed when the run ends\n",
                   run_path.c_str());
    file.stream() << sim::xdmf_document(run, reference_from(out, run_path));
  } else if (format == "lammps-dump") {
    sim::write_lammps_dump(run, file.stream());
  } else {
    sim::write_extxyz(run, file.stream());
  }
  file.commit();
  std::fprintf(stderr, "granflow export: wrote %s (%s, %zu frames, %zu disks + %zu base disks)\n", out.c_str(),
               format.c_str(), run.frames(), run.n(), run.base().x.size());
  return 0;
}

}  // namespace granflow::cli
