// auvgrav replay — feeds a recording's inputs, in the order live consumed them, through the same causal
// path (io::replay_recording, onboard_node.hpp): the track it writes is identical to live's, bit for bit.

#include "auvgrav/io/onboard/onboard_node.hpp"
#include "cli/args.hpp"
#include "cli/commands.hpp"
#include "cli/onboard_args.hpp"

#include <cstdio>
#include <memory>

namespace auvgrav::cli {

void add_replay(CLI::App& app, Context& ctx) {
  auto o = std::make_shared<OnboardOpts>();
  auto rec = std::make_shared<std::string>();
  auto* sub = app.add_subcommand("replay", "Re-run the live causal path on a recording: the same track, bit for bit");
  sub->add_option("--record", *rec, "Recording folder written by `auvgrav live`")->required()->check(CLI::ExistingDirectory);
  sub->add_option("--config", o->config, "The processing configuration live used")->check(CLI::ExistingFile);
  sub->add_option("--calibration", o->calibration, "The calibration live used")->check(CLI::ExistingFile);
  sub->add_option("--out", o->out, "Output folder")->required();
  add_tie_options(*sub, *o);
  add_tumble_options(*sub, *o);
  add_json_flag(*sub, ctx.json);
  sub->callback([o, rec, &ctx] {
    const io::ReplaySummary s = io::replay_recording(onboard_config(*o, "auvgrav-replay"), *rec);
    if (s.ties) add_tie_report(ctx.report, *s.ties);
    ctx.report.add("out", s.out_dir);
    ctx.report.add("inputs", static_cast<double>(s.inputs));
    ctx.report.add("outputs", static_cast<double>(s.outputs));
    ctx.report.add("elapsed_s", s.elapsed_s, "s");
    ctx.report.add("input_samples_per_s", s.elapsed_s > 0 ? static_cast<double>(s.inputs) / s.elapsed_s : 0.0);
    for (const auto& w : s.warnings) {
      std::fprintf(stderr, "auvgrav replay: warning: %s\n", w.c_str());
      ctx.report.add("warning", w);
    }
  });
}

}  // namespace auvgrav::cli
