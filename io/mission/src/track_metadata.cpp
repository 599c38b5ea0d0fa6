#include "auvgrav/io/mission/track_metadata.hpp"

#include "auvgrav/io/formats/calibration_file.hpp"
#include "auvgrav/io/formats/staged_file.hpp"
#include "auvgrav/models/conventions.hpp"
#include "auvgrav/models/time.hpp"

#include <yaml-cpp/yaml.h>

#include "csv_table.hpp"

#include <cctype>
#include <cmath>
#include <charconv>
#include <sstream>
#include <vector>

namespace auvgrav::io {

namespace {

void flatten(const YAML::Node& node, const std::string& prefix, NetcdfTrackOptions& out) {
  if (node.IsMap()) {
    for (const auto& kv : node) {
      std::string key = kv.first.as<std::string>();
      for (char& c : key)
        if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) c = '_';
      flatten(kv.second, prefix + "_" + key, out);
    }
    return;
  }
  if (node.IsScalar()) {
    const std::string text = node.Scalar();
    double v = 0;
    const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
    if (!text.empty() && r.ec == std::errc() && r.ptr == text.data() + text.size()) {
      out.attributes.emplace_back(prefix, v);
    } else {
      out.attributes.emplace_back(prefix, text);
    }
    return;
  }
  YAML::Emitter e;
  e << YAML::Flow << node;
  out.attributes.emplace_back(prefix, std::string(e.c_str()));
}

}  // namespace

NetcdfTrackOptions netcdf_track_options(const ProcessConfig& config, const drift::CalibrationModel& calibration,
                                        const std::string& calibration_source, const std::string& history) {
  NetcdfTrackOptions o;
  o.history = history;
#ifdef AUVGRAV_VERSION
  o.source = std::string("auvgrav ") + AUVGRAV_VERSION;
#endif
  std::ostringstream yaml;
  write_process_config(config, yaml);
  o.attributes.emplace_back("processing_configuration", yaml.str());
  flatten(YAML::Load(yaml.str()), "processing", o);
  std::ostringstream cal;
  write_calibration(calibration, cal);
  o.attributes.emplace_back("calibration", cal.str());
  o.attributes.emplace_back("calibration_source", calibration_source);
  o.attributes.emplace_back("calibration_t0", models::format_iso8601_utc_ns(calibration.t0_ns()));
  o.attributes.emplace_back("calibration_t_ref_degC", calibration.t_ref_degC());
  o.attributes.emplace_back("calibration_units", std::string("b0 mGal, b1 mGal/day, c mGal/K, d mGal/(K/s), a mGal, tau day"));
  for (const auto p : drift::kAllParameters) {
    const auto e = calibration.parameter(p);
    const double scale = p == drift::Parameter::kTau ? 1.0 : kMgalPerMps2;
    const std::string name = "calibration_" + std::string(drift::parameter_name(p));
    o.attributes.emplace_back(name + "_value", e.value * scale);
    o.attributes.emplace_back(name + "_sigma", e.sigma * scale);
    o.attributes.emplace_back(name + "_estimated", e.estimated ? 1.0 : 0.0);
  }
  return o;
}

std::uint64_t write_netcdf_track_from_csv(const std::string& anomaly_csv, const std::string& nc_path,
                                          const NetcdfTrackOptions& options) {
  // The columns after time, in NetcdfTrackWriter::write_row's order, then line_id and flags.
  detail::Table t(anomaly_csv, {"time", "lat_deg", "lon_deg", "depth_m", "heading_deg", "speed_mps", "g_obs_mgal",
                                "kinematic_mgal", "eotvos_mgal", "gamma_surface_mgal", "free_water_mgal", "tide_mgal",
                                "drift_mgal", "thermal_mgal", "anomaly_mgal", "sigma_mgal", "half_wavelength_m",
                                "line_id", "flags"});
  StagedFile staged(nc_path);
  std::uint64_t n = 0;
  {
    NetcdfTrackWriter w(staged.path(), options);
    std::vector<double> v;
    std::int64_t t_ns = 0;
    while (t.next(v, t_ns)) {
      static_assert(NetcdfTrackWriter::kRowValues == 16);
      const double line = v[17], flags = v[18];
      w.write_row(t_ns, v.data() + 1, std::isfinite(line) ? static_cast<int>(line) : -1,
                  std::isfinite(flags) && flags >= 0 ? static_cast<std::uint32_t>(flags) : 0u);
      ++n;
    }
    w.close();
  }
  staged.commit();
  return n;
}

}  // namespace auvgrav::io
