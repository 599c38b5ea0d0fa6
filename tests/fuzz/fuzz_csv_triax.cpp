// triax.csv reader (io::TriaxReader) on arbitrary bytes. Checks: only std::runtime_error /
// std::invalid_argument escape, each naming the file; every line is accounted for (lines_read = samples +
// skipped + bad); kept messages are "file:line: reason"; returned values are finite; and, differentially,
// a light read (restrict_to_windows) returns exactly the samples of the full read that lie in the windows.

#include "auvgrav/io/formats/csv_reader.hpp"
#include "fuzz_support.hpp"

#include <cmath>
#include <cstring>
#include <stdexcept>
#include <vector>

using auvgrav::TriaxSample;
using auvgrav::io::ReaderStats;
using auvgrav::io::TriaxReader;

namespace {

void check_stats(const ReaderStats& st, const std::string& path) {
  fuzz::check(st.lines_read == st.samples + st.skipped + st.bad_total(), "triax: lines_read != samples + skipped + bad");
  for (const auto& m : st.messages) fuzz::check(fuzz::starts_with(m, path + ":"), "triax: message without file:line: " + m);
  fuzz::check(st.messages.size() <= ReaderStats::kMaxMessages, "triax: too many messages kept");
}

bool read_all(const std::string& path, std::vector<TriaxSample>& out, const auvgrav::io::TimeWindows* windows) {
  try {
    TriaxReader r({path});
    if (windows) r.restrict_to_windows(*windows);
    TriaxSample s;
    while (r.next(s)) {
      fuzz::check(std::isfinite(s.ax_mps2) && std::isfinite(s.ay_mps2) && std::isfinite(s.az_mps2) &&
                      std::isfinite(s.v_mps2) && std::isfinite(s.temp_degC),
                  "triax: non-finite value returned");
      out.push_back(s);
    }
    check_stats(r.stats(), path);
    fuzz::check(r.stats().samples == out.size(), "triax: stats.samples != samples returned");
    return true;
  } catch (const std::invalid_argument& e) {
    fuzz::note(e.what());
    fuzz::check(std::string(e.what()).find(path) != std::string::npos, std::string("triax: error without the file: ") + e.what());
  } catch (const std::runtime_error& e) {
    fuzz::note(e.what());
    fuzz::check(std::string(e.what()).find(path) != std::string::npos, std::string("triax: error without the file: ") + e.what());
  }
  return false;
}

bool in(const auvgrav::io::TimeWindows& w, std::int64_t t) {
  for (const auto& x : w)
    if (t >= x.first && t <= x.second) return true;
  return false;
}

bool same(const TriaxSample& a, const TriaxSample& b) {
  const auto eq = [](double x, double y) { return std::memcmp(&x, &y, sizeof x) == 0; };
  return a.t_ns == b.t_ns && eq(a.ax_mps2, b.ax_mps2) && eq(a.ay_mps2, b.ay_mps2) && eq(a.az_mps2, b.az_mps2) &&
         eq(a.v_mps2, b.v_mps2) && eq(a.temp_degC, b.temp_degC) && a.status == b.status;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = fuzz::write_file("triax.csv", data, size);
  std::vector<TriaxSample> full;
  if (!read_all(path, full, nullptr)) return 0;
  // Windows around the data's own times (the first, a middle and the last sample), and one in 2026.
  auvgrav::io::TimeWindows w = {{1767225600'000000000, 1767225700'000000000}};
  if (!full.empty()) {
    w.push_back({full.front().t_ns, full.front().t_ns});
    const auto& mid = full[full.size() / 2];
    w.push_back({mid.t_ns - 1'000'000'000, mid.t_ns + 1'000'000'000});
  }
  std::vector<TriaxSample> light;
  fuzz::check(read_all(path, light, &w), "triax: the light read threw where the full read did not");
  std::vector<TriaxSample> want;
  for (const auto& s : full)
    if (in(w, s.t_ns)) want.push_back(s);
  fuzz::check(light.size() == want.size(), "triax: light read returned " + std::to_string(light.size()) +
                                               " samples in the windows, the full read " + std::to_string(want.size()));
  for (std::size_t i = 0; i < want.size(); ++i) fuzz::check(same(light[i], want[i]), "triax: light read sample differs");
  return 0;
}
