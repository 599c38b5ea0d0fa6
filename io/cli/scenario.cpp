// auvgrav scenario run SCENARIO.yaml — simulate + process + evaluate, checked against the scenario's bounds.

#include "auvgrav/io/mission/scenario_run.hpp"
#include "cli/args.hpp"
#include "cli/commands.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>

namespace auvgrav::cli {

void add_scenario(CLI::App& app, Context& ctx) {
  auto* scen = app.add_subcommand("scenario", "Scenario tests against known truth");
  scen->require_subcommand(1);
  struct Opts {
    std::string path, out;
    std::vector<std::string> overrides;
    std::string tumble;
    double tumble_change_mgal = 1.0;
    std::optional<std::uint64_t> seed;
    bool budget = false;
  };
  auto o = std::make_shared<Opts>();
  auto* run = scen->add_subcommand("run", "Simulate, process, evaluate; exit 1 if a bound of the scenario fails");
  run->add_option("scenario", o->path, "Scenario file (scenarios/*.yaml)")->required()->check(CLI::ExistingFile);
  run->add_option("--out", o->out, "Working folder (default: out/<scenario name>)");
  run->add_option("--seed", o->seed, "Random seed (overrides the scenario's)");
  run->add_option("--set", o->overrides, "Override a scenario or process value, KEY=VALUE; repeatable");
  run->add_option("--tumble", o->tumble, "Tumble calibration (calibrate tumble) applied to the mission and its prior scenario")
      ->check(CLI::ExistingFile);
  run->add_option("--tumble-change-mgal", o->tumble_change_mgal, "With --tumble: assumed X/Y bias change since the tumble")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  run->add_flag("--budget", o->budget,
                 "Error budget: also run with each error source of the sensor/nav model switched off in turn "
                 "(same seed) and print, per source, the RMS of the track difference and the RMS error without it");
  add_json_flag(*run, ctx.json);
  run->callback([o, &ctx] {
    io::ScenarioRunOptions opt;
    opt.overrides = o->overrides;
    opt.tumble_file = o->tumble;
    opt.tumble_change_mps2 = o->tumble_change_mgal * 1e-5;
    if (o->seed) opt.overrides.push_back("seed=" + std::to_string(*o->seed));
    const bool quiet = ctx.json;
    opt.status = [quiet](const std::string& s) {
      if (!quiet) std::fprintf(stderr, "scenario: %s\n", s.c_str());
    };
    const std::string out = !o->out.empty()
                                ? o->out
                                : (std::filesystem::path("out") / std::filesystem::path(o->path).stem()).string();
    std::optional<io::ScenarioBudgetResult> budget;
    if (o->budget) budget = io::run_scenario_budget(o->path, out, opt);
    const io::ScenarioRunResult r = budget ? budget->all : io::run_scenario(o->path, out, opt);
    auto& rep = ctx.report;
    rep.add("scenario", r.name);
    rep.add("out", r.out_dir);
    rep.add("mode", r.mode);
    rep.add("triax_samples", static_cast<double>(r.triax_samples));
    rep.add("clipped_samples", static_cast<double>(r.clipped_samples));
    rep.add("b1_change_since_bench_mgal_per_day", r.b1_change_since_bench_mgal_per_day);
    rep.add("settling_change_since_bench_mgal", r.settling_change_since_bench_mgal);
    rep.add("outputs", static_cast<double>(r.outputs));
    rep.add("simulate_s", r.simulate_s, "s");
    rep.add("process_s", r.process_s, "s");
    for (const auto& m : r.metrics) {
      rep.add(m.metric, m.value);
      if (std::isfinite(m.min)) rep.add(m.metric + "_min", m.min);
      if (std::isfinite(m.max)) rep.add(m.metric + "_max", m.max);
      rep.add(m.metric + "_pass", m.pass ? "pass" : "FAIL");
    }
    if (budget) add_budget(rep, budget->budget, budget->sources_off);
    rep.add("result", r.all_pass() ? "pass" : "FAIL");
    if (!r.all_pass()) ctx.exit_code = 1;
  });
}

}  // namespace auvgrav::cli
