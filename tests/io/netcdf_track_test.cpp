// anomaly.nc (io/formats/netcdf_track.hpp): read back with netcdf-c itself across several buffered blocks
// (kBlock points each), values bit-equal to what was written, fills for non-finite values and no line,
// the CF/ACDD attributes, an empty track. (The full CF check with ncdump and xarray on a `process` run
// is tests/tools/field_tools_test.py.)
#include "auvgrav/io/formats/netcdf_track.hpp"

#include <gtest/gtest.h>
#include <netcdf.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using auvgrav::engine::TrackPoint;
using auvgrav::io::NetcdfTrackOptions;
using auvgrav::io::NetcdfTrackWriter;

namespace {

std::string text_att(int nc, int var, const char* name) {
  std::size_t n = 0;
  if (nc_inq_attlen(nc, var, name, &n) != NC_NOERR) return "<missing>";
  std::string s(n, '\0');
  nc_get_att_text(nc, var, name, s.data());
  return s;
}

std::vector<double> doubles(int nc, const char* name, std::size_t n) {
  int v = -1;
  EXPECT_EQ(nc_inq_varid(nc, name, &v), NC_NOERR) << name;
  std::vector<double> out(n);
  if (n) {
    EXPECT_EQ(nc_get_var_double(nc, v, out.data()), NC_NOERR) << name;
  }
  return out;
}

std::vector<int> ints(int nc, const char* name, std::size_t n) {
  int v = -1;
  EXPECT_EQ(nc_inq_varid(nc, name, &v), NC_NOERR) << name;
  std::vector<int> out(n);
  if (n) {
    EXPECT_EQ(nc_get_var_int(nc, v, out.data()), NC_NOERR) << name;
  }
  return out;
}

TrackPoint point(std::size_t i) {
  TrackPoint p;
  p.t_ns = 1'772'323'200'000'000'000 + static_cast<std::int64_t>(i) * 10'000'000'000 + 123'456'789;
  p.lat_deg = 36.8 + 1e-5 * static_cast<double>(i);
  p.lon_deg = -122.0 - 1e-5 * static_cast<double>(i);
  p.depth_m = 50.0 + 0.001 * static_cast<double>(i);
  p.line_id = i % 7 == 0 ? -1 : static_cast<int>(i / 100);
  p.anomaly_mps2 = 1e-5 * std::sin(0.01 * static_cast<double>(i));
  p.sigma_mps2 = i == 5000 ? std::numeric_limits<double>::quiet_NaN() : 2e-6;
  p.flags = static_cast<std::uint32_t>(i % 1024);
  return p;
}

}  // namespace

TEST(NetcdfTrack, ReadsBackEveryValueAcrossBlocksWithCfAttributes) {
  const fs::path dir = fs::temp_directory_path() / ("auvgrav_nc_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string path = (dir / "anomaly.nc").string();
  const std::size_t n = 2 * NetcdfTrackWriter::kBlock + 17;
  NetcdfTrackOptions opt;
  opt.trajectory_id = "AUV7";
  opt.attributes.emplace_back("processing_filter_length_s", 300.0);
  opt.attributes.emplace_back("calibration_source", std::string("given calibration file"));
  {
    NetcdfTrackWriter w(path, opt);
    for (std::size_t i = 0; i < n; ++i) w.write(point(i));
    w.close();
    EXPECT_EQ(w.points(), n);
  }
  int nc = -1;
  ASSERT_EQ(nc_open(path.c_str(), NC_NOWRITE, &nc), NC_NOERR);
  int obs = -1;
  std::size_t len = 0;
  ASSERT_EQ(nc_inq_dimid(nc, "obs", &obs), NC_NOERR);
  ASSERT_EQ(nc_inq_dimlen(nc, obs, &len), NC_NOERR);
  ASSERT_EQ(len, n);
  EXPECT_EQ(text_att(nc, NC_GLOBAL, "Conventions"), "CF-1.8, ACDD-1.3");
  EXPECT_EQ(text_att(nc, NC_GLOBAL, "featureType"), "trajectory");
  EXPECT_EQ(text_att(nc, NC_GLOBAL, "calibration_source"), "given calibration file");
  EXPECT_EQ(text_att(nc, NC_GLOBAL, "time_coverage_start"), "2026-03-01T00:00:00.123456789Z");
  double flen = 0;
  EXPECT_EQ(nc_get_att_double(nc, NC_GLOBAL, "processing_filter_length_s", &flen), NC_NOERR);
  EXPECT_EQ(flen, 300.0);
  const auto t = doubles(nc, "time", n);
  const auto lat = doubles(nc, "lat", n);
  const auto anom = doubles(nc, "anomaly_mgal", n);
  const auto sigma = doubles(nc, "sigma_mgal", n);
  const auto flags = ints(nc, "flags", n);
  const auto line = ints(nc, "line_id", n);
  for (std::size_t i = 0; i < n; ++i) {
    const TrackPoint p = point(i);
    ASSERT_NEAR(t[i], static_cast<double>(p.t_ns) * 1e-9, 1e-6) << i;  // seconds since 1970, 1 µs
    ASSERT_EQ(lat[i], p.lat_deg) << i;
    ASSERT_EQ(anom[i], p.anomaly_mps2 * 1e5) << i;
    ASSERT_EQ(flags[i], static_cast<int>(p.flags)) << i;
    ASSERT_EQ(line[i], p.line_id) << i;  // −1 is the fill value: no line
    if (i == 5000) {
      ASSERT_TRUE(std::isnan(sigma[i]));
    } else {
      ASSERT_EQ(sigma[i], 2e-6 * 1e5) << i;
    }
  }
  int fv = -1;
  ASSERT_EQ(nc_inq_varid(nc, "flags", &fv), NC_NOERR);
  std::size_t n_masks = 0;
  ASSERT_EQ(nc_inq_attlen(nc, fv, "flag_masks", &n_masks), NC_NOERR);
  ASSERT_EQ(n_masks, 10u);  // engine::TrackFlag bits 0..9
  int masks[10] = {};
  ASSERT_EQ(nc_get_att_int(nc, fv, "flag_masks", masks), NC_NOERR);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(masks[i], 1 << i);
  nc_close(nc);

  // An empty track is a valid file with no observations and no coverage.
  const std::string empty = (dir / "empty.nc").string();
  { NetcdfTrackWriter w(empty, opt); }
  ASSERT_EQ(nc_open(empty.c_str(), NC_NOWRITE, &nc), NC_NOERR);
  ASSERT_EQ(nc_inq_dimid(nc, "obs", &obs), NC_NOERR);
  ASSERT_EQ(nc_inq_dimlen(nc, obs, &len), NC_NOERR);
  EXPECT_EQ(len, 0u);
  EXPECT_EQ(text_att(nc, NC_GLOBAL, "time_coverage_start"), "<missing>");
  nc_close(nc);
  EXPECT_THROW(NetcdfTrackWriter((dir / "no/such/folder/x.nc").string(), opt), std::runtime_error);
  fs::remove_all(dir);
}
