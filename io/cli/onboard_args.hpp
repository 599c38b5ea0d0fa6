#pragma once
/// @file onboard_args.hpp
/// What `auvgrav live` and `auvgrav replay` share: their options, the io::OnboardConfig they make, and the
/// report keys of the tie recalibration. The node itself is io/onboard/include/auvgrav/io/onboard/onboard_node.hpp.

#include "auvgrav/io/onboard/onboard_node.hpp"
#include "cli/report.hpp"

#include <CLI/CLI.hpp>

#include <string>

namespace auvgrav::cli {

/// The DDS options of every command that creates a participant (live, simulate --publish).
struct DdsOpts {
  int domain_id = 0;
  std::string transport = "default";
  std::string security;             // --security DIR: a role folder of tools/make-dds-pki.sh
  std::string profiles_file;        // --dds-profile FILE: Fast DDS XML profiles
  std::string participant_profile;  // --dds-participant-profile NAME
};

/// --domain-id, --transport, --security, --dds-profile, --dds-participant-profile.
void add_dds_options(CLI::App& sub, DdsOpts& o);
/// The participant's configuration from the options (security files from the --security folder, named
/// in the message when one is missing).
io::DdsConfig dds_config(const DdsOpts& o, const std::string& participant_name);

struct OnboardOpts {
  std::string config, calibration, out, record;
  std::string ties;  // --ties: the mission's tie file; b0 re-estimated at each tie (io/live_tie.hpp)
  double tie_b1_change_mgal_per_day = io::kDefaultB1ChangeMgalPerDay;
  DdsOpts dds;
  double idle_exit_s = 0;
  double max_duration_s = 0;
  bool resume = false;
  double checkpoint_s = 1;
  bool volatile_inputs = false;
  std::string sync = "full";
  std::string tumble;  // --tumble: a tumble calibration applied to every triax sample (io/formats/tumble_file.hpp)
  double tumble_change_mgal = 1.0;
};

/// --tumble, --tumble-change-mgal (as `process`).
void add_tumble_options(CLI::App& sub, OnboardOpts& o);

/// --ties, --tie-b1-change-mgal-per-day.
void add_tie_options(CLI::App& sub, OnboardOpts& o);
/// add_dds_options(sub, o.dds).
void add_dds_options(CLI::App& sub, OnboardOpts& o);

/// The node's configuration from the options: --config (or the defaults), --calibration (or the config's
/// calibration.prior_file, or none), the ties, the output folder, and for live the recording, DDS and run options.
io::OnboardConfig onboard_config(const OnboardOpts& o, const std::string& participant_name);

/// The --json keys of the tie recalibration: tie<i>_b0_before_mgal … per used tie, ties_used,
/// calibration_provisional_to_end.
void add_tie_report(Report& report, const io::LiveTieCalibration& tie);

}  // namespace auvgrav::cli
