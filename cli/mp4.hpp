#pragma once
// `granflow movie -o FILE.mp4`: the frames drawn by gnuplot as PNGs, encoded
// by ffmpeg (H.264, yuv420p, which every player reads). ffmpeg is optional:
// without it an .mp4 is refused with how to get it, and .gif still works.
#include <string>

namespace granflow::cli {

// The program run as ffmpeg: GRANFLOW_FFMPEG, else `ffmpeg` on the PATH.
std::string ffmpeg_program();
// Throws InputError (before any drawing) when ffmpeg cannot be run.
void require_ffmpeg();
// Encodes `dir`/frame%05d.png at `fps` frames per second into `out` (an MP4
// whatever its name: the atomic writer's temporary one).
void encode_mp4(const std::string& dir, double fps, const std::string& out);

}  // namespace granflow::cli
