#pragma once
/// @file input_checks.hpp
/// Checks that a `process` run produced a usable result, and explanations of why it did not.
///
/// A run fails (std::runtime_error, exit 1) when
///  - it produced no output point, or
///  - the pipeline used at most kMinTriaxUsedFraction (10 %) of the triax data lines read (the rest
///    skipped as bad lines or rejected by the engine): such a track is a fragment of the mission, and
///    almost always means the inputs do not belong together (another time zone, a reversed file,
///    another mission's navigation), not that the mission was that short.
/// The message names the cause when the time stamps show it (TimeSpans): no samples at all, times that
/// run backwards, triax and navigation time spans that do not overlap (or barely do); otherwise the
/// rejection counts by reason.
///
/// The same explanation is given when the calibration fit finds no data in its tie windows or static
/// periods: a span scan of both streams (explain_inputs) runs then, so that the message blames the
/// inputs rather than the tie windows. A run that succeeds pays nothing for it.

#include "auvgrav/engine/pipeline.hpp"
#include "auvgrav/io/formats/csv_reader.hpp"

#include <cstdint>
#include <limits>
#include <string>

namespace auvgrav::io {

struct MissionInputs;

/// A run that used this fraction of its triax lines or less fails (see the file comment).
inline constexpr double kMinTriaxUsedFraction = 0.10;

/// First, last, lowest and highest time of a stream, and how often the time went back.
struct TimeSpan {
  std::uint64_t samples = 0;
  std::uint64_t backwards = 0;  ///< samples earlier than the one before
  std::int64_t first_ns = 0, last_ns = 0;
  std::int64_t min_ns = std::numeric_limits<std::int64_t>::max(), max_ns = std::numeric_limits<std::int64_t>::min();
  void add(std::int64_t t_ns) {
    if (samples == 0) first_ns = t_ns;
    else if (t_ns < last_ns) ++backwards;
    last_ns = t_ns;
    if (t_ns < min_ns) min_ns = t_ns;
    if (t_ns > max_ns) max_ns = t_ns;
    ++samples;
  }
};

/// A source (TriaxSource or NavSource) that records the TimeSpan of what it passes on.
template <class Source, class Sample>
class SpanSource final : public Source {
 public:
  explicit SpanSource(Source& src) : src_(src) {}
  bool next(Sample& s) override {
    if (!src_.next(s)) return false;
    span_.add(s.t_ns);
    return true;
  }
  const ReaderStats& stats() const override { return src_.stats(); }
  const TimeSpan& span() const { return span_; }

 private:
  Source& src_;
  TimeSpan span_;
};
using SpanTriaxSource = SpanSource<TriaxSource, TriaxSample>;
using SpanNavSource = SpanSource<NavSource, NavSample>;

/// What the streams' time stamps say is wrong ("" when nothing is): no samples, times that run backwards
/// (at least 10 % of the steps), or triax and navigation spans (the navigation moved to the triax clock by
/// nav_time_offset_s) that overlap by no more than kMinTriaxUsedFraction of the triax span.
/// triax_name / nav_name name the inputs in the message (file names).
std::string explain_time_spans(const TimeSpan& triax, const ReaderStats& triax_reader, const TimeSpan& nav,
                               const ReaderStats& nav_reader, double nav_time_offset_s,
                               const std::string& triax_name, const std::string& nav_name);

/// Reads both streams of the mission in full (times only kept) and returns explain_time_spans of them.
std::string explain_inputs(const MissionInputs& inputs, double nav_time_offset_s);

/// Throws std::runtime_error when the pass produced no output point or used too little of the triax data
/// (see the file comment), with explain_time_spans or else the rejection counts as the reason.
void check_run_result(const engine::RunCounters& counters, std::uint64_t outputs, const TimeSpan& triax,
                      const ReaderStats& triax_reader, const TimeSpan& nav, const ReaderStats& nav_reader,
                      double nav_time_offset_s, const std::string& triax_name, const std::string& nav_name);

/// The names of a mission's triax and navigation inputs for messages ("'a.csv'", "'a.csv' + 1 more", or the
/// recording).
std::string triax_inputs_name(const MissionInputs& inputs);
std::string nav_inputs_name(const MissionInputs& inputs);

}  // namespace auvgrav::io
