#pragma once
// An output file that appears whole or not at all, and never replaces an
// existing file unless asked: written under PATH.tmp, then linked to PATH
// (which fails if PATH exists, so two writers cannot both win) or, with
// force, renamed over it. An AtomicFile dropped before commit() removes its
// temporary file, so a failed export leaves nothing behind.
#include <fstream>
#include <string>

namespace granflow::sim {

class AtomicFile {
 public:
  // Throws InputError naming the path if it exists (and !force), if its folder
  // does not exist, or if the temporary file cannot be created.
  AtomicFile(std::string path, bool force);
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  ~AtomicFile();

  // The text stream onto the temporary file (opened on first use).
  std::ostream& stream();
  // For another program that writes the file itself (gnuplot, ffmpeg).
  const std::string& temp_path() const { return temp_; }
  const std::string& path() const { return path_; }
  // Flushes the data to disk and moves the file into place.
  void commit();

 private:
  std::string path_, temp_;
  bool force_ = false, committed_ = false;
  std::ofstream out_;
};

// The checks AtomicFile makes before writing, for callers that must refuse
// before doing any work: throws InputError.
void check_output_path(const std::string& path, bool force);

}  // namespace granflow::sim
