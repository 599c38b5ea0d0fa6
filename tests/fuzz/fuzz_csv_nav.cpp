// nav.csv reader (io::NavReader) on arbitrary bytes. Checks: only std::runtime_error / std::invalid_argument
// escape, naming the file; lines_read = samples + bad; messages "file:line: reason"; returned values finite
// and inside the reader's documented domain (|lat_deg| <= 90, |lon_deg| <= 360, |heading_deg| <= 360).

#include "auvgrav/io/formats/csv_reader.hpp"
#include "fuzz_support.hpp"

#include <cmath>
#include <stdexcept>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = fuzz::write_file("nav.csv", data, size);
  try {
    auvgrav::io::NavReader r({path});
    auvgrav::NavSample s;
    std::uint64_t n = 0;
    while (r.next(s)) {
      ++n;
      fuzz::check(std::isfinite(s.lat_deg) && std::isfinite(s.lon_deg) && std::isfinite(s.depth_m) &&
                      std::isfinite(s.v_east_mps) && std::isfinite(s.v_north_mps) && std::isfinite(s.v_up_mps) &&
                      std::isfinite(s.heading_deg) && std::isfinite(s.pitch_deg) && std::isfinite(s.roll_deg),
                  "nav: non-finite value returned");
      fuzz::check(std::fabs(s.lat_deg) <= 90 && std::fabs(s.lon_deg) <= 360 && std::fabs(s.heading_deg) <= 360,
                  "nav: value outside the documented domain returned");
    }
    const auto& st = r.stats();
    fuzz::check(st.samples == n, "nav: stats.samples != samples returned");
    fuzz::check(st.lines_read == st.samples + st.skipped + st.bad_total(), "nav: lines_read != samples + bad");
    for (const auto& m : st.messages) fuzz::check(fuzz::starts_with(m, path + ":"), "nav: message without file:line: " + m);
  } catch (const std::invalid_argument& e) {
    fuzz::note(e.what());
    fuzz::check(std::string(e.what()).find(path) != std::string::npos, std::string("nav: error without the file: ") + e.what());
  } catch (const std::runtime_error& e) {
    fuzz::note(e.what());
    fuzz::check(std::string(e.what()).find(path) != std::string::npos, std::string("nav: error without the file: ") + e.what());
  }
  return 0;
}
