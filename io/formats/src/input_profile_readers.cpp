// Readers over an input profile (input_profile.hpp): csv_reader.cpp's CsvStream with the profile's dialect.
//
// In a translation unit of their own: compiled next to the native readers, they changed how the compiler
// inlines CsvStream's number/u32 into TriaxReader::next (+1.7 % instructions on the native triax path,
// callgrind). This file includes csv_reader.cpp for its private stream (AUVGRAV_CSV_STREAM_ONLY leaves the
// public definitions out), so both readers share one implementation of lines, numbers and bad-line
// accounting; the stream's code is compiled into both units (internal linkage).

#define AUVGRAV_CSV_STREAM_ONLY
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"  // the native specs, unused here
#include "csv_reader.cpp"
#pragma GCC diagnostic pop

#include "auvgrav/models/frames.hpp"

namespace auvgrav::io {


namespace {

// The file columns a profiled reader asks its stream for, and where each of ours sits among them.
class ProfiledColumns {
 public:
  static constexpr int kAbsent = -1;
  ProfiledColumns(const InputProfile& p, const std::vector<std::string>& ours, const std::vector<std::string>& optional)
      : profile_(p) {
    p.validate();
    add(p.time_column, true);
    ours_.push_back("time");
    if (p.time_format == TimeFormat::kGpsWeekSeconds) {
      week_ = add(p.gps_week_column, true);
      ours_.push_back("GPS week");
    }
    for (const auto& k : ours) {
      if (k == "time") continue;
      const bool mapped = p.columns.count(k) > 0;
      const bool opt = std::find(optional.begin(), optional.end(), k) != optional.end();
      if (!mapped && opt && k == "v_down_mps") {  // only as a mapped column
        index_[k] = kAbsent;
        continue;
      }
      const ColumnSource src = p.source(k);
      index_[k] = add(src.column, mapped || !opt);
      ours_.push_back(k);
      source_[k] = src;
    }
    for (const auto& n : names_) spec_.push_back({n.c_str(), true});
    for (std::size_t i = 0; i < spec_.size(); ++i) spec_[i].required = required_[i];
  }
  const std::vector<ColumnSpec>& spec() const { return spec_; }
  int index(const std::string& k) const { return index_.at(k); }
  int week() const { return week_; }
  const ColumnSource& source(const std::string& k) const { return source_.at(k); }
  const InputProfile& profile() const { return profile_; }
  const std::vector<std::string>& ours() const { return ours_; }

 private:
  int add(const std::string& name, bool required) {
    names_.push_back(name);
    required_.push_back(required);
    return static_cast<int>(names_.size() - 1);
  }
  InputProfile profile_;
  std::vector<std::string> names_;  // the spec's names point into these (not changed after construction)
  std::vector<bool> required_;
  std::vector<std::string> ours_;
  std::vector<ColumnSpec> spec_;
  std::map<std::string, int> index_;
  std::map<std::string, ColumnSource> source_;
  int week_ = kAbsent;
};

// The reading shared by both streams: the time in the profile's format, scaled numbers.
struct ProfiledReading {
  ProfiledReading(const char* kind, const std::vector<std::string>& paths, const InputProfile& p,
                  const std::vector<std::string>& ours, const std::vector<std::string>& optional)
      : cols(p, ours, optional), s(kind, paths, cols.spec(), {}, false, &cols.profile(), cols.ours()) {}

  bool has(const std::string& k) const {
    const int i = cols.index(k);
    return i >= 0 && s.has(static_cast<std::size_t>(i));
  }
  bool value(const std::string& k, double& v) {
    const auto col = static_cast<std::size_t>(cols.index(k));
    if (!s.number(col, v)) return false;
    const ColumnSource& src = cols.source(k);
    v = v * src.scale + src.offset;
    return true;
  }
  bool u32(const std::string& k, std::uint32_t& v) { return s.u32(static_cast<std::size_t>(cols.index(k)), v); }
  bool time(std::int64_t& t_ns) {
    const InputProfile& p = cols.profile();
    const std::string_view text = s.field(0);
    switch (p.time_format) {
      case TimeFormat::kAuto: return s.time(0, t_ns);
      case TimeFormat::kIso:
        if (!looks_iso(text)) return s.bad_time(0, "not ISO 8601 (the profile's time format): " + quoted(text));
        return s.time(0, t_ns);
      case TimeFormat::kUnix:
        if (!parse_unix_seconds(text, t_ns)) return s.bad_time(0, "not Unix seconds (the profile's time format): " + quoted(text));
        return true;
      case TimeFormat::kStrftime: {
        std::string why;
        if (parse_strftime_utc_ns(text, p.time_pattern, t_ns, s.wants_detail() ? &why : nullptr)) return true;
        return s.bad_time(0, why);
      }
      case TimeFormat::kGpsWeekSeconds: {
        std::int64_t sow_ns = 0;
        if (!parse_unix_seconds(text, sow_ns) || sow_ns < 0 || sow_ns > 604800 * kNsPerSecond)
          return s.bad_time(0, "GPS seconds of week not a number in [0, 604800]: " + quoted(text));
        const auto wcol = static_cast<std::size_t>(cols.week());
        double week = 0;
        if (!s.number(wcol, week)) return false;
        if (!(week >= 0 && week < 100000 && week == std::floor(week)))
          return s.bad_time(wcol, "GPS week not a whole number in [0, 100000): " + quoted(s.field(wcol)));
        t_ns = utc_ns_from_gps(static_cast<std::int64_t>(week), sow_ns, p.leap_seconds);
        return true;
      }
    }
    return false;
  }

  ProfiledColumns cols;
  CsvStream s;
};

class ProfiledTriaxReader final : public TriaxSource {
 public:
  ProfiledTriaxReader(const std::vector<std::string>& paths, const InputProfile& p)
      : r_("triax", paths, p, TriaxReader::columns(), {"v_mps2", "seq", "status"}), frd_(p.sensor_frd) {}
  bool next(TriaxSample& out) override {
    while (r_.s.next_line()) {
      TriaxSample x;
      if (!r_.time(x.t_ns) || !r_.value("ax_mps2", x.ax_mps2) || !r_.value("ay_mps2", x.ay_mps2) ||
          !r_.value("az_mps2", x.az_mps2) || !r_.value("temp_degC", x.temp_degC))
        continue;
      const bool has_v = r_.has("v_mps2");
      if (has_v && !r_.value("v_mps2", x.v_mps2)) continue;
      const bool has_seq = r_.has("seq");
      if (has_seq && !r_.u32("seq", x.seq)) continue;
      if (r_.has("status") && !r_.u32("status", x.status)) continue;
      if (frd_) {  // forward, right, down → our X (starboard), Y (forward), Z (up): models/frames.hpp
        const Eigen::Vector3d f = models::enu_from_ned(Eigen::Vector3d(x.ax_mps2, x.ay_mps2, x.az_mps2));
        x.ax_mps2 = f.x();
        x.ay_mps2 = f.y();
        x.az_mps2 = f.z();
      }
      if (!has_v) x.v_mps2 = std::sqrt(x.ax_mps2 * x.ax_mps2 + x.ay_mps2 * x.ay_mps2 + x.az_mps2 * x.az_mps2);
      r_.s.accept(x.t_ns);
      if (!has_seq) x.seq = counter_++;
      out = x;
      return true;
    }
    return false;
  }
  const ReaderStats& stats() const override { return r_.s.stats(); }

 private:
  ProfiledReading r_;
  bool frd_;
  std::uint32_t counter_ = 0;
};

class ProfiledNavReader final : public NavSource {
 public:
  ProfiledNavReader(const std::vector<std::string>& paths, const InputProfile& p)
      : r_("nav", paths, p, profile_columns("nav"), {"v_up_mps", "v_down_mps", "quality"}),
        ned_(p.nav_ned), rad_(p.radians) {}
  bool next(NavSample& out) override {
    constexpr double kDeg = 180.0 / M_PI;
    while (r_.s.next_line()) {
      NavSample x;
      if (!r_.time(x.t_ns) || !r_.value("lat_deg", x.lat_deg) || !r_.value("lon_deg", x.lon_deg) ||
          !r_.value("depth_m", x.depth_m) || !r_.value("v_east_mps", x.v_east_mps) ||
          !r_.value("v_north_mps", x.v_north_mps))
        continue;
      const char* vk = ned_ ? "v_down_mps" : "v_up_mps";
      if (r_.has(vk)) {
        if (!r_.value(vk, x.v_up_mps)) continue;
        if (ned_) x.v_up_mps = -x.v_up_mps;
      }
      if (!r_.value("heading_deg", x.heading_deg) || !r_.value("pitch_deg", x.pitch_deg) ||
          !r_.value("roll_deg", x.roll_deg))
        continue;
      if (r_.has("quality") && !r_.u32("quality", x.quality)) continue;
      if (rad_) {
        x.lat_deg *= kDeg;
        x.lon_deg *= kDeg;
        x.heading_deg *= kDeg;
        x.pitch_deg *= kDeg;
        x.roll_deg *= kDeg;
      }
      const auto col = [&](const char* k) { return static_cast<std::size_t>(r_.cols.index(k)); };
      if (!r_.s.in_range(col("lat_deg"), x.lat_deg, -90, 90, "deg") ||
          !r_.s.in_range(col("lon_deg"), x.lon_deg, -360, 360, "deg") ||
          !r_.s.in_range(col("heading_deg"), x.heading_deg, -360, 360, "deg"))
        continue;
      r_.s.accept(x.t_ns);
      out = x;
      return true;
    }
    return false;
  }
  const ReaderStats& stats() const override { return r_.s.stats(); }

 private:
  ProfiledReading r_;
  bool ned_, rad_;
};

}  // namespace

std::unique_ptr<TriaxSource> open_profiled_triax(const std::vector<std::string>& paths, const InputProfile& profile) {
  if (profile.stream != "triax")
    throw std::invalid_argument("input profile '" + profile.name + "' is for " + profile.stream + ", not triax");
  return std::make_unique<ProfiledTriaxReader>(paths, profile);
}

std::unique_ptr<NavSource> open_profiled_nav(const std::vector<std::string>& paths, const InputProfile& profile) {
  if (profile.stream != "nav")
    throw std::invalid_argument("input profile '" + profile.name + "' is for " + profile.stream + ", not nav");
  return std::make_unique<ProfiledNavReader>(paths, profile);
}

}  // namespace auvgrav::io
