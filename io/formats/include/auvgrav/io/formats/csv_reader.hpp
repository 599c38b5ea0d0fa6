#pragma once
/// @file csv_reader.hpp
/// Streaming readers for the input CSV formats of csv.hpp (triax.csv, nav.csv, ties.csv), with a column
/// mapping for real loggers' files, and the small source interfaces the engine consumes.
///
/// Memory is bounded: each reader holds one 1 MiB read buffer and one field table, whatever the file size;
/// fields are std::string_views into the buffer, numbers parse with std::from_chars (no per-field
/// allocation). Times: ISO 8601 UTC exactly as models::parse_iso8601_utc_ns accepts it (a fast path for
/// "YYYY-MM-DDThh:mm:ss[.f…]Z" with the date cached, everything else through that function), or a plain
/// number = Unix seconds (up to 9 fractional digits are exact; further digits round to the nearest ns).
///
/// Failure handling (style point 7):
///   - configuration: a file that cannot be opened, a missing required column, an unknown key in the
///     ColumnMap → std::runtime_error / std::invalid_argument at construction, naming the file, the column
///     and the header found. Every file of a stream is checked at construction, before any sample is read.
///   - a bad line (BadLine below) is skipped and counted by reason; the first ReaderStats::kMaxMessages
///     are kept as "file:line: reason". Nothing is repaired (no unit stripping, no NaN → 0).
///   - overlapping files of one stream (a file starts before the previous one ended) → std::runtime_error
///     from next(), naming both files: continuing would feed the engine a time series that doubles back.
///   Time going backwards or duplicated *within* a file is passed through: the engine counts those.
///
/// Accepted text: UTF-8 (a leading BOM is skipped), LF or CRLF line ends, spaces/tabs around a field are
/// ignored, a leading '+' on a number is allowed, empty lines are ignored. Integer columns (seq, status,
/// quality) take non-negative decimal integers only.

#include "auvgrav/models/samples.hpp"

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace auvgrav::io {

/// Our column name → the file's column name, e.g. {{"ax_mps2", "AX"}, {"time", "timestamp"}}.
/// Columns without an entry are looked up under our own name. Keys must be our column names.
using ColumnMap = std::map<std::string, std::string>;

/// Why a line (or binary record) was skipped.
enum class BadLine : int {
  kFieldCount = 0,   ///< number of fields differs from the header's
  kNotANumber,       ///< empty or non-numeric field where a number is required
  kTrailingText,     ///< a number followed by text, e.g. "9.8 m/s2" (units belong in the header)
  kNonFinite,        ///< NaN, ±inf, or beyond the double range
  kBadTime,          ///< time neither ISO 8601 UTC nor Unix seconds
  kLineTooLong,      ///< a line longer than the read buffer (1 MiB): not a text file of ours
  kTruncatedRecord,  ///< binary input: file ends inside a record
  kOutOfRange,       ///< a number outside its physical domain (nav: |lat_deg| > 90, |lon_deg| > 360, |heading_deg| > 360)
};
inline constexpr int kBadLineReasons = 8;
/// Stable snake_case name of a reason ("field_count", "not_a_number", …), for summaries.
const char* to_string(BadLine reason);

/// What a reader saw. Accumulates over all files of a stream.
struct ReaderStats {
  static constexpr std::size_t kMaxMessages = 20;
  std::uint64_t lines_read = 0;    ///< data lines (binary: records) read, bad ones included; headers and blank lines not
  std::uint64_t samples = 0;       ///< samples returned by next()
  /// Lines passed over by a light read (TriaxSource::restrict_to_windows): their time parsed and outside
  /// every window, the rest of the line not looked at. lines_read = samples + skipped + bad_total().
  std::uint64_t skipped = 0;
  std::array<std::uint64_t, kBadLineReasons> bad{};  ///< skipped lines by BadLine
  std::vector<std::string> messages;                 ///< first kMaxMessages skips, "file:line: reason"
  std::uint64_t files_opened = 0;

  std::uint64_t bad_total() const;
  std::uint64_t bad_count(BadLine r) const { return bad[static_cast<std::size_t>(r)]; }
  /// Counts a skip; keeps its message while fewer than kMaxMessages are held.
  void add_bad(BadLine r, std::string_view where, std::string_view detail);
};

/// Closed time windows [first, second], ns.
using TimeWindows = std::vector<std::pair<std::int64_t, std::int64_t>>;

/// A stream of triax samples (CSV, binary, later DDS). next() returns false at the end.
class TriaxSource {
 public:
  virtual ~TriaxSource() = default;
  virtual bool next(TriaxSample& out) = 0;
  virtual const ReaderStats& stats() const = 0;
  /// Light read, for a pass that needs only the samples inside these windows (the tie pass): a source
  /// that supports it may pass over samples outside every window without reading them in full (counted
  /// in ReaderStats::skipped); every sample inside a window is returned exactly as without the call.
  /// Call before the first next(). Returns false when the source reads everything anyway (the default).
  virtual bool restrict_to_windows(TimeWindows /*windows*/) { return false; }
};

/// A stream of navigation samples.
class NavSource {
 public:
  virtual ~NavSource() = default;
  virtual bool next(NavSample& out) = 0;
  virtual const ReaderStats& stats() const = 0;
};

/// triax.csv reader. Columns (csv.hpp): time, ax_mps2, ay_mps2, az_mps2, v_mps2, temp_degC required;
/// seq optional (absent: the reader numbers the samples 0, 1, 2, … in the order returned, across files),
/// status optional (absent: 0).
class TriaxReader final : public TriaxSource {
 public:
  /// Files of one stream, read in order. @throws as described in the file comment.
  explicit TriaxReader(std::vector<std::string> paths, const ColumnMap& map = {});
  ~TriaxReader() override;
  TriaxReader(const TriaxReader&) = delete;
  TriaxReader& operator=(const TriaxReader&) = delete;

  bool next(TriaxSample& out) override;
  const ReaderStats& stats() const override;
  /// Light read: a line whose time field parses to a time outside every window is passed over after
  /// parsing that one field (no field count check, no other field parsed: the full pass reports those);
  /// a line whose time does not parse, or lies inside a window, is read in full as usual (so bad times
  /// are counted and reported the same). The file-overlap check sees the skipped lines' times too.
  /// Windows may overlap and come in any order; none at all (empty) = read every line in full. Without a
  /// seq column the passed-over lines are numbered too. Returns true.
  bool restrict_to_windows(TimeWindows windows) override;

  /// Our column names, in csv.hpp order (the keys a ColumnMap may use).
  static const std::vector<std::string>& columns();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// nav.csv reader. Columns (csv.hpp): time, lat_deg, lon_deg, depth_m, v_east_mps, v_north_mps,
/// heading_deg, pitch_deg, roll_deg required; v_up_mps optional (absent: 0 — the engine takes the vertical
/// velocity from depth), quality optional (absent: 0 = good).
class NavReader final : public NavSource {
 public:
  explicit NavReader(std::vector<std::string> paths, const ColumnMap& map = {});
  ~NavReader() override;
  NavReader(const NavReader&) = delete;
  NavReader& operator=(const NavReader&) = delete;

  bool next(NavSample& out) override;
  const ReaderStats& stats() const override;
  static const std::vector<std::string>& columns();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Reads ties.csv (t_start, t_end, lat_deg, lon_deg, depth_m, g_mgal, sigma_mgal; mGal converted to m/s²).
/// Ties are few and each one steers the drift fit, so a bad line is not skipped: it throws
/// std::runtime_error "file:line: reason". An empty or header-only file gives no ties.
/// Domain (a value outside is a unit slip or a wrong column, refused with the column named):
/// t_end > t_start; |lat_deg| <= 90; |lon_deg| <= 360; depth_m in [-50, 12000] (the engine's navigation
/// range); g_mgal in [970000, 990000] (absolute gravity at the sensor: 978 000–983 300 mGal at sea level,
/// about +2 600 mGal at 12 km depth); sigma_mgal in (0, 1000]. Two ties whose windows overlap (the same tie
/// twice, say) are refused, naming both lines.
std::vector<GravityTie> read_ties(const std::string& path, const ColumnMap& map = {});

/// Parses one time field as the readers do (ISO 8601 UTC or Unix seconds).
/// @throws std::invalid_argument naming the text. Exposed for the CLI and tests.
std::int64_t parse_time_field(std::string_view text);

}  // namespace auvgrav::io
