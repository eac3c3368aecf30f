#include "cli/picture.hpp"

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "libsim/core/errors.hpp"
#include "libsim/core/format.hpp"

namespace granflow::cli {

namespace {

std::string num(double v) { return sim::format_number(v); }

// gnuplot single-quoted text: '' stands for '.
std::string quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

double colour_value(ColourBy c, const sim::Frame& f, std::size_t i) {
  switch (c) {
    case ColourBy::vx: return f.vx[i];
    case ColourBy::vy: return f.vy[i];
    case ColourBy::omega: return f.omega.empty() ? 0.0 : f.omega[i];
    case ColourBy::speed: break;
  }
  return std::hypot(f.vx[i], f.vy[i]);
}

const char* colour_label(ColourBy c) {
  switch (c) {
    case ColourBy::vx: return "v_x (d/tau), + down the slope";
    case ColourBy::vy: return "v_y (d/tau), + up from the base";
    case ColourBy::omega: return "omega (rad/tau), + counter-clockwise";
    case ColourBy::speed: break;
  }
  return "speed |v| (d/tau)";
}

}  // namespace

ColourBy colour_by(const std::string& name) {
  if (name == "speed") return ColourBy::speed;
  if (name == "vx") return ColourBy::vx;
  if (name == "vy") return ColourBy::vy;
  if (name == "omega") return ColourBy::omega;
  throw sim::InputError("--colour '" + name + "': one of speed, vx, vy, omega");
}

PictureLayout layout_for(const sim::FrameReader& run, const std::vector<sim::Frame>& frames, ColourBy colour,
                         double max_row_length) {
  PictureLayout p;
  p.colour = colour;
  p.L = run.L();
  p.rows = static_cast<std::size_t>(std::max(1.0, std::ceil(p.L / max_row_length)));
  p.row_length = p.L / static_cast<double>(p.rows);
  double top = 0.0;
  std::vector<double> heights;
  for (const auto& f : frames) {
    for (std::size_t i = 0; i < f.y.size(); ++i) {
      if (std::isfinite(f.y[i])) heights.push_back(f.y[i] + run.radius());
      const double v = std::abs(colour_value(colour, f, i));
      if (std::isfinite(v)) top = std::max(top, v);
    }
  }
  // The top is where 99% of the disks are below, not the highest jump: one
  // disk thrown to y = 80 would otherwise squeeze the flow into a thin line.
  // The few above are counted on the figure.
  double hi = 1.0;
  if (!heights.empty()) {
    const std::size_t q = std::min(heights.size() - 1, static_cast<std::size_t>(0.99 * static_cast<double>(heights.size())));
    std::nth_element(heights.begin(), heights.begin() + static_cast<std::ptrdiff_t>(q), heights.end());
    hi = std::max(hi, heights[q] + 1.0);
  }
  p.y_lo = run.base().x.empty() ? -0.5 : -run.base().radius;
  for (const auto& f : frames)
    for (double y : f.y)
      if (std::isfinite(y)) p.y_lo = std::min(p.y_lo, y - run.radius());
  p.y_hi = std::ceil(hi + 0.5);
  // Speed from 0; a signed field symmetric about 0, so that 0 has one colour.
  p.colour_hi = top > 0.0 ? top : 1.0;
  p.colour_lo = colour == ColourBy::speed ? 0.0 : -p.colour_hi;
  // Equal scales on both axes: a row's plot area is width * (y range / row length) tall.
  const double plot_width = p.width - 200.0;
  const double row_px = std::max(60.0, plot_width * (p.y_hi - p.y_lo) / p.row_length);
  p.height = static_cast<int>(std::lround(static_cast<double>(p.rows) * (row_px + 45.0) + 110.0));
  return p;
}

std::string frame_commands(const sim::FrameReader& run, const sim::Frame& f, const PictureLayout& p,
                           const std::string& title) {
  std::ostringstream o;
  const double r = run.radius(), L = p.L;
  // Disks within r of an end of the box are drawn at both ends, as the periodic box has them.
  o << "$disks << EOD\n";
  for (std::size_t i = 0; i < f.x.size(); ++i) {
    const double value = colour_value(p.colour, f, i);
    for (double shift : {-L, 0.0, L}) {
      const double x = f.x[i] + shift;
      if (x < -r || x > L + r) continue;
      o << num(x) << " " << num(f.y[i]) << " " << num(r) << " " << num(value) << "\n";
    }
  }
  o << "EOD\n$base << EOD\n";
  const auto& b = run.base();
  for (std::size_t k = 0; k < b.x.size(); ++k)
    for (double shift : {-L, 0.0, L}) {
      const double x = b.x[k] + shift;
      if (x >= -b.radius && x <= L + b.radius) o << num(x) << " " << num(b.y[k]) << " " << num(b.radius) << "\n";
    }
  if (b.x.empty()) o << "0 -1000 0\n";  // gnuplot refuses an empty datablock
  o << "EOD\n";
  std::size_t above = 0;
  for (double y : f.y) above += y - r > p.y_hi;
  const std::string note = above ? ";  " + std::to_string(above) + (above == 1 ? " disk" : " disks") + " above y = " +
                                        num(p.y_hi) + " d (not shown)"
                                 : "";
  o << "set multiplot title " << quoted(title + note) << " font ',13'\n";
  o << "set style fill solid 1.0 noborder\nset palette rgb 33,13,10\nset cbrange [" << num(p.colour_lo) << ":"
    << num(p.colour_hi) << "]\n";
  o << "set yrange [" << num(p.y_lo) << ":" << num(p.y_hi) << "]\nset size ratio -1\nunset key\n";
  o << "set ylabel 'y (d), above the base'\nset cblabel " << quoted(colour_label(p.colour)) << "\n";
  const double top = 1.0 - 90.0 / p.height, bottom = 70.0 / p.height;
  const double row_h = (top - bottom) / static_cast<double>(p.rows);
  for (std::size_t row = 0; row < p.rows; ++row) {
    const double x0 = p.row_length * static_cast<double>(row), x1 = x0 + p.row_length;
    o << "set origin 0," << num(top - row_h * static_cast<double>(row + 1)) << "\nset size 1," << num(row_h) << "\n";
    o << "set xrange [" << num(x0) << ":" << num(x1) << "]\n";
    if (row + 1 == p.rows) o << "set xlabel 'x (d), down the slope  ->  (periodic, L = " << num(L) << ")'\n";
    else o << "unset xlabel\n";
    // A colour bar on every row keeps the rows' x scales equal.
    o << "plot $base using 1:2:3 with circles lc rgb 'gray55', $disks using 1:2:3:4 with circles lc palette\n";
  }
  o << "unset multiplot\n";
  return o.str();
}

void run_gnuplot(const std::string& script, const std::string& work_dir) {
  const char* env = std::getenv("GRANFLOW_GNUPLOT");
  const std::string program = env && *env ? env : "gnuplot";
  const std::string script_path = work_dir + "/picture.gp";
  {
    std::ofstream out(script_path, std::ios::binary);
    out << script;
    if (!out) throw std::runtime_error("cannot write '" + script_path + "'");
  }
  const std::string log = work_dir + "/gnuplot.log";
  const std::string cmd = "'" + program + "' '" + script_path + "' > '" + log + "' 2>&1";
  const int status = std::system(cmd.c_str());
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (code == 127)
    throw sim::InputError("gnuplot not found (looked for '" + program +
                          "'); install it (Debian: apt-get install gnuplot-nox) or set GRANFLOW_GNUPLOT");
  if (code != 0) {
    std::ifstream in(log);
    std::ostringstream said;
    said << in.rdbuf();
    throw std::runtime_error("gnuplot failed (exit " + std::to_string(code) + "): " + said.str().substr(0, 2000));
  }
}

}  // namespace granflow::cli
