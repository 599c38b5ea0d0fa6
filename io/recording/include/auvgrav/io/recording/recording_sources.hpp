#pragma once
/// @file recording_sources.hpp
/// TriaxSource / NavSource over a live recording (recording.hpp): `auvgrav process --record FOLDER`
/// reprocesses exactly what the vehicle received. Each source opens its own RecordingReader and returns
/// only its topic's samples, in recorded order (messages.id: the order live consumed them — per topic,
/// the publication order of each writer). Other topics (gravity, status, unknown) are skipped.

#include "auvgrav/io/formats/csv_reader.hpp"

#include <memory>
#include <string>

namespace auvgrav::io {

class RecordingReader;

/// rt/auvgrav/triax samples of a recording. ReaderStats::samples counts what next() returned,
/// files_opened is 1; no line can be "bad" (a payload that does not decode throws, naming its id).
class RecordingTriaxSource final : public TriaxSource {
 public:
  /// @throws std::runtime_error as RecordingReader (the folder or its .db3).
  explicit RecordingTriaxSource(const std::string& folder_or_db3);
  ~RecordingTriaxSource() override;
  RecordingTriaxSource(const RecordingTriaxSource&) = delete;
  RecordingTriaxSource& operator=(const RecordingTriaxSource&) = delete;
  bool next(TriaxSample& out) override;
  const ReaderStats& stats() const override { return stats_; }

 private:
  std::unique_ptr<RecordingReader> reader_;
  ReaderStats stats_;
};

/// rt/auvgrav/nav samples of a recording.
class RecordingNavSource final : public NavSource {
 public:
  explicit RecordingNavSource(const std::string& folder_or_db3);
  ~RecordingNavSource() override;
  RecordingNavSource(const RecordingNavSource&) = delete;
  RecordingNavSource& operator=(const RecordingNavSource&) = delete;
  bool next(NavSample& out) override;
  const ReaderStats& stats() const override { return stats_; }

 private:
  std::unique_ptr<RecordingReader> reader_;
  ReaderStats stats_;
};

}  // namespace auvgrav::io
