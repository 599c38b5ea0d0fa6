// auvgrav — strap-down gravimetry for AUVs. Command-line entry point.
// Exit codes: 0 success, 1 runtime failure (I/O, a check that failed), 2 bad usage or configuration
// (the message names the argument, or the file, line and key).

#include "auvgrav/io/config/scenario_file.hpp"
#include "cli/args.hpp"
#include "cli/commands.hpp"

#include <CLI/CLI.hpp>

#include <exception>
#include <iostream>

int main(int argc, char** argv) {
  using namespace auvgrav::cli;
  CLI::App app{"auvgrav " AUVGRAV_VERSION " — strap-down gravimetry for autonomous underwater vehicles", "auvgrav"};
  app.set_version_flag("--version", "auvgrav " AUVGRAV_VERSION);
  app.require_subcommand(1);

  Context ctx;
  auto* calc = app.add_subcommand("calc", "Evaluate one physical model (GeographicLib-style tools)");
  calc->require_subcommand(1);
  add_calc_normal_gravity(*calc, ctx);
  add_calc_eotvos(*calc, ctx);
  add_calc_tide(*calc, ctx);
  add_calc_tilt(*calc, ctx);
  add_calc_level(*calc, ctx);
  add_calc_rotation(*calc, ctx);
  add_calc_prism(*calc, ctx);
  add_simulate(app, ctx);
  add_process(app, ctx);
  add_fit(app, ctx);
  add_calibrate(app, ctx);
  add_evaluate(app, ctx);
  add_convert(app, ctx);
  add_scenario(app, ctx);
  add_live(app, ctx);
  add_replay(app, ctx);
  add_bench(app, ctx);
  add_config(app, ctx);
  add_psd(app, ctx);
  add_report(app, ctx);
  add_crossovers(app, ctx);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "auvgrav: " << e.what() << "\n";
    return 2;
  } catch (const UsageError& e) {
    std::cerr << "auvgrav: " << e.what() << "\n";
    return 2;
  } catch (const auvgrav::io::ScenarioError& e) {  // a bad scenario/config file: the user's input
    std::cerr << "auvgrav: " << e.what() << "\n";
    return 2;
  } catch (const std::invalid_argument& e) {
    std::cerr << "auvgrav: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "auvgrav: error: " << e.what() << "\n";
    return 1;
  }
  ctx.report.print(std::cout, ctx.json);
  return ctx.exit_code;
}
