// granflow snapshot / granflow movie: the disks of a run, drawn to scale.
#include <boost/program_options.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "cli/commands.hpp"
#include "cli/mp4.hpp"
#include "cli/options.hpp"
#include "cli/picture.hpp"
#include "cli/run_notes.hpp"
#include "libsim/core/errors.hpp"
#include "libsim/core/format.hpp"
#include "libsim/io/atomic_file.hpp"
#include "libsim/io/frames.hpp"
#include "libsim/io/probe.hpp"

namespace po = boost::program_options;
namespace fs = std::filesystem;

namespace granflow::cli {

namespace {

// gnuplot's scratch files (its script) live here and go with it.
struct ScratchDir {
  std::string path;
  ScratchDir() {
    std::string t = (fs::temp_directory_path() / "granflow-picture-XXXXXX").string();
    if (!::mkdtemp(t.data())) throw std::runtime_error("cannot create a scratch folder in " + fs::temp_directory_path().string());
    path = t;
  }
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

std::string extension_of(const std::string& path) {
  std::string e = fs::path(path).extension().string();
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

std::string title_for(const std::string& run_path, const sim::FrameReader& run, const sim::Frame& f) {
  return fs::path(run_path).filename().string() + ":  t = " + sim::format_number(std::round(f.time * 1000.0) / 1000.0) +
         " tau,  n = " + std::to_string(run.n()) + ",  L = " + sim::format_number(run.L()) + " d,  sin theta = " +
         sim::format_number(run.sin_theta()) + "  (gravity along the slope: +x, to the right)";
}

sim::FrameReader open_run(const std::string& path, const char* command) {
  if (path.empty()) throw sim::InputError("no run file given");
  sim::probe_read(path, [&] {
    const sim::FrameReader r(path);
    if (r.frames() > 0) (void)r.frame(r.frames() - 1);
  });
  sim::FrameReader run(path);
  if (run.frames() == 0) throw sim::InputError("'" + path + "' holds no snapshot frames (the scene's output.snapshot_every was 0)");
  note_run_state(stderr, command, path, run.end());
  return run;
}

}  // namespace

int cmd_snapshot(const std::vector<std::string>& args) {
  po::options_description opts(
      "granflow snapshot RUN.h5 --t T -o FILE.png|FILE.svg [options]\n\n"
      "The disks at the snapshot frame nearest t = T, to scale: moving disks coloured by\n"
      "speed (or --colour), the rough base in grey, time and slope direction in the title.\n\nOptions");
  std::string run_path, out, colour = "speed";
  double t = 0.0;
  opts.add_options()("help,h", "this help")("t", po::value(&t), "time of the frame (tau); the nearest frame is drawn")(
      "output,o", po::value(&out), "picture to write: .png or .svg")(
      "colour", po::value(&colour)->default_value("speed"), "what the colour shows: speed, vx, vy or omega")(
      "force", "replace an existing picture");
  const auto parsed = parse_run_command(args, opts, run_path);
  if (!parsed) return 0;  // --help
  const po::variables_map& vm = *parsed;
  if (out.empty()) throw sim::InputError("missing -o FILE.png or FILE.svg");
  const std::string ext = extension_of(out);
  if (ext != ".png" && ext != ".svg") throw sim::InputError("-o " + out + ": the picture must end in .png or .svg");
  if (!vm.count("t")) throw sim::InputError("missing --t T (the time to draw)");
  const ColourBy by = colour_by(colour);
  if (!std::isfinite(t)) throw sim::InputError("--t must be a finite time");
  const bool force = vm.count("force") > 0;
  sim::check_output_path(out, force);
  const sim::FrameReader run = open_run(run_path, "snapshot");
  const std::size_t k = run.frame_at(t);
  const sim::Frame f = run.frame(k);
  const PictureLayout layout = layout_for(run, {f}, by);
  sim::AtomicFile file(out, force);
  ScratchDir scratch;
  const std::string terminal = ext == ".png" ? "pngcairo enhanced font 'Sans,11'" : "svg enhanced font 'Sans,11'";
  const std::string script = "set terminal " + terminal + " size " + std::to_string(layout.width) + "," +
                             std::to_string(layout.height) + "\nset output '" + file.temp_path() + "'\n" +
                             frame_commands(run, f, layout, title_for(run_path, run, f)) + "unset output\n";
  run_gnuplot(script, scratch.path);
  file.commit();
  std::fprintf(stderr, "granflow snapshot: wrote %s (frame %zu of %zu, t = %s%s)\n", out.c_str(), k, run.frames(),
               sim::format_number(f.time).c_str(),
               std::abs(f.time - t) > 1e-9 ? (", the frame nearest t = " + sim::format_number(t)).c_str() : "");
  return 0;
}

int cmd_movie(const std::vector<std::string>& args) {
  po::options_description opts(
      "granflow movie RUN.h5 -o FILE.gif|FILE.mp4 [options]\n\n"
      "The snapshot frames from --from to --to as an animated GIF (gnuplot) or an H.264 MP4\n"
      "(gnuplot's PNGs encoded by ffmpeg, when it is installed), drawn as granflow snapshot\n"
      "draws one; one colour scale for the whole movie.\n\nOptions");
  std::string run_path, out, colour = "speed";
  double from = -INFINITY, to = INFINITY, fps = 10.0;
  std::size_t every = 1;
  opts.add_options()("help,h", "this help")("output,o", po::value(&out), "movie to write: .gif or .mp4")(
      "from", po::value(&from), "first time (tau; default: the first frame)")(
      "to", po::value(&to), "last time (tau; default: the last frame)")(
      "fps", po::value(&fps)->default_value(10.0), "frames per second")(
      "every", po::value(&every)->default_value(1), "use every k-th snapshot frame")(
      "colour", po::value(&colour)->default_value("speed"), "what the colour shows: speed, vx, vy or omega")(
      "force", "replace an existing movie");
  const auto parsed = parse_run_command(args, opts, run_path);
  if (!parsed) return 0;  // --help
  const po::variables_map& vm = *parsed;
  if (out.empty()) throw sim::InputError("missing -o FILE.gif or FILE.mp4");
  const std::string ext = extension_of(out);
  if (ext != ".gif" && ext != ".mp4") throw sim::InputError("-o " + out + ": the movie must end in .gif or .mp4");
  const bool mp4 = ext == ".mp4";
  if (!(fps > 0.0 && fps <= 100.0)) throw sim::InputError("--fps must be in (0, 100]");
  if (every < 1) throw sim::InputError("--every must be >= 1");
  const ColourBy by = colour_by(colour);
  if (std::isnan(from) || std::isnan(to) || from > to) throw sim::InputError("--from must not be after --to");
  const bool force = vm.count("force") > 0;
  sim::check_output_path(out, force);
  if (mp4) require_ffmpeg();  // before any drawing
  const sim::FrameReader run = open_run(run_path, "movie");
  std::vector<std::size_t> picked;
  for (std::size_t k = 0; k < run.frames(); ++k)
    if (run.times()[k] >= from - 1e-9 && run.times()[k] <= to + 1e-9) picked.push_back(k);
  std::vector<std::size_t> use;
  for (std::size_t j = 0; j < picked.size(); j += every) use.push_back(picked[j]);
  if (use.empty())
    throw sim::InputError("no snapshot frame between t = " + sim::format_number(from) + " and " + sim::format_number(to) +
                          " (the run's frames span t = " + sim::format_number(run.times().front()) + " .. " +
                          sim::format_number(run.times().back()) + ")");
  std::vector<sim::Frame> frames;
  for (std::size_t k : use) frames.push_back(run.frame(k));
  const PictureLayout layout = layout_for(run, frames, by);
  sim::AtomicFile file(out, force);
  ScratchDir scratch;
  if (mp4) {  // one PNG per frame, then ffmpeg at the exact --fps
    std::string script = "set terminal pngcairo enhanced font 'Sans,11' size " + std::to_string(layout.width) + "," +
                         std::to_string(layout.height) + "\n";
    for (std::size_t j = 0; j < frames.size(); ++j) {
      char name[32];
      std::snprintf(name, sizeof name, "/frame%05zu.png", j);
      script += "set output '" + scratch.path + name + "'\n" +
                frame_commands(run, frames[j], layout, title_for(run_path, run, frames[j])) + "unset output\n";
    }
    run_gnuplot(script, scratch.path);
    encode_mp4(scratch.path, fps, file.temp_path());
    file.commit();
    std::fprintf(stderr, "granflow movie: wrote %s (%zu frames, t = %s .. %s, %g frames per second, H.264)\n",
                 out.c_str(), frames.size(), sim::format_number(frames.front().time).c_str(),
                 sim::format_number(frames.back().time).c_str(), fps);
    return 0;
  }
  const int delay = std::max(1, static_cast<int>(std::lround(100.0 / fps)));  // GIF delays are in 1/100 s
  std::string script = "set terminal gif animate delay " + std::to_string(delay) + " loop 0 optimize size " +
                       std::to_string(layout.width) + "," + std::to_string(layout.height) + " font 'Sans,11'\n" +
                       "set output '" + file.temp_path() + "'\n";
  for (const auto& f : frames) script += frame_commands(run, f, layout, title_for(run_path, run, f));
  script += "unset output\n";
  run_gnuplot(script, scratch.path);
  file.commit();
  std::fprintf(stderr, "granflow movie: wrote %s (%zu frames, t = %s .. %s, %g frames per second)\n", out.c_str(),
               frames.size(), sim::format_number(frames.front().time).c_str(),
               sim::format_number(frames.back().time).c_str(), 100.0 / delay);
  return 0;
}

}  // namespace granflow::cli
