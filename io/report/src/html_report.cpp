#include "auvgrav/io/report/html_report.hpp"

#include "auvgrav/engine/track.hpp"
#include "auvgrav/io/formats/csv_reader.hpp"
#include "auvgrav/io/formats/staged_file.hpp"
#include "auvgrav/io/formats/track_readers.hpp"
#include "auvgrav/io/mission/evaluation.hpp"
#include "auvgrav/io/report/decimate.hpp"
#include "auvgrav/io/report/triax_psd.hpp"
#include "auvgrav/models/conventions.hpp"
#include "auvgrav/models/time.hpp"
#include "report_assets.hpp"

#include "../../mission/src/csv_table.hpp"  // the one reader of our own CSV outputs (named columns)

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>

namespace auvgrav::io {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Rounds for display; non-finite values become null in the JSON.
json rnd(double v, double step) {
  if (!std::isfinite(v)) return nullptr;
  return std::round(v / step) * step;
}
json rnd_sig(double v, int digits) {  // significant digits (PSD values span decades)
  if (!std::isfinite(v)) return nullptr;
  if (v == 0.0) return 0.0;
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.*e", digits - 1, v);
  return std::strtod(buf, nullptr);
}
json arr(const std::vector<double>& v, const std::vector<std::size_t>& idx, double step) {
  json a = json::array();
  for (std::size_t i : idx) a.push_back(rnd(v[i], step));
  return a;
}
json num_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

std::string read_text(const fs::path& p, std::size_t max_bytes = 2u << 20) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open '" + p.string() + "'");
  std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (s.size() > max_bytes) s = s.substr(0, max_bytes) + "\n… (cut at " + std::to_string(max_bytes) + " bytes)\n";
  return s;
}

json read_json_file(const fs::path& p) {
  std::ifstream in(p);
  if (!in) throw std::runtime_error("cannot open '" + p.string() + "'");
  try {
    return json::parse(in);
  } catch (const std::exception& e) {
    throw std::runtime_error("'" + p.string() + "': not valid JSON: " + e.what());
  }
}

const char* const kFlagNames[] = {"nav gap", "clipped", "filter edge", "turn", "static",
                                  "rejected input", "no calibration", "tilt leak", "calibration provisional"};
constexpr int kFlagBits = 9;

// anomaly.nc's columns that the evaluation reads, written as an anomaly.csv-like table (exact: %.17g, time
// to the ns it was read back as), so that evaluate_track reads a NetCDF-only folder as it reads the CSV.
void write_evaluation_table(const fs::path& nc, const std::string& out_path) {
  const auto c = read_netcdf_track_columns(nc.string(), {"anomaly_mgal", "heading_deg", "speed_mps", "flags", "sigma_mgal"});
  std::ofstream out(out_path, std::ios::trunc);
  out << "time,anomaly_mgal,heading_deg,speed_mps,flags,sigma_mgal\n";
  char buf[40];
  for (std::size_t i = 0; i < c.t_ns.size(); ++i) {
    out << models::format_iso8601_utc_ns(c.t_ns[i]);
    for (std::size_t j = 0; j < c.values.size(); ++j) {
      std::snprintf(buf, sizeof buf, "%.17g", c.values[j][i]);
      out << ',' << buf;
    }
    out << '\n';
  }
  out.flush();
  if (!out) throw std::runtime_error("cannot write the evaluation table '" + out_path + "'");
}

// The track, column by column (mGal as in anomaly.csv).
struct Track {
  std::vector<std::int64_t> t_ns;
  std::vector<double> lat, lon, depth, line, g_obs, kin, eot, fw, tide, drift, thermal, anom, sigma, hw;
  std::vector<std::uint32_t> flags;
  std::size_t size() const { return t_ns.size(); }
};

Track read_track(const fs::path& p) {
  if (p.extension() == ".nc") {  // anomaly.nc (netcdf_track.hpp): the same columns under its variable names
    const auto c = read_netcdf_track_columns(
        p.string(), {"lat", "lon", "depth", "line_id", "g_obs_mgal", "kinematic_mgal", "eotvos_mgal", "free_water_mgal",
                     "tide_mgal", "drift_mgal", "thermal_mgal", "anomaly_mgal", "sigma_mgal", "half_wavelength_m", "flags"});
    Track k;
    k.t_ns = c.t_ns;
    std::vector<double>* cols[] = {&k.lat,  &k.lon,   &k.depth, &k.line,    &k.g_obs, &k.kin,   &k.eot, &k.fw,
                                   &k.tide, &k.drift, &k.thermal, &k.anom, &k.sigma, &k.hw};
    for (std::size_t j = 0; j < 14; ++j) *cols[j] = c.values[j];
    for (const double f : c.values[14]) k.flags.push_back(std::isfinite(f) && f >= 0 ? static_cast<std::uint32_t>(f) : 0u);
    return k;
  }
  detail::Table t(p.string(), {"time", "lat_deg", "lon_deg", "depth_m", "line_id", "g_obs_mgal", "kinematic_mgal",
                               "eotvos_mgal", "free_water_mgal", "tide_mgal", "drift_mgal", "thermal_mgal",
                               "anomaly_mgal", "sigma_mgal", "half_wavelength_m", "flags"});
  Track k;
  std::vector<double> v;
  std::int64_t tn = 0;
  while (t.next(v, tn)) {
    k.t_ns.push_back(tn);
    k.lat.push_back(v[1]);
    k.lon.push_back(v[2]);
    k.depth.push_back(v[3]);
    k.line.push_back(v[4]);
    k.g_obs.push_back(v[5]);
    k.kin.push_back(v[6]);
    k.eot.push_back(v[7]);
    k.fw.push_back(v[8]);
    k.tide.push_back(v[9]);
    k.drift.push_back(v[10]);
    k.thermal.push_back(v[11]);
    k.anom.push_back(v[12]);
    k.sigma.push_back(v[13]);
    k.hw.push_back(v[14]);
    k.flags.push_back(std::isfinite(v[15]) && v[15] >= 0 ? static_cast<std::uint32_t>(v[15]) : 0u);
  }
  return k;
}

// Along-track distance, km (spherical, mean Earth radius 6371.0088 km; positions that are not finite add 0).
std::vector<double> distance_km(const Track& k) {
  std::vector<double> d(k.size(), 0.0);
  constexpr double kR = 6371.0088;
  const double rad = kPi / 180.0;
  std::size_t last = k.size();
  double acc = 0.0;
  for (std::size_t i = 0; i < k.size(); ++i) {
    if (std::isfinite(k.lat[i]) && std::isfinite(k.lon[i])) {
      if (last < k.size()) {
        const double p1 = k.lat[last] * rad, p2 = k.lat[i] * rad;
        const double dp = p2 - p1, dl = (k.lon[i] - k.lon[last]) * rad;
        const double a = std::sin(dp / 2) * std::sin(dp / 2) + std::cos(p1) * std::cos(p2) * std::sin(dl / 2) * std::sin(dl / 2);
        acc += 2.0 * kR * std::asin(std::min(1.0, std::sqrt(a)));
      }
      last = i;
    }
    d[i] = acc;
  }
  return d;
}

double median(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  if (v.empty()) return kNaN;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

double percentile(std::vector<double> v, double q) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(std::clamp(q, 0.0, 1.0) * static_cast<double>(v.size() - 1));
  return v[i];
}

json histogram(const std::vector<double>& v, double lo, double hi, int bins) {
  std::vector<std::uint64_t> c(static_cast<std::size_t>(bins), 0);
  std::uint64_t below = 0, above = 0;
  const double w = (hi - lo) / bins;
  for (double x : v) {
    if (!std::isfinite(x)) continue;
    if (x < lo) { ++below; continue; }
    if (x >= hi) { ++above; continue; }
    c[std::min(static_cast<std::size_t>((x - lo) / w), c.size() - 1)]++;
  }
  json edges = json::array();
  for (int i = 0; i <= bins; ++i) edges.push_back(rnd_sig(lo + i * w, 6));
  return {{"edges", edges}, {"counts", c}, {"below", below}, {"above", above}};
}

// The first path that exists (as given, then relative to each base).
std::string find_input(const std::string& given, const std::vector<fs::path>& bases) {
  if (given.empty()) return {};
  if (fs::exists(given)) return given;
  for (const auto& b : bases) {
    for (fs::path p = given; !p.empty(); p = p.relative_path().lexically_normal()) {
      const fs::path c = b / p;
      if (fs::exists(c)) return c.string();
      // Drop the first component (a path given relative to another working folder).
      auto it = p.begin();
      if (it == p.end() || ++it == p.end()) break;
      fs::path rest;
      for (; it != p.end(); ++it) rest /= *it;
      p = rest;
      if (fs::exists(b / p)) return (b / p).string();
    }
  }
  return {};
}

struct Layout {
  fs::path track, sim, root;
  fs::path track_file;  // track/anomaly.csv, or anomaly.nc when the folder has only that
  std::vector<std::pair<std::string, fs::path>> without;  // budget runs
};

// A track folder: anomaly.csv, or anomaly.nc alone (the report reads either; the evaluation needs the CSV).
bool has_track(const fs::path& d) { return fs::exists(d / "anomaly.csv") || fs::exists(d / "anomaly.nc"); }

Layout locate(const fs::path& dir) {
  Layout l;
  l.root = dir;
  if (has_track(dir)) {
    l.track = dir;
    if (fs::exists(dir.parent_path() / "sim" / "truth.csv") && dir.filename() == "track") l.sim = dir.parent_path() / "sim";
    if (fs::exists(dir / "sim")) l.sim = dir / "sim";
  } else if (has_track(dir / "track")) {
    l.track = dir / "track";
    l.sim = dir / "sim";
  } else if (has_track(dir / "all" / "track")) {
    l.track = dir / "all" / "track";
    l.sim = dir / "all" / "sim";
    std::vector<fs::path> subs;
    for (const auto& e : fs::directory_iterator(dir)) subs.push_back(e.path());
    std::sort(subs.begin(), subs.end());
    for (const auto& s : subs) {
      const std::string n = s.filename().string();
      if (n.rfind("without_", 0) == 0 && fs::exists(s / "track" / "anomaly.csv"))
        l.without.emplace_back(n.substr(8), s / "track" / "anomaly.csv");
    }
  } else {
    throw std::runtime_error("'" + dir.string() + "' has no anomaly.csv or anomaly.nc (nor in track/, all/track/): "
                             "give the output folder of process, live or scenario run");
  }
  if (!fs::exists(l.track / "summary.json")) throw std::runtime_error("'" + (l.track / "summary.json").string() + "' not found");
  l.track_file = l.track / (fs::exists(l.track / "anomaly.csv") ? "anomaly.csv" : "anomaly.nc");
  return l;
}

double hours(std::int64_t t_ns, std::int64_t t0_ns) { return static_cast<double>(t_ns - t0_ns) / 3.6e12; }

std::string escape_script(std::string s) {
  // Inside <script>, "</" could close the element; in JSON it only occurs inside strings, where "<\/" is
  // the same string.
  std::string out;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '<' && i + 1 < s.size() && s[i + 1] == '/') {
      out += "<\\/";
      ++i;
    } else {
      out += s[i];
    }
  }
  return out;
}

std::string html_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

}  // namespace

HtmlReportResult write_html_report(const HtmlReportOptions& opt) {
  if (opt.max_points < 100) throw std::invalid_argument("report: max_points must be at least 100");
  const fs::path dir = opt.dir;
  if (!fs::is_directory(dir)) throw std::runtime_error("'" + opt.dir + "' is not a folder");
  const Layout L = locate(dir);
  HtmlReportResult res;
  res.out = opt.out.empty() ? (dir / "report.html").string() : opt.out;
  json D;
  json missing = json::array(), warnings = json::array();
  const auto miss = [&](const std::string& section, const std::string& why) {
    missing.push_back(section + ": " + why);
    res.missing.push_back(section + ": " + why);
  };
  const auto warn = [&](const std::string& w) {
    warnings.push_back(w);
    res.warnings.push_back(w);
  };

  const json summary = read_json_file(L.track / "summary.json");
  const Track k = read_track(L.track_file);
  if (k.size() == 0) throw std::runtime_error("'" + L.track_file.string() + "' has no output point");
  res.track_points = k.size();
  const std::int64_t t0 = k.t_ns.front();
  std::vector<double> th(k.size());
  for (std::size_t i = 0; i < k.size(); ++i) th[i] = hours(k.t_ns[i], t0);
  const std::vector<double> dist = distance_km(k);

  // ---------------------------------------------------------------- meta
  D["meta"] = {{"title", opt.title.empty() ? fs::absolute(dir).lexically_normal().filename().string() : opt.title},
               {"dir", fs::absolute(dir).lexically_normal().string()},
               {"track_dir", L.track.string()},
               {"generated", models::format_iso8601_utc_ns(std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count())},
               {"auvgrav_version", AUVGRAV_VERSION},
               {"processed_by", summary.value("auvgrav_version", std::string("?"))},
               {"t0", models::format_iso8601_utc_ns(t0)},
               {"t0_ms", static_cast<double>(t0 / 1000000)},
               {"t_end", models::format_iso8601_utc_ns(k.t_ns.back())},
               {"max_points", opt.max_points},
               {"libraries", {{"chartjs", report_assets::chartjs_source}, {"leaflet", report_assets::leaflet_js_source}}}};

  // ---------------------------------------------------------------- track, profile
  std::vector<double> lo(k.size()), hi(k.size());
  for (std::size_t i = 0; i < k.size(); ++i) {
    lo[i] = k.anom[i] - k.sigma[i];
    hi[i] = k.anom[i] + k.sigma[i];
  }
  const auto idx = decimate_minmax(k.size(), {&k.anom, &lo, &hi}, opt.max_points);
  res.displayed_points = idx.size();
  std::array<std::uint64_t, kFlagBits> flag_count{};
  std::uint64_t flagged_n = 0;
  for (auto f : k.flags) {
    if (f & ~static_cast<std::uint32_t>(engine::kFlagStatic)) ++flagged_n;
    for (int b = 0; b < kFlagBits; ++b)
      if (f & (1u << b)) flag_count[static_cast<std::size_t>(b)]++;
  }
  json fc = json::object();
  for (int b = 0; b < kFlagBits; ++b) fc[kFlagNames[b]] = flag_count[static_cast<std::size_t>(b)];
  std::vector<double> anom_ok;  // unflagged anomalies: the colour range of the map
  for (std::size_t i = 0; i < k.size(); ++i)
    if (!(k.flags[i] & ~static_cast<std::uint32_t>(engine::kFlagStatic))) anom_ok.push_back(k.anom[i]);
  if (anom_ok.empty()) anom_ok = k.anom;
  // The profile's y range: the unflagged outputs with their band (filter edges can be 1000s of mGal off).
  double y_lo = kNaN, y_hi = kNaN;
  for (std::size_t i = 0; i < k.size(); ++i) {
    if ((k.flags[i] & ~static_cast<std::uint32_t>(engine::kFlagStatic)) && flagged_n < k.size()) continue;
    if (std::isfinite(lo[i]) && !(lo[i] >= y_lo)) y_lo = lo[i];
    if (std::isfinite(hi[i]) && !(hi[i] <= y_hi)) y_hi = hi[i];
  }
  D["track"] = {{"n", k.size()},
                {"shown", idx.size()},
                {"t_h", arr(th, idx, 1e-5)},
                {"dist_km", arr(dist, idx, 1e-5)},
                {"anomaly", arr(k.anom, idx, 1e-4)},
                {"lo", arr(lo, idx, 1e-4)},
                {"hi", arr(hi, idx, 1e-4)},
                {"half_wavelength_m", num_or_null(median(k.hw))},
                {"sigma_median_mgal", num_or_null(median(k.sigma))},
                {"anomaly_p02", num_or_null(percentile(anom_ok, 0.02))},
                {"anomaly_p98", num_or_null(percentile(anom_ok, 0.98))},
                {"length_km", dist.back()},
                {"y_lo", num_or_null(y_lo)},
                {"y_hi", num_or_null(y_hi)},
                {"flag_counts", fc},
                {"flagged", flagged_n}};
  // Flagged outputs (any flag but static): all up to max_flag_points, then the first per bucket.
  {
    std::vector<std::size_t> fi;
    for (std::size_t i = 0; i < k.size(); ++i)
      if (k.flags[i] & ~static_cast<std::uint32_t>(engine::kFlagStatic)) fi.push_back(i);
    std::vector<std::size_t> keep;
    if (fi.size() <= opt.max_flag_points) {
      keep = fi;
    } else {
      for (std::size_t b = 0; b < opt.max_flag_points; ++b) keep.push_back(fi[b * fi.size() / opt.max_flag_points]);
    }
    json fl = {{"total", fi.size()}, {"shown", keep.size()}};
    json ft = json::array(), fa = json::array(), fd = json::array(), fla = json::array(), flo = json::array(), ff = json::array();
    for (std::size_t i : keep) {
      ft.push_back(rnd(th[i], 1e-5));
      fa.push_back(rnd(k.anom[i], 1e-4));
      fd.push_back(rnd(dist[i], 1e-5));
      fla.push_back(rnd(k.lat[i], 1e-7));
      flo.push_back(rnd(k.lon[i], 1e-7));
      ff.push_back(k.flags[i]);
    }
    fl["t_h"] = ft;
    fl["anomaly"] = fa;
    fl["dist_km"] = fd;
    fl["lat"] = fla;
    fl["lon"] = flo;
    fl["flags"] = ff;
    D["flagged"] = fl;
  }
  D["flag_names"] = json::array();
  for (int b = 0; b < kFlagBits; ++b) D["flag_names"].push_back(kFlagNames[b]);

  // ---------------------------------------------------------------- map
  {
    const auto midx = decimate_minmax(k.size(), {&k.anom}, opt.max_points);
    json m = {{"lat", arr(k.lat, midx, 1e-7)}, {"lon", arr(k.lon, midx, 1e-7)}, {"anomaly", arr(k.anom, midx, 1e-3)},
              {"t_h", arr(th, midx, 1e-4)}};
    bool any_pos = false;
    for (std::size_t i = 0; i < k.size() && !any_pos; ++i) any_pos = std::isfinite(k.lat[i]) && std::isfinite(k.lon[i]);
    if (!any_pos) miss("map", "no finite position in anomaly.csv");
    else D["map"] = m;
  }

  // ---------------------------------------------------------------- corrections
  {
    json c = json::object();
    const std::vector<std::pair<const char*, const std::vector<double>*>> terms = {
        {"kinematic_mgal", &k.kin}, {"eotvos_mgal", &k.eot},  {"free_water_mgal", &k.fw},
        {"tide_mgal", &k.tide},     {"drift_mgal", &k.drift}, {"thermal_mgal", &k.thermal}};
    for (const auto& [name, v] : terms) {
      const auto ci = decimate_minmax(k.size(), {v}, opt.max_points);
      c[name] = {{"t_h", arr(th, ci, 1e-5)}, {"y", arr(*v, ci, 1e-4)}};
    }
    D["corrections"] = c;
  }

  // ---------------------------------------------------------------- ties and inputs
  std::vector<fs::path> bases = {fs::current_path(), dir, dir.parent_path(), L.track, L.track.parent_path()};
  std::string ties_path;
  if (summary.contains("inputs") && summary["inputs"].contains("ties") && summary["inputs"]["ties"].is_string())
    ties_path = find_input(summary["inputs"]["ties"].get<std::string>(), bases);
  if (ties_path.empty() && !L.sim.empty() && fs::exists(L.sim / "ties.csv")) ties_path = (L.sim / "ties.csv").string();
  std::vector<GravityTie> ties;
  if (!ties_path.empty()) {
    try {
      ties = read_ties(ties_path);
    } catch (const std::exception& e) {
      warn(std::string("ties not shown: ") + e.what());
    }
  }
  // ---------------------------------------------------------------- calibration
  {
    json cal;
    if (summary.contains("calibration")) {
      const json& sc = summary["calibration"];
      json params = json::array();
      for (const char* p : {"b0", "b1", "c", "d", "a", "tau"}) {
        if (!sc.contains(p)) continue;
        const json& e = sc[p];
        std::string src;
        if (sc.contains("parameter_sources") && sc["parameter_sources"].contains(p)) src = sc["parameter_sources"][p].get<std::string>();
        params.push_back({{"name", p}, {"value", e.value("value", kNaN)}, {"sigma", e.value("sigma", kNaN)},
                          {"unit", e.value("unit", std::string())}, {"estimated", e.value("estimated", false)}, {"source", src}});
      }
      cal["parameters"] = params;
      for (const char* key : {"source", "fit", "t_ref_degC", "residual_rms_mgal", "n_observations"})
        if (sc.contains(key)) cal[key] = sc[key];
      cal["warnings"] = sc.value("warnings", json::array());
      if (sc.contains("static_periods")) cal["static_periods"] = sc["static_periods"];
    } else {
      miss("calibration", "summary.json has no calibration");
    }
    // The prior (bench) calibration: --prior, else scenario run's prior/calibration.json.
    fs::path prior = opt.prior;
    if (prior.empty())
      for (const auto& c : {dir / "prior" / "calibration.json", dir / "all" / "prior" / "calibration.json"})
        if (fs::exists(c)) { prior = c; break; }
    if (!prior.empty()) {
      const json pj = read_json_file(prior);
      json pp = json::array();
      if (pj.contains("parameters") && pj["parameters"].is_object())
        for (const auto& [name, e] : pj["parameters"].items())
          pp.push_back({{"name", name}, {"value", e.value("value", kNaN)}, {"sigma", e.value("sigma", kNaN)},
                        {"estimated", e.value("estimated", false)}});
      cal["prior"] = {{"file", prior.string()}, {"t0", pj.value("t0", std::string())}, {"parameters", pp},
                      {"residual_rms_mgal", pj.value("residual_rms_mgal", kNaN)}, {"data_used", pj.value("data_used", std::string())}};
    }
    if (fs::exists(L.track / "calibration.json")) {
      const json cj = read_json_file(L.track / "calibration.json");
      for (const char* key : {"t0", "data_used", "n_downweighted", "covariance_parameters", "covariance_mgal2", "model"})
        if (cj.contains(key)) cal["file_" + std::string(key)] = cj[key];
    }
    // Tie residuals: g at the sensor from the track (g_obs + Eötvös + tide − drift − thermal) − the tie's
    // g, for the outputs inside the tie window less the margin, without filter edges.
    const double margin_s = 60.0;
    json tr = json::array();
    for (std::size_t n = 0; n < ties.size(); ++n) {
      const auto& tie = ties[n];
      const std::int64_t a = tie.t_start_ns + static_cast<std::int64_t>(margin_s * 1e9);
      const std::int64_t b = tie.t_end_ns - static_cast<std::int64_t>(margin_s * 1e9);
      json t = json::array(), r = json::array();
      double s = 0, s2 = 0;
      std::size_t m = 0;
      for (std::size_t i = 0; i < k.size(); ++i) {
        if (k.t_ns[i] < a || k.t_ns[i] > b) continue;
        if (k.flags[i] & (engine::kFlagFilterEdge | engine::kFlagNavGap)) continue;
        const double g = k.g_obs[i] + k.eot[i] + k.tide[i] - k.drift[i] - k.thermal[i];
        const double e = g - mgal_from_mps2(tie.g_mps2);
        if (!std::isfinite(e)) continue;
        t.push_back(rnd(th[i], 1e-5));
        r.push_back(rnd(e, 1e-4));
        s += e;
        s2 += e * e;
        ++m;
      }
      json one = {{"label", "tie " + std::to_string(n + 1)},
                  {"start", models::format_iso8601_utc_ns(tie.t_start_ns)},
                  {"end", models::format_iso8601_utc_ns(tie.t_end_ns)},
                  {"g_mgal", mgal_from_mps2(tie.g_mps2)},
                  {"sigma_mgal", mgal_from_mps2(tie.sigma_mps2)},
                  {"lat_deg", tie.lat_deg},
                  {"lon_deg", tie.lon_deg},
                  {"n", m},
                  {"t_h", t},
                  {"r", r}};
      if (m > 0) {
        one["mean_mgal"] = s / static_cast<double>(m);
        one["rms_mgal"] = std::sqrt(s2 / static_cast<double>(m));
      }
      tr.push_back(one);
    }
    cal["tie_residual_margin_s"] = margin_s;
    cal["tie_residuals"] = tr;
    if (ties.empty()) cal["tie_note"] = ties_path.empty() ? "no ties file found (summary.json inputs.ties)" : "no ties in " + ties_path;
    // Static-period residuals: the same g at the sensor, less its mean over the period, for used periods.
    json sr = json::array();
    if (cal.contains("static_periods")) {
      int n = 0;
      for (const auto& p : cal["static_periods"]) {
        ++n;
        if (!p.value("used", false)) continue;
        std::int64_t a = 0, b = 0;
        try {
          a = parse_time_field(p.value("start", std::string()));
          b = parse_time_field(p.value("end", std::string()));
        } catch (const std::exception&) {
          continue;
        }
        std::vector<double> t, g;
        for (std::size_t i = 0; i < k.size(); ++i) {
          if (k.t_ns[i] < a || k.t_ns[i] > b || (k.flags[i] & (engine::kFlagFilterEdge | engine::kFlagNavGap))) continue;
          const double v = k.g_obs[i] + k.eot[i] + k.tide[i] - k.drift[i] - k.thermal[i];
          if (!std::isfinite(v)) continue;
          t.push_back(th[i]);
          g.push_back(v);
        }
        if (g.empty()) continue;
        double mean = 0;
        for (double v : g) mean += v;
        mean /= static_cast<double>(g.size());
        json tt = json::array(), rr = json::array();
        double s2 = 0;
        for (std::size_t i = 0; i < g.size(); ++i) {
          tt.push_back(rnd(t[i], 1e-5));
          rr.push_back(rnd(g[i] - mean, 1e-4));
          s2 += (g[i] - mean) * (g[i] - mean);
        }
        sr.push_back({{"label", "rest " + std::to_string(n) + " (site " + std::to_string(p.value("site", -1)) + ")"},
                      {"t_h", tt}, {"r", rr}, {"n", g.size()}, {"rms_mgal", std::sqrt(s2 / static_cast<double>(g.size()))}});
      }
    }
    cal["static_residuals"] = sr;
    D["calibration"] = cal;
    json mk = json::array();
    for (std::size_t n = 0; n < ties.size(); ++n)
      mk.push_back({{"label", "tie " + std::to_string(n + 1)}, {"lat", ties[n].lat_deg}, {"lon", ties[n].lon_deg}});
    if (cal.contains("static_periods")) {
      int n = 0;
      for (const auto& p : cal["static_periods"]) {
        ++n;
        if (p.contains("lat_deg") && p["lat_deg"].is_number())
          mk.push_back({{"label", "rest " + std::to_string(n) + (p.value("used", false) ? " (used)" : " (not used)")},
                        {"lat", p["lat_deg"]}, {"lon", p["lon_deg"]}, {"rest", true}});
      }
    }
    D["markers"] = mk;
  }

  // ---------------------------------------------------------------- PSD
  {
    std::vector<std::string> triax = opt.triax;
    if (triax.empty() && summary.contains("inputs") && summary["inputs"].contains("triax")) {
      for (const auto& p : summary["inputs"]["triax"]) {
        if (!p.is_string()) continue;
        const std::string f = find_input(p.get<std::string>(), bases);
        if (!f.empty()) triax.push_back(f);
      }
      if (triax.size() != summary["inputs"]["triax"].size()) triax.clear();
    }
    if (triax.empty() && !L.sim.empty() && fs::exists(L.sim / "triax.csv")) triax.push_back((L.sim / "triax.csv").string());
    if (triax.empty()) {
      miss("psd", "no triax file found (summary.json inputs.triax; give --triax)");
    } else {
      try {
        TriaxPsdOptions po;
        po.axes = {PsdAxis::kX, PsdAxis::kY, PsdAxis::kZ, PsdAxis::kV};
        const TriaxPsdResult r = triax_psd(triax, po);
        const auto psd_obj = [](const TriaxPsdResult& q) {
          json p = {{"fs_hz", q.fs_hz}, {"nperseg", q.nperseg}, {"noverlap", q.noverlap}, {"segments", q.segments},
                    {"segment_s", static_cast<double>(q.nperseg) / q.fs_hz},
                    {"time_first", models::format_iso8601_utc_ns(q.t_first_ns)},
                    {"time_last", models::format_iso8601_utc_ns(q.t_last_ns)},
                    {"samples_in_segments", q.samples_in_segments},
                    {"breaks", q.breaks_gap + q.breaks_backward + q.breaks_clipped},
                    {"band_hz", {q.floor_lo_hz, q.floor_hi_hz}}};
          json f = json::array();
          for (std::size_t i = 1; i < q.axes.front().psd.f_hz.size(); ++i) f.push_back(rnd_sig(q.axes.front().psd.f_hz[i], 6));
          p["f_hz"] = f;  // DC left out (log axis; it is 0 after the mean removal)
          json ax = json::object();
          for (const auto& a : q.axes) {
            json v = json::array();
            for (std::size_t i = 1; i < a.psd.psd.size(); ++i) v.push_back(rnd_sig(a.psd.psd[i], 4));
            ax[to_string(a.axis)] = {{"psd", v}, {"floor", a.noise_floor}, {"floor_db", psd_db(a.noise_floor)},
                                     {"rms_mps2", a.rms_mps2}};
          }
          p["axes"] = ax;
          return p;
        };
        json P = psd_obj(r);
        P["inputs"] = triax;
        // The longest tie window: the vehicle at rest (the seed's Fig. 3 is a seafloor record).
        const GravityTie* best = nullptr;
        for (const auto& t : ties)
          if (!best || t.t_end_ns - t.t_start_ns > best->t_end_ns - best->t_start_ns) best = &t;
        if (best) {
          try {
            TriaxPsdOptions ro;
            ro.axes = {PsdAxis::kV};
            ro.from_ns = best->t_start_ns;
            ro.until_ns = best->t_end_ns;
            const TriaxPsdResult rr = triax_psd(triax, ro);
            json R = psd_obj(rr);
            R["label"] = "during tie " + std::to_string(best - ties.data() + 1) + " (" +
                         models::format_iso8601_utc_ns(best->t_start_ns) + " – " + models::format_iso8601_utc_ns(best->t_end_ns) + ")";
            P["rest"] = R;
          } catch (const std::exception& e) {
            warn(std::string("PSD at rest not computed: ") + e.what());
          }
        }
        D["psd"] = P;
      } catch (const std::exception& e) {
        miss("psd", e.what());
      }
    }
  }

  // ---------------------------------------------------------------- evaluation against truth
  std::string truth = opt.truth;
  if (truth.empty()) {
    if (!L.sim.empty() && fs::exists(L.sim / "truth.csv")) truth = (L.sim / "truth.csv").string();
    else if (fs::exists(dir / "truth.csv")) truth = (dir / "truth.csv").string();
  }
  if (truth.empty()) {
    miss("evaluation", "no truth file (give --truth truth.csv; scenario run folders have sim/truth.csv)");
  } else {
    // A folder with anomaly.nc only: its columns through a scratch table.
    const bool from_nc = L.track_file.extension() == ".nc";
    const TrackFilterSpec spec = read_filter_spec((L.track / "summary.json").string());
    fs::path scratch_dir = fs::path(res.out).parent_path();
    if (scratch_dir.empty()) scratch_dir = ".";
    ScratchFile errs(scratch_dir.string(), ".report-errors");
    std::optional<ScratchFile> nc_table;
    std::string track_table = (L.track / "anomaly.csv").string();
    if (from_nc) {
      nc_table.emplace(scratch_dir.string(), ".report-track");
      write_evaluation_table(L.track_file, nc_table->path());
      track_table = nc_table->path();
    }
    const EvaluationResult ev = evaluate_track(truth, track_table, spec, 0.0, errs.path());
    std::map<std::int64_t, double> sig;
    for (std::size_t i = 0; i < k.size(); ++i) sig[k.t_ns[i]] = k.sigma[i];
    detail::Table et(errs.path(), {"time", "error_mgal", "flags"});
    std::vector<double> eh, ee, es, ez;
    std::vector<std::uint32_t> ef;
    std::vector<double> v;
    std::int64_t tn = 0;
    while (et.next(v, tn)) {
      eh.push_back(hours(tn, t0));
      ee.push_back(v[1]);
      const auto it = sig.find(tn);
      const double s = it == sig.end() ? kNaN : it->second;
      es.push_back(s);
      ef.push_back(std::isfinite(v[2]) ? static_cast<std::uint32_t>(v[2]) : 0u);
      if (!(ef.back() & kDriftFitExcludedFlags) && s > 0) ez.push_back(v[1] / s);
    }
    std::vector<double> elo(ee.size()), ehi(ee.size()), eflag;
    for (std::size_t i = 0; i < ee.size(); ++i) {
      elo[i] = -es[i];
      ehi[i] = es[i];
    }
    const auto ei = decimate_minmax(ee.size(), {&ee}, opt.max_points);
    std::vector<double> e_ok;
    for (std::size_t i = 0; i < ee.size(); ++i)
      if (!(ef[i] & kDriftFitExcludedFlags)) e_ok.push_back(ee[i]);
    const auto& st = ev.stats;
    const auto& span_of = e_ok.empty() ? ee : e_ok;  // the unflagged errors set the range; beyond: counted
    const double span = std::max({std::fabs(percentile(span_of, 0.005)), std::fabs(percentile(span_of, 0.995)), 1e-3});
    json E = {{"truth", truth},
              {"n", ee.size()},
              {"t_h", arr(eh, ei, 1e-5)},
              {"e", arr(ee, ei, 1e-4)},
              {"sigma", arr(es, ei, 1e-4)},
              {"hist_e_all", histogram(ee, -span, span, 40)},
              {"hist_e_unflagged", histogram(e_ok, -span, span, 40)},
              {"hist_z", histogram(ez, -5.0, 5.0, 40)},
              {"n_z", ez.size()},
              {"stats",
               {{"compared", ev.matched},
                {"skipped_flagged", ev.skipped_flagged},
                {"unmatched", ev.unmatched},
                {"mean_mgal", num_or_null(st.mean)},
                {"rms_mgal", num_or_null(st.rms)},
                {"std_mgal", num_or_null(st.std)},
                {"max_abs_mgal", num_or_null(st.max_abs)},
                {"rms_without_tilt_leak_mgal", num_or_null(ev.rms_error_without_tilt_leak_mgal)},
                {"tilt_leak_points", ev.tilt_leak_points},
                {"drift_mgal_per_day", num_or_null(st.drift_per_day)},
                {"drift_sigma_mgal_per_day", num_or_null(st.drift_per_day_sigma)},
                {"rms_detrended_mgal", num_or_null(st.rms_detrended)},
                {"n_coverage", st.n_coverage},
                {"within_1sigma_fraction", num_or_null(st.within_1sigma_fraction)},
                {"within_2sigma_fraction", num_or_null(st.within_2sigma_fraction)},
                {"sigma_ratio_rms", num_or_null(st.sigma_ratio_rms)},
                {"truth_rms_mgal", num_or_null(ev.truth_rms_mgal)}}}};
    D["evaluation"] = E;
    if (!L.without.empty()) {
      try {
        std::vector<std::pair<std::string, std::string>> w;
        for (const auto& [n, p] : L.without) w.emplace_back(n, p.string());
        const ErrorBudget b = error_budget(truth, track_table, w, spec);
        json lines = json::array();
        for (const auto& l : b.lines)
          lines.push_back({{"source", l.source}, {"compared", l.compared}, {"diff_rms_mgal", l.diff_rms_mgal},
                           {"diff_mean_mgal", l.diff_mean_mgal}, {"rms_without_mgal", l.rms_without_mgal}});
        D["budget"] = {{"total_rms_mgal", b.total.stats.rms}, {"rss_mgal", b.rss_mgal}, {"rss_over_total", b.rss_ratio},
                       {"lines", lines}};
      } catch (const std::exception& e) {
        warn(std::string("error budget not computed: ") + e.what());
      }
    }
  }
  if (!D.contains("budget")) miss("budget", "no without_NAME runs in the folder (scenario run --budget writes them)");

  // ---------------------------------------------------------------- crossovers
  {
    fs::path xc;
    std::vector<fs::path> cands;
    if (!opt.crossovers.empty()) {
      cands.push_back(fs::is_directory(opt.crossovers) ? fs::path(opt.crossovers) / "crossovers.csv" : fs::path(opt.crossovers));
    } else {
      cands = {dir / "crossovers.csv", dir / "crossovers" / "crossovers.csv", L.track / "crossovers.csv"};
    }
    for (const auto& c : cands)
      if (fs::exists(c)) { xc = c; break; }
    if (xc.empty()) {
      if (!opt.crossovers.empty()) throw std::runtime_error("--crossovers: '" + cands.front().string() + "' not found");
      miss("crossovers", "no crossovers.csv in the folder or its crossovers/ (auvgrav crossovers writes it; or give --crossovers)");
    } else {
      try {
        // Named columns: lat_deg, lon_deg, coe_mgal required; coe_after_mgal (after the adjustment) optional.
        std::ifstream in(xc);
        std::string line;
        if (!std::getline(in, line)) throw std::runtime_error(xc.string() + ": empty");
        const auto split = [](const std::string& t) {
          std::vector<std::string> f;
          std::size_t st = 0;
          while (true) {
            const auto c = t.find(',', st);
            f.push_back(t.substr(st, c == std::string::npos ? std::string::npos : c - st));
            if (c == std::string::npos) break;
            st = c + 1;
          }
          return f;
        };
        if (!line.empty() && line.back() == '\r') line.pop_back();
        const auto head = split(line);
        const auto col = [&](const std::string& n) -> long {
          const auto it = std::find(head.begin(), head.end(), n);
          return it == head.end() ? -1 : static_cast<long>(it - head.begin());
        };
        const long ila = col("lat_deg"), ilo = col("lon_deg"), ic = col("coe_mgal");
        long ia = col("coe_after_mgal");
        if (ia < 0) ia = col("coe_adjusted_mgal");
        if (ila < 0 || ilo < 0 || ic < 0)
          throw std::runtime_error(xc.string() + ": needs the columns lat_deg, lon_deg, coe_mgal (header: " + line + ")");
        std::vector<double> la, lo2, ce, ca;
        std::size_t ln = 1;
        while (std::getline(in, line)) {
          ++ln;
          if (!line.empty() && line.back() == '\r') line.pop_back();
          if (line.empty()) continue;
          const auto f = split(line);
          const auto get = [&](long i) {
            if (i < 0) return kNaN;
            if (static_cast<std::size_t>(i) >= f.size()) throw std::runtime_error(xc.string() + ":" + std::to_string(ln) + ": too few fields");
            const std::string& t = f[static_cast<std::size_t>(i)];
            if (t.empty()) return kNaN;
            char* end = nullptr;
            const double v = std::strtod(t.c_str(), &end);
            if (end == t.c_str() || *end != '\0')
              throw std::runtime_error(xc.string() + ":" + std::to_string(ln) + ": " + head[static_cast<std::size_t>(i)] + " '" + t + "' is not a number");
            return v;
          };
          la.push_back(get(ila));
          lo2.push_back(get(ilo));
          ce.push_back(get(ic));
          ca.push_back(get(ia));
        }
        std::vector<std::size_t> all(ce.size());
        for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
        const double span = std::max({std::fabs(percentile(ce, 0.01)), std::fabs(percentile(ce, 0.99)), 1e-3});
        json X = {{"file", xc.string()}, {"n", ce.size()}, {"lat", arr(la, all, 1e-7)}, {"lon", arr(lo2, all, 1e-7)},
                  {"coe", arr(ce, all, 1e-4)}, {"hist_before", histogram(ce, -span, span, 30)}};
        if (ia >= 0) {
          X["coe_adjusted"] = arr(ca, all, 1e-4);
          X["hist_after"] = histogram(ca, -span, span, 30);
        }
        const fs::path xs = xc.parent_path() / "summary.json";
        if (fs::exists(xs) && fs::weakly_canonical(xc.parent_path()) != fs::weakly_canonical(L.track)) X["summary"] = read_json_file(xs);
        D["crossovers"] = X;
      } catch (const std::exception& e) {
        miss("crossovers", e.what());
      }
    }
  }

  // ---------------------------------------------------------------- run: counters, warnings, configuration
  {
    json run;
    run["summary"] = summary;
    if (fs::exists(L.track / "summary.txt")) run["summary_txt"] = read_text(L.track / "summary.txt");
    json cfg = json::array();
    std::vector<fs::path> yamls;
    for (const auto& p : opt.config) yamls.push_back(p);
    for (const auto& d2 : {dir, L.track, L.sim}) {
      if (d2.empty() || !fs::is_directory(d2)) continue;
      for (const auto& e : fs::directory_iterator(d2)) {
        const auto ext = e.path().extension().string();
        if (ext == ".yaml" || ext == ".yml") yamls.push_back(e.path());
      }
    }
    std::sort(yamls.begin() + static_cast<std::ptrdiff_t>(opt.config.size()), yamls.end());
    yamls.erase(std::unique(yamls.begin(), yamls.end()), yamls.end());
    for (const auto& y : yamls) cfg.push_back({{"name", y.string()}, {"text", read_text(y)}});
    if (cfg.empty()) warn("no configuration file in the folder: the configuration shown is summary.json's (give --config)");
    run["configs"] = cfg;
    if (fs::exists(L.track / "checkpoint.json")) run["checkpoint"] = read_json_file(L.track / "checkpoint.json");
    D["run"] = run;
    if (summary.contains("warnings"))
      for (const auto& w : summary["warnings"]) warn("process: " + w.get<std::string>());
  }
  D["missing"] = missing;
  D["warnings"] = warnings;

  for (const char* s : {"map", "profile", "corrections", "calibration", "psd", "evaluation", "budget", "crossovers", "run"}) {
    const std::string id = s;
    if (id == "profile" || id == "corrections" || id == "run" || D.contains(id)) res.sections.push_back(id);
  }
  res.sections.insert(res.sections.begin(), "overview");

  // ---------------------------------------------------------------- HTML
  const std::string title = D["meta"]["title"].get<std::string>();
  StagedFile staged(res.out);
  {
    std::ofstream out(staged.path(), std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write '" + staged.path() + "'");
    out << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
        // No network, ever: everything the page needs is in this file.
        << "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; script-src 'unsafe-inline'; "
           "style-src 'unsafe-inline'; img-src data:; font-src data:\">\n"
        << "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
        << "<meta name=\"generator\" content=\"auvgrav report " << AUVGRAV_VERSION << "\">\n"
        << "<title>auvgrav QC report — " << html_escape(title) << "</title>\n"
        << "<style>\n" << report_assets::leaflet_css << "\n</style>\n"
        << "<style>\n" << report_assets::report_css << "\n</style>\n"
        << "</head>\n<body>\n<div id=\"app\"><noscript>This report needs JavaScript (it is inlined: no network).</noscript></div>\n"
        << "<script id=\"auvgrav-data\" type=\"application/json\">" << escape_script(D.dump()) << "</script>\n"
        << "<script>/* Chart.js (" << report_assets::chartjs_source << "), MIT */\n" << report_assets::chartjs << "\n</script>\n"
        << "<script>/* Leaflet (" << report_assets::leaflet_js_source << "), BSD-2-Clause */\n" << report_assets::leaflet_js << "\n</script>\n"
        << "<script>\n" << report_assets::report_js << "\n</script>\n"
        << "</body>\n</html>\n";
    out.flush();
    if (!out) throw std::runtime_error("write error on '" + staged.path() + "'");
  }
  staged.commit();
  res.bytes = fs::file_size(res.out);
  return res;
}

}  // namespace auvgrav::io
