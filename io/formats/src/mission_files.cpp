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
  triax_.time(s.t_ns).num(s.ax_mps2).num(s.ay_mps2).num(s.az_mps2).num(s.v_mps2).num(s.temp_degC).integer(s.seq).integer(
      s.status);
  triax_.end_row();
  truth_.time(t.t_ns).num(t.lat_deg).num(t.lon_deg).num(t.depth_m);
  truth_.num(mgal_from_mps2(t.g_true_mps2)).num(mgal_from_mps2(t.gamma_depth_mps2)).num(mgal_from_mps2(t.anomaly_mps2));
  truth_.num(mgal_from_mps2(t.tide_mps2)).num(t.f_true_mps2);
  truth_.num(mgal_from_mps2(t.bias_mps2)).num(mgal_from_mps2(t.scale_mps2)).num(mgal_from_mps2(t.misalignment_mps2));
  truth_.num(mgal_from_mps2(t.drift_mps2)).num(mgal_from_mps2(t.thermal_mps2)).num(mgal_from_mps2(t.noise_mps2));
  truth_.num(t.temp_degC).num(t.v_east_mps).num(t.v_north_mps).num(t.v_up_mps);
  truth_.num(t.heading_deg).num(t.pitch_deg).num(t.roll_deg).integer(t.line_id).integer(t.clipped ? 1 : 0);
  truth_.end_row();
}

void MissionCsvWriter::on_nav(const NavSample& s) {
  nav_.time(s.t_ns).num(s.lat_deg).num(s.lon_deg).num(s.depth_m).num(s.v_east_mps).num(s.v_north_mps).num(s.v_up_mps);
  nav_.num(s.heading_deg).num(s.pitch_deg).num(s.roll_deg);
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
