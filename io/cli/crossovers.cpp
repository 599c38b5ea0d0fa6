// auvgrav crossovers — crossover errors between and within gravity tracks (GMT x2sys conventions), and the
// least-squares adjustment of line biases and mission drifts. The computation is auvgrav::crossovers
// (crossovers/); the track readers io/formats/track_readers.hpp; this file parses, writes and prints.
//
// Outputs in --out (each written as NAME.partial and renamed when complete, summary.json last):
//   crossovers.csv   one row per crossing (see kCrossoverHeader)
//   adjusted/        with --adjust: one adjusted track per input (anomaly.csv inputs keep every column,
//                    the field replaced by its adjusted value, plus crossover_correction_mgal and
//                    crossover_correction_sigma_mgal; other inputs: time,lon_deg,lat_deg,line_id,value,
//                    correction, sigma, adjusted value)
//   summary.txt, summary.json

#include "auvgrav/crossovers/crossovers.hpp"
#include "auvgrav/io/formats/staged_file.hpp"
#include "auvgrav/io/formats/track_readers.hpp"
#include "auvgrav/models/time.hpp"
#include "cli/args.hpp"
#include "cli/commands.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

namespace auvgrav::cli {
namespace {

namespace xo = auvgrav::crossovers;
namespace fs = std::filesystem;

constexpr const char* kCrossoverHeader =
    "track_1,track_2,line_1,line_2,time_1,time_2,lon_deg,lat_deg,dist_1_km,dist_2_km,heading_1_deg,"
    "heading_2_deg,speed_1_mps,speed_2_mps,value_1,value_2,coe_mgal,mean_mgal";

std::string num(double v, int decimals) {
  if (!std::isfinite(v)) return "nan";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::string csv_quote(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) {
    if (c == '"') q += '"';
    q += c;
  }
  return q + "\"";
}

struct Stat {
  std::uint64_t n = 0;
  double sum = 0, sum2 = 0, max_abs = 0;
  void add(double v) {
    ++n;
    sum += v;
    sum2 += v * v;
    max_abs = std::max(max_abs, std::fabs(v));
  }
  double mean() const { return n ? sum / static_cast<double>(n) : std::nan(""); }
  double rms() const { return n ? std::sqrt(sum2 / static_cast<double>(n)) : std::nan(""); }
  double std_dev() const {
    if (n < 2) return std::nan("");
    const double m = mean();
    return std::sqrt(std::max(0.0, (sum2 - static_cast<double>(n) * m * m) / static_cast<double>(n - 1)));
  }
};

nlohmann::json stat_json(const Stat& s) {
  auto f = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  return {{"crossovers", s.n}, {"coe_mean_mgal", f(s.mean())}, {"coe_rms_mgal", f(s.rms())},
          {"coe_std_mgal", f(s.std_dev())}, {"coe_max_abs_mgal", s.n ? nlohmann::json(s.max_abs) : nlohmann::json(nullptr)}};
}

void write_text_file(const std::string& path, const std::string& text) {
  std::ofstream o(path, std::ios::binary | std::ios::trunc);
  if (!o) throw std::runtime_error(path + ": cannot create");
  o << text;
  o.flush();
  if (!o) throw std::runtime_error(path + ": write failed");
}

// The adjusted copy of one track.
void write_adjusted(const std::string& in_path, const xo::Track& t, const io::TrackReadInfo& info,
                    const xo::CorrectionModel& model, std::uint32_t ti, const std::string& out_path) {
  std::ofstream o(out_path, std::ios::binary | std::ios::trunc);
  if (!o) throw std::runtime_error(out_path + ": cannot create");
  if (info.format == io::TrackFormat::kAnomalyCsv) {
    // Every column kept; the field replaced by its adjusted value; the correction appended.
    std::ifstream in(in_path, std::ios::binary);
    std::string line;
    std::getline(in, line);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    int col = -1, i = 0;
    std::stringstream hs(line);
    for (std::string name; std::getline(hs, name, ','); ++i) {
      if (name == info.field) col = i;
    }
    o << line << ",crossover_correction_mgal,crossover_correction_sigma_mgal\n";
    std::size_t rec = 0;
    while (std::getline(in, line)) {
      if (!line.empty() && line.back() == '\r') line.pop_back();
      if (line.find_first_not_of(" \t") == std::string::npos) continue;
      if (rec >= t.size()) throw std::runtime_error(in_path + ": changed while it was read");
      const double c = model.at(ti, rec), s = model.sigma_at(ti, rec);
      std::stringstream ls(line);
      std::string field, outl;
      int k = 0;
      for (; std::getline(ls, field, ','); ++k) {
        if (k) outl += ',';
        if (k == col && std::isfinite(c) && std::isfinite(t.value[rec])) {
          outl += num(t.value[rec] + c, 6);
        } else {
          outl += field;
        }
      }
      o << outl << ',' << num(c, 6) << ',' << num(s, 6) << '\n';
      ++rec;
    }
    if (rec != t.size()) throw std::runtime_error(in_path + ": changed while it was read");
  } else {
    o << "time,lon_deg,lat_deg,line_id,value,crossover_correction_mgal,crossover_correction_sigma_mgal,value_adjusted\n";
    for (std::size_t r = 0; r < t.size(); ++r) {
      const double c = model.at(ti, r), s = model.sigma_at(ti, r);
      o << (t.has_time() ? models::format_iso8601_utc_ns(t.t_ns[r]) : std::string()) << ',' << num(t.lon_deg[r], 8) << ','
        << num(t.lat_deg[r], 8) << ',' << t.line_at(r) << ',' << num(t.value[r], 6) << ',' << num(c, 6) << ','
        << num(s, 6) << ',' << num(std::isfinite(c) ? t.value[r] + c : t.value[r], 6) << '\n';
    }
  }
  o.flush();
  if (!o) throw std::runtime_error(out_path + ": write failed");
}

}  // namespace

void add_crossovers(CLI::App& app, Context& ctx) {
  struct Opts {
    std::vector<std::string> tracks, columns, fix, datum;
    std::string out, kind = "both", field, format = "auto", interp = "linear", adjust = "none", unit = "line";
    double max_gap_km = std::numeric_limits<double>::infinity();
    double max_gap_s = std::numeric_limits<double>::infinity();
    int window = 3, jobs = 1;
    std::uint32_t exclude_flags = 511;  // every engine flag, static (16) too
    double auto_lines_deg = 0;
    double huber_k = 1.345;
  };
  auto o = std::make_shared<Opts>();
  auto* sub = app.add_subcommand("crossovers", "Crossover errors between/within gravity tracks, and their line adjustment");
  sub->add_option("tracks", o->tracks, "Tracks: anomaly.csv, anomaly.nc, MGD77T (.m77t) or delimited text")->required()->check(CLI::ExistingFile);
  sub->add_option("--out", o->out, "Output folder")->required();
  sub->add_option("--kind", o->kind, "internal (a track with itself), external (between tracks) or both")
      ->check(CLI::IsMember({"internal", "external", "both"}));
  sub->add_option("--format", o->format, "Track format: auto, anomaly, netcdf, m77t, delimited")
      ->check(CLI::IsMember({"auto", "anomaly", "netcdf", "m77t", "delimited"}));
  sub->add_option("--field", o->field, "Value column: anomaly.csv column (anomaly_mgal), MGD77T field (faa, gobs, ...)");
  sub->add_option("--columns", o->columns, "Delimited tracks: the fields in order, e.g. lon,lat,time,value (also line, -)")
      ->delimiter(',');
  sub->add_option("--max-gap-km", o->max_gap_km, "No crossing farther than this from the nearest valid record on either side (x2sys -Wd)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--max-gap-s", o->max_gap_s, "The same in time (x2sys -Wt)")->check(CLI::PositiveNumber);
  sub->add_option("--interp", o->interp, "Value at the crossing: linear or akima (x2sys_cross -Il / -Ia)")
      ->check(CLI::IsMember({"linear", "akima"}));
  sub->add_option("--window", o->window, "Valid records used on each side of a crossing (x2sys_cross -W)")->check(CLI::Range(1, 50));
  sub->add_option("--adjust", o->adjust, "none, bias (per line or track), bias+drift (and a linear drift per mission)")
      ->check(CLI::IsMember({"none", "bias", "bias+drift"}));
  sub->add_option("--adjust-unit", o->unit, "What carries a bias: line (line ids of the tracks) or track")
      ->check(CLI::IsMember({"line", "track"}));
  sub->add_option("--fix", o->fix, "A tie: UNIT=MGAL fixes that unit's correction (UNIT as in the summary, TRACK or TRACK:LINE); "
                                   "without ties the datum is the sum of the biases = 0");
  sub->add_option("--datum", o->datum,
                  "A reference track (e.g. a mission tied to a gravity station; repeatable): the datum is the sum of "
                  "its biases = 0 instead of the sum over all");
  sub->add_option("--huber-k", o->huber_k, "Robust loss: Huber threshold in robust sigmas of the residuals (0 = plain least squares)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--exclude-flags", o->exclude_flags,
                  "anomaly.csv: values whose flags share a bit with this mask are not used (default 511: every flag, "
                  "static too: a vehicle at rest crosses itself in its navigation noise; 0 uses all)");
  sub->add_option("--auto-lines", o->auto_lines_deg,
                  "Tracks without line ids: split into lines where the course turns by more than this many degrees "
                  "(runs under 500 m, turns and transits, get no line)")
      ->check(CLI::Range(1.0, 179.0));
  sub->add_option("--jobs", o->jobs, "Tracks read in parallel")->check(CLI::Range(1, 256));
  add_json_flag(*sub, ctx.json);

  sub->callback([o, &ctx] {
    const auto t_start = std::chrono::steady_clock::now();
    io::TrackReadOptions ropt;
    ropt.format = o->format == "anomaly" ? io::TrackFormat::kAnomalyCsv
                  : o->format == "m77t"  ? io::TrackFormat::kMgd77t
                  : o->format == "delimited" ? io::TrackFormat::kDelimited
                  : o->format == "netcdf"    ? io::TrackFormat::kNetcdf
                                             : io::TrackFormat::kAuto;
    ropt.field = o->field;
    ropt.columns = o->columns;
    ropt.exclude_flags = o->exclude_flags;
    if (!ropt.columns.empty() && ropt.format == io::TrackFormat::kAuto) ropt.format = io::TrackFormat::kDelimited;
    std::vector<std::pair<std::string, double>> fixes;
    for (const auto& f : o->fix) {
      const auto eq = f.rfind('=');
      double v = 0;
      try {
        if (eq == std::string::npos || eq == 0) throw std::invalid_argument("");
        std::size_t used = 0;
        v = std::stod(f.substr(eq + 1), &used);
        if (used != f.size() - eq - 1 || !std::isfinite(v)) throw std::invalid_argument("");
      } catch (const std::exception&) {
        throw UsageError("--fix '" + f + "': expected UNIT=MGAL, e.g. survey/anomaly.csv:3=0");
      }
      fixes.emplace_back(f.substr(0, eq), v);
    }
    if (o->adjust == "none" && !fixes.empty()) throw UsageError("--fix needs --adjust bias or bias+drift");
    {
      std::map<std::string, int> seen;
      for (const auto& p : o->tracks) {
        if (seen[fs::weakly_canonical(p).string()]++) throw UsageError("track '" + p + "' given twice");
      }
    }

    // Read (in parallel with --jobs).
    const std::size_t nt = o->tracks.size();
    std::vector<xo::Track> tracks(nt);
    std::vector<io::TrackReadInfo> infos(nt);
    std::vector<std::exception_ptr> errors(nt);
    {
      std::atomic<std::size_t> next{0};
      auto work = [&] {
        for (std::size_t i; (i = next++) < nt;) {
          try {
            io::TrackReadOptions ro = ropt;
            if (ro.format == io::TrackFormat::kAuto || ro.format == io::TrackFormat::kAnomalyCsv) {
              // exclude_flags applies to anomaly.csv only; other formats have no flags column.
              std::ifstream probe(o->tracks[i]);
              std::string first;
              std::getline(probe, first);
              const bool netcdf = first.rfind("CDF", 0) == 0 || first.rfind("\x89HDF", 0) == 0;  // anomaly.nc has flags
              if (first.rfind("time,lat_deg,lon_deg", 0) != 0 && !netcdf) ro.exclude_flags = 0;
            }
            tracks[i] = io::read_track(o->tracks[i], ro, &infos[i]);
            tracks[i].name = o->tracks[i];
            if (o->auto_lines_deg > 0 && tracks[i].line_id.empty()) {
              xo::assign_lines_by_course(tracks[i], o->auto_lines_deg, 500.0);
            }
          } catch (...) {
            errors[i] = std::current_exception();
          }
        }
      };
      std::vector<std::thread> pool;
      const std::size_t nj = std::min<std::size_t>(static_cast<std::size_t>(o->jobs), nt);
      for (std::size_t j = 1; j < nj; ++j) pool.emplace_back(work);
      work();
      for (auto& th : pool) th.join();
      for (auto& e : errors) {
        if (e) std::rethrow_exception(e);
      }
    }
    const auto t_read = std::chrono::steady_clock::now();

    xo::DetectOptions dopt;
    dopt.kind = o->kind == "internal" ? xo::Kind::kInternal : o->kind == "external" ? xo::Kind::kExternal : xo::Kind::kBoth;
    dopt.interp = o->interp == "akima" ? xo::Interp::kAkima : xo::Interp::kLinear;
    dopt.window = o->window;
    dopt.max_gap_m = o->max_gap_km * 1000.0;
    dopt.max_gap_s = o->max_gap_s;
    xo::DetectStats dstats;
    const std::vector<xo::Crossing> xs = xo::find_crossings(tracks, dopt, &dstats);
    const auto t_detect = std::chrono::steady_clock::now();

    std::optional<xo::AdjustResult> adj;
    xo::AdjustOptions aopt;
    if (o->adjust != "none") {
      if (xs.empty()) throw std::runtime_error("crossovers: no crossings found, nothing to adjust");
      aopt.model = o->adjust == "bias" ? xo::Model::kBias : xo::Model::kBiasDrift;
      aopt.unit = o->unit == "track" ? xo::Unit::kTrack : xo::Unit::kLine;
      aopt.huber_k = o->huber_k;
      aopt.fixed_bias_mgal = fixes;
      for (const auto& d : o->datum) {
        const auto it = std::find(o->tracks.begin(), o->tracks.end(), d);
        if (it == o->tracks.end()) throw UsageError("--datum '" + d + "' is not one of the tracks");
        aopt.datum_tracks.push_back(static_cast<std::uint32_t>(it - o->tracks.begin()));
      }
      adj = xo::adjust(tracks, xs, aopt);
    }
    const auto t_adjust = std::chrono::steady_clock::now();

    // Statistics.
    Stat all, internal, external, after;
    std::map<std::string, Stat> per_track, per_line;
    for (std::size_t i = 0; i < xs.size(); ++i) {
      const auto& c = xs[i];
      all.add(c.coe);
      (c.track[0] == c.track[1] ? internal : external).add(c.coe);
      per_track[tracks[c.track[0]].name].add(c.coe);
      if (c.track[1] != c.track[0]) per_track[tracks[c.track[1]].name].add(-c.coe);
      for (int k = 0; k < 2; ++k) {
        if (c.line[k] != xo::kNoLine) per_line[xo::unit_name(tracks[c.track[k]], c.line[k], xo::Unit::kLine)].add(k == 0 ? c.coe : -c.coe);
      }
      if (adj) after.add(adj->coe_after[i]);
    }

    fs::create_directories(o->out);
    const std::string out = o->out;
    std::vector<io::StagedFile> staged;
    // crossovers.csv
    {
      staged.emplace_back(out + "/crossovers.csv");
      std::ofstream f(staged.back().path(), std::ios::binary | std::ios::trunc);
      if (!f) throw std::runtime_error(staged.back().path() + ": cannot create");
      f << kCrossoverHeader << (adj ? ",coe_after_mgal,weight" : "") << '\n';
      for (std::size_t i = 0; i < xs.size(); ++i) {
        const auto& c = xs[i];
        const auto& a = tracks[c.track[0]];
        const auto& b = tracks[c.track[1]];
        auto tm = [](const xo::Track& t, std::int64_t ns) { return t.has_time() ? models::format_iso8601_utc_ns(ns) : std::string(); };
        f << csv_quote(a.name) << ',' << csv_quote(b.name) << ',' << c.line[0] << ',' << c.line[1] << ',' << tm(a, c.t_ns[0]) << ','
          << tm(b, c.t_ns[1]) << ',' << num(c.lon_deg, 8) << ',' << num(c.lat_deg, 8) << ',' << num(c.dist_m[0] / 1000.0, 6) << ','
          << num(c.dist_m[1] / 1000.0, 6) << ',' << num(c.heading_deg[0], 3) << ',' << num(c.heading_deg[1], 3) << ','
          << num(c.speed_mps[0], 4) << ',' << num(c.speed_mps[1], 4) << ',' << num(c.value[0], 6) << ',' << num(c.value[1], 6)
          << ',' << num(c.coe, 6) << ',' << num(c.mean, 6);
        if (adj) f << ',' << num(adj->coe_after[i], 6) << ',' << num(adj->weight[i], 4);
        f << '\n';
      }
      f.flush();
      if (!f) throw std::runtime_error(staged.back().path() + ": write failed");
    }
    // Adjusted tracks.
    std::vector<std::string> adjusted_paths;
    if (adj) {
      const xo::CorrectionModel model(tracks, *adj, aopt);
      fs::create_directories(out + "/adjusted");
      std::map<std::string, int> used;
      for (std::uint32_t ti = 0; ti < nt; ++ti) {
        // A name per input: the file name, or the path as given when file names repeat (anomaly.csv).
        const fs::path p(o->tracks[ti]);
        std::string stem = p.filename().string();
        if (std::count_if(o->tracks.begin(), o->tracks.end(), [&](const std::string& q) { return fs::path(q).filename() == p.filename(); }) > 1) {
          stem = p.lexically_normal().string();  // the path as given, folders joined by '_'
          std::replace(stem.begin(), stem.end(), '/', '_');
          while (!stem.empty() && (stem[0] == '_' || stem[0] == '.')) stem.erase(0, 1);
        }
        if (used[stem]++) stem = std::to_string(ti + 1) + "_" + stem;
        if (infos[ti].format != io::TrackFormat::kAnomalyCsv) stem = fs::path(stem).stem().string() + "_adjusted.csv";
        const std::string path = out + "/adjusted/" + stem;
        staged.emplace_back(path);
        write_adjusted(o->tracks[ti], tracks[ti], infos[ti], model, ti, staged.back().path());
        adjusted_paths.push_back(path);
      }
    }

    // Summary.
    nlohmann::json j;
    auto fin = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
    j["tracks"] = nt;
    std::uint64_t records = 0;
    for (const auto& t : tracks) records += t.size();
    j["records"] = records;
    j["kind"] = o->kind;
    j["exclude_flags"] = o->exclude_flags;
    j["auto_lines_deg"] = o->auto_lines_deg > 0 ? nlohmann::json(o->auto_lines_deg) : nlohmann::json(nullptr);
    j["interp"] = o->interp;
    j["window"] = o->window;
    j["max_gap_km"] = fin(o->max_gap_km);
    j["max_gap_s"] = fin(o->max_gap_s);
    j["crossovers"] = all.n;
    j["internal_crossovers"] = internal.n;
    j["external_crossovers"] = external.n;
    j["coe_mean_mgal"] = fin(all.mean());
    j["coe_rms_mgal"] = fin(all.rms());
    j["coe_std_mgal"] = fin(all.std_dev());
    j["coe_max_abs_mgal"] = all.n ? nlohmann::json(all.max_abs) : nlohmann::json(nullptr);
    j["dropped_gap"] = dstats.dropped_gap;
    j["dropped_no_value"] = dstats.dropped_no_value;
    j["segments"] = dstats.segments;
    j["pairs_tested"] = dstats.pairs_tested;
    j["grid_cell_deg"] = dstats.cell_deg;
    nlohmann::json jt = nlohmann::json::array();
    for (std::size_t i = 0; i < nt; ++i) {
      nlohmann::json e = stat_json(per_track[tracks[i].name]);
      e["track"] = tracks[i].name;
      e["format"] = io::to_string(infos[i].format);
      e["field"] = infos[i].field;
      e["records"] = infos[i].records;
      e["values"] = infos[i].values;
      e["values_excluded_by_flags"] = infos[i].excluded;
      e["line_ids"] = tracks[i].line_id.empty() ? "none" : (o->auto_lines_deg > 0 && infos[i].format != io::TrackFormat::kMgd77t ? "file or course" : "file");
      jt.push_back(e);
    }
    j["per_track"] = jt;
    nlohmann::json jl = nlohmann::json::array();
    for (const auto& [name, s] : per_line) {
      nlohmann::json e = stat_json(s);
      e["line"] = name;
      jl.push_back(e);
    }
    j["per_line"] = jl;
    if (adj) {
      j["adjust"] = o->adjust;
      j["adjust_unit"] = o->unit;
      j["datum"] = !fixes.empty() ? "fixed units (--fix)"
                   : o->datum.empty() ? "sum of biases = 0 (per connected group)"
                                      : "sum of the --datum tracks' biases = 0 (per connected group)";
      j["huber_k"] = o->huber_k;
      j["coe_rms_after_mgal"] = fin(after.rms());
      j["coe_mean_after_mgal"] = fin(after.mean());
      j["sigma0_mgal"] = fin(adj->sigma0);
      j["downweighted"] = adj->downweighted;
      j["iterations"] = adj->iterations;
      nlohmann::json jb = nlohmann::json::array();
      for (const auto& b : adj->biases) {
        jb.push_back(nlohmann::json{{"unit", b.unit}, {"bias_mgal", b.bias_mgal}, {"bias_sigma_mgal", fin(b.bias_sigma_mgal)}, {"crossings", b.crossings}});
      }
      j["corrections"] = jb;
      nlohmann::json jd = nlohmann::json::array();
      for (const auto& d : adj->drifts) {
        jd.push_back(nlohmann::json{{"mission", d.mission}, {"drift_mgal_per_day", d.drift_mgal_per_day},
                      {"drift_sigma_mgal_per_day", fin(d.drift_sigma_mgal_per_day)},
                      {"t_ref", models::format_iso8601_utc_ns(d.t_ref_ns)}});
      }
      j["drifts"] = jd;
      j["unobservable"] = adj->unobservable;
      j["adjusted_tracks"] = adjusted_paths;
    }
    const double s_read = std::chrono::duration<double>(t_read - t_start).count();
    const double s_detect = std::chrono::duration<double>(t_detect - t_read).count();
    const double s_adjust = std::chrono::duration<double>(t_adjust - t_detect).count();
    j["read_s"] = s_read;
    j["detect_s"] = s_detect;
    j["adjust_s"] = s_adjust;

    std::ostringstream txt;
    txt << "auvgrav crossovers: " << nt << " tracks, " << records << " records\n";
    txt << "crossovers " << all.n << " (internal " << internal.n << ", external " << external.n << ")\n";
    txt << "COE mean " << num(all.mean(), 4) << " mGal, RMS " << num(all.rms(), 4) << " mGal, std " << num(all.std_dev(), 4)
        << " mGal, max |COE| " << num(all.n ? all.max_abs : std::nan(""), 4) << " mGal\n";
    txt << "dropped: gap " << dstats.dropped_gap << ", no value " << dstats.dropped_no_value << "\n";
    txt << "per track:\n";
    for (std::size_t i = 0; i < nt; ++i) {
      const Stat& s = per_track[tracks[i].name];
      txt << "  " << tracks[i].name << ": " << s.n << " crossovers, mean " << num(s.mean(), 4) << ", RMS " << num(s.rms(), 4) << " mGal\n";
    }
    if (!per_line.empty()) {
      txt << "per line:\n";
      for (const auto& [name, s] : per_line) {
        txt << "  " << name << ": " << s.n << " crossovers, mean " << num(s.mean(), 4) << ", RMS " << num(s.rms(), 4) << " mGal\n";
      }
    }
    if (adj) {
      txt << "adjustment (" << o->adjust << ", per " << o->unit << "): COE RMS after " << num(after.rms(), 4) << " mGal, sigma0 "
          << num(adj->sigma0, 4) << " mGal, " << adj->downweighted << " crossings downweighted\n";
      for (const auto& b : adj->biases) {
        txt << "  bias " << b.unit << ": " << num(b.bias_mgal, 4) << " +- " << num(b.bias_sigma_mgal, 4) << " mGal (" << b.crossings << " crossings)\n";
      }
      for (const auto& d : adj->drifts) {
        txt << "  drift " << d.mission << ": " << num(d.drift_mgal_per_day, 4) << " +- " << num(d.drift_sigma_mgal_per_day, 4)
            << " mGal/day about " << models::format_iso8601_utc_ns(d.t_ref_ns) << "\n";
      }
      for (const auto& u : adj->unobservable) txt << "  not corrected (no crossing): " << u << "\n";
    }
    staged.emplace_back(out + "/summary.txt");
    write_text_file(staged.back().path(), txt.str());
    staged.emplace_back(out + "/summary.json");
    write_text_file(staged.back().path(), j.dump(2) + "\n");
    for (auto& s : staged) s.commit();  // summary.json last

    Report& r = ctx.report;
    r.add("out", out);
    r.add("tracks", static_cast<double>(nt));
    r.add("records", static_cast<double>(records));
    r.add("crossovers", static_cast<double>(all.n));
    r.add("internal_crossovers", static_cast<double>(internal.n));
    r.add("external_crossovers", static_cast<double>(external.n));
    if (all.n) {
      r.add("coe_mean_mgal", all.mean(), "mGal");
      r.add("coe_rms_mgal", all.rms(), "mGal");
      r.add("coe_max_abs_mgal", all.max_abs, "mGal");
    }
    r.add("dropped_gap", static_cast<double>(dstats.dropped_gap));
    if (adj) {
      r.add("coe_rms_after_mgal", after.rms(), "mGal");
      r.add("sigma0_mgal", adj->sigma0, "mGal");
      r.add("corrections", static_cast<double>(adj->biases.size()));
      r.add("downweighted", static_cast<double>(adj->downweighted));
      for (const auto& d : adj->drifts) {
        r.add("drift_" + d.mission + "_mgal_per_day", d.drift_mgal_per_day, "mGal/day");
      }
    }
    r.add("read_s", s_read, "s");
    r.add("detect_s", s_detect, "s");
  });
}

}  // namespace auvgrav::cli
