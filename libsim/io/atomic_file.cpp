#include "libsim/io/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "libsim/core/errors.hpp"

namespace granflow::sim {

namespace fs = std::filesystem;

void check_output_path(const std::string& path, bool force) {
  if (path.empty()) throw InputError("empty output path");
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw InputError("'" + path + "' is a folder; give a file name");
  if (!force && fs::exists(path, ec))
    throw InputError("'" + path + "' exists; granflow never overwrites a file unless asked (--force)");
  const fs::path parent = fs::path(path).parent_path();
  if (!parent.empty() && !fs::is_directory(parent, ec))
    throw InputError("cannot write '" + path + "': the folder '" + parent.string() + "' does not exist");
}

AtomicFile::AtomicFile(std::string path, bool force) : path_(std::move(path)), temp_(path_ + ".tmp"), force_(force) {
  check_output_path(path_, force_);
  // Created now, so that an unwritable folder is refused before any work.
  const int fd = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) throw InputError("cannot create '" + temp_ + "': " + std::strerror(errno));
  ::close(fd);
}

AtomicFile::~AtomicFile() {
  if (committed_) return;
  if (out_.is_open()) out_.close();
  std::error_code ec;
  fs::remove(temp_, ec);
}

std::ostream& AtomicFile::stream() {
  if (!out_.is_open()) {
    out_.open(temp_, std::ios::binary | std::ios::trunc);
    if (!out_) throw InputError("cannot write '" + temp_ + "'");
  }
  return out_;
}

void AtomicFile::commit() {
  if (out_.is_open()) {
    out_.flush();
    const bool ok = static_cast<bool>(out_);
    out_.close();
    if (!ok) throw std::runtime_error("cannot write '" + temp_ + "' (disk full?)");
  }
  // On disk before it gets its name: a crash never leaves a named, empty file.
  const int fd = ::open(temp_.c_str(), O_RDONLY);
  if (fd < 0) throw std::runtime_error("'" + temp_ + "' vanished before it was moved into place");
  const int synced = ::fsync(fd);
  ::close(fd);
  if (synced != 0) throw std::runtime_error("cannot flush '" + temp_ + "' to disk: " + std::strerror(errno));
  if (force_) {
    if (::rename(temp_.c_str(), path_.c_str()) != 0)
      throw std::runtime_error("cannot move '" + temp_ + "' to '" + path_ + "': " + std::strerror(errno));
  } else {
    // link() refuses an existing target: nothing that appeared meanwhile is replaced.
    if (::link(temp_.c_str(), path_.c_str()) == 0) {
      ::unlink(temp_.c_str());
    } else {
      if (errno == EEXIST)
        throw InputError("'" + path_ + "' appeared while it was being written; nothing was overwritten (--force to replace it)");
      // A file system without hard links: check, then rename.
      std::error_code ec;
      if (fs::exists(path_, ec)) throw InputError("'" + path_ + "' appeared while it was being written; nothing was overwritten");
      if (::rename(temp_.c_str(), path_.c_str()) != 0)
        throw std::runtime_error("cannot move '" + temp_ + "' to '" + path_ + "': " + std::strerror(errno));
    }
  }
  committed_ = true;
}

}  // namespace granflow::sim
