// Whether a process run produced a usable result, and why not (see input_checks.hpp).
#include "auvgrav/io/mission/input_checks.hpp"

#include "auvgrav/io/mission/mission_processing.hpp"
#include "auvgrav/models/conventions.hpp"
#include "auvgrav/models/time.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace auvgrav::io {

namespace {

std::string t(std::int64_t t_ns) { return models::format_iso8601_utc_ns(t_ns); }

std::string fixed(double v, int decimals) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  return b;
}

std::string no_samples(const char* kind, const ReaderStats& r, const std::string& name) {
  if (r.lines_read == 0) return std::string("no ") + kind + " samples: " + name + " has no data lines";
  std::string s = std::string("no ") + kind + " samples: all " + std::to_string(r.lines_read) + " data lines of " +
                  name + " are bad";
  if (!r.messages.empty()) s += " (first: " + r.messages.front() + ")";
  return s;
}

std::string backwards(const char* kind, const TimeSpan& s, const std::string& name) {
  return std::string("the ") + kind + " times run backwards (" + std::to_string(s.backwards) + " of " +
         std::to_string(s.samples - 1) + " steps go back; first sample " + t(s.first_ns) + ", last " + t(s.last_ns) +
         "): is " + name + " in reverse order?";
}

bool runs_backwards(const TimeSpan& s) { return s.samples >= 2 && s.backwards * 10 >= s.samples - 1; }

}  // namespace

std::string explain_time_spans(const TimeSpan& triax, const ReaderStats& triax_reader, const TimeSpan& nav,
                               const ReaderStats& nav_reader, double nav_time_offset_s, const std::string& triax_name,
                               const std::string& nav_name) {
  if (triax.samples == 0) return no_samples("triax", triax_reader, triax_name);
  if (nav.samples == 0) return no_samples("navigation", nav_reader, nav_name);
  if (runs_backwards(triax)) return backwards("triax", triax, triax_name);
  if (runs_backwards(nav)) return backwards("navigation", nav, nav_name);
  // The navigation in the triax clock, as the pipeline takes it.
  const double off_ns = std::round(nav_time_offset_s * 1e9);
  const double nav_lo = static_cast<double>(nav.min_ns) - off_ns, nav_hi = static_cast<double>(nav.max_ns) - off_ns;
  const double tri_lo = static_cast<double>(triax.min_ns), tri_hi = static_cast<double>(triax.max_ns);
  const double overlap = std::min(tri_hi, nav_hi) - std::max(tri_lo, nav_lo);
  const double length = tri_hi - tri_lo;
  if (overlap >= 0 && overlap > kMinTriaxUsedFraction * length) return "";
  std::string spans = "triax " + t(triax.min_ns) + " to " + t(triax.max_ns) + ", navigation " + t(nav.min_ns) + " to " +
                      t(nav.max_ns);
  if (nav_time_offset_s != 0) spans += " (nav_time_offset_s " + fixed(nav_time_offset_s, 3) + " s)";
  const double apart_h = (static_cast<double>(nav.min_ns) - off_ns - tri_lo) / 3.6e12;
  spans += "; the navigation starts " + fixed(apart_h, 2) + " h after the triax";
  const std::string hint = "; is one file in another time zone, or from another mission?";
  if (overlap < 0)
    return "all " + std::to_string(triax.samples) + " triax samples are outside the navigation's time span (" + spans +
           ")" + hint;
  return "only " + fixed(100.0 * overlap / length, 1) + " % of the triax time span is inside the navigation's (" +
         spans + ")" + hint;
}

std::string explain_inputs(const MissionInputs& inputs, double nav_time_offset_s) {
  auto triax = open_mission_triax(inputs);
  auto nav = open_mission_nav(inputs);
  TimeSpan ts, ns;
  TriaxSample a;
  while (triax->next(a)) ts.add(a.t_ns);
  NavSample b;
  while (nav->next(b)) ns.add(b.t_ns);
  return explain_time_spans(ts, triax->stats(), ns, nav->stats(), nav_time_offset_s, triax_inputs_name(inputs),
                            nav_inputs_name(inputs));
}

void check_run_result(const engine::RunCounters& c, std::uint64_t outputs, const TimeSpan& triax,
                      const ReaderStats& triax_reader, const TimeSpan& nav, const ReaderStats& nav_reader,
                      double nav_time_offset_s, const std::string& triax_name, const std::string& nav_name) {
  const std::uint64_t lines = std::max<std::uint64_t>(triax_reader.lines_read, static_cast<std::uint64_t>(c.triax_in));
  const auto used = static_cast<std::uint64_t>(std::max<std::int64_t>(0, c.triax_used));
  const bool enough = static_cast<double>(used) > kMinTriaxUsedFraction * static_cast<double>(lines);
  if (outputs > 0 && enough) return;
  std::string head = outputs == 0 ? "the run produced no output points"
                                  : "the run used only " + std::to_string(used) + " of the " + std::to_string(lines) +
                                        " triax data lines (a run that uses 10 % or less fails)";
  std::string why = explain_time_spans(triax, triax_reader, nav, nav_reader, nav_time_offset_s, triax_name, nav_name);
  if (why.empty()) {
    why = std::to_string(used) + " of " + std::to_string(lines) + " triax data lines used";
    if (triax_reader.bad_total() > 0) why += ", " + std::to_string(triax_reader.bad_total()) + " bad lines";
    std::string rej;
    for (int i = 0; i < static_cast<int>(engine::Reject::kCount); ++i) {
      const auto n = c.rejected[static_cast<std::size_t>(i)];
      if (n > 0) rej += (rej.empty() ? "" : ", ") + std::string(engine::to_string(static_cast<engine::Reject>(i))) + " " +
                        std::to_string(n);
    }
    if (!rej.empty()) why += "; rejected: " + rej;
    if (outputs == 0 && enough)
      why += " (spanning " + fixed(static_cast<double>(triax.max_ns - triax.min_ns) / 1e9, 1) +
             " s: is the mission shorter than the output filter, filter.length_s?)";
  }
  throw std::runtime_error(head + ": " + why);
}

namespace {
std::string files_name(const std::vector<std::string>& files, const std::string& record) {
  if (!record.empty()) return "the recording '" + record + "'";
  if (files.empty()) return "(no file)";
  std::string s = "'" + files.front() + "'";
  if (files.size() > 1) s += " (+ " + std::to_string(files.size() - 1) + " more)";
  return s;
}
}  // namespace

std::string triax_inputs_name(const MissionInputs& in) { return files_name(in.triax, in.record); }
std::string nav_inputs_name(const MissionInputs& in) { return files_name(in.nav, in.record); }

}  // namespace auvgrav::io
