// auvgrav calibrate tumble: the multi-position (tumble) calibration of the triax (tumble/tumble_fit.hpp),
// from a triax log of static positions in 1 G, to a tumble calibration file (io/formats/tumble_file.hpp).

#include "auvgrav/io/formats/binary.hpp"
#include "auvgrav/io/formats/tumble_file.hpp"
#include "auvgrav/models/conventions.hpp"
#include "auvgrav/tumble/tumble_fit.hpp"
#include "cli/args.hpp"
#include "cli/commands.hpp"

#include <cmath>
#include <iostream>
#include <limits>
#include <optional>

namespace auvgrav::cli {

void add_calibrate(CLI::App& app, Context& ctx) {
  auto* cal = app.add_subcommand("calibrate", "Calibrate the sensor itself (multi-position tumble in 1 G)");
  cal->require_subcommand(1);
  struct Opts {
    std::vector<std::string> triax;
    std::string out;
    double lat_deg = 0, lon_deg = 0, height_m = 0;
    std::optional<double> g_mgal, t_ref_degC, settle_s;
    double g_sigma_mgal = 0;
    double iir_corner_hz = 0.16, min_dwell_s = 60, motion_threshold = 1e-4;
    double thermal_sigma = 2.0, drift_sigma = 1.0;
    bool no_tide = false;
  };
  auto o = std::make_shared<Opts>();
  auto* sub = cal->add_subcommand(
      "tumble",
      "Fit bias, scale and non-orthogonality per axis (with thermal and drift) to the static positions of a tumble "
      "in 1 G; write a tumble calibration JSON with covariance");
  sub->add_option("--triax", o->triax, "Triax log(s) of the tumble (CSV or AUVGRAV1 binary)")->required()->check(CLI::ExistingFile);
  sub->add_option("--lat-deg", o->lat_deg, "Site latitude, degrees")->required()->check(latitude_deg());
  sub->add_option("--lon-deg", o->lon_deg, "Site longitude, degrees (for the tide)")->required()->check(finite());
  sub->add_option("--height-m", o->height_m, "Site ellipsoidal height, m")->capture_default_str()->check(finite());
  sub->add_option("--g-mgal", o->g_mgal,
                  "Absolute gravity at the sensor, tide-free, mGal (default: WGS84 normal gravity at the site)")
      ->check(finite());
  sub->add_option("--g-sigma-mgal", o->g_sigma_mgal, "1 sigma of the site gravity, mGal (a common scale-factor error)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--iir-corner-hz", o->iir_corner_hz, "The electronics' 5-stage IIR corner (settling skipped after each rotation); 0 = none")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--settle-s", o->settle_s, "Time skipped after each rotation, s (default: the IIR's settling to 1e-10)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--min-dwell-s", o->min_dwell_s, "Shortest usable static position, s")->capture_default_str()->check(CLI::PositiveNumber);
  sub->add_option("--motion-threshold-mps2-per-s", o->motion_threshold, "Sample-to-sample change that counts as motion")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  sub->add_option("--t-ref-degC", o->t_ref_degC, "Reference temperature of the biases (default: the positions' mean)")->check(finite());
  sub->add_option("--thermal-prior-sigma-mgal-per-K", o->thermal_sigma, "Prior 1 sigma of each axis's thermal coefficient (prior value 0)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  sub->add_option("--drift-prior-sigma-mgal-per-day", o->drift_sigma, "Prior 1 sigma of each axis's drift rate (prior value 0)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  sub->add_flag("--no-tide", o->no_tide, "Do not add the solid-earth tide to the reference gravity");
  sub->add_option("--out", o->out, "Tumble calibration file to write (JSON)")->required();
  add_json_flag(*sub, ctx.json);
  sub->callback([o, &ctx] {
    std::vector<TriaxSample> samples;
    {
      auto src = io::open_triax(o->triax);
      TriaxSample s;
      while (src->next(s)) samples.push_back(s);
      if (samples.empty()) throw std::runtime_error("--triax: no usable triax samples");
    }
    tumble::DetectOptions d;
    d.iir_corner_hz = o->iir_corner_hz;
    d.min_dwell_s = o->min_dwell_s;
    d.motion_threshold_mps2_per_s = o->motion_threshold;
    if (o->settle_s) d.settle_s = *o->settle_s;
    const auto positions = tumble::detect_positions(samples, d);
    tumble::TumbleFitOptions f;
    f.site.lat_deg = o->lat_deg;
    f.site.lon_deg = o->lon_deg;
    f.site.height_m = o->height_m;
    if (o->g_mgal) f.site.g_mps2 = mps2_from_mgal(*o->g_mgal);
    f.site.g_sigma_mps2 = mps2_from_mgal(o->g_sigma_mgal);
    f.site.tide = !o->no_tide;
    if (o->t_ref_degC) f.t_ref_degC = *o->t_ref_degC;
    f.thermal_prior_sigma_mps2_per_K = mps2_from_mgal(o->thermal_sigma);
    f.drift_prior_sigma_mps2_per_day = mps2_from_mgal(o->drift_sigma);
    const tumble::TumbleCalibration c = tumble::fit_tumble(positions, f);
    io::write_tumble_calibration(c, o->out);
    for (const auto& w : c.warnings) std::cerr << "auvgrav calibrate tumble: warning: " << w << "\n";
    Report& r = ctx.report;
    r.add("n_samples", static_cast<double>(samples.size()));
    r.add("n_positions", c.n_positions);
    r.add("n_directions", c.n_directions);
    r.add("g_reference_mgal", mgal_from_mps2(c.g_reference_mps2), "mGal");
    r.add("g_source", c.g_source);
    r.add("t_ref_degC", c.t_ref_degC, "degC");
    const char* ax[3] = {"x", "y", "z"};
    const char* al[3] = {"yx", "zx", "zy"};
    for (int i = 0; i < 3; ++i) {
      r.add(std::string("bias_") + ax[i] + "_mgal", mgal_from_mps2(c.model.bias_mps2[i]), "mGal");
      r.add(std::string("bias_") + ax[i] + "_sigma_mgal", mgal_from_mps2(std::sqrt(c.covariance(i, i))), "mGal");
    }
    for (int i = 0; i < 3; ++i) {
      r.add(std::string("scale_") + ax[i] + "_ppm", c.model.scale[i] * 1e6, "ppm");
      r.add(std::string("scale_") + ax[i] + "_sigma_ppm", std::sqrt(c.covariance(3 + i, 3 + i)) * 1e6, "ppm");
    }
    for (int i = 0; i < 3; ++i) {
      r.add(std::string("alpha_") + al[i] + "_urad", c.model.alpha[i] * 1e6, "urad");
      r.add(std::string("alpha_") + al[i] + "_sigma_urad", std::sqrt(c.covariance(6 + i, 6 + i)) * 1e6, "urad");
    }
    for (int i = 0; i < 3; ++i) {
      r.add(std::string("thermal_") + ax[i] + "_mgal_per_K", mgal_from_mps2(c.thermal_mps2_per_K[i]), "mGal/K");
      r.add(std::string("source_thermal_") + ax[i], c.source[static_cast<std::size_t>(9 + i)]);
    }
    for (int i = 0; i < 3; ++i) {
      r.add(std::string("drift_") + ax[i] + "_mgal_per_day", mgal_from_mps2(c.drift_mps2_per_day[i]), "mGal/day");
      r.add(std::string("source_drift_") + ax[i], c.source[static_cast<std::size_t>(12 + i)]);
    }
    r.add("residual_rms_mgal", mgal_from_mps2(c.residual_rms_mps2), "mGal");
    r.add("chi2_per_dof", c.chi2_per_dof);
    r.add("n_downweighted", c.n_downweighted);
    r.add("out", o->out);
  });
}

}  // namespace auvgrav::cli
