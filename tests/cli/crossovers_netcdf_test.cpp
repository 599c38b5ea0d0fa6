// `crossovers` reads anomaly.nc (netcdf_track.hpp) as it reads anomaly.csv (issue 14, item 1's last point):
// a processed simulated mission's two track files give the same track (read_track) and the same
// crossover result from the command line.
#include "run_cli.hpp"

#include "auvgrav/io/formats/track_readers.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

using auvgrav::test::run_cli;

namespace {
bool ends_with_s(const std::string& k) { return k.size() > 2 && k.compare(k.size() - 2, 2, "_s") == 0; }  // timings
}  // namespace
namespace fs = std::filesystem;

TEST(CrossoversNetcdf, AnomalyNcReadsAsAnomalyCsv) {
  const fs::path dir = fs::temp_directory_path() / ("auvgrav_crossovers_nc_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const std::string src = AUVGRAV_SOURCE_DIR;
  auto r = run_cli({"simulate", src + "/tests/data/scenarios/short_survey.yaml", "--out", (dir / "sim").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ofstream(dir / "cfg.yaml") << "mount_pitch_deg: 0.3\nmount_roll_deg: -0.2\nmount_yaw_deg: 0.5\nlever_arm_m: [0.0, 0.5, -0.2]\n"
                                  << "calibration: {fit: ties, drift_rate: false, thermal: false}\n"
                                  << "filter: {length_s: 300, output_interval_s: 10}\n";
  r = run_cli({"process", "--triax", (dir / "sim" / "triax.csv").string(), "--nav", (dir / "sim" / "nav.csv").string(),
               "--ties", (dir / "sim" / "ties.csv").string(), "--config", (dir / "cfg.yaml").string(), "--out",
               (dir / "track").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string csv = (dir / "track" / "anomaly.csv").string(), nc = (dir / "track" / "anomaly.nc").string();

  for (const std::uint32_t exclude : {0u, 511u}) {
    auvgrav::io::TrackReadOptions o;
    o.exclude_flags = exclude;
    auvgrav::io::TrackReadInfo ia, ib;
    const auto a = auvgrav::io::read_track(csv, o, &ia);
    const auto b = auvgrav::io::read_track(nc, o, &ib);
    EXPECT_EQ(ib.format, auvgrav::io::TrackFormat::kNetcdf);
    ASSERT_EQ(a.size(), b.size());
    ASSERT_GT(a.size(), 50u);
    EXPECT_EQ(ia.values, ib.values);
    EXPECT_EQ(ia.excluded, ib.excluded);
    EXPECT_EQ(a.line_id, b.line_id);
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_LE(std::llabs(a.t_ns[i] - b.t_ns[i]), 1000) << i;  // anomaly.nc's time is exact to 1 µs
      EXPECT_NEAR(a.lat_deg[i], b.lat_deg[i], 1e-12) << i;
      EXPECT_NEAR(a.lon_deg[i], b.lon_deg[i], 1e-12) << i;
      EXPECT_EQ(std::isnan(a.value[i]), std::isnan(b.value[i])) << i;
      if (!std::isnan(a.value[i])) {
        EXPECT_NEAR(a.value[i], b.value[i], 1e-9) << i;  // mGal
      }
    }
    if (exclude) {
      EXPECT_GT(ib.excluded, 0u);  // the filter edges are flagged: the mask is applied
    }
  }
  // Another value variable, and one that is not there.
  auvgrav::io::TrackReadOptions o;
  o.field = "g_obs_mgal";
  EXPECT_NEAR(auvgrav::io::read_track(csv, o).value[10], auvgrav::io::read_track(nc, o).value[10], 1e-9);
  o.field = "nonexistent_mgal";
  EXPECT_THROW(auvgrav::io::read_track(nc, o), std::exception);

  // From the command line: the same crossover summary from either file.
  r = run_cli({"crossovers", csv, "--out", (dir / "xo_csv").string(), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto jc = r.json();
  r = run_cli({"crossovers", nc, "--out", (dir / "xo_nc").string(), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto jn = r.json();
  for (const char* k : {"crossovers", "tracks"}) {
    if (jc.contains(k)) {
      EXPECT_EQ(jc[k], jn[k]) << k;
    }
  }
  for (auto it = jc.begin(); it != jc.end(); ++it) {
    if (it.value().is_number() && jn.contains(it.key()) && !ends_with_s(it.key())) {
      EXPECT_NEAR(it.value().get<double>(), jn[it.key()].get<double>(), 1e-6) << it.key();
    }
  }
  fs::remove_all(dir);
}
