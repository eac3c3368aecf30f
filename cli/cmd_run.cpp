#include <boost/program_options.hpp>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

#include "cli/commands.hpp"
#include "cli/options.hpp"
#include "studies/progress.hpp"
#include "cli/safe_read.hpp"
#include "cli/stop_signal.hpp"
#include "cli/thermo_printer.hpp"
#include "libsim/core/errors.hpp"
#include "libsim/core/format.hpp"
#include "libsim/integrate/stability.hpp"
#include "libsim/io/checkpoint.hpp"
#include "libsim/io/continuation.hpp"
#include "libsim/io/output_size.hpp"
#include "libsim/io/probe.hpp"
#include "libsim/scene/initial.hpp"
#include "libsim/io/run_file.hpp"
#include "libsim/run/run.hpp"
#include "libsim/scene/scene.hpp"

namespace po = boost::program_options;
namespace fs = std::filesystem;

namespace granflow::cli {

int cmd_run(const std::vector<std::string>& args) {
  po::options_description opts("granflow run [SCENE.ini] [options]\n\nWithout SCENE.ini: the built-in default scene "
                               "(fig. 2 of the paper at rho = 1).\n\nOptions");
  std::string scene_path, out;
  std::vector<std::string> sets;
  opts.add_options()("help,h", "this help")("set", po::value(&sets)->composing(), "override a scene key: section.key=value (repeatable)")(
      "output,o", po::value(&out), "run file to write (HDF5)")("force", "replace an existing run file (only that)")(
      "allow-unstable-dt", "run a scene.dt beyond the integrator's stability bound (with a warning)")(
      "quiet,q", "no progress output: only warnings and the final one-line summary")(
      "silent", "print nothing but errors (not even the summary)")(
      "thermo", po::value<double>(), "print a line every N time units (t, mean E, mean velocity, granular temperature, "
                                     "contacts, rate) and keep them in the run file's thermo/ (sets output.thermo_every)")("resume", po::value<std::string>(),
                                        "continue the killed or stopped run RUN.h5 from its last checkpoint (no scene, no --set); with --set "
                                        "scene.t_end=T, extend the finished RUN.h5 to T (in place, or into -o)");
  po::options_description hidden;
  hidden.add_options()("scene", po::value(&scene_path));
  po::positional_options_description pos;
  pos.add("scene", 1);
  const po::variables_map vm = parse_command_line(args, opts, hidden, pos);
  if (vm.count("help")) {
    std::cout << opts << "\nScene keys: granflow keys\n";
    return 0;
  }
  const bool resume = vm.count("resume") > 0;
  if (vm.count("thermo")) {
    const double every = vm["thermo"].as<double>();
    if (resume) throw sim::InputError("--thermo with --resume: the run keeps its own output.thermo_every");
    if (!(every > 0.0)) throw sim::InputError("--thermo " + sim::format_number(every) + ": must be a positive time");
    sets.push_back("output.thermo_every=" + sim::format_number(every));
  }
  // --resume with --set scene.t_end=T: a finished run extended (to -o, or in place).
  const bool extend = resume && !sets.empty();
  std::string source;  // the finished run an extension continues
  if (resume) {
    source = vm["resume"].as<std::string>();
    if (!scene_path.empty())
      throw sim::InputError("--resume continues the run's own scene: give no scene file");
    if (!extend && !out.empty() && out != source)
      throw sim::InputError("--resume " + source + " with -o " + out + ": give one run file");
    if (out.empty()) out = source;
  }
  if (out.empty()) throw sim::InputError("missing -o RUN.h5 (the run file to write)");
  if (const fs::path folder = fs::path(out).parent_path(); !folder.empty() && !fs::is_directory(folder))
    throw sim::InputError("cannot write '" + out + "': the folder '" + folder.string() + "' does not exist");

  // What to run: a scene; on --resume the killed run's checkpoint (or, killed
  // before its first checkpoint, its own scene from the start); on an
  // extension the finished run's end state.
  const std::string partial = sim::RunFileWriter::partial_path(out), ckpt = sim::RunFileWriter::checkpoint_path(out);
  std::optional<sim::CheckpointInfo> from;
  sim::Scene scene;
  if (extend) {
    for (const std::string& busy : {sim::RunFileWriter::partial_path(source), sim::RunFileWriter::checkpoint_path(source)})
      if (fs::exists(busy))
        throw sim::InputError("'" + busy + "' exists: '" + source + "' is being run or was killed; resume it first (granflow run --resume " + source + ", no --set)");
    if (!fs::exists(source)) throw sim::InputError("nothing to extend: '" + source + "' does not exist");
    if (out != source && !vm.count("force") && (fs::exists(out) || fs::exists(partial)))
      throw sim::InputError("'" + out + "' exists; granflow never overwrites a result unless asked (--force)");
    const sim::RunData d = read_run_file_safely(source);
    scene = sim::extended_scene(d, sets);
    from = read_checkpoint_info_safely(source, sim::kEngineGroup);
  } else if (!resume) {
    scene = sim::load_scene(scene_path, sets);
  } else if (fs::exists(ckpt)) {
    from = read_checkpoint_info_safely(ckpt);
    scene = sim::parse_recorded_scene(from->scene_text, "the checkpoint '" + ckpt + "'");
  } else if (fs::exists(partial)) {
    scene = sim::parse_recorded_scene(read_run_file_safely(partial).scene_text, "'" + partial + "'");
  } else if (fs::exists(out)) {
    const sim::RunData d = read_run_file_safely(out);
    std::fprintf(stderr, "granflow run: '%s' is finished (%s at t = %g); nothing to resume (to extend it: --set scene.t_end=T)\n",
                 out.c_str(), d.end.c_str(), d.energy_time.empty() ? 0.0 : d.energy_time.back());
    return 0;
  } else {
    throw sim::InputError("nothing to resume: neither '" + out + "' nor '" + partial + "' exists");
  }
  // Overwriting and running past the stability bound are separate choices, each its own flag.
  const sim::DtCheck dt_check = sim::check_dt(scene);
  if (dt_check.verdict == sim::DtVerdict::unstable && !vm.count("allow-unstable-dt") && !resume)
    throw sim::InputError(dt_check.refusal());
  // -q drops the progress and the scene line; --silent everything but errors.
  const bool silent = vm.count("silent") > 0, quiet = silent || vm.count("quiet") > 0;
  if (dt_check.verdict != sim::DtVerdict::ok && !resume && !silent)
    std::fprintf(stderr, "granflow run: warning: %s\n", dt_check.warning().c_str());
  // The whole run file is written afresh (a resume or an extension copies what it keeps): it must fit.
  const sim::ProjectedSize size = sim::projected_size(scene);
  sim::require_room(size, out);
  if (!quiet) std::fprintf(stderr, "granflow run: projected output %s\n", size.summary().c_str());
  // A scene that starts from another run reads that file: in a child first, as every handed file.
  if (!scene.initial_from.empty())
    sim::probe_read(scene.initial_from, [&] {
      sim::State start;
      sim::place_initial(scene, start);
    });
  // The bound was checked above (with its flag and its warning); resumed runs were accepted when they started.
  sim::Run run(scene, sim::DtPolicy::allow);
  if (extend) {
    restore_checkpoint_safely(source, run, sim::kEngineGroup);
    check_resume_frames_safely(source, scene, from->frames);
    sim::drop_end_only_sample(run);
  } else if (from) {
    restore_checkpoint_safely(ckpt, run);
    check_resume_frames_safely(partial, scene, from->frames);
  }
  std::unique_ptr<sim::RunFileWriter> writer_owner =
      from ? std::make_unique<sim::RunFileWriter>(out, run, *from, extend ? source : std::string())
           : std::make_unique<sim::RunFileWriter>(out, run, vm.count("force") > 0 || resume);
  sim::RunFileWriter& writer = *writer_owner;
  // An extension is checkpointed at once: killed early, it resumes from here, not from t = 0.
  if (extend) writer.checkpoint();
  if (extend && !quiet)
    std::fprintf(stderr, "granflow run: extending '%s' from t = %g to t = %g into '%s'\n", source.c_str(), run.time(),
                 scene.t_end, out.c_str());
  else if (resume && !quiet)
    std::fprintf(stderr, "granflow run: resuming '%s' from %s\n", out.c_str(),
                 from ? ("its checkpoint at t = " + std::to_string(run.time())).c_str() : "the start (no checkpoint was written)");
  if (!quiet)
    std::fprintf(stderr, "granflow run: scene '%s': n = %lld, L = %g, rho = %g, sin theta = %g, t_end = %g, dt = %g\n  %s\n",
                 scene.name.c_str(), static_cast<long long>(scene.n), scene.L(), scene.rho(), scene.sin_theta,
                 scene.t_end, scene.dt, run.description().c_str());
  // Thermo lines on stdout (the progress is on stderr): -q keeps them, --silent not.
  ThermoPrinter thermo_printer(!quiet && isatty(2) != 0);
  if (scene.thermo_every > 0 && !silent) writer.on_thermo = [&](const sim::ThermoRow& r) { thermo_printer(r); };
  studies::Progress progress("run", quiet);
  const auto t0 = std::chrono::steady_clock::now();
  auto wall = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  catch_stop_signals();
  try {
    run.run(&writer, [&](double f) {
      // Stopped by a signal: checkpoint here (a point the run's own checkpoints use) and leave.
      if (const int sig = stop_signal(); sig != 0 && f < 1.0) {
        writer.checkpoint();
        throw Interrupted(sig);
      }
      progress(f);
    });
  } catch (const sim::RunFailure&) {
    writer.finish(wall());  // what was written stays readable, marked failed
    throw;
  } catch (const Interrupted& i) {
    if (!quiet) std::fprintf(stderr, "\n");
    std::fprintf(stderr,
                 "granflow run: stopped by %s at t = %g; checkpoint written; continue with: granflow run --resume %s\n",
                 i.signal == SIGINT ? "SIGINT" : "SIGTERM", run.time(), out.c_str());
    return 128 + i.signal;  // what the shell reports for a process ended by that signal
  }
  writer.finish(wall());
  if (!silent)
    std::fprintf(stderr, "granflow run: %s at t = %g after %.1f s; mean E = %.6g; wrote %s\n",
                 std::string(sim::to_string(run.end())).c_str(), run.time(), wall(), run.energy().mean_E.back(),
                 out.c_str());
  return 0;
}

}  // namespace granflow::cli
