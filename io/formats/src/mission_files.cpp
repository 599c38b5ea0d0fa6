#include "auvgrav/io/formats/mission_files.hpp"

#include "auvgrav/models/conventions.hpp"

#include <filesystem>
#include <stdexcept>

namespace auvgrav::io {
namespace {
std::string prepare(const std::string& dir, const char* name) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create output folder '" + dir + "': " + ec.message());
  return (std::filesystem::path(dir) / name).string();
}
}  // namespace

MissionCsvWriter::MissionCsvWriter(const std::string& dir, std::function<void(double)> progress)
    : triax_file_(prepare(dir, "triax.csv")),
      nav_file_(prepare(dir, "nav.csv")),
      ties_file_(prepare(dir, "ties.csv")),
      truth_file_(prepare(dir, "truth.csv")),
      triax_(triax_file_.path(), kTriaxHeader),
      nav_(nav_file_.path(), kNavHeader),
      ties_(ties_file_.path(), kTiesHeader),
      truth_(truth_file_.path(), kTruthHeader),
      progress_(std::move(progress)) {}

void MissionCsvWriter::on_triax(const TriaxSample& s, const scenarios::TruthSample& t) {
  triax_.time(s.t_ns).nums({s.ax_mps2, s.ay_mps2, s.az_mps2, s.v_mps2, s.temp_degC}).integer(s.seq).integer(s.status);
  triax_.end_row();
  truth_.time(t.t_ns).nums({t.lat_deg, t.lon_deg, t.depth_m, mgal_from_mps2(t.g_true_mps2),
                            mgal_from_mps2(t.gamma_depth_mps2), mgal_from_mps2(t.anomaly_mps2),
                            mgal_from_mps2(t.tide_mps2), t.f_true_mps2, mgal_from_mps2(t.bias_mps2),
                            mgal_from_mps2(t.scale_mps2), mgal_from_mps2(t.misalignment_mps2),
                            mgal_from_mps2(t.drift_mps2), mgal_from_mps2(t.thermal_mps2),
                            mgal_from_mps2(t.noise_mps2), t.temp_degC, t.v_east_mps, t.v_north_mps, t.v_up_mps,
                            t.heading_deg, t.pitch_deg, t.roll_deg});
  truth_.integer(t.line_id).integer(t.clipped ? 1 : 0);
  truth_.end_row();
}

void MissionCsvWriter::on_nav(const NavSample& s) {
  nav_.time(s.t_ns).nums({s.lat_deg, s.lon_deg, s.depth_m, s.v_east_mps, s.v_north_mps, s.v_up_mps, s.heading_deg,
                          s.pitch_deg, s.roll_deg});
  nav_.end_row();
}

void MissionCsvWriter::on_tie(const GravityTie& t) {
  ties_.time(t.t_start_ns).time(t.t_end_ns).num(t.lat_deg).num(t.lon_deg).num(t.depth_m);
  ties_.num(mgal_from_mps2(t.g_mps2)).num(mgal_from_mps2(t.sigma_mps2));
  ties_.end_row();
}

void MissionCsvWriter::on_progress(double fraction) {
  if (progress_) progress_(fraction);
}

void MissionCsvWriter::close() {
  triax_.close();
  nav_.close();
  ties_.close();
  truth_.close();
  // The truth last: a folder with truth.csv holds a whole simulated mission.
  for (StagedFile* f : {&triax_file_, &nav_file_, &ties_file_, &truth_file_}) f->commit();
}

}  // namespace auvgrav::io
