// Options and report keys shared by `auvgrav live` and `auvgrav replay` (onboard_args.hpp).
#include "cli/onboard_args.hpp"

#include "auvgrav/io/formats/calibration_file.hpp"
#include "auvgrav/io/formats/tumble_file.hpp"
#include "auvgrav/io/config/process_config.hpp"
#include "auvgrav/models/conventions.hpp"

namespace auvgrav::cli {

void add_tie_options(CLI::App& sub, OnboardOpts& o) {
  sub.add_option("--ties", o.ties,
                 "The mission's ties (ties.csv: t_start, t_end, position, g_mgal, sigma_mgal): at the end of each tie "
                 "window b0 of the calibration is re-estimated there; outputs before are flagged calibration "
                 "provisional (256)")
      ->check(CLI::ExistingFile);
  sub.add_option("--tie-b1-change-mgal-per-day", o.tie_b1_change_mgal_per_day,
                 "With --ties: 1-sigma change of the drift rate b1 between the bench and the mission (added to the "
                 "b1 variance)")
      ->check(CLI::Range(0.0, 1.0e3))
      ->capture_default_str();
}

void add_tumble_options(CLI::App& sub, OnboardOpts& o) {
  sub.add_option("--tumble", o.tumble,
                 "Tumble calibration (JSON from `auvgrav calibrate tumble`): raw -> aligned axes, bias and scale "
                 "removed on every triax sample; its X/Y bias sigma replaces noise.horizontal_bias_mps2")
      ->check(CLI::ExistingFile);
  sub.add_option("--tumble-change-mgal", o.tumble_change_mgal,
                 "With --tumble: assumed 1-sigma change of the X/Y biases since the tumble (added to its sigma)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
}

void add_dds_options(CLI::App& sub, DdsOpts& o) {
  sub.add_option("--domain-id", o.domain_id, "DDS domain id (used even when an XML profile sets another)")
      ->check(CLI::Range(0, 232))
      ->capture_default_str();
  sub.add_option("--transport", o.transport,
                 "DDS transport: default (the XML profile's, else shared memory + UDP), shm, udp-loopback, udp")
      ->check(CLI::IsMember({"default", "shm", "udp-loopback", "udp"}))
      ->capture_default_str();
  sub.add_option("--security", o.security,
                 "DDS-Security (PKI-DH authentication, signed governance + permissions, AES-GCM): a role folder "
                 "made by tools/make-dds-pki.sh (identity_ca.pem, cert.pem, key.pem, permissions_ca.pem, "
                 "governance.p7s, permissions.p7s); replaces an XML profile's dds.sec.* properties")
      ->check(CLI::ExistingDirectory);
  sub.add_option("--dds-profile", o.profiles_file,
                 "Fast DDS XML profiles file (as FASTRTPS_DEFAULT_PROFILES_FILE, loaded after it): the participant "
                 "starts from its default participant profile; --transport and --security override it")
      ->check(CLI::ExistingFile);
  sub.add_option("--dds-participant-profile", o.participant_profile,
                 "Use this participant profile (profile_name) of the XML profiles instead of the default one");
}

void add_dds_options(CLI::App& sub, OnboardOpts& o) { add_dds_options(sub, o.dds); }

io::DdsConfig dds_config(const DdsOpts& o, const std::string& participant_name) {
  io::DdsConfig c;
  c.domain_id = o.domain_id;
  c.participant_name = participant_name;
  if (o.transport == "shm") c.transport = io::DdsConfig::Transport::kShm;
  else if (o.transport == "udp-loopback") c.transport = io::DdsConfig::Transport::kUdpLoopback;
  else if (o.transport == "udp") c.transport = io::DdsConfig::Transport::kUdp;
  if (!o.security.empty()) c.security = io::DdsSecurity::from_dir(o.security);
  c.profiles_file = o.profiles_file;
  c.participant_profile = o.participant_profile;
  return c;
}

io::OnboardConfig onboard_config(const OnboardOpts& o, const std::string& participant_name) {
  io::OnboardConfig c;
  c.process = o.config.empty() ? io::ProcessConfig{} : io::load_process_config(o.config);
  const std::string cal = !o.calibration.empty() ? o.calibration : c.process.calibration.prior_file;
  c.calibration = cal.empty() ? drift::CalibrationModel::none() : io::read_calibration(cal);
  if (!o.tumble.empty())
    io::apply_tumble_calibration(c.process.engine, io::read_tumble_calibration(o.tumble),
                                 mps2_from_mgal(o.tumble_change_mgal));
  c.ties_file = o.ties;
  c.tie_b1_change_mgal_per_day = o.tie_b1_change_mgal_per_day;
  c.out_dir = o.out;
  c.recording_dir = o.record;
  c.dds = dds_config(o.dds, participant_name);
  c.durable_inputs = !o.volatile_inputs;
  c.resume = o.resume;
  c.checkpoint_s = o.checkpoint_s;
  c.sync_full = o.sync == "full";
  c.idle_exit_s = o.idle_exit_s;
  c.max_duration_s = o.max_duration_s;
  return c;
}

void add_tie_report(Report& report, const io::LiveTieCalibration& tie) {
  int used = 0;
  for (std::size_t i = 0; i < tie.ties().size(); ++i) {
    const auto& u = tie.ties()[i];
    if (!u.used) continue;
    ++used;
    const std::string k = "tie" + std::to_string(i + 1);
    report.add(k + "_b0_before_mgal", mgal_from_mps2(u.b0_before_mps2), "mGal");
    report.add(k + "_b0_before_sigma_mgal", mgal_from_mps2(u.b0_before_sigma_mps2), "mGal");
    report.add(k + "_b0_after_mgal", mgal_from_mps2(u.b0_after_mps2), "mGal");
    report.add(k + "_b0_after_sigma_mgal", mgal_from_mps2(u.b0_after_sigma_mps2), "mGal");
    report.add(k + "_epochs", static_cast<double>(u.epochs));
  }
  report.add("ties_used", static_cast<double>(used));
  report.add("calibration_provisional_to_end", tie.updated() ? 0.0 : 1.0);
}

}  // namespace auvgrav::cli
