#include "auvgrav/io/formats/track_writers.hpp"

#include "auvgrav/io/formats/csv.hpp"  // format_shortest

#include "auvgrav/models/conventions.hpp"
#include "auvgrav/models/time.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <system_error>

namespace auvgrav::io {

namespace detail {

/// The shortest text of the last doubles formatted on this thread, by their bits (direct-mapped, 64
/// entries): the track writers write the same values of a point in several files (the CSV, the GeoJSON
/// point and its line; lat and lon twice in the GeoJSON), so all but the first copy is a look-up instead
/// of a formatting. The text is format_shortest's, so the files are the same bytes
/// (io_track_writers_test compares with the numbers formatted afresh).
class ShortestMemo {
 public:
  char* write(double v, char* out) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    Entry& e = entries_[(bits * 0x9E3779B97F4A7C15ULL) >> 58];
    if (e.len != 0 && e.bits == bits) {
      std::memcpy(out, e.text, sizeof e.text);  // (fixed size: the caller reserved 32 bytes)
      return out + e.len;
    }
    char* const end = format_shortest(v, out);
    e.bits = bits;
    e.len = static_cast<std::uint8_t>(end - out);
    std::memcpy(e.text, out, sizeof e.text);
    return end;
  }

 private:
  struct Entry {
    std::uint64_t bits = 0;
    std::uint8_t len = 0;  // 0: empty (a number's text has at least one character)
    char text[32] = {};
  };
  std::array<Entry, 64> entries_{};
};

/// Buffered writer over a FILE* it owns. Number formatting with std::to_chars (no allocation).
class OutFile {
 public:
  OutFile(std::FILE* f, std::string path, std::uint64_t bytes = 0)
      : f_(f), path_(std::move(path)), buf_(new char[kSize]), bytes_(bytes) {}
  ~OutFile() {
    if (f_) std::fclose(f_);
  }
  OutFile(const OutFile&) = delete;
  OutFile& operator=(const OutFile&) = delete;

  static std::unique_ptr<OutFile> create(const std::string& path) {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) {
      throw std::runtime_error("cannot open '" + path + "' for writing: " + std::generic_category().message(errno));
    }
    return std::make_unique<OutFile>(f, path);
  }
  /// Opens an existing file of `size` bytes to append to it.
  static std::unique_ptr<OutFile> append(const std::string& path, std::uint64_t size) {
    std::FILE* f = std::fopen(path.c_str(), "ab");
    if (!f) {
      throw std::runtime_error("cannot open '" + path + "' for appending: " + std::generic_category().message(errno));
    }
    return std::make_unique<OutFile>(f, path, size);
  }
  /// An anonymous temporary file (removed by the system when closed).
  static std::unique_ptr<OutFile> temporary(const std::string& for_path) {
    std::FILE* f = std::tmpfile();
    if (!f) {
      throw std::runtime_error("cannot create a temporary file for '" + for_path +
                               "': " + std::generic_category().message(errno));
    }
    return std::make_unique<OutFile>(f, "temporary file for '" + for_path + "'");
  }

  void put(char c) {
    reserve(1);
    buf_[len_++] = c;
  }
  void put(std::string_view s) {
    if (s.size() > kSize / 2) {
      flush();
      write_raw(s.data(), s.size());
      return;
    }
    reserve(s.size());
    std::memcpy(buf_.get() + len_, s.data(), s.size());
    len_ += s.size();
  }
  /// Shortest round-trip form (format_shortest: std::to_chars's text, faster), through this thread's memo.
  void num(double v) {
    static thread_local ShortestMemo memo;
    reserve(32);
    len_ = static_cast<std::size_t>(memo.write(v, buf_.get() + len_) - buf_.get());
  }
  /// Fixed decimals; "-0.000" is written "0.000".
  void fixed(double v, int decimals) {
    reserve(311 + static_cast<std::size_t>(std::max(decimals, 0)));  // (format_fixed: DBL_MAX has 309 digits)
    char* const b = buf_.get() + len_;
    std::size_t n = static_cast<std::size_t>(format_fixed(v, decimals, b) - b);  // std::to_chars's text
    if (n > 1 && b[0] == '-') {
      bool zero = true;
      for (std::size_t i = 1; i < n; ++i) zero = zero && (b[i] == '0' || b[i] == '.');
      if (zero) {
        std::memmove(b, b + 1, n - 1);
        --n;
      }
    }
    len_ += n;
  }
  void integer(std::int64_t v) {
    reserve(24);
    const auto r = std::to_chars(buf_.get() + len_, buf_.get() + len_ + 24, v);
    len_ = static_cast<std::size_t>(r.ptr - buf_.get());
  }
  void flush() {
    write_raw(buf_.get(), len_);
    len_ = 0;
  }
  /// Flushes to the OS (std::fflush) and, with sync, to the disk (fsync); @returns the bytes in the file.
  std::uint64_t flush_to_os(bool sync) {
    flush();
    if (std::fflush(f_) != 0 || (sync && ::fsync(::fileno(f_)) != 0)) {
      throw std::runtime_error("write error on '" + path_ + "': " + std::generic_category().message(errno));
    }
    return bytes_;
  }
  std::uint64_t bytes() const { return bytes_ + len_; }
  /// Flushes and closes; @throws std::runtime_error on a write error.
  void close() {
    if (!f_) return;
    bool ok = true;
    try {
      flush();
    } catch (...) {
      ok = false;
    }
    ok = (std::fclose(f_) == 0) && ok;
    f_ = nullptr;
    if (!ok) throw std::runtime_error("write error on '" + path_ + "'");
  }
  /// Flushes, then replaces the bytes at `at` (already in the file) with s, through a second descriptor
  /// (the FILE* may be in append mode, where pwrite would append). The file size does not change.
  void overwrite(std::uint64_t at, std::string_view s) {
    flush();
    if (std::fflush(f_) != 0) throw std::runtime_error("write error on '" + path_ + "': " + std::generic_category().message(errno));
    if (at + s.size() > bytes_) throw std::logic_error("overwrite past the end of '" + path_ + "'");
    const int fd = ::open(path_.c_str(), O_WRONLY | O_CLOEXEC);
    if (fd < 0) throw std::runtime_error("cannot reopen '" + path_ + "': " + std::generic_category().message(errno));
    const ssize_t n = ::pwrite(fd, s.data(), s.size(), static_cast<off_t>(at));
    const int err = errno;
    ::close(fd);
    if (n != static_cast<ssize_t>(s.size())) {
      throw std::runtime_error("write error on '" + path_ + "': " + std::generic_category().message(err));
    }
  }
  /// Copies everything written to `from` (a temporary file) into this file.
  void append_file(OutFile& from) {
    from.flush();
    if (std::fflush(from.f_) != 0 || std::fseek(from.f_, 0, SEEK_SET) != 0) {
      throw std::runtime_error("cannot rewind the " + from.path_);
    }
    flush();
    for (;;) {
      const std::size_t n = std::fread(buf_.get(), 1, kSize, from.f_);
      if (n == 0) break;
      write_raw(buf_.get(), n);
    }
    if (std::ferror(from.f_)) throw std::runtime_error("read error on the " + from.path_);
  }
  const std::string& path() const { return path_; }

 private:
  static constexpr std::size_t kSize = std::size_t{1} << 20;
  void reserve(std::size_t n) {
    if (len_ + n > kSize) flush();
  }
  void write_raw(const char* p, std::size_t n) {
    if (n && std::fwrite(p, 1, n, f_) != n) throw std::runtime_error("write error on '" + path_ + "'");
    bytes_ += n;
  }
  std::FILE* f_;
  std::string path_;
  std::unique_ptr<char[]> buf_;
  std::size_t len_ = 0;
  std::uint64_t bytes_ = 0;  // written to f_ (not counting the buffer)
};

}  // namespace detail

namespace {

using detail::OutFile;

constexpr std::int64_t kNsPerDay = 86400 * kNsPerSecond;

std::int64_t floor_div(std::int64_t a, std::int64_t b) {
  std::int64_t q = a / b;
  if ((a % b != 0) && ((a < 0) != (b < 0))) --q;
  return q;
}

void json_num(OutFile& o, double v) {
  if (std::isfinite(v)) {
    o.num(v);
  } else {
    o.put("null");
  }
}

void json_key(OutFile& o, std::string_view key) {
  o.put(",\"");
  o.put(key);
  o.put("\":");
}

void json_time(OutFile& o, std::int64_t t_ns, std::int64_t& cached_day, char* date) {
  char buf[32];
  const std::size_t n = format_time(t_ns, buf, cached_day, date);
  o.put('"');
  o.put(std::string_view(buf, n));
  o.put('"');
}

// Every output term, in anomaly.csv order, as (name, value in mGal).
template <typename F>
void for_each_term_mgal(const engine::TrackPoint& p, F&& f) {
  f("g_obs_mgal", mgal_from_mps2(p.g_obs_mps2));
  f("kinematic_mgal", mgal_from_mps2(p.kinematic_mps2));
  f("eotvos_mgal", mgal_from_mps2(p.eotvos_mps2));
  f("gamma_surface_mgal", mgal_from_mps2(p.gamma_surface_mps2));
  f("free_water_mgal", mgal_from_mps2(p.free_water_mps2));
  f("tide_mgal", mgal_from_mps2(p.tide_mps2));
  f("drift_mgal", mgal_from_mps2(p.drift_mps2));
  f("thermal_mgal", mgal_from_mps2(p.thermal_mps2));
  f("anomaly_mgal", mgal_from_mps2(p.anomaly_mps2));
  f("sigma_mgal", mgal_from_mps2(p.sigma_mps2));
}

// --- append / repair (see track_writers.hpp) ---

std::uint64_t size_of(const std::string& path) {
  std::error_code ec;
  const auto n = std::filesystem::file_size(path, ec);
  if (ec) throw std::runtime_error("cannot read the size of '" + path + "': " + ec.message());
  return n;
}

void resize(const std::string& path, std::uint64_t size) {
  std::error_code ec;
  std::filesystem::resize_file(path, size, ec);
  if (ec) throw std::runtime_error("cannot truncate '" + path + "': " + ec.message());
}

std::string position_text(const TrackFilePosition& p) {
  return std::to_string(p.bytes) + " bytes, " + std::to_string(p.points) + " points";
}

/// The common first step: false when the file is missing (created as new); cuts back to mode.cut_to.
/// @returns the file size after the cut.
bool cut_for_append(const std::string& path, const TrackAppend& mode, TrackRepair& rep, std::uint64_t& size) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    if (mode.cut_to && mode.cut_to->bytes > 0) {
      throw std::runtime_error("cannot resume '" + path + "': the file is missing, the checkpoint says it held " +
                               position_text(*mode.cut_to));
    }
    return false;
  }
  rep.existed = true;
  size = size_of(path);
  if (mode.cut_to) {
    if (size < mode.cut_to->bytes) {
      throw std::runtime_error("cannot resume '" + path + "': it has " + std::to_string(size) +
                               " bytes, fewer than the checkpoint's " + position_text(*mode.cut_to));
    }
    rep.cut_bytes = size - mode.cut_to->bytes;
    if (rep.cut_bytes > 0) resize(path, mode.cut_to->bytes);
    size = mode.cut_to->bytes;
  }
  return true;
}

void check_cut_position(const std::string& path, const TrackAppend& mode, std::uint64_t end, std::uint64_t points) {
  if (mode.cut_to && !(*mode.cut_to == TrackFilePosition{end, points})) {
    throw std::runtime_error("cannot resume '" + path + "': the checkpoint position (" + position_text(*mode.cut_to) +
                             ") is not the end of its last complete record (" +
                             position_text(TrackFilePosition{end, points}) + ")");
  }
}

/// A line-per-record file (anomaly.csv, anomaly.m77t) with a header line: cut, check the header, drop a
/// partial last line. @returns the file to append to, or nullptr when it must be created afresh (missing,
/// or a crash before its header reached the disk).
std::unique_ptr<OutFile> open_lines_for_append(const std::string& path, std::string_view header,
                                               const TrackAppend& mode, TrackRepair& rep,
                                               std::uint64_t* line2_end = nullptr) {
  std::uint64_t size = 0;
  if (!cut_for_append(path, mode, rep, size)) return nullptr;
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw std::runtime_error("cannot open '" + path + "': " + std::generic_category().message(errno));
  std::string head(header.size() + 1, '\0');
  std::uint64_t newlines = 0, end = 0, at = 0, second_end = 0;
  std::size_t head_n = 0;
  char buf[65536];
  for (;;) {
    const std::size_t n = std::fread(buf, 1, sizeof buf, f);
    if (n == 0) break;
    for (std::size_t i = 0; i < n; ++i, ++at) {
      if (head_n < head.size()) head[head_n++] = buf[i];
      if (buf[i] == '\n') {
        ++newlines;
        end = at + 1;
        if (newlines == 2) second_end = end;
      }
    }
  }
  const bool read_error = std::ferror(f) != 0;
  std::fclose(f);
  if (read_error) throw std::runtime_error("read error on '" + path + "'");
  const std::string expected = std::string(header) + "\n";
  if (head_n < expected.size()) {  // not even the header: a crash before the first flush
    if (expected.compare(0, head_n, head, 0, head_n) != 0) {
      throw std::runtime_error("cannot resume '" + path + "': line 1 is not the expected header");
    }
    check_cut_position(path, mode, 0, 0);
    rep.dropped_bytes = size;
    resize(path, 0);
    return nullptr;
  }
  if (head != expected) throw std::runtime_error("cannot resume '" + path + "': line 1 is not the expected header");
  if (line2_end) {  // a second header line (the MGD77T header record): the caller checks and keeps it
    *line2_end = newlines >= 2 ? second_end : 0;
    if (newlines < 2) {  // line 2 missing or partial: back to line 1 alone
      check_cut_position(path, mode, expected.size(), 0);
      rep.dropped_bytes = size - expected.size();
      if (rep.dropped_bytes > 0) resize(path, expected.size());
      return OutFile::append(path, expected.size());
    }
    rep.points = newlines - 2;
    rep.dropped_bytes = size - end;
    check_cut_position(path, mode, end, rep.points);
    if (rep.dropped_bytes > 0) resize(path, end);
    return OutFile::append(path, end);
  }
  rep.points = newlines - 1;
  rep.dropped_bytes = size - end;
  check_cut_position(path, mode, end, rep.points);
  if (rep.dropped_bytes > 0) resize(path, end);
  return OutFile::append(path, end);
}

std::string prepare_dir(const std::string& dir, const char* name) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create output folder '" + dir + "': " + ec.message());
  return (std::filesystem::path(dir) / name).string();
}

}  // namespace

// ---------------------------------------------------------------------------------------------------------
// anomaly.csv

// Written with OutFile (not CsvWriter) so that it can flush, report its position and append; the bytes
// are the same as CsvWriter's (format_time, shortest round-trip numbers, ',' separators, '\n' rows).
AnomalyCsvWriter::AnomalyCsvWriter(const std::string& path, const TrackAppend& mode) : path_(path) {
  if (mode.append) out_ = open_lines_for_append(path, kAnomalyHeader, mode, repair_);
  if (!out_) {
    out_ = OutFile::create(path);
    out_->put(kAnomalyHeader);
    out_->put('\n');
  }
  skip_ = repair_.points;
}

AnomalyCsvWriter::~AnomalyCsvWriter() {
  try {
    close();
  } catch (...) {
  }
}

void AnomalyCsvWriter::write(const engine::TrackPoint& p) {
  if (!out_) throw std::logic_error("AnomalyCsvWriter '" + path_ + "': write after close");
  ++points_;
  if (skip_ > 0) {
    --skip_;
    return;
  }
  OutFile& o = *out_;
  char tbuf[32];
  o.put(std::string_view(tbuf, format_time(p.t_ns, tbuf, cached_day_, date_)));
  const auto num = [&o](double v) {
    o.put(',');
    o.num(v);
  };
  num(p.lat_deg);
  num(p.lon_deg);
  num(p.depth_m);
  o.put(',');
  o.integer(p.line_id);
  num(p.heading_deg);
  num(p.speed_mps);
  for_each_term_mgal(p, [&num](const char*, double v) { num(v); });
  num(p.half_wavelength_m);
  o.put(',');
  o.integer(p.flags);
  o.put('\n');
}

TrackFilePosition AnomalyCsvWriter::flush(bool sync) {
  if (!out_) throw std::logic_error("AnomalyCsvWriter '" + path_ + "': flush after close");
  const std::uint64_t bytes = out_->flush_to_os(sync);
  return {bytes, points_ + skip_};
}

void AnomalyCsvWriter::close() {
  if (!out_) return;
  std::unique_ptr<OutFile> o = std::move(out_);
  o->close();
}

// ---------------------------------------------------------------------------------------------------------
// anomaly.geojson

namespace {
constexpr std::string_view kGeoJsonHead = "{\"type\":\"FeatureCollection\",\"features\":[";
constexpr std::string_view kGeoJsonPoint = "{\"type\":\"Feature\",\"geometry\":";
constexpr std::string_view kGeoJsonCoords = "{\"type\":\"Point\",\"coordinates\":";
constexpr std::string_view kGeoJsonTime = "\"properties\":{\"time\":\"";

bool ends_with(std::string_view s, std::string_view tail) {
  return s.size() >= tail.size() && s.substr(s.size() - tail.size()) == tail;
}
}  // namespace

GeoJsonTrackWriter::GeoJsonTrackWriter(const std::string& path, const TrackAppend& mode, std::string line_path)
    : path_(path), line_path_(std::move(line_path)), line_(OutFile::temporary(path)) {
  std::uint64_t size = 0;
  if (mode.append && cut_for_append(path, mode, repair_, size)) {
    // One point feature per line, written "<feature>" and ",\n" before the next; close() adds the
    // LineString feature and "]}". Keep the complete point features, rebuild the LineString from them.
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error("cannot open '" + path + "'");
    std::string line;
    std::uint64_t at = 0, end = 0;
    bool head = false;
    while (std::getline(in, line)) {
      const bool had_newline = !in.eof();
      const std::uint64_t start = at;
      at += line.size() + (had_newline ? 1 : 0);
      if (!head) {
        if (line != kGeoJsonHead || !had_newline) break;
        head = true;
        end = at;
        continue;
      }
      std::string_view v(line);
      if (!v.empty() && v.back() == ',') v.remove_suffix(1);
      if (v.substr(0, kGeoJsonPoint.size()) != kGeoJsonPoint || !ends_with(v, "}}") ||
          v.find(",\"flags\":") == std::string_view::npos)
        break;  // the LineString feature, "]}", or a partial feature: the tail to drop
      const std::size_t tp = v.find(kGeoJsonTime);
      if (tp == std::string_view::npos) break;
      const std::size_t tq = v.find('"', tp + kGeoJsonTime.size());
      if (tq == std::string_view::npos) break;
      std::int64_t t = 0;
      try {
        t = models::parse_iso8601_utc_ns(v.substr(tp + kGeoJsonTime.size(), tq - tp - kGeoJsonTime.size()));
      } catch (const std::exception& e) {
        throw std::runtime_error("cannot resume '" + path + "': point " + std::to_string(points_ + 1) +
                                 ": bad time: " + e.what());
      }
      const std::string_view geom = v.substr(kGeoJsonPoint.size());
      if (geom.substr(0, kGeoJsonCoords.size()) == kGeoJsonCoords) {
        const std::size_t close = geom.find(']');
        if (close == std::string_view::npos) break;
        OutFile& l = *line_;
        if (line_positions_ > 0) l.put(',');
        l.put(geom.substr(kGeoJsonCoords.size(), close + 1 - kGeoJsonCoords.size()));
        ++line_positions_;
      }
      if (points_ == 0) t_first_ = t;
      t_last_ = t;
      ++points_;
      end = start + v.size();
    }
    if (!head) {
      // Not even the first line: a crash before the first flush (a prefix of it), else not our file.
      in.clear();
      in.seekg(0);
      std::string first;
      std::getline(in, first);
      if (first.size() > kGeoJsonHead.size() || std::string_view(first) != kGeoJsonHead.substr(0, first.size())) {
        throw std::runtime_error("cannot resume '" + path + "': line 1 is not a GeoJSON FeatureCollection of ours");
      }
      check_cut_position(path, mode, 0, 0);
      repair_.dropped_bytes = size;
      resize(path, 0);
    } else {
      repair_.points = points_;
      repair_.dropped_bytes = size - end;
      check_cut_position(path, mode, end, points_);
      if (repair_.dropped_bytes > 0) resize(path, end);
      main_ = OutFile::append(path, end);
    }
  }
  if (!main_) {
    main_ = OutFile::create(path);
    main_->put(kGeoJsonHead);
    main_->put('\n');
  }
  skip_ = points_;
}

GeoJsonTrackWriter::~GeoJsonTrackWriter() {
  try {
    close();
  } catch (...) {
  }
}

void GeoJsonTrackWriter::write(const engine::TrackPoint& p) {
  if (closed_) throw std::logic_error("GeoJsonTrackWriter '" + path_ + "': write after close");
  if (skip_ > 0) {
    --skip_;
    return;
  }
  OutFile& o = *main_;
  if (points_ > 0) o.put(",\n");
  if (points_ == 0) t_first_ = p.t_ns;
  t_last_ = p.t_ns;
  ++points_;
  const bool positioned = std::isfinite(p.lat_deg) && std::isfinite(p.lon_deg);
  o.put("{\"type\":\"Feature\",\"geometry\":");
  if (positioned) {
    o.put("{\"type\":\"Point\",\"coordinates\":[");
    o.num(p.lon_deg);
    o.put(',');
    o.num(p.lat_deg);
    o.put("]}");
    OutFile& l = *line_;
    if (line_positions_ > 0) l.put(',');
    l.put('[');
    l.num(p.lon_deg);
    l.put(',');
    l.num(p.lat_deg);
    l.put(']');
    ++line_positions_;
  } else {
    o.put("null");
  }
  o.put(",\"properties\":{\"time\":");
  json_time(o, p.t_ns, cached_day_, date_);
  {
    // The same instant in the ISO 8601 basic format: a text field for GIS tools, which turn the extended
    // form into a date-time (a Shapefile keeps only its date).
    char ext[32], basic[32];
    const std::size_t n = format_time(p.t_ns, ext, cached_day_, date_);
    std::size_t m = 0;
    for (std::size_t i = 0; i < n; ++i)
      if (ext[i] != '-' && ext[i] != ':') basic[m++] = ext[i];
    o.put(",\"time_iso\":\"");
    o.put(std::string_view(basic, m));
    o.put('"');
  }
  json_key(o, "depth_m");
  json_num(o, p.depth_m);
  json_key(o, "line_id");
  o.integer(p.line_id);
  json_key(o, "heading_deg");
  json_num(o, p.heading_deg);
  json_key(o, "speed_mps");
  json_num(o, p.speed_mps);
  for_each_term_mgal(p, [&o](const char* name, double v) {
    json_key(o, name);
    json_num(o, v);
  });
  json_key(o, "half_wavelength_m");
  json_num(o, p.half_wavelength_m);
  json_key(o, "flags");
  o.integer(p.flags);
  o.put("}}");
}

TrackFilePosition GeoJsonTrackWriter::flush(bool sync) {
  if (closed_) throw std::logic_error("GeoJsonTrackWriter '" + path_ + "': flush after close");
  return {main_->flush_to_os(sync), points_};
}

void GeoJsonTrackWriter::close() {
  if (closed_) return;
  closed_ = true;
  OutFile& o = *main_;
  o.put("\n]}\n");
  // The track as a line, in its own file (a GIS layer holds one geometry type).
  if (!line_path_.empty()) {
    auto lf = OutFile::create(line_path_);
    OutFile& l = *lf;
    l.put("{\"type\":\"FeatureCollection\",\"features\":[\n");
    l.put("{\"type\":\"Feature\",\"properties\":{\"name\":\"track\",\"points\":");
    l.integer(static_cast<std::int64_t>(points_));
    l.put(",\"time_start\":");
    if (points_ > 0) {
      json_time(l, t_first_, cached_day_, date_);
    } else {
      l.put("null");
    }
    l.put(",\"time_end\":");
    if (points_ > 0) {
      json_time(l, t_last_, cached_day_, date_);
    } else {
      l.put("null");
    }
    l.put("},\"geometry\":");
    if (line_positions_ >= 2) {
      l.put("{\"type\":\"LineString\",\"coordinates\":[");
      l.append_file(*line_);
      l.put("]}");
    } else {
      l.put("null");
    }
    l.put("}\n]}\n");
    l.close();
  }
  line_->close();
  o.close();
}

// ---------------------------------------------------------------------------------------------------------
// anomaly.m77t

namespace {
void check_mgd77_text(const std::string& value, const char* field, std::size_t max_len) {
  if (value.size() > max_len) {
    throw std::invalid_argument("mgd77t " + std::string(field) + " '" + value + "' is longer than " +
                                std::to_string(max_len) + " characters (what GMT keeps)");
  }
  for (const char c : value) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7F) {
      throw std::invalid_argument("mgd77t " + std::string(field) + " '" + value + "' holds a TAB or control character");
    }
  }
}

constexpr std::string_view kMgd77DefaultDoc =
    "CORR_DEPTH is the vehicle depth below the sea surface, not the water depth";

std::string mgd77_date(std::int64_t t_ns) {
  const std::string iso = models::format_iso8601_utc_ns(t_ns);
  return iso.substr(0, 4) + iso.substr(5, 2) + iso.substr(8, 2);
}

/// Signed whole degrees, fixed width (e.g. "+46", "-063").
std::string mgd77_degrees(double v, int digits) {
  char buf[32];
  const long d = static_cast<long>(v);
  std::snprintf(buf, sizeof buf, "%c%0*ld", d < 0 ? '-' : '+', digits, d < 0 ? -d : d);
  return buf;
}
}  // namespace

Mgd77tWriter::Mgd77tWriter(const std::string& path, const Mgd77tOptions& options, const TrackAppend& mode)
    : path_(path), survey_id_(options.survey_id), options_(options) {
  if (survey_id_.empty()) throw std::invalid_argument("mgd77t survey_id must not be empty");
  check_mgd77_text(options.survey_id, "survey_id", 8);
  check_mgd77_text(options.institution, "institution (INST_SRC)", 39);
  check_mgd77_text(options.country, "country (COUNTRY)", 18);
  check_mgd77_text(options.platform, "platform (PLATFORM)", 21);
  check_mgd77_text(options.chief, "chief (CHIEF)", 32);
  check_mgd77_text(options.project, "project (PROJECT)", 58);
  check_mgd77_text(options.funding, "funding (FUNDING)", 20);
  check_mgd77_text(options.nav_instrument, "nav_instrument (NAV_INSTR)", 40);
  check_mgd77_text(options.grav_instrument, "grav_instrument (GRAV_INSTR)", 40);
  check_mgd77_text(options.grav_reference, "grav_reference (GRAV_RFSYS)", 16);
  check_mgd77_text(options.documentation, "documentation (ADD_DOC)", 78);
  if (!options.creation_date.empty()) {
    bool ok = options.creation_date.size() == 8;
    for (const char c : options.creation_date) ok = ok && c >= '0' && c <= '9';
    if (!ok) throw std::invalid_argument("mgd77t creation_date '" + options.creation_date + "' is not YYYYMMDD");
  }
  if (mode.append) {
    std::uint64_t line2_end = 0;
    out_ = open_lines_for_append(path, kMgd77tHeaderFields, mode, repair_, &line2_end);
    if (out_ && line2_end > 0) {
      header_at_ = kMgd77tHeaderFields.size() + 1;
      if (repair_.points == 0) {
        // A header record without data (written by close()): written again at the first point.
        resize(path, header_at_);
        out_ = OutFile::append(path, header_at_);
        repair_.dropped_bytes += line2_end - header_at_;
      } else {
        // Same options, same fixed-width record (the values are rewritten once the points are fed again).
        std::string line(line2_end - header_at_ - 1, '\0');
        std::ifstream in(path, std::ios::binary);
        in.seekg(static_cast<std::streamoff>(header_at_));
        in.read(line.data(), static_cast<std::streamsize>(line.size()));
        const std::string prefix = survey_id_ + "\tMGD77T\t";
        if (!in || line.compare(0, prefix.size(), prefix) != 0) {
          throw std::runtime_error("cannot resume '" + path + "': line 2 is not the MGD77T header record of survey '" +
                                   survey_id_ + "'");
        }
        any_point_ = true;  // for the record's width
        if (line.size() != header_record().size()) {
          throw std::runtime_error("cannot resume '" + path +
                                   "': line 2 is not the header record these options write (another configuration?)");
        }
        any_point_ = false;
        header_written_ = true;
      }
    }
  }
  if (!out_) {
    out_ = OutFile::create(path);
    out_->put(kMgd77tHeaderFields);
    out_->put('\n');
  }
  header_at_ = kMgd77tHeaderFields.size() + 1;
  skip_ = repair_.points;
}

std::string Mgd77tWriter::header_record() const {
  const Mgd77tOptions& o = options_;
  std::string r;
  r.reserve(512);
  const auto f = [&r](std::string_view v) {
    r += v;
    r += '\t';
  };
  const std::string dep = any_point_ ? mgd77_date(t_first_) : std::string();
  const std::string arr = any_point_ ? mgd77_date(t_last_) : std::string();
  double top = 90, bottom = -90, left = -180, right = 180;
  if (any_position_) {
    top = std::ceil(lat_max_);
    bottom = std::floor(lat_min_);
    left = std::floor(lon_min_);
    right = std::ceil(lon_max_);
    if (top == bottom) top += 1;  // a track on a whole degree: enclose it
    if (left == right) right += 1;
    top = std::min(top, 90.0);
    right = std::min(right, 180.0);
  }
  f(o.survey_id);                 // SURVEY_ID
  f("MGD77T");                    // FORMAT_77
  f("");                          // CENTER_ID
  f("01511");                     // PARAMS_CO
  f(o.creation_date.empty() ? arr : o.creation_date);  // DATE_CREAT (GMT misreads an empty one)
  f(o.institution);               // INST_SRC
  f(o.country);                   // COUNTRY
  f(o.platform);                  // PLATFORM
  f("2");                         // PLAT_TYPCO: submersible
  f("AUV");                       // PLAT_TYP
  f(o.chief);                     // CHIEF
  f(o.project);                   // PROJECT
  f(o.funding);                   // FUNDING
  f(dep);                         // DATE_DEP
  f("");                          // PORT_DEP
  f(arr);                         // DATE_ARR
  f("");                          // PORT_ARR
  f(o.nav_instrument);            // NAV_INSTR
  f("WGS84; navigation interpolated");  // POS_INFO
  f("");                          // BATH_INSTR
  f("");                          // BATH_ADD
  f("");                          // MAG_INSTR
  f("");                          // MAG_ADD
  f(o.grav_instrument);           // GRAV_INSTR
  f("");                          // GRAV_ADD
  f("");                          // SEIS_INSTR
  f("");                          // SEIS_FRMTS
  f(mgd77_degrees(top, 2));       // LAT_TOP
  f(mgd77_degrees(bottom, 2));    // LAT_BOTTOM
  f(mgd77_degrees(left, 3));      // LON_LEFT
  f(mgd77_degrees(right, 3));     // LON_RIGHT
  for (int i = 0; i < 15; ++i) f("");  // BATH_DRATE … GRAV_SRATE: nil
  f("8");                         // G_FORMU_CO: other
  f("WGS84 Somigliana");          // GRAV_FORMU
  f(o.grav_reference.empty() ? "" : "9");  // G_RFSYS_CO
  f(o.grav_reference);            // GRAV_RFSYS
  f("Eotvos,tide,drift,thermal,free-water");  // GRAV_CORR
  for (int i = 0; i < 6; ++i) f("");   // G_ST_DEP_G … IDS_10DEG: nil
  r += o.documentation.empty() ? kMgd77DefaultDoc : std::string_view(o.documentation);  // ADD_DOC
  return r;
}

void Mgd77tWriter::rewrite_header() {
  if (!header_written_ || !any_point_) return;
  out_->overwrite(header_at_, header_record());
}

Mgd77tWriter::~Mgd77tWriter() {
  try {
    close();
  } catch (...) {
  }
}

void Mgd77tWriter::write(const engine::TrackPoint& p) {
  if (!out_) throw std::logic_error("Mgd77tWriter '" + path_ + "': write after close");
  ++points_;
  if (!any_point_) t_first_ = p.t_ns;
  t_last_ = p.t_ns;
  any_point_ = true;
  if (std::isfinite(p.lat_deg) && std::isfinite(p.lon_deg)) {
    double lon = p.lon_deg;
    if (lon > 180.0 || lon < -180.0) lon = std::remainder(lon, 360.0);
    if (!any_position_) {
      lat_min_ = lat_max_ = p.lat_deg;
      lon_min_ = lon_max_ = lon;
      any_position_ = true;
    }
    lat_min_ = std::min(lat_min_, p.lat_deg);
    lat_max_ = std::max(lat_max_, p.lat_deg);
    lon_min_ = std::min(lon_min_, lon);
    lon_max_ = std::max(lon_max_, lon);
  }
  if (skip_ > 0) {
    --skip_;
    return;
  }
  OutFile& o = *out_;
  if (!header_written_) {
    o.put(header_record());
    o.put('\n');
    header_written_ = true;
  }
  const auto value = [&o](double v, int decimals) {
    o.put('\t');
    if (std::isfinite(v)) o.fixed(v, decimals);
  };
  const auto empty = [&o](int n) {
    for (int i = 0; i < n; ++i) o.put('\t');
  };

  // 1 SURVEY_ID, 2 TIMEZONE
  o.put(survey_id_);
  o.put("\t0\t");
  // 3 DATE, 4 TIME: round to the TIME resolution (1e-4 min = 6 ms) first, so 23:59:59.998 becomes the next day
  // (In the int64 range throughout: the rounding saturates in the last 3 ms before 2262-04-11, and the day's
  // date and time of day come from tr itself, not from the day's start, which is before −2⁶³ ns on the
  // first day, 1677-09-21; format_time had that overflow, fuzz_time found it.)
  constexpr std::int64_t kTick = 6'000'000;
  const std::int64_t t_sat = std::min(p.t_ns, std::numeric_limits<std::int64_t>::max() - kTick / 2);
  const std::int64_t tr = floor_div(t_sat + kTick / 2, kTick) * kTick;
  const std::int64_t day = floor_div(tr, kNsPerDay);
  if (day != cached_day_) {
    const std::string iso = models::format_iso8601_utc_ns(tr);  // YYYY-MM-DDT…
    std::memcpy(date_, iso.data(), 4);
    std::memcpy(date_ + 4, iso.data() + 5, 2);
    std::memcpy(date_ + 6, iso.data() + 8, 2);
    cached_day_ = day;
  }
  o.put(std::string_view(date_, 8));
  o.put('\t');
  std::int64_t in_day = tr % kNsPerDay;
  if (in_day < 0) in_day += kNsPerDay;
  const std::int64_t ticks = in_day / kTick;  // 1e-4 min since midnight
  const std::int64_t hh = ticks / 600'000;
  const std::int64_t mm = (ticks / 10'000) % 60;
  const std::int64_t frac = ticks % 10'000;
  o.integer(hh * 100 + mm);
  o.put('.');
  char f4[4] = {static_cast<char>('0' + frac / 1000), static_cast<char>('0' + (frac / 100) % 10),
                static_cast<char>('0' + (frac / 10) % 10), static_cast<char>('0' + frac % 10)};
  o.put(std::string_view(f4, 4));
  // 5 LAT, 6 LON
  value(p.lat_deg, 6);
  double lon = p.lon_deg;
  if (std::isfinite(lon) && (lon > 180.0 || lon < -180.0)) lon = std::remainder(lon, 360.0);
  value(lon, 6);
  // 7 POS_TYPE, 8 NAV_QUALCO
  o.put("\t3\t");
  if (p.flags & engine::kFlagNavGap) o.put('5');
  // 9 BAT_TTIME nil, 10 CORR_DEPTH = the vehicle depth, 11..20 bathymetry codes and magnetics: nil
  o.put('\t');
  value(p.depth_m, 3);
  empty(10);
  // 21 GRA_OBS, 22 EOTVOS, 23 FREEAIR (mGal)
  const double faa = mgal_from_mps2(p.anomaly_mps2);
  value(faa + mgal_from_mps2(p.gamma_surface_mps2), 3);
  value(mgal_from_mps2(p.eotvos_mps2), 3);
  value(faa, 3);
  // 24 GRA_QUALCO, 25 LINEID, 26 POINTID
  o.put('\t');
  o.put((p.flags & ~static_cast<std::uint32_t>(engine::kFlagStatic)) ? '5' : '1');
  o.put('\t');
  if (p.line_id >= 0) o.integer(p.line_id);
  o.put("\t\n");
}

TrackFilePosition Mgd77tWriter::flush(bool sync) {
  if (!out_) throw std::logic_error("Mgd77tWriter '" + path_ + "': flush after close");
  rewrite_header();
  return {out_->flush_to_os(sync), points_ + skip_};
}

void Mgd77tWriter::close() {
  if (!out_) return;
  if (!header_written_ && skip_ == 0) {  // no point: the record without dates
    out_->put(header_record());
    out_->put('\n');
    header_written_ = true;
  } else {
    rewrite_header();
  }
  std::unique_ptr<OutFile> o = std::move(out_);
  o->close();
}

// ---------------------------------------------------------------------------------------------------------
// TrackWriterSet

namespace {
TrackAppend append_mode(const TrackWriterOptions& o, TrackFilePosition TrackSetPosition::*which) {
  TrackAppend m;
  m.append = o.append;
  if (o.append && o.cut_to) m.cut_to = (*o.cut_to).*which;
  return m;
}
}  // namespace

namespace {
constexpr const char* kTrackNames[5] = {"anomaly.csv", "anomaly.geojson", "anomaly.m77t", "anomaly_track.geojson",
                                        "anomaly.nc"};

std::vector<StagedFile> staged_files(const std::string& out_dir, const TrackWriterOptions& o) {
  if (o.staged && o.append) throw std::invalid_argument("TrackWriterOptions: staged and append exclude each other");
  if (o.netcdf && o.append) throw std::invalid_argument("TrackWriterOptions: a NetCDF track cannot be appended to");
  std::vector<StagedFile> v;
  if (o.staged) {
    v.reserve(5);
    for (const char* name : kTrackNames) {
      if (std::string_view(name) == "anomaly.nc" && !o.netcdf) continue;
      v.emplace_back(prepare_dir(out_dir, name));
    }
  }
  return v;
}

std::string track_path(const std::vector<StagedFile>& staged, const std::string& out_dir, int i) {
  return staged.empty() ? prepare_dir(out_dir, kTrackNames[i]) : staged[static_cast<std::size_t>(i)].path();
}
}  // namespace

TrackWriterSet::TrackWriterSet(const std::string& out_dir, const TrackWriterOptions& options)
    : staged_(staged_files(out_dir, options)),
      csv_(track_path(staged_, out_dir, 0), append_mode(options, &TrackSetPosition::csv)),
      geojson_(track_path(staged_, out_dir, 1), append_mode(options, &TrackSetPosition::geojson),
               track_path(staged_, out_dir, 3)),
      m77t_(track_path(staged_, out_dir, 2), options.mgd77t, append_mode(options, &TrackSetPosition::m77t)) {
  if (options.netcdf) netcdf_ = std::make_unique<NetcdfTrackWriter>(track_path(staged_, out_dir, 4), *options.netcdf);
}

void TrackWriterSet::commit() {
  close();
  for (auto& f : staged_) f.commit();
}

TrackSetPosition TrackWriterSet::flush(bool sync) { return {csv_.flush(sync), geojson_.flush(sync), m77t_.flush(sync)}; }

void TrackWriterSet::write(const engine::TrackPoint& p) {
  csv_.write(p);
  geojson_.write(p);
  m77t_.write(p);
  if (netcdf_) netcdf_->write(p);
  ++points_;
}

void TrackWriterSet::set_netcdf_attributes_at_close(
    std::vector<std::pair<std::string, std::variant<double, std::string>>> a) {
  if (netcdf_) netcdf_->set_attributes_at_close(std::move(a));
}

void TrackWriterSet::close() {
  std::exception_ptr first;
  const auto attempt = [&first](auto&& f) {
    try {
      f();
    } catch (...) {
      if (!first) first = std::current_exception();
    }
  };
  attempt([this] { csv_.close(); });
  attempt([this] { geojson_.close(); });
  attempt([this] { m77t_.close(); });
  if (netcdf_) attempt([this] { netcdf_->close(); });
  if (first) std::rethrow_exception(first);
}

}  // namespace auvgrav::io
