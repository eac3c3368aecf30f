#pragma once
// The one gnuplot driver of granflow: the figures of `granflow analyze
// --plots`, of every study's --plots and of `granflow accuracy --plots` are
// written as a script by gnuplot_script and drawn by run_gnuplot. Each caller
// keeps its own look (terminal, font, what closes a figure) in a FigureLook.
#include <stdexcept>
#include <string>
#include <vector>

namespace granflow::present {

// gnuplot missing, failing, or not writing a figure it was asked for.
class FigureError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Figure {
  std::string name;  // file stem inside the directory, e.g. regimes
  std::string body;  // gnuplot commands after the terminal and the output are set
  int width = 960, height = 640;
};

struct FigureLook {
  std::vector<std::string> formats{"png", "svg"};
  // The "set terminal ..." line (with its newline) of a format at a size.
  std::string (*terminal)(const std::string& format, int width, int height) = nullptr;
  std::string after;  // written after each body, e.g. "unset output\n"
};

// `header`, then for each figure and format: the terminal, "set output
// 'NAME.FORMAT'", the body and look.after.
std::string gnuplot_script(const std::string& header, const std::vector<Figure>& figures, const FigureLook& look);
// NAME.FORMAT of every figure and format, in the script's order.
std::vector<std::string> figure_files(const std::vector<Figure>& figures, const FigureLook& look);

// A gnuplot single-quoted string: no escapes inside but '' for '.
std::string gnuplot_quote(const std::string& s);
// The program's path: `name` itself when it holds a '/', else the first
// executable of that name on PATH; empty when there is none.
std::string find_program(const std::string& name);
// What to say when gnuplot is not there.
std::string missing_gnuplot(const std::string& name);

// Runs `program` on `script` (a file in dir) with dir as the working
// directory. Throws FigureError, with what gnuplot said, when it cannot be
// found or started, exits non-zero, or leaves one of `outputs` (names in dir)
// missing or empty. Returns the paths of the outputs.
std::vector<std::string> run_gnuplot(const std::string& program, const std::string& dir, const std::string& script,
                                     const std::vector<std::string>& outputs);

}  // namespace granflow::present
