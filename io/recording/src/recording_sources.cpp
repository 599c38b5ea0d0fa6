#include "auvgrav/io/recording/recording_sources.hpp"

#include "auvgrav/io/formats/binary.hpp"
#include "auvgrav/io/mission/mission_processing.hpp"
#include "auvgrav/io/recording/recording.hpp"

#include <stdexcept>

namespace auvgrav::io {

RecordingTriaxSource::RecordingTriaxSource(const std::string& folder_or_db3)
    : reader_(std::make_unique<RecordingReader>(folder_or_db3, RecordingReader::Order::kRecorded)) {
  stats_.files_opened = 1;
}
RecordingTriaxSource::~RecordingTriaxSource() = default;

bool RecordingTriaxSource::next(TriaxSample& out) {
  RecordedMessage m;
  while (reader_->next(m)) {
    if (const auto* s = std::get_if<TriaxSample>(&m.sample)) {
      out = *s;
      ++stats_.samples;
      return true;
    }
  }
  return false;
}

RecordingNavSource::RecordingNavSource(const std::string& folder_or_db3)
    : reader_(std::make_unique<RecordingReader>(folder_or_db3, RecordingReader::Order::kRecorded)) {
  stats_.files_opened = 1;
}
RecordingNavSource::~RecordingNavSource() = default;

bool RecordingNavSource::next(NavSample& out) {
  RecordedMessage m;
  while (reader_->next(m)) {
    if (const auto* s = std::get_if<NavSample>(&m.sample)) {
      out = *s;
      ++stats_.samples;
      return true;
    }
  }
  return false;
}

namespace {
void check_one_kind(const MissionInputs& in) {
  if (!in.record.empty() && (!in.triax.empty() || !in.nav.empty()))
    throw std::invalid_argument("a recording and triax/nav files were both given: use one or the other");
}
}  // namespace

std::unique_ptr<TriaxSource> open_mission_triax(const MissionInputs& in) {
  check_one_kind(in);
  if (!in.record.empty()) return std::make_unique<RecordingTriaxSource>(in.record);
  if (in.triax_profile) return open_profiled_triax(in.triax, *in.triax_profile);
  return open_triax(in.triax, in.triax_map);
}

std::unique_ptr<NavSource> open_mission_nav(const MissionInputs& in) {
  check_one_kind(in);
  if (!in.record.empty()) return std::make_unique<RecordingNavSource>(in.record);
  if (in.nav_profile) return open_profiled_nav(in.nav, *in.nav_profile);
  return open_nav(in.nav, in.nav_map);
}

}  // namespace auvgrav::io
