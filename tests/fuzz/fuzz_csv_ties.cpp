// ties.csv reader (io::read_ties) on arbitrary bytes. Ties are strict: a bad line throws
// std::runtime_error "file:line: reason". Checks: only that (or std::invalid_argument) escapes, naming the
// file; every returned tie is in the documented domain (t_end > t_start, |lat| <= 90, |lon| <= 360, depth in
// [-50, 12000] m, g in [970000, 990000] mGal, sigma in (0, 1000] mGal) and no two windows overlap.

#include "auvgrav/io/formats/csv_reader.hpp"
#include "auvgrav/models/conventions.hpp"
#include "fuzz_support.hpp"

#include <cmath>
#include <stdexcept>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = fuzz::write_file("ties.csv", data, size);
  try {
    const auto ties = auvgrav::io::read_ties(path);
    for (std::size_t i = 0; i < ties.size(); ++i) {
      const auto& t = ties[i];
      const double g_mgal = auvgrav::mgal_from_mps2(t.g_mps2), s_mgal = auvgrav::mgal_from_mps2(t.sigma_mps2);
      fuzz::check(t.t_end_ns > t.t_start_ns, "ties: t_end <= t_start accepted");
      fuzz::check(std::fabs(t.lat_deg) <= 90 && std::fabs(t.lon_deg) <= 360, "ties: position out of domain accepted");
      fuzz::check(t.depth_m >= -50 && t.depth_m <= 12000, "ties: depth out of domain accepted");
      // (mGal -> m/s² -> mGal may move the last bit: compare with a margin of 1e-9 relative)
      fuzz::check(g_mgal >= 970000 * (1 - 1e-12) && g_mgal <= 990000 * (1 + 1e-12), "ties: g out of domain accepted");
      fuzz::check(s_mgal > 0 && s_mgal <= 1000 * (1 + 1e-12), "ties: sigma out of domain accepted");
      for (std::size_t j = 0; j < i; ++j)
        fuzz::check(!(t.t_start_ns < ties[j].t_end_ns && ties[j].t_start_ns < t.t_end_ns), "ties: overlapping windows accepted");
    }
  } catch (const std::invalid_argument& e) {
    fuzz::note(e.what());
    fuzz::check(std::string(e.what()).find(path) != std::string::npos, std::string("ties: error without the file: ") + e.what());
  } catch (const std::runtime_error& e) {
    fuzz::note(e.what());
    fuzz::check(std::string(e.what()).find(path) != std::string::npos, std::string("ties: error without the file: ") + e.what());
  }
  return 0;
}
