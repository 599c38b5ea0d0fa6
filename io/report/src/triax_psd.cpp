#include "auvgrav/io/report/triax_psd.hpp"

#include "auvgrav/io/formats/binary.hpp"
#include "auvgrav/io/formats/staged_file.hpp"
#include "auvgrav/models/time.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <memory>
#include <stdexcept>

namespace auvgrav::io {

const char* to_string(PsdAxis axis) {
  switch (axis) {
    case PsdAxis::kX: return "x";
    case PsdAxis::kY: return "y";
    case PsdAxis::kZ: return "z";
    case PsdAxis::kV: return "v";
  }
  return "?";
}

std::vector<PsdAxis> parse_psd_axes(const std::string& text) {
  if (text == "all") return {PsdAxis::kX, PsdAxis::kY, PsdAxis::kZ, PsdAxis::kV};
  std::vector<PsdAxis> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t c = text.find(',', start);
    const std::string a = text.substr(start, c == std::string::npos ? std::string::npos : c - start);
    PsdAxis axis;
    if (a == "x") axis = PsdAxis::kX;
    else if (a == "y") axis = PsdAxis::kY;
    else if (a == "z") axis = PsdAxis::kZ;
    else if (a == "v") axis = PsdAxis::kV;
    else throw std::invalid_argument("axis '" + a + "': expected x, y, z, v (comma-separated) or all");
    if (std::find(out.begin(), out.end(), axis) != out.end()) throw std::invalid_argument("axis '" + a + "' given twice");
    out.push_back(axis);
    if (c == std::string::npos) break;
    start = c + 1;
  }
  return out;
}

double psd_db(double psd) { return psd > 0.0 ? 10.0 * std::log10(psd) : -std::numeric_limits<double>::infinity(); }

namespace {

double axis_value(const TriaxSample& s, PsdAxis a) {
  switch (a) {
    case PsdAxis::kX: return s.ax_mps2;
    case PsdAxis::kY: return s.ay_mps2;
    case PsdAxis::kZ: return s.az_mps2;
    case PsdAxis::kV: return s.v_mps2;
  }
  return 0.0;
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& p : v) s += (s.empty() ? "" : ", ") + p;
  return s;
}

// Accumulators for one segment length, one per axis.
struct Ladder {
  std::size_t nperseg;
  std::vector<engine::WelchAccumulator> acc;
  std::size_t run = 0;                  // samples in the current contiguous run
  std::uint64_t covered = 0;            // distinct samples in completed segments
};

}  // namespace

TriaxPsdResult triax_psd(const std::vector<std::string>& paths, const TriaxPsdOptions& opt) {
  if (paths.empty()) throw std::invalid_argument("psd: no triax file given");
  if (opt.axes.empty()) throw std::invalid_argument("psd: no axis given");
  if (opt.from_ns > opt.until_ns) throw std::invalid_argument("psd: --from is after --until");
  if (opt.nperseg == 1) throw std::invalid_argument("psd: nperseg must be at least 2");
  if (opt.nperseg == 0 && opt.noverlap >= 0) {
    throw std::invalid_argument("psd: --noverlap needs an explicit --nperseg");
  }
  if (opt.nperseg > 0 && opt.noverlap >= static_cast<long>(opt.nperseg)) {
    throw std::invalid_argument("psd: noverlap = " + std::to_string(opt.noverlap) + " must be less than nperseg = " +
                                std::to_string(opt.nperseg));
  }
  if (!(std::isfinite(opt.floor_lo_hz) && std::isfinite(opt.floor_hi_hz)) || opt.floor_lo_hz < 0.0) {
    throw std::invalid_argument("psd: the noise-floor band must be finite and non-negative");
  }

  TriaxPsdResult r;
  auto src = open_triax(paths);
  // The sampling interval: the median of the first 16 intervals in the window. The first 17 samples are
  // held until it is known (bounded).
  std::vector<TriaxSample> head;
  TriaxSample s;
  bool more = true;
  while (head.size() < 17 && (more = src->next(s))) {
    ++r.samples_read;
    if (s.t_ns < opt.from_ns || s.t_ns > opt.until_ns) continue;
    head.push_back(s);
  }
  if (head.size() < 3) {
    throw std::runtime_error("psd: " + std::to_string(head.size()) + " triax sample(s) in the time window of " +
                             join(paths) + " (at least 3 are needed to find the sampling interval)");
  }
  std::vector<std::int64_t> dts;
  for (std::size_t i = 1; i < head.size(); ++i) dts.push_back(head[i].t_ns - head[i - 1].t_ns);
  const auto mid = dts.begin() + static_cast<std::ptrdiff_t>((dts.size() - 1) / 2);
  std::nth_element(dts.begin(), mid, dts.end());
  const std::int64_t dt0 = *mid;
  if (dt0 <= 0) throw std::runtime_error("psd: the median interval of the first samples of " + join(paths) + " is not positive");
  r.fs_hz = 1e9 / static_cast<double>(dt0);

  std::vector<Ladder> ladders;
  const std::vector<std::size_t> sizes = opt.nperseg > 0 ? std::vector<std::size_t>{opt.nperseg}
                                                         : std::vector<std::size_t>{4096, 1024, 256, 64, 16};
  for (std::size_t n : sizes) {
    Ladder l{n, {}, 0, 0};
    for (std::size_t a = 0; a < opt.axes.size(); ++a) {
      engine::WelchOptions w;
      w.fs_hz = r.fs_hz;
      w.nperseg = n;
      w.noverlap = opt.nperseg > 0 ? opt.noverlap : -1;
      w.scaling = opt.scaling;
      l.acc.emplace_back(w);
    }
    ladders.push_back(std::move(l));
  }
  const auto step_of = [&](const Ladder& l) { return l.nperseg - static_cast<std::size_t>(l.acc.front().options().noverlap); };

  std::int64_t prev_t = 0;
  bool have_prev = false;
  std::size_t longest_run = 0, run = 0;
  const auto restart = [&] {
    for (auto& l : ladders) {
      for (auto& a : l.acc) a.restart();
      l.run = 0;
    }
    run = 0;
  };
  const auto feed = [&](const TriaxSample& x) {
    if (x.t_ns < opt.from_ns || x.t_ns > opt.until_ns) return;
    if (r.samples_in_window == 0) r.t_first_ns = x.t_ns;
    ++r.samples_in_window;
    r.t_last_ns = std::max(r.t_last_ns, x.t_ns);
    if (have_prev) {
      const std::int64_t dt = x.t_ns - prev_t;
      if (dt <= 0) {
        ++r.breaks_backward;
        restart();
      } else if (std::llabs(dt - dt0) * 2 > dt0) {
        ++r.breaks_gap;
        restart();
      }
    }
    prev_t = x.t_ns;
    have_prev = true;
    if (x.status & kTriaxStatusClipped) {
      ++r.breaks_clipped;
      restart();
      have_prev = false;  // the next sample starts a run
      return;
    }
    ++run;
    longest_run = std::max(longest_run, run);
    for (auto& l : ladders) {
      const std::size_t before = l.acc.front().segments();
      for (std::size_t a = 0; a < opt.axes.size(); ++a) l.acc[a].push(axis_value(x, opt.axes[a]));
      ++l.run;
      if (l.acc.front().segments() > before) {
        // A segment completed: it adds nperseg new samples when it is the run's first, else one step.
        l.covered += l.run == l.nperseg ? l.nperseg : step_of(l);
      }
    }
  };
  for (const auto& h : head) feed(h);
  while (more && src->next(s)) {
    ++r.samples_read;
    feed(s);
  }
  r.reader = src->stats();

  // Choose the segment length.
  const Ladder* chosen = nullptr;
  if (opt.nperseg > 0) {
    chosen = &ladders.front();
  } else {
    r.auto_nperseg = true;
    for (const auto& l : ladders) {
      if (l.acc.front().segments() >= kAutoMinSegments) { chosen = &l; break; }
    }
    if (!chosen) {
      for (const auto& l : ladders) {
        if (l.acc.front().segments() > 0) { chosen = &l; break; }
      }
    }
  }
  if (!chosen || chosen->acc.front().segments() == 0) {
    throw std::runtime_error("psd: no complete segment of " + std::to_string(sizes.back()) + " samples in " + join(paths) +
                             " (longest run without a gap: " + std::to_string(longest_run) + " samples; give a smaller --nperseg)");
  }
  r.scaling = opt.scaling;
  r.nperseg = chosen->nperseg;
  r.noverlap = chosen->acc.front().options().noverlap;
  r.segments = chosen->acc.front().segments();
  r.samples_in_segments = chosen->covered;
  if (opt.floor_lo_hz < opt.floor_hi_hz) {
    r.floor_lo_hz = opt.floor_lo_hz;
    r.floor_hi_hz = opt.floor_hi_hz;
  } else {
    r.floor_lo_hz = 0.3 * r.fs_hz;
    r.floor_hi_hz = 0.45 * r.fs_hz;
  }
  const double df = r.fs_hz / static_cast<double>(r.nperseg);
  for (std::size_t a = 0; a < opt.axes.size(); ++a) {
    AxisPsd ap;
    ap.axis = opt.axes[a];
    ap.psd = chosen->acc[a].result();
    ap.noise_floor = engine::noise_floor(ap.psd, r.floor_lo_hz, r.floor_hi_hz);
    double var = 0.0;
    for (double p : ap.psd.psd) var += p;
    ap.rms_mps2 = opt.scaling == engine::PsdScaling::kDensity ? std::sqrt(var * df) : std::sqrt(var);
    r.axes.push_back(std::move(ap));
  }
  return r;
}

namespace {

std::string num(double v) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);  // shortest round-trip
  return std::string(buf, res.ptr);
}

bool density(const TriaxPsdResult& r) { return r.scaling == engine::PsdScaling::kDensity; }

}  // namespace

std::string psd_unit(const TriaxPsdResult& r) { return density(r) ? "m2/s4/Hz" : "m2/s4"; }

void write_psd_csv(const TriaxPsdResult& r, const std::string& path) {
  StagedFile staged(path);
  {
    std::ofstream out(staged.path(), std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write '" + staged.path() + "'");
    const std::string unit = density(r) ? "_m2_per_s4_per_hz" : "_m2_per_s4";
    out << "f_hz";
    for (const auto& a : r.axes) out << ",psd_" << to_string(a.axis) << unit << ",psd_" << to_string(a.axis) << "_db";
    out << '\n';
    const std::size_t m = r.axes.front().psd.f_hz.size();
    std::string line;
    for (std::size_t k = 0; k < m; ++k) {
      line = num(r.axes.front().psd.f_hz[k]);
      for (const auto& a : r.axes) {
        const double p = a.psd.psd[k];
        line += ',' + num(p) + ',';
        if (p > 0.0) line += num(psd_db(p));
      }
      line += '\n';
      out << line;
    }
    out.flush();
    if (!out) throw std::runtime_error("write error on '" + staged.path() + "'");
  }
  staged.commit();
}

std::string psd_json(const TriaxPsdResult& r, const std::vector<std::string>& inputs) {
  nlohmann::ordered_json j;
  j["method"] = "Welch (1967), as scipy.signal.welch";
  j["window"] = "hann (periodic, DFT-even)";
  j["detrend"] = "constant (segment mean removed)";
  j["scaling"] = density(r) ? "density" : "spectrum";
  j["sides"] = "one-sided (all bins but DC and Nyquist doubled)";
  j["average"] = "mean";
  j["unit"] = density(r) ? "m2/s4/Hz ((m/s2)^2/Hz)" : "m2/s4 ((m/s2)^2)";
  j["db_reference"] = density(r) ? "dB re 1 (m/s2)^2/Hz" : "dB re 1 (m/s2)^2";
  j["inputs"] = inputs;
  j["fs_hz"] = r.fs_hz;
  j["nperseg"] = r.nperseg;
  j["noverlap"] = r.noverlap;
  j["overlap_fraction"] = static_cast<double>(r.noverlap) / static_cast<double>(r.nperseg);
  j["nperseg_auto"] = r.auto_nperseg;
  j["segment_s"] = static_cast<double>(r.nperseg) / r.fs_hz;
  j["resolution_hz"] = r.fs_hz / static_cast<double>(r.nperseg);
  j["segments"] = r.segments;
  j["time_first"] = models::format_iso8601_utc_ns(r.t_first_ns);
  j["time_last"] = models::format_iso8601_utc_ns(r.t_last_ns);
  j["samples_read"] = r.samples_read;
  j["samples_in_window"] = r.samples_in_window;
  j["samples_in_segments"] = r.samples_in_segments;
  j["breaks_gap"] = r.breaks_gap;
  j["breaks_backward"] = r.breaks_backward;
  j["breaks_clipped"] = r.breaks_clipped;
  j["bad_lines"] = r.reader.bad_total();
  j["noise_floor_band_hz"] = {r.floor_lo_hz, r.floor_hi_hz};
  j["f_hz"] = r.axes.front().psd.f_hz;
  nlohmann::ordered_json axes = nlohmann::ordered_json::object();
  for (const auto& a : r.axes) {
    nlohmann::ordered_json x;
    x["noise_floor"] = a.noise_floor;
    x["noise_floor_db"] = psd_db(a.noise_floor);
    if (density(r)) x["noise_floor_asd_mps2_per_rthz"] = std::sqrt(a.noise_floor);
    x["rms_mps2"] = a.rms_mps2;
    x["psd"] = a.psd.psd;
    nlohmann::ordered_json db = nlohmann::ordered_json::array();
    for (double p : a.psd.psd) {
      if (p > 0.0) db.push_back(psd_db(p));
      else db.push_back(nullptr);
    }
    x["psd_db"] = db;
    axes[to_string(a.axis)] = x;
  }
  j["axes"] = axes;
  return j.dump();
}

void write_psd_json(const TriaxPsdResult& r, const std::vector<std::string>& inputs, const std::string& path) {
  StagedFile staged(path);
  {
    std::ofstream out(staged.path(), std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write '" + staged.path() + "'");
    out << psd_json(r, inputs) << '\n';
    out.flush();
    if (!out) throw std::runtime_error("write error on '" + staged.path() + "'");
  }
  staged.commit();
}

}  // namespace auvgrav::io
