// Crossover detection on a uniform (lon mod 360, lat) grid: see crossovers.hpp for the conventions.

#include "auvgrav/crossovers/crossovers.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace auvgrav::crossovers {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
constexpr double kEarthRadiusM = 6371008.7714;  // mean radius (IUGG), as GMT's great-circle distances

double wrap180(double d) {  // (−180, 180]
  d = std::fmod(d, 360.0);
  if (d > 180.0) d -= 360.0;
  if (d <= -180.0) d += 360.0;
  return d;
}

double great_circle_m(double lon1, double lat1, double lon2, double lat2) {
  const double p1 = lat1 * kDeg, p2 = lat2 * kDeg;
  const double dp = p2 - p1, dl = (lon2 - lon1) * kDeg;
  const double a = std::sin(dp / 2) * std::sin(dp / 2) + std::cos(p1) * std::cos(p2) * std::sin(dl / 2) * std::sin(dl / 2);
  return 2.0 * kEarthRadiusM * std::asin(std::min(1.0, std::sqrt(a)));
}

double azimuth_deg(double lon1, double lat1, double lon2, double lat2) {  // initial bearing 1 → 2, [0, 360)
  const double p1 = lat1 * kDeg, p2 = lat2 * kDeg, dl = (lon2 - lon1) * kDeg;
  const double y = std::sin(dl) * std::cos(p2);
  const double x = std::cos(p1) * std::sin(p2) - std::sin(p1) * std::cos(p2) * std::cos(dl);
  double az = std::atan2(y, x) / kDeg;
  if (az < 0) az += 360.0;
  if (az >= 360.0) az -= 360.0;
  return az;
}

struct Prepared {
  std::vector<double> ulon;  // unwrapped longitude
  std::vector<double> dist;  // cumulative distance, m
  std::vector<double> ts;    // time in s relative to t0 (or record number)
  std::int64_t t0 = 0;
};

struct Segment {
  std::uint32_t track;
  std::uint32_t rec;  // segment rec → rec + 1
};

struct Entry {
  std::int64_t key;
  std::uint32_t seg;
  bool operator<(const Entry& o) const { return key != o.key ? key < o.key : seg < o.seg; }
};

void validate(const Track& t) {
  const std::size_t n = t.lat_deg.size();
  auto bad = [&](const std::string& what) { throw std::invalid_argument("track '" + t.name + "': " + what); };
  if (t.lon_deg.size() != n) bad("lon and lat differ in length");
  if (t.value.size() != n) bad("value and lat differ in length");
  if (!t.t_ns.empty() && t.t_ns.size() != n) bad("time and lat differ in length");
  if (!t.line_id.empty() && t.line_id.size() != n) bad("line_id and lat differ in length");
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(t.lat_deg[i]) || std::fabs(t.lat_deg[i]) > 90.0) {
      bad("record " + std::to_string(i + 1) + ": latitude not in [-90, 90]");
    }
    if (!std::isfinite(t.lon_deg[i])) bad("record " + std::to_string(i + 1) + ": longitude not finite");
    if (!t.t_ns.empty() && i > 0 && t.t_ns[i] < t.t_ns[i - 1]) {
      bad("record " + std::to_string(i + 1) + ": time runs backwards");
    }
  }
}

Prepared prepare(const Track& t) {
  Prepared p;
  const std::size_t n = t.size();
  p.ulon.resize(n);
  p.dist.resize(n);
  p.ts.resize(n);
  if (n == 0) return p;
  p.ulon[0] = wrap180(t.lon_deg[0]);
  if (p.ulon[0] == 180.0) p.ulon[0] = -180.0;
  p.dist[0] = 0;
  for (std::size_t i = 1; i < n; ++i) {
    p.ulon[i] = p.ulon[i - 1] + wrap180(t.lon_deg[i] - t.lon_deg[i - 1]);
    p.dist[i] = p.dist[i - 1] + great_circle_m(t.lon_deg[i - 1], t.lat_deg[i - 1], t.lon_deg[i], t.lat_deg[i]);
  }
  if (t.has_time()) {
    p.t0 = t.t_ns[0];
    for (std::size_t i = 0; i < n; ++i) p.ts[i] = static_cast<double>(t.t_ns[i] - p.t0) * 1e-9;
  } else {
    for (std::size_t i = 0; i < n; ++i) p.ts[i] = static_cast<double>(i);
  }
  return p;
}

std::int64_t floor_index(double v) { return static_cast<std::int64_t>(std::floor(v)); }

}  // namespace

std::size_t assign_lines_by_course(Track& t, double max_turn_deg, double min_length_m) {
  const std::size_t n = t.size();
  t.line_id.assign(n, kNoLine);
  if (n < 2) return 0;
  std::vector<double> dist(n, 0.0);
  for (std::size_t i = 1; i < n; ++i) dist[i] = dist[i - 1] + great_circle_m(t.lon_deg[i - 1], t.lat_deg[i - 1], t.lon_deg[i], t.lat_deg[i]);
  // Course at each record: from the record ~step metres before to ~step after (smooths navigation noise).
  const double step = std::max(1.0, min_length_m / 10.0);
  std::vector<double> course(n, std::nan(""));
  std::size_t lo = 0, hi = 0;
  for (std::size_t i = 0; i < n; ++i) {
    while (lo < i && dist[i] - dist[lo + 1] >= step) ++lo;
    while (hi + 1 < n && dist[hi] - dist[i] < step) ++hi;
    if (dist[hi] - dist[lo] > 0.5 * step) course[i] = azimuth_deg(t.lon_deg[lo], t.lat_deg[lo], t.lon_deg[hi], t.lat_deg[hi]);
  }
  std::size_t lines = 0, start = 0;
  double c0 = std::nan("");
  auto close = [&](std::size_t end) {  // records [start, end)
    if (end > start && dist[end - 1] - dist[start] >= min_length_m) {
      for (std::size_t k = start; k < end; ++k) t.line_id[k] = static_cast<std::int64_t>(lines);
      ++lines;
    }
  };
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(course[i])) {
      close(i);
      start = i + 1;
      c0 = std::nan("");
      continue;
    }
    if (!std::isfinite(c0)) {
      c0 = course[i];
      start = i;
      continue;
    }
    if (std::fabs(wrap180(course[i] - c0)) > max_turn_deg) {
      close(i);
      start = i;
      c0 = course[i];
    }
  }
  close(n);
  return lines;
}

double interpolate(const double* x, const double* y, int n, double u, Interp mode) {
  if (n <= 0) return std::nan("");
  if (n == 1) return y[0];
  // Interval holding u (clamped to the ends: extrapolation uses the end interval).
  int k = 0;
  while (k < n - 2 && u >= x[k + 1]) ++k;
  bool increasing = true;
  for (int i = 0; i + 1 < n; ++i) increasing = increasing && x[i + 1] > x[i];
  if (mode == Interp::kLinear || n < 4 || !increasing) {
    // Nearest points bracketing u (the whole window is not needed for linear).
    const double h = x[k + 1] - x[k];
    if (!(h > 0)) return 0.5 * (y[k] + y[k + 1]);
    return y[k] + (u - x[k]) / h * (y[k + 1] - y[k]);
  }
  // Akima (1970): slopes m_i of the n − 1 intervals, extended by two on each side, then the derivative at
  // each point from the weights |m_{i+1} − m_i| and |m_{i−1} − m_{i−2}|.
  std::vector<double> m(static_cast<std::size_t>(n + 3));
  auto M = [&](int i) -> double& { return m[static_cast<std::size_t>(i + 2)]; };
  for (int i = 0; i < n - 1; ++i) M(i) = (y[i + 1] - y[i]) / (x[i + 1] - x[i]);
  M(-1) = 2 * M(0) - M(1);
  M(-2) = 2 * M(-1) - M(0);
  M(n - 1) = 2 * M(n - 2) - M(n - 3);
  M(n) = 2 * M(n - 1) - M(n - 2);
  auto deriv = [&](int i) {
    const double w1 = std::fabs(M(i + 1) - M(i)), w2 = std::fabs(M(i - 1) - M(i - 2));
    if (w1 + w2 == 0.0) return 0.5 * (M(i - 1) + M(i));
    return (w1 * M(i - 1) + w2 * M(i)) / (w1 + w2);
  };
  const double h = x[k + 1] - x[k];
  const double d0 = deriv(k), d1 = deriv(k + 1);
  const double s = (u - x[k]) / h;
  const double h00 = (1 + 2 * s) * (1 - s) * (1 - s), h10 = s * (1 - s) * (1 - s);
  const double h01 = s * s * (3 - 2 * s), h11 = s * s * (s - 1);
  return h00 * y[k] + h10 * h * d0 + h01 * y[k + 1] + h11 * h * d1;
}

std::vector<Crossing> find_crossings(const std::vector<Track>& tracks, const DetectOptions& opt,
                                     DetectStats* stats_out) {
  if (opt.window < 1) throw std::invalid_argument("crossovers: window must be >= 1");
  DetectStats stats;
  std::vector<Prepared> prep;
  prep.reserve(tracks.size());
  for (const auto& t : tracks) {
    validate(t);
    prep.push_back(prepare(t));
  }

  // Segments (non-degenerate, finite).
  std::vector<Segment> segs;
  std::vector<double> sizes;
  for (std::uint32_t ti = 0; ti < tracks.size(); ++ti) {
    const auto& p = prep[ti];
    const auto& t = tracks[ti];
    for (std::size_t i = 0; i + 1 < t.size(); ++i) {
      const double dx = p.ulon[i + 1] - p.ulon[i], dy = t.lat_deg[i + 1] - t.lat_deg[i];
      if (dx == 0.0 && dy == 0.0) continue;
      segs.push_back({ti, static_cast<std::uint32_t>(i)});
      if (sizes.size() < 200000 || (segs.size() % 16) == 0) sizes.push_back(std::max(std::fabs(dx), std::fabs(dy)));
    }
  }
  stats.segments = segs.size();
  std::vector<Crossing> out;
  if (segs.empty()) {
    if (stats_out) *stats_out = stats;
    return out;
  }

  // Cell size: ~4 median segment sizes, with no more cells over the data's extent than ~4× segments.
  double cell = opt.cell_deg;
  if (!(cell > 0)) {
    std::nth_element(sizes.begin(), sizes.begin() + static_cast<std::ptrdiff_t>(sizes.size() / 2), sizes.end());
    cell = 4.0 * sizes[sizes.size() / 2];
    double lat_min = 90, lat_max = -90, lon_min = 1e300, lon_max = -1e300;
    for (std::uint32_t ti = 0; ti < tracks.size(); ++ti) {
      for (std::size_t i = 0; i < tracks[ti].size(); ++i) {
        lat_min = std::min(lat_min, tracks[ti].lat_deg[i]);
        lat_max = std::max(lat_max, tracks[ti].lat_deg[i]);
        const double l = wrap180(prep[ti].ulon[i]);
        lon_min = std::min(lon_min, l);
        lon_max = std::max(lon_max, l);
      }
    }
    const double area = std::max(lat_max - lat_min, 1e-9) * std::max(lon_max - lon_min, 1e-9);
    cell = std::max(cell, std::sqrt(area / (4.0 * static_cast<double>(segs.size()))));
    cell = std::max(cell, 1e-7);
  }
  const std::int64_t ncols = std::max<std::int64_t>(1, static_cast<std::int64_t>(std::llround(360.0 / cell)));
  cell = 360.0 / static_cast<double>(ncols);
  stats.cell_deg = cell;
  auto col_of = [&](double lon) {  // any unwrapped lon → [0, ncols)
    std::int64_t c = floor_index((lon + 180.0) / cell) % ncols;
    if (c < 0) c += ncols;
    return c;
  };
  auto row_of = [&](double lat) { return floor_index((lat + 90.0) / cell); };

  // Enter each segment in the cells it passes through (row by row, its x-interval in the row widened by
  // a tiny margin so rounding never loses the cell of a crossing).
  std::vector<Entry> entries;
  entries.reserve(segs.size() * 3);
  const double eps = 1e-9 * cell;
  for (std::uint32_t si = 0; si < segs.size(); ++si) {
    const auto& sg = segs[si];
    const auto& p = prep[sg.track];
    const auto& t = tracks[sg.track];
    const double x0 = p.ulon[sg.rec], x1 = p.ulon[sg.rec + 1];
    const double y0 = t.lat_deg[sg.rec], y1 = t.lat_deg[sg.rec + 1];
    const double ylo = std::min(y0, y1), yhi = std::max(y0, y1);
    const std::int64_t r0 = row_of(ylo - eps), r1 = row_of(yhi + eps);
    for (std::int64_t r = r0; r <= r1; ++r) {
      double xa, xb;
      if (y1 == y0) {
        xa = x0;
        xb = x1;
      } else {
        const double yb = std::max(ylo, static_cast<double>(r) * cell - 90.0);
        const double yt = std::min(yhi, static_cast<double>(r + 1) * cell - 90.0);
        xa = x0 + (yb - y0) / (y1 - y0) * (x1 - x0);
        xb = x0 + (yt - y0) / (y1 - y0) * (x1 - x0);
      }
      if (xa > xb) std::swap(xa, xb);
      const std::int64_t c0 = floor_index((xa - eps + 180.0) / cell), c1 = floor_index((xb + eps + 180.0) / cell);
      for (std::int64_t c = c0; c <= c1; ++c) {
        std::int64_t cm = c % ncols;
        if (cm < 0) cm += ncols;
        entries.push_back({r * ncols + cm, si});
      }
      if (c1 - c0 + 1 >= ncols) break;  // the whole row (a segment longer than 360°: malformed, harmless)
    }
  }
  std::sort(entries.begin(), entries.end());
  stats.cell_entries = entries.size();

  const bool want_internal = opt.kind != Kind::kExternal, want_external = opt.kind != Kind::kInternal;
  const std::size_t W = static_cast<std::size_t>(opt.window);
  std::vector<double> xs(2 * W), ys(2 * W);

  // Attributes of one track at a crossing (GMT x2sys conventions); false when no value can be had.
  auto evaluate = [&](std::uint32_t ti, std::uint32_t rec, double f, Crossing& c, int k) -> bool {
    const auto& t = tracks[ti];
    const auto& p = prep[ti];
    std::size_t left = rec, right = rec + 1;
    if (f == 0.0 && rec > 0) {  // exactly on a record: use the segment ending there
      left = rec - 1;
      right = rec;
    }
    const double node = static_cast<double>(rec) + f;
    const double df = node - static_cast<double>(left);
    const double deld = p.dist[right] - p.dist[left];
    const double ts_x = p.ts[left] + df * (p.ts[right] - p.ts[left]);
    const double dist_x = p.dist[left] + df * deld;
    c.node[k] = node;
    c.dist_m[k] = dist_x;
    c.heading_deg[k] = azimuth_deg(t.lon_deg[left], t.lat_deg[left], t.lon_deg[right], t.lat_deg[right]);
    if (t.has_time()) {
      const std::int64_t dt_ns = t.t_ns[right] - t.t_ns[left];
      c.t_ns[k] = t.t_ns[left] + static_cast<std::int64_t>(std::llround(df * static_cast<double>(dt_ns)));
      c.speed_mps[k] = dt_ns > 0 ? deld / (static_cast<double>(dt_ns) * 1e-9) : std::nan("");
    } else {
      c.t_ns[k] = 0;
      c.speed_mps[k] = std::nan("");
    }
    c.line[k] = t.line_at(df < 0.5 ? left : right);
    // Up to W valid records on each side.
    std::size_t nl = 0, nr = 0;
    std::size_t near_left = left, near_right = right;
    for (std::size_t j = left + 1; j-- > 0 && nl < W;) {
      if (std::isfinite(t.value[j])) {
        if (nl == 0) near_left = j;
        ++nl;
        xs[W - nl] = p.ts[j] - ts_x;
        ys[W - nl] = t.value[j];
      }
    }
    for (std::size_t j = right; j < t.size() && nr < W; ++j) {
      if (std::isfinite(t.value[j])) {
        if (nr == 0) near_right = j;
        xs[W + nr] = p.ts[j] - ts_x;
        ys[W + nr] = t.value[j];
        ++nr;
      }
    }
    if (nl == 0 || nr == 0) {
      ++stats.dropped_no_value;
      return false;
    }
    const bool timed = t.has_time();
    if ((timed && (ts_x - p.ts[near_left] > opt.max_gap_s || p.ts[near_right] - ts_x > opt.max_gap_s)) ||
        dist_x - p.dist[near_left] > opt.max_gap_m || p.dist[near_right] - dist_x > opt.max_gap_m) {
      ++stats.dropped_gap;
      return false;
    }
    const std::size_t first = W - nl;
    c.value[k] = interpolate(&xs[first], &ys[first], static_cast<int>(nl + nr), 0.0, opt.interp);
    return std::isfinite(c.value[k]);
  };

  for (std::size_t g = 0; g < entries.size();) {
    std::size_t e = g + 1;
    while (e < entries.size() && entries[e].key == entries[g].key) ++e;
    const std::int64_t key = entries[g].key;
    for (std::size_t a = g; a < e; ++a) {
      const Segment& A = segs[entries[a].seg];
      const auto& pa = prep[A.track];
      const auto& ta = tracks[A.track];
      const double ax0 = pa.ulon[A.rec], ay0 = ta.lat_deg[A.rec];
      const double rx = pa.ulon[A.rec + 1] - ax0, ry = ta.lat_deg[A.rec + 1] - ay0;
      const double amin = std::min(ay0, ay0 + ry), amax = std::max(ay0, ay0 + ry);
      for (std::size_t b = a + 1; b < e; ++b) {
        const Segment& B = segs[entries[b].seg];
        const bool same = A.track == B.track;
        if (same ? !want_internal : !want_external) continue;
        if (same && B.rec <= A.rec + 1) continue;  // adjacent segments share a record
        const auto& pb = prep[B.track];
        const auto& tb = tracks[B.track];
        const double by0 = tb.lat_deg[B.rec], sy = tb.lat_deg[B.rec + 1] - by0;
        if (std::max(by0, by0 + sy) < amin || std::min(by0, by0 + sy) > amax) continue;
        // Shift B by a multiple of 360° to A's longitudes.
        double bx0 = pb.ulon[B.rec];
        const double sx = pb.ulon[B.rec + 1] - bx0;
        bx0 += 360.0 * std::round(((ax0 + 0.5 * rx) - (bx0 + 0.5 * sx)) / 360.0);
        ++stats.pairs_tested;
        const double qx = bx0 - ax0, qy = by0 - ay0;
        const double den = rx * sy - ry * sx;
        if (den == 0.0) continue;  // parallel or collinear
        const double tpar = (qx * sy - qy * sx) / den;
        const double upar = (qx * ry - qy * rx) / den;
        if (!(tpar >= 0.0 && tpar < 1.0 && upar >= 0.0 && upar < 1.0)) continue;
        const double xlon = ax0 + tpar * rx, xlat = ay0 + tpar * ry;
        if (row_of(xlat) * ncols + col_of(xlon) != key) continue;  // another cell reports it
        ++stats.intersections;
        Crossing c;
        c.track[0] = A.track;
        c.track[1] = B.track;
        double lon = wrap180(xlon);
        if (lon == 180.0) lon = -180.0;
        c.lon_deg = lon;
        c.lat_deg = xlat;
        // External: track 1 is the track given first. Internal: as x2sys_cross -Qi orders them, track 1 is
        // the segment whose lower end is further south (the earlier one on a tie).
        const double bmin = std::min(by0, by0 + sy);
        const int ka = same ? (amin < bmin || (amin == bmin && A.rec < B.rec) ? 0 : 1) : 0;
        if (!evaluate(A.track, A.rec, tpar, c, ka)) continue;
        if (!evaluate(B.track, B.rec, upar, c, 1 - ka)) continue;
        c.coe = c.value[0] - c.value[1];
        c.mean = 0.5 * (c.value[0] + c.value[1]);
        out.push_back(c);
      }
    }
    g = e;
  }
  std::sort(out.begin(), out.end(), [](const Crossing& x, const Crossing& y) {
    if (x.track[0] != y.track[0]) return x.track[0] < y.track[0];
    if (x.track[1] != y.track[1]) return x.track[1] < y.track[1];
    return std::min(x.node[0], x.node[1]) < std::min(y.node[0], y.node[1]);
  });
  if (stats_out) *stats_out = stats;
  return out;
}

}  // namespace auvgrav::crossovers
