#include "libanalysis/present/figure.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

namespace granflow::present {

namespace fs = std::filesystem;

namespace {

// A POSIX shell single-quoted word.
std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

}  // namespace

std::string gnuplot_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

std::string gnuplot_script(const std::string& header, const std::vector<Figure>& figures, const FigureLook& look) {
  std::string s = header;
  for (const Figure& f : figures)
    for (const std::string& format : look.formats) {
      s += look.terminal(format, f.width, f.height);
      s += "set output " + gnuplot_quote(f.name + "." + format) + "\n";
      s += f.body;
      s += look.after;
    }
  return s;
}

std::vector<std::string> figure_files(const std::vector<Figure>& figures, const FigureLook& look) {
  std::vector<std::string> out;
  for (const Figure& f : figures)
    for (const std::string& format : look.formats) out.push_back(f.name + "." + format);
  return out;
}

std::string find_program(const std::string& name) {
  if (name.find('/') != std::string::npos) return ::access(name.c_str(), X_OK) == 0 ? name : std::string();
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "/usr/local/bin:/usr/bin:/bin";
  for (std::size_t a = 0; a <= dirs.size();) {
    const std::size_t b = std::min(dirs.find(':', a), dirs.size());
    const std::string d = dirs.substr(a, b - a);
    const std::string p = (d.empty() ? std::string(".") : d) + "/" + name;
    if (::access(p.c_str(), X_OK) == 0 && !fs::is_directory(p)) return p;
    a = b + 1;
  }
  return {};
}

std::string missing_gnuplot(const std::string& name) {
  return "gnuplot not found (looked for '" + name + "'" + (name.find('/') == std::string::npos ? " on PATH" : "") +
         "); install it (Debian: apt-get install gnuplot-nox)";
}

std::vector<std::string> run_gnuplot(const std::string& name, const std::string& dir, const std::string& script,
                                     const std::vector<std::string>& outputs) {
  const std::string program = find_program(name);
  if (program.empty()) throw FigureError(missing_gnuplot(name));
  const std::string cmd = "cd " + shell_quote(dir) + " && " + shell_quote(program) + " " + shell_quote(script) + " 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) throw FigureError("cannot start gnuplot ('" + program + "')");
  std::string said;
  std::array<char, 4096> buf;
  std::size_t got;
  while ((got = std::fread(buf.data(), 1, buf.size(), p)) > 0) said.append(buf.data(), got);
  const int status = ::pclose(p);
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (said.size() > 2000) said = said.substr(0, 2000) + "...";
  const std::string where = (fs::path(dir) / script).string();
  if (code != 0)
    throw FigureError("gnuplot failed on '" + where + "' (exit " + std::to_string(code) + ")" +
                      (said.empty() ? std::string() : ":\n" + said));
  std::vector<std::string> written;
  for (const std::string& name_out : outputs) {
    const fs::path out = fs::path(dir) / name_out;
    std::error_code ec;
    const auto size = fs::file_size(out, ec);
    if (ec || size == 0)
      throw FigureError("gnuplot did not write '" + out.string() + "'" + (said.empty() ? std::string() : ":\n" + said));
    written.push_back(out.string());
  }
  return written;
}

}  // namespace granflow::present
