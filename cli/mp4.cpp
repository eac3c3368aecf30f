#include "cli/mp4.hpp"

#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "libsim/core/errors.hpp"
#include "libsim/core/format.hpp"

namespace granflow::cli {

namespace {

int run_quietly(const std::string& cmd) {
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

std::string ffmpeg_program() {
  const char* env = std::getenv("GRANFLOW_FFMPEG");
  return env && *env ? env : "ffmpeg";
}

void require_ffmpeg() {
  const std::string program = ffmpeg_program();
  if (run_quietly("'" + program + "' -hide_banner -version > /dev/null 2>&1") != 0)
    throw sim::InputError("an .mp4 needs ffmpeg, which was not found (looked for '" + program +
                          "'); install it (Debian: apt-get install ffmpeg), set GRANFLOW_FFMPEG, or make a .gif");
}

void encode_mp4(const std::string& dir, double fps, const std::string& out) {
  const std::string log = dir + "/ffmpeg.log";
  // Even sizes: yuv420p halves the chroma planes; gnuplot's sizes may be odd.
  const std::string cmd = std::string("'") + ffmpeg_program() + "' -hide_banner -loglevel error -nostdin -y -framerate " +
                          sim::format_number(fps) + " -i '" + dir +
                          "/frame%05d.png' -vf 'pad=ceil(iw/2)*2:ceil(ih/2)*2' -c:v libx264 -pix_fmt yuv420p "
                          "-movflags +faststart -f mp4 '" + out + "' > '" + log + "' 2>&1";
  const int code = run_quietly(cmd);
  if (code != 0) {
    std::ifstream in(log);
    std::ostringstream said;
    said << in.rdbuf();
    throw std::runtime_error("ffmpeg failed (exit " + std::to_string(code) + "): " + said.str().substr(0, 2000));
  }
}

}  // namespace granflow::cli
