#pragma once
/// @file staged_file.hpp
/// Output files that appear under their final name only when complete, and scratch files that no exit
/// (not even kill -9) leaves behind.
///
/// StagedFile: the writer writes to "<final>.partial" (path()); commit() renames it to the final name
/// (rename(2): atomic within a file system, and it replaces an older file of that name in one step).
/// Without commit() — an exception, an early return — the destructor removes the ".partial" file. A run
/// that is killed leaves at most the ".partial" file: never a torn file under the final name. A later run
/// writes the same ".partial" name afresh (a stale one is truncated, never read).
///
/// ScratchFile: a file that exists only while its owner runs (the navigation that `process` keeps from its
/// first pass for the second). It is created in a folder without a name (O_TMPFILE; else created and
/// unlinked at once) and stays reachable through path() = "/proc/self/fd/N" (Linux) for as long as the
/// object lives, so it can be reopened by name for writing and reading; the kernel frees it when the
/// process ends, however it ends. Where /proc is not available it falls back to a named file that the
/// destructor removes.

#include <string>

namespace auvgrav::io {

/// The suffix of a file being written (StagedFile).
inline constexpr const char* kPartialSuffix = ".partial";

class StagedFile {
 public:
  /// Nothing is created here: the caller writes to path().
  explicit StagedFile(std::string final_path);
  /// Removes path() unless committed (errors ignored).
  ~StagedFile();
  StagedFile(StagedFile&& other) noexcept;
  StagedFile& operator=(StagedFile&&) = delete;
  StagedFile(const StagedFile&) = delete;
  StagedFile& operator=(const StagedFile&) = delete;

  /// Where to write: final_path() + ".partial".
  const std::string& path() const { return partial_; }
  const std::string& final_path() const { return final_; }
  /// Renames path() to final_path(). @throws std::runtime_error naming both paths on failure.
  void commit();
  bool committed() const { return committed_; }

 private:
  std::string final_, partial_;
  bool committed_ = false;
};

class ScratchFile {
 public:
  /// Creates the file in dir (which must exist), named from stem while it is being created.
  /// @throws std::runtime_error naming the folder when it cannot be created.
  ScratchFile(const std::string& dir, const std::string& stem);
  ~ScratchFile();
  ScratchFile(const ScratchFile&) = delete;
  ScratchFile& operator=(const ScratchFile&) = delete;

  /// A name that opens the file (for writing, which truncates it, or for reading) while this object lives.
  const std::string& path() const { return path_; }
  /// false when the file has a name in the folder (no /proc): it is then removed by the destructor only.
  bool anonymous() const { return fd_ >= 0; }

 private:
  int fd_ = -1;
  std::string path_;
};

}  // namespace auvgrav::io
