// auvgrav live — the onboard node (io/onboard/include/auvgrav/io/onboard/onboard_node.hpp) from the command line: subscribes
// to rt/auvgrav/triax + rt/auvgrav/nav, runs the engine's causal path, publishes rt/auvgrav/gravity (every
// output) and rt/auvgrav/status (1 Hz), writes the track files as it goes and records every received input
// sample (rosbag2 SQLite3 layout) before processing it; --resume continues an interrupted run. This file is
// the options, SIGINT/SIGTERM (a stop request to the node) and the report.

#include "auvgrav/io/onboard/onboard_node.hpp"
#include "cli/args.hpp"
#include "cli/commands.hpp"
#include "cli/onboard_args.hpp"

#include <csignal>
#include <cstdio>
#include <memory>

namespace auvgrav::cli {
namespace {

io::StopToken g_stop;
extern "C" void on_signal(int) { g_stop.request_stop(); }

void report_live(Report& report, const io::OnboardSummary& s) {
  if (s.ties) add_tie_report(report, *s.ties);
  report.add("out", s.out_dir);
  report.add("recording", s.recording_dir);
  report.add("triax_received", static_cast<double>(s.triax.received));
  report.add("nav_received", static_cast<double>(s.nav.received));
  report.add("triax_lost", static_cast<double>(s.triax_loss.missing));
  report.add("nav_lost", static_cast<double>(s.nav_loss.missing));
  report.add("triax_lost_fraction", s.triax_loss.missing_fraction);
  report.add("nav_lost_fraction", s.nav_loss.missing_fraction);
  report.add("triax_duplicates", static_cast<double>(s.triax_loss.duplicates));
  report.add("nav_duplicates", static_cast<double>(s.nav_loss.duplicates));
  report.add("triax_gap_events", static_cast<double>(s.triax_loss.gap_events));
  report.add("nav_gap_events", static_cast<double>(s.nav_loss.gap_events));
  report.add("triax_dds_sample_lost", static_cast<double>(s.triax.lost));
  report.add("nav_dds_sample_lost", static_cast<double>(s.nav.lost));
  report.add("max_triax_publishers", static_cast<double>(s.triax.max_publishers));
  report.add("triax_incompatible_writers", static_cast<double>(s.triax.incompatible_writers));
  report.add("nav_incompatible_writers", static_cast<double>(s.nav.incompatible_writers));
  report.add("triax_used", static_cast<double>(s.counters.triax_used));
  report.add("outputs", static_cast<double>(s.outputs));
  report.add("filter_delay_s", s.filter_delay_s, "s");
  report.add("latency_count", static_cast<double>(s.latency.count));
  report.add("latency_p50_s", s.latency.p50_s, "s");
  report.add("latency_p99_s", s.latency.p99_s, "s");
  report.add("latency_max_s", s.latency.max_s, "s");
  report.add("latency_epochs_at_stop", static_cast<double>(s.latency_epochs_at_stop));
  report.add("output_latency_count", static_cast<double>(s.output_latency.count));
  report.add("output_latency_p50_s", s.output_latency.p50_s, "s");
  report.add("output_latency_p99_s", s.output_latency.p99_s, "s");
  const std::pair<const char*, const io::LatencySummary*> parts[] = {
      {"transport", &s.transport_latency}, {"nav_wait", &s.nav_wait_latency},
      {"queue", &s.queue_latency},         {"engine", &s.engine_latency},
      {"all_but_nav_wait", &s.all_but_nav_wait_latency}, {"record_call", &s.record_call}};
  for (const auto& [name, l] : parts) {
    report.add(std::string("latency_") + name + "_p50_s", l->p50_s, "s");
    report.add(std::string("latency_") + name + "_p99_s", l->p99_s, "s");
    report.add(std::string("latency_") + name + "_max_s", l->max_s, "s");
  }
  report.add("latency_note", std::string(io::kOnboardLatencyNote));
  report.add("elapsed_s", s.elapsed_s, "s");
  report.add("triax_samples_per_s", s.elapsed_s > 0 ? static_cast<double>(s.counters.triax_in) / s.elapsed_s : 0.0);
  report.add("checkpoints", static_cast<double>(s.checkpoints));
  report.add("checkpoint_mean_s", s.checkpoint_mean_s, "s");
  report.add("checkpoint_max_s", s.checkpoint_max_s, "s");
  report.add("checkpoint_write_mean_s", s.checkpoint_write_mean_s, "s");
  report.add("checkpoint_write_max_s", s.checkpoint_write_max_s, "s");
  report.add("checkpoints_superseded", static_cast<double>(s.checkpoints_superseded));
  if (s.resume) {
    const io::ResumeSummary& r = *s.resume;
    report.add("resumed", 1.0);
    report.add("replayed_inputs", static_cast<double>(r.replayed_inputs));
    report.add("replayed_outputs", static_cast<double>(r.replayed_outputs));
    report.add("replay_s", r.replay_s, "s");
    report.add("triax_backlog_duplicates", static_cast<double>(r.triax_backlog_duplicates));
    report.add("nav_backlog_duplicates", static_cast<double>(r.nav_backlog_duplicates));
    report.add("triax_unrecovered", static_cast<double>(r.triax_unrecovered));
    report.add("nav_unrecovered_estimate", static_cast<double>(r.nav_unrecovered_estimate));
  }
}

}  // namespace

void add_live(CLI::App& app, Context& ctx) {
  auto o = std::make_shared<OnboardOpts>();
  auto* sub = app.add_subcommand("live", "Onboard: subscribe to triax + nav over DDS, publish gravity and status, record");
  sub->add_option("--config", o->config, "Processing configuration (YAML, as `process --config`); the filter is causal")
      ->check(CLI::ExistingFile);
  sub->add_option("--calibration", o->calibration, "Calibration (JSON from `auvgrav fit`) applied to the stream")
      ->check(CLI::ExistingFile);
  sub->add_option("--out", o->out, "Folder for the track files (anomaly.csv/.geojson/.m77t) and summary.json")->required();
  add_tie_options(*sub, *o);
  add_tumble_options(*sub, *o);
  sub->add_option("--record", o->record, "Recording folder (rosbag2 SQLite3); default OUT/recording");
  add_dds_options(*sub, *o);
  sub->add_option("--idle-exit-s", o->idle_exit_s,
                  "Stop when no input arrived for this long after the publishers left (0 = run until SIGINT)")
      ->check(finite());
  sub->add_option("--max-duration-s", o->max_duration_s, "Stop after this long (0 = no limit)")->check(finite());
  sub->add_flag("--resume", o->resume,
                "Continue an interrupted run in OUT: check OUT/checkpoint.json against the configuration and the "
                "recording, append to the recording and the track files, rebuild the engine state by replaying "
                "the recording, then go on live (without it, a folder holding a checkpoint is refused)");
  sub->add_option("--checkpoint-s", o->checkpoint_s,
                  "Write OUT/checkpoint.json (recording committed, track files flushed) at most this often, s")
      ->check(CLI::Range(0.05, 3600.0))
      ->capture_default_str();
  sub->add_flag("--volatile-inputs", o->volatile_inputs,
                "Subscribe to triax/nav VOLATILE (to match third-party VOLATILE writers); the default "
                "TRANSIENT_LOCAL receives the publishers' history on a restart");
  sub->add_option("--sync", o->sync,
                  "full: before each checkpoint the recording and the track files are fsync'ed, then the "
                  "checkpoint (off the live loop), so a power loss cannot leave a checkpoint ahead of them; "
                  "normal: nothing is fsync'ed, safe against a process crash only")
      ->check(CLI::IsMember({"full", "normal"}))
      ->capture_default_str();
  // Loss and the exit code (README, "Loss accounting"): every lost sample is counted and warned about; a
  // run that lost more than this fraction of either input stream exits 1 (its files are complete and the
  // outputs at the gaps flagged, but the track is not what the vehicle measured).
  auto max_lost = std::make_shared<double>(0.05);
  sub->add_option("--max-lost-fraction", *max_lost,
                  "Exit 1 when more than this fraction of the triax or nav samples never arrived (0..1; the "
                  "files are still written, the loss counted and warned about)")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  add_json_flag(*sub, ctx.json);
  sub->callback([o, max_lost, &ctx] {
    io::OnboardNode node(onboard_config(*o, "auvgrav-live"));
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    const io::OnboardSummary s = node.run(g_stop);
    report_live(ctx.report, s);
    for (const auto& w : s.warnings) {
      std::fprintf(stderr, "auvgrav live: warning: %s\n", w.c_str());
      ctx.report.add("warning", w);
    }
    for (const auto* l : {&s.triax_loss, &s.nav_loss}) {
      if (l->missing_fraction > *max_lost) {
        std::fprintf(stderr,
                     "auvgrav live: ERROR: %.3g %% of the %s samples never arrived (%llu of %llu; "
                     "--max-lost-fraction %.3g): exit 1\n",
                     100 * l->missing_fraction, l == &s.triax_loss ? "triax" : "nav",
                     static_cast<unsigned long long>(l->missing),
                     static_cast<unsigned long long>(l->missing + l->recorded), *max_lost);
        ctx.exit_code = 1;
      }
    }
  });
}

}  // namespace auvgrav::cli
