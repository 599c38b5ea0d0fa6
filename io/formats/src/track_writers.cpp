#include "auvgrav/io/formats/track_writers.hpp"

#include "auvgrav/models/conventions.hpp"
#include "auvgrav/models/time.hpp"

#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <system_error>

namespace auvgrav::io {

namespace detail {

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
  /// Shortest round-trip form.
  void num(double v) {
    reserve(32);
    const auto r = std::to_chars(buf_.get() + len_, buf_.get() + len_ + 32, v);
    len_ = static_cast<std::size_t>(r.ptr - buf_.get());
  }
  /// Fixed decimals; "-0.000" is written "0.000".
  void fixed(double v, int decimals) {
    reserve(64);
    char* const b = buf_.get() + len_;
    const auto r = std::to_chars(b, b + 64, v, std::chars_format::fixed, decimals);
    std::size_t n = static_cast<std::size_t>(r.ptr - b);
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
                                               const TrackAppend& mode, TrackRepair& rep) {
  std::uint64_t size = 0;
  if (!cut_for_append(path, mode, rep, size)) return nullptr;
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw std::runtime_error("cannot open '" + path + "': " + std::generic_category().message(errno));
  std::string head(header.size() + 1, '\0');
  std::uint64_t newlines = 0, end = 0, at = 0;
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

GeoJsonTrackWriter::GeoJsonTrackWriter(const std::string& path, const TrackAppend& mode)
    : path_(path), line_(OutFile::temporary(path)) {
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
  if (points_ > 0) o.put(",\n");
  o.put("{\"type\":\"Feature\",\"properties\":{\"name\":\"track\",\"points\":");
  o.integer(static_cast<std::int64_t>(points_));
  o.put(",\"time_start\":");
  if (points_ > 0) {
    json_time(o, t_first_, cached_day_, date_);
  } else {
    o.put("null");
  }
  o.put(",\"time_end\":");
  if (points_ > 0) {
    json_time(o, t_last_, cached_day_, date_);
  } else {
    o.put("null");
  }
  o.put("},\"geometry\":");
  if (line_positions_ >= 2) {
    o.put("{\"type\":\"LineString\",\"coordinates\":[");
    o.append_file(*line_);
    o.put("]}");
  } else {
    o.put("null");
  }
  o.put("}\n]}\n");
  line_->close();
  o.close();
}

// ---------------------------------------------------------------------------------------------------------
// anomaly.m77t

Mgd77tWriter::Mgd77tWriter(const std::string& path, const Mgd77tOptions& options, const TrackAppend& mode)
    : path_(path), survey_id_(options.survey_id) {
  if (survey_id_.empty()) throw std::invalid_argument("mgd77t survey_id must not be empty");
  for (const char c : survey_id_) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7F) {
      throw std::invalid_argument("mgd77t survey_id '" + survey_id_ + "' holds a TAB or control character");
    }
  }
  if (mode.append) out_ = open_lines_for_append(path, kMgd77tHeader, mode, repair_);
  if (!out_) {
    out_ = OutFile::create(path);
    out_->put(kMgd77tHeader);
    out_->put('\n');
  }
  skip_ = repair_.points;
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
  if (skip_ > 0) {
    --skip_;
    return;
  }
  OutFile& o = *out_;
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
  constexpr std::int64_t kTick = 6'000'000;
  const std::int64_t tr = floor_div(p.t_ns + kTick / 2, kTick) * kTick;
  const std::int64_t day = floor_div(tr, kNsPerDay);
  if (day != cached_day_) {
    const std::string iso = models::format_iso8601_utc_ns(day * kNsPerDay);  // YYYY-MM-DDT…
    std::memcpy(date_, iso.data(), 4);
    std::memcpy(date_ + 4, iso.data() + 5, 2);
    std::memcpy(date_ + 6, iso.data() + 8, 2);
    cached_day_ = day;
  }
  o.put(std::string_view(date_, 8));
  o.put('\t');
  const std::int64_t ticks = (tr - day * kNsPerDay) / kTick;  // 1e-4 min since midnight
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
  // 9..20 bathymetry and magnetics: nil
  empty(12);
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
  return {out_->flush_to_os(sync), points_ + skip_};
}

void Mgd77tWriter::close() {
  if (!out_) return;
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
constexpr const char* kTrackNames[3] = {"anomaly.csv", "anomaly.geojson", "anomaly.m77t"};

std::vector<StagedFile> staged_files(const std::string& out_dir, const TrackWriterOptions& o) {
  if (o.staged && o.append) throw std::invalid_argument("TrackWriterOptions: staged and append exclude each other");
  std::vector<StagedFile> v;
  if (o.staged) {
    v.reserve(3);
    for (const char* name : kTrackNames) v.emplace_back(prepare_dir(out_dir, name));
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
      geojson_(track_path(staged_, out_dir, 1), append_mode(options, &TrackSetPosition::geojson)),
      m77t_(track_path(staged_, out_dir, 2), options.mgd77t, append_mode(options, &TrackSetPosition::m77t)) {}

void TrackWriterSet::commit() {
  close();
  for (auto& f : staged_) f.commit();
}

TrackSetPosition TrackWriterSet::flush(bool sync) { return {csv_.flush(sync), geojson_.flush(sync), m77t_.flush(sync)}; }

void TrackWriterSet::write(const engine::TrackPoint& p) {
  csv_.write(p);
  geojson_.write(p);
  m77t_.write(p);
  ++points_;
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
  if (first) std::rethrow_exception(first);
}

}  // namespace auvgrav::io
