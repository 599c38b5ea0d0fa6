#pragma once
/// @file mission_files.hpp
/// Writes a simulated mission as the CSV files of csv.hpp (triax, nav, ties, truth) into a folder.

#include "auvgrav/io/formats/csv.hpp"
#include "auvgrav/io/formats/staged_file.hpp"
#include "auvgrav/scenarios/simulator.hpp"

#include <functional>
#include <string>

namespace auvgrav::io {

/// The four files are written under ".partial" names (staged_file.hpp) and renamed by close(): a
/// simulation that fails or is killed leaves no cut CSV under the final names.
class MissionCsvWriter final : public scenarios::SimulationSink {
 public:
  /// Creates dir (and parents) if needed. @throws std::runtime_error naming the path on failure.
  explicit MissionCsvWriter(const std::string& dir, std::function<void(double)> progress = {});
  void on_triax(const TriaxSample& s, const scenarios::TruthSample& truth) override;
  void on_nav(const NavSample& s) override;
  void on_tie(const GravityTie& tie) override;
  void on_progress(double fraction) override;
  /// Completes the four files and renames them to their final names. @throws std::runtime_error.
  void close();

 private:
  StagedFile triax_file_, nav_file_, ties_file_, truth_file_;  // before the writers (destroyed after them)
  CsvWriter triax_, nav_, ties_, truth_;
  std::function<void(double)> progress_;
};

}  // namespace auvgrav::io
