// Staged output files and scratch files (see staged_file.hpp).
#include "auvgrav/io/formats/staged_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <system_error>

namespace auvgrav::io {

namespace fs = std::filesystem;

StagedFile::StagedFile(std::string final_path) : final_(std::move(final_path)), partial_(final_ + kPartialSuffix) {}

StagedFile::StagedFile(StagedFile&& o) noexcept
    : final_(std::move(o.final_)), partial_(std::move(o.partial_)), committed_(o.committed_) {
  o.committed_ = true;  // the moved-from object removes nothing
}

StagedFile::~StagedFile() {
  if (committed_) return;
  std::error_code ec;
  fs::remove(partial_, ec);
}

void StagedFile::commit() {
  std::error_code ec;
  fs::rename(partial_, final_, ec);
  if (ec) throw std::runtime_error("cannot rename '" + partial_ + "' to '" + final_ + "': " + ec.message());
  committed_ = true;
}

ScratchFile::ScratchFile(const std::string& dir, const std::string& stem) {
#ifdef O_TMPFILE
  // An unnamed file from the start (Linux ≥ 3.11; ext4, xfs, btrfs, tmpfs): not even a kill at this line
  // can leave a name behind.
  const int tfd = ::open(dir.c_str(), O_TMPFILE | O_RDWR | O_CLOEXEC, 0600);
  if (tfd >= 0) {
    const std::string proc = "/proc/self/fd/" + std::to_string(tfd);
    if (::access(proc.c_str(), R_OK | W_OK) == 0) {
      fd_ = tfd;
      path_ = proc;
      return;
    }
    ::close(tfd);
  }
#endif
  // Else a named file, unlinked at once when /proc can reach it.
  std::string tmpl = (fs::path(dir) / (stem + ".XXXXXX")).string();
  const int fd = ::mkstemp(tmpl.data());
  if (fd < 0) throw std::runtime_error("cannot create a scratch file in '" + dir + "': " + std::strerror(errno));
  const std::string proc = "/proc/self/fd/" + std::to_string(fd);
  if (::access(proc.c_str(), R_OK | W_OK) == 0 && ::unlink(tmpl.c_str()) == 0) {
    fd_ = fd;
    path_ = proc;
  } else {
    ::close(fd);
    path_ = tmpl;
  }
}

ScratchFile::~ScratchFile() {
  if (fd_ >= 0) {
    ::close(fd_);
  } else if (!path_.empty()) {
    std::error_code ec;
    fs::remove(path_, ec);
  }
}

}  // namespace auvgrav::io
