// AUVGRAV1 binary readers (io::open_triax / io::open_nav, which pick binary by the magic) on arbitrary
// bytes, read both as triax and as nav (one of them must refuse a file of the other type). Checks: only
// std::runtime_error / std::invalid_argument escape, naming the file; lines_read (records) = samples + bad;
// messages name the file; values finite; a file that opens as triax does not also open as nav. Inputs
// shorter than the header are completed to a valid header half of the time (first byte), so that the
// records themselves get fuzzed.

#include "auvgrav/io/formats/binary.hpp"
#include "fuzz_support.hpp"

#include <cmath>
#include <cstring>
#include <stdexcept>
#include <vector>

namespace {

bool finite(const auvgrav::TriaxSample& s) {
  return std::isfinite(s.ax_mps2) && std::isfinite(s.ay_mps2) && std::isfinite(s.az_mps2) && std::isfinite(s.v_mps2) &&
         std::isfinite(s.temp_degC);
}
bool finite(const auvgrav::NavSample& s) {
  return std::isfinite(s.lat_deg) && std::isfinite(s.lon_deg) && std::isfinite(s.depth_m) && std::isfinite(s.v_east_mps) &&
         std::isfinite(s.v_north_mps) && std::isfinite(s.v_up_mps) && std::isfinite(s.heading_deg) &&
         std::isfinite(s.pitch_deg) && std::isfinite(s.roll_deg);
}

template <class Sample, class Open>
bool read(const std::string& path, Open open, const char* kind) {
  try {
    auto r = open();
    Sample s;
    std::uint64_t n = 0;
    while (r->next(s)) {
      ++n;
      fuzz::check(finite(s), std::string(kind) + ": non-finite value returned");
    }
    const auto& st = r->stats();
    fuzz::check(st.samples == n, std::string(kind) + ": stats.samples != samples returned");
    fuzz::check(st.lines_read == st.samples + st.skipped + st.bad_total(), std::string(kind) + ": records != samples + bad");
    for (const auto& m : st.messages)
      fuzz::check(fuzz::starts_with(m, path + ":"), std::string(kind) + ": message without the file: " + m);
    return true;
  } catch (const std::invalid_argument& e) {
    fuzz::note(e.what());
    fuzz::check(std::string(e.what()).find(path) != std::string::npos, std::string(kind) + ": error without the file: " + e.what());
  } catch (const std::runtime_error& e) {
    fuzz::note(e.what());
    fuzz::check(std::string(e.what()).find(path) != std::string::npos, std::string(kind) + ": error without the file: " + e.what());
  }
  return false;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::uint8_t> bytes(data, data + size);
  if (size >= 1 && (data[0] & 0x80) == 0x80) {
    // A valid header for the type in bit 0, then the remaining bytes as records.
    const bool nav = data[0] & 1;
    std::vector<std::uint8_t> h(auvgrav::io::kBinaryHeaderSize, 0);
    std::memcpy(h.data(), auvgrav::io::kBinaryMagic.data(), 8);
    h[8] = nav ? 2 : 1;
    h[9] = auvgrav::io::kBinaryVersion;
    const auto rs = static_cast<std::uint16_t>(nav ? auvgrav::io::kBinaryNavRecordSize : auvgrav::io::kBinaryTriaxRecordSize);
    h[10] = static_cast<std::uint8_t>(rs & 0xff);
    h[11] = static_cast<std::uint8_t>(rs >> 8);
    h.insert(h.end(), data + 1, data + size);
    bytes.swap(h);
  }
  const std::string path = fuzz::write_file("input.auvgrav1", bytes.data(), bytes.size());
  const bool triax = read<auvgrav::TriaxSample>(path, [&] { return auvgrav::io::open_triax({path}); }, "triax");
  const bool nav = read<auvgrav::NavSample>(path, [&] { return auvgrav::io::open_nav({path}); }, "nav");
  bool binary = false;
  try {
    binary = auvgrav::io::is_binary_file(path);
  } catch (const std::runtime_error& e) {
    fuzz::note(e.what());
    fuzz::fail(std::string("is_binary_file threw on a readable file: ") + e.what());
  }
  if (binary) fuzz::check(!(triax && nav), "binary: one file opened both as triax and as nav");
  return 0;
}
