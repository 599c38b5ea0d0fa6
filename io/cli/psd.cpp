// auvgrav psd — the power spectral density (Welch) of the gravity vector V or any triax axis, from triax
// files, as CSV or JSON (io/report/triax_psd.hpp). What it prints states the method, window, overlap,
// units and the noise floor; the file holds the spectrum.

#include "auvgrav/io/report/triax_psd.hpp"
#include "auvgrav/models/time.hpp"
#include "cli/args.hpp"
#include "cli/commands.hpp"

#include <cmath>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace auvgrav::cli {

void add_psd(CLI::App& app, Context& ctx) {
  struct Opts {
    std::vector<std::string> triax;
    std::string axis = "v", out, from, until, scaling = "density", floor_band;
    std::size_t nperseg = 0;
    long noverlap = -1;
  };
  auto o = std::make_shared<Opts>();
  auto* sub = app.add_subcommand(
      "psd", "Power spectral density (Welch: periodic Hann, 50 % overlap, one-sided, m²/s⁴/Hz) of V or an axis");
  sub->add_option("--triax", o->triax, "Triax file(s): triax.csv or binary, in time order")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("--axis", o->axis, "v (the total gravity vector, default), x, y, z, a comma list, or all");
  sub->add_option("--nperseg", o->nperseg,
                  "Samples per segment (default: auto, the longest of 4096/1024/256/64/16 with >= 8 segments)");
  sub->add_option("--noverlap", o->noverlap, "Overlapping samples (default nperseg/2)");
  sub->add_option("--scaling", o->scaling, "density (m²/s⁴/Hz, default) or spectrum (m²/s⁴)")
      ->check(CLI::IsMember({"density", "spectrum"}));
  sub->add_option("--from", o->from, "Use samples from this time on (ISO 8601 UTC or Unix seconds)");
  sub->add_option("--until", o->until, "Use samples up to this time");
  sub->add_option("--floor-band-hz", o->floor_band, "LO,HI: band of the noise floor (median PSD); default 0.3 fs … 0.45 fs");
  sub->add_option("--out", o->out, "Write the spectrum: F.csv (one row per bin) or F.json (everything)");
  add_json_flag(*sub, ctx.json);
  sub->callback([o, &ctx] {
    io::TriaxPsdOptions opt;
    opt.axes = io::parse_psd_axes(o->axis);  // std::invalid_argument → exit 2, naming the axis
    opt.nperseg = o->nperseg;
    if (o->nperseg == 1) throw UsageError("--nperseg must be at least 2");
    if (o->noverlap < -1) throw UsageError("--noverlap must be >= 0");
    opt.noverlap = o->noverlap;
    opt.scaling = o->scaling == "spectrum" ? engine::PsdScaling::kSpectrum : engine::PsdScaling::kDensity;
    const auto time_of = [](const std::string& text, const char* option) {
      try {
        return io::parse_time_field(text);
      } catch (const std::exception& e) {
        throw UsageError(std::string(option) + " '" + text + "': " + e.what());
      }
    };
    if (!o->from.empty()) opt.from_ns = time_of(o->from, "--from");
    if (!o->until.empty()) opt.until_ns = time_of(o->until, "--until");
    if (!o->floor_band.empty()) {
      const auto b = parse_number_list(o->floor_band, 2, "--floor-band-hz");
      if (!(b[0] >= 0.0 && b[0] < b[1])) throw UsageError("--floor-band-hz: need 0 <= LO < HI");
      opt.floor_lo_hz = b[0];
      opt.floor_hi_hz = b[1];
    }
    std::string ext;
    if (!o->out.empty()) {
      ext = std::filesystem::path(o->out).extension().string();
      if (ext != ".csv" && ext != ".json") throw UsageError("--out '" + o->out + "': give a .csv or .json file name");
    }
    const io::TriaxPsdResult r = io::triax_psd(o->triax, opt);
    if (ext == ".csv") io::write_psd_csv(r, o->out);
    if (ext == ".json") io::write_psd_json(r, o->triax, o->out);

    Report& rep = ctx.report;
    const bool density = r.scaling == engine::PsdScaling::kDensity;
    rep.add("method", std::string("Welch, as scipy.signal.welch"));
    rep.add("window", std::string("hann (periodic)"));
    rep.add("detrend", std::string("constant"));
    rep.add("scaling", std::string(density ? "density, one-sided" : "spectrum, one-sided"));
    rep.add("unit", std::string(density ? "m2/s4/Hz" : "m2/s4"));
    rep.add("db_reference", std::string(density ? "dB re 1 (m/s2)^2/Hz" : "dB re 1 (m/s2)^2"));
    rep.add("fs_hz", r.fs_hz, "Hz");
    rep.add("nperseg", static_cast<double>(r.nperseg));
    rep.add("nperseg_auto", std::string(r.auto_nperseg ? "true" : "false"));
    rep.add("noverlap", static_cast<double>(r.noverlap));
    rep.add("overlap_fraction", static_cast<double>(r.noverlap) / static_cast<double>(r.nperseg));
    rep.add("segment_s", static_cast<double>(r.nperseg) / r.fs_hz, "s");
    rep.add("resolution_hz", r.fs_hz / static_cast<double>(r.nperseg), "Hz");
    rep.add("segments", static_cast<double>(r.segments));
    rep.add("bins", static_cast<double>(r.axes.front().psd.f_hz.size()));
    rep.add("time_first", models::format_iso8601_utc_ns(r.t_first_ns));
    rep.add("time_last", models::format_iso8601_utc_ns(r.t_last_ns));
    rep.add("samples_read", static_cast<double>(r.samples_read));
    rep.add("samples_in_window", static_cast<double>(r.samples_in_window));
    rep.add("samples_in_segments", static_cast<double>(r.samples_in_segments));
    rep.add("breaks_gap", static_cast<double>(r.breaks_gap));
    rep.add("breaks_backward", static_cast<double>(r.breaks_backward));
    rep.add("breaks_clipped", static_cast<double>(r.breaks_clipped));
    rep.add("bad_lines", static_cast<double>(r.reader.bad_total()));
    for (std::size_t i = 0; i < r.reader.messages.size(); ++i) rep.add("bad_line_" + std::to_string(i + 1), r.reader.messages[i]);
    rep.add("noise_floor_band_hz", std::vector<double>{r.floor_lo_hz, r.floor_hi_hz}, "Hz");
    for (const auto& a : r.axes) {
      const std::string n = io::to_string(a.axis);
      rep.add("noise_floor_" + n, a.noise_floor, density ? "m2/s4/Hz" : "m2/s4");
      rep.add("noise_floor_" + n + "_db", io::psd_db(a.noise_floor), "dB");
      if (density) rep.add("noise_floor_" + n + "_asd", std::sqrt(a.noise_floor), "m/s2/rtHz");
      rep.add("rms_" + n, a.rms_mps2, "m/s2");
    }
    if (!o->out.empty()) rep.add("out", o->out);
  });
}

}  // namespace auvgrav::cli
