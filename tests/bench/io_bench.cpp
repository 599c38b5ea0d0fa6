// io_bench: read/write throughput of the triax input paths (CSV and binary) on this machine.
// Not a ctest test. Usage: io_bench [lines = 1000000] [folder = system temp]  (IO_BENCH_KEEP=1 keeps the files)
// Writes triax.csv twice — full-precision doubles as the simulator writes them (shortest round trip,
// ~17 significant digits) and logger-like values (7 decimals) — and a binary file, then reads each back
// (best of 5) and prints samples/s by wall-clock and by process CPU time (the machine may be shared).
#include "auvgrav/io/formats/binary.hpp"
#include "auvgrav/io/formats/csv.hpp"
#include "auvgrav/io/formats/csv_reader.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

using namespace auvgrav;
using namespace auvgrav::io;
namespace fs = std::filesystem;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

TriaxSample sample(std::size_t i, std::mt19937_64& rng, bool rounded) {
  std::normal_distribution<double> noise(0.0, 2e-4);
  TriaxSample s;
  s.t_ns = 1'767'225'600'000'000'000 + static_cast<std::int64_t>(i) * 50'000'000;  // 20 Hz
  s.ax_mps2 = noise(rng);
  s.ay_mps2 = noise(rng);
  s.az_mps2 = 9.8061 + noise(rng);
  s.v_mps2 = std::sqrt(s.ax_mps2 * s.ax_mps2 + s.ay_mps2 * s.ay_mps2 + s.az_mps2 * s.az_mps2);
  s.temp_degC = 4.0 + 1e-6 * static_cast<double>(i);
  if (rounded) {
    for (double* v : {&s.ax_mps2, &s.ay_mps2, &s.az_mps2, &s.v_mps2, &s.temp_degC}) *v = std::round(*v * 1e7) / 1e7;
  }
  s.seq = static_cast<std::uint32_t>(i);
  return s;
}

template <typename Make>
void bench_read(const char* label, const std::string& path, std::size_t n, Make make) {
  const double mb = static_cast<double>(fs::file_size(path)) / 1e6;
  double best = 1e300, best_cpu = 1e300;
  double checksum = 0;
  for (int rep = 0; rep < 5; ++rep) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::clock_t c0 = std::clock();
    auto reader = make();
    TriaxSample s;
    std::size_t got = 0;
    while (reader->next(s)) {
      checksum += s.az_mps2;
      ++got;
    }
    const double dt = seconds_since(t0);
    const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
    if (got != n || reader->stats().bad_total() != 0) {
      std::fprintf(stderr, "%s: read %zu of %zu samples, %llu bad\n", label, got, n,
                   static_cast<unsigned long long>(reader->stats().bad_total()));
      std::exit(1);
    }
    best = std::min(best, dt);
    best_cpu = std::min(best_cpu, cpu);
  }
  std::printf("%-30s %6.1f MB  wall %6.3f s = %6.2f M samples/s (%4.0f MB/s)  cpu %6.3f s = %6.2f M samples/s\n",
              label, mb, best, static_cast<double>(n) / best / 1e6, mb / best, best_cpu,
              static_cast<double>(n) / best_cpu / 1e6);
  if (checksum == 0) std::printf("(checksum 0)\n");  // keeps the loop from being optimised away
}

}  // namespace

int main(int argc, char** argv) {
  const std::size_t n = argc > 1 ? static_cast<std::size_t>(std::strtoull(argv[1], nullptr, 10)) : 1'000'000;
  const fs::path dir = argc > 2 ? fs::path(argv[2]) : fs::temp_directory_path() / "auvgrav_io_bench";
  fs::create_directories(dir);
  const std::string full = (dir / "triax_full.csv").string();
  const std::string logger = (dir / "triax_logger.csv").string();
  const std::string bin = (dir / "triax.bin").string();

  std::printf("io_bench: %zu triax lines\n", n);
  for (const bool rounded : {false, true}) {
    std::mt19937_64 rng(1);
    const auto t0 = std::chrono::steady_clock::now();
    CsvWriter w(rounded ? logger : full, kTriaxHeader);
    for (std::size_t i = 0; i < n; ++i) {
      const TriaxSample s = sample(i, rng, rounded);
      w.time(s.t_ns).num(s.ax_mps2).num(s.ay_mps2).num(s.az_mps2).num(s.v_mps2).num(s.temp_degC).integer(s.seq).integer(
          s.status);
      w.end_row();
    }
    w.close();
    std::printf("%-34s %7.3f s  %6.2f M samples/s\n", rounded ? "write CSV (logger-like)" : "write CSV (full precision)",
                seconds_since(t0), static_cast<double>(n) / seconds_since(t0) / 1e6);
  }
  {
    std::mt19937_64 rng(1);
    const auto t0 = std::chrono::steady_clock::now();
    BinaryWriter w(bin, BinaryRecordType::kTriax);
    for (std::size_t i = 0; i < n; ++i) w.write(sample(i, rng, false));
    w.close();
    std::printf("%-34s %7.3f s  %6.2f M samples/s\n", "write binary", seconds_since(t0),
                static_cast<double>(n) / seconds_since(t0) / 1e6);
  }
  bench_read("read CSV (full precision)", full, n, [&] { return std::make_unique<TriaxReader>(std::vector{full}); });
  bench_read("read CSV (logger-like, 7 dp)", logger, n, [&] { return std::make_unique<TriaxReader>(std::vector{logger}); });
  bench_read("read binary", bin, n, [&] { return std::make_unique<BinaryTriaxReader>(std::vector{bin}); });
  bench_read("read via open_triax (CSV)", full, n, [&] { return open_triax({full}); });
  if (std::getenv("IO_BENCH_KEEP")) return 0;
  fs::remove(full);
  fs::remove(logger);
  fs::remove(bin);
  return 0;
}
