#pragma once
// Pictures of the disks (granflow snapshot, granflow movie), drawn to scale
// by gnuplot: moving disks coloured by speed, the rough base in grey, time
// and the slope's direction on the figure. A long box (fig. 4: L = 1002) is
// cut into rows stacked top to bottom, so that a disk stays a few pixels wide.
#include <cstddef>
#include <string>
#include <vector>

#include "libsim/io/frames.hpp"

namespace granflow::cli {

// What the disks' colour shows.
enum class ColourBy { speed, vx, vy, omega };
// "speed", "vx", "vy", "omega" -> the field; throws InputError naming the value otherwise.
ColourBy colour_by(const std::string& name);

struct PictureLayout {
  ColourBy colour = ColourBy::speed;
  double L = 0.0;
  double row_length = 0.0;  // x extent of one row (d)
  std::size_t rows = 1;
  double y_lo = -0.5, y_hi = 1.0;  // the same for every frame of a movie
  double colour_lo = 0.0, colour_hi = 1.0;  // colour scale, the same for every frame of a movie
  int width = 1600, height = 400; // pixels
};

// The layout for these frames of the run: rows of at most max_row_length d.
PictureLayout layout_for(const sim::FrameReader& run, const std::vector<sim::Frame>& frames, ColourBy colour,
                         double max_row_length = 120.0);

// One frame's gnuplot commands (after `set terminal` and `set output`): the
// data inline, so that the script is the whole picture.
std::string frame_commands(const sim::FrameReader& run, const sim::Frame& f, const PictureLayout& layout,
                           const std::string& title);

// Runs gnuplot (GRANFLOW_GNUPLOT, else gnuplot on PATH) on `script`; throws
// InputError when it is missing, runtime_error with its messages when it fails.
void run_gnuplot(const std::string& script, const std::string& work_dir);

}  // namespace granflow::cli
