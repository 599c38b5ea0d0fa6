// auvgrav report — one self-contained HTML QC report of a processed mission (io/report/html_report.hpp).
// (cli/report.hpp is something else: the key/value printer every command's stdout goes through.)

#include "auvgrav/io/report/html_report.hpp"
#include "cli/args.hpp"
#include "cli/commands.hpp"

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace auvgrav::cli {

void add_report(CLI::App& app, Context& ctx) {
  auto o = std::make_shared<io::HtmlReportOptions>();
  auto* sub = app.add_subcommand("report", "Self-contained HTML QC report of a processed mission (opens offline in a browser)");
  sub->add_option("dir", o->dir, "Output folder of process, live or scenario run")->required()->check(CLI::ExistingDirectory);
  sub->add_option("--out", o->out, "HTML file to write (default DIR/report.html)");
  sub->add_option("--truth", o->truth, "truth.csv for the evaluation section (scenario run folders: found in sim/)")
      ->check(CLI::ExistingFile);
  sub->add_option("--triax", o->triax, "Triax file(s) for the PSD (default: summary.json's inputs)")->check(CLI::ExistingFile);
  sub->add_option("--config", o->config, "Configuration file(s) to show (the folder's *.yaml are always shown)")
      ->check(CLI::ExistingFile);
  sub->add_option("--prior", o->prior, "The prior (bench) calibration.json to show (default: DIR/prior/calibration.json)")
      ->check(CLI::ExistingFile);
  sub->add_option("--crossovers", o->crossovers, "crossovers.csv of auvgrav crossovers, or its folder (default: DIR, DIR/crossovers)")
      ->check(CLI::ExistingPath);
  sub->add_option("--title", o->title, "Title (default: the folder's name)");
  sub->add_option("--max-points", o->max_points, "Display points per series; longer series keep min/max per bucket")
      ->check(CLI::Range(static_cast<std::size_t>(100), static_cast<std::size_t>(10000000)));
  add_json_flag(*sub, ctx.json);
  sub->callback([o, &ctx] {
    if (!o->out.empty()) {
      const auto parent = std::filesystem::path(o->out).parent_path();
      if (!parent.empty() && !std::filesystem::is_directory(parent)) throw UsageError("--out '" + o->out + "': folder does not exist");
    }
    const io::HtmlReportResult r = io::write_html_report(*o);
    Report& rep = ctx.report;
    rep.add("out", r.out);
    rep.add("bytes", static_cast<double>(r.bytes), "B");
    std::string s;
    for (const auto& x : r.sections) s += (s.empty() ? "" : " ") + x;
    rep.add("sections", s);
    rep.add("track_points", static_cast<double>(r.track_points));
    rep.add("displayed_points", static_cast<double>(r.displayed_points));
    for (std::size_t i = 0; i < r.missing.size(); ++i) rep.add("missing_" + std::to_string(i + 1), r.missing[i]);
    for (std::size_t i = 0; i < r.warnings.size(); ++i) rep.add("warning_" + std::to_string(i + 1), r.warnings[i]);
  });
}

}  // namespace auvgrav::cli
