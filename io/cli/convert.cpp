// auvgrav convert — triax or navigation CSV (csv.hpp) to the AUVGRAV1 binary input format (binary.hpp),
// the fast input path of `auvgrav process` (which tells the formats apart by the file's magic).
// The CSV is read as `process` reads it: bad lines are skipped, counted by reason and the first of them
// reported as "file:line: reason"; the binary file holds exactly the samples `process` would have used,
// bit for bit. A real logger's file is read through an input profile (`--input-profile`, `--column` with a
// scale or unit: README "Real loggers' files"), as `process` reads it with the same options; a plain
// `--column OURS=THEIRS` without a profile only renames (the time column too), as before.

#include "auvgrav/io/config/input_profile_file.hpp"
#include "auvgrav/io/formats/binary.hpp"
#include "auvgrav/io/formats/input_profile.hpp"
#include "auvgrav/io/formats/csv_reader.hpp"
#include "auvgrav/io/formats/staged_file.hpp"
#include "cli/args.hpp"
#include "cli/commands.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace auvgrav::cli {

namespace {

bool plain_rename(const std::string& c) {  // OURS=THEIRS with a bare column name: the rename of old
  const auto eq = c.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == c.size()) return true;  // refused as before
  const std::string ours = c.substr(0, eq);
  if (ours.find(':') != std::string::npos) return false;
  for (const char ch : c.substr(eq + 1))
    if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '.' || ch == '-')) return false;
  return true;
}

// The stream's profile: the --input-profile file (its stream must be the one converted), amended by every
// --column (process's rules, input_profile_file.hpp). The native CSV dialect when only --column is given.
io::InputProfile convert_profile(const std::string& file, const std::vector<std::string>& columns, bool is_triax) {
  const std::string stream = is_triax ? "triax" : "nav";
  io::InputProfile tp, np;
  tp.stream = "triax";
  np.stream = "nav";
  tp.name = np.name = "--column";
  io::InputProfile& p = is_triax ? tp : np;
  if (!file.empty()) {
    io::InputProfile loaded = io::load_input_profile(file);
    if (loaded.stream != stream)
      throw UsageError("--input-profile '" + file + "' is a " + loaded.stream + " profile; this converts --" + stream);
    p = std::move(loaded);
  }
  for (const auto& c : columns) {
    const io::InputProfile other_before = is_triax ? np : tp;
    try {
      io::apply_column_option(c, tp, np);
    } catch (const std::invalid_argument& e) {
      throw UsageError(e.what());
    }
    if ((is_triax ? np : tp).columns.size() != other_before.columns.size() ||
        c.rfind(is_triax ? "nav:" : "triax:", 0) == 0)
      throw UsageError("--column '" + c + "': a " + std::string(is_triax ? "nav" : "triax") + " column; this converts --" + stream);
  }
  try {
    p.validate();
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  return p;
}

}  // namespace

void add_convert(CLI::App& app, Context& ctx) {
  struct Opts {
    std::vector<std::string> triax, nav, columns;
    std::string out, profile;
  };
  auto o = std::make_shared<Opts>();
  auto* sub = app.add_subcommand("convert", "Triax or nav CSV to the AUVGRAV1 binary input format (fast input of process)");
  auto* tr = sub->add_option("--triax", o->triax, "Triax CSV file(s), in time order")->check(CLI::ExistingFile);
  auto* nv = sub->add_option("--nav", o->nav, "Navigation CSV file(s), in time order")->check(CLI::ExistingFile);
  tr->excludes(nv);
  sub->add_option("--input-profile", o->profile,
                 "Input profile (YAML, README \"Real loggers' files\"; e.g. io/formats/profiles/*.yaml) of a real "
                 "logger's file, as process reads it; its stream: must be the one converted")
      ->check(CLI::ExistingFile);
  sub->add_option("--column", o->columns,
                  "Column map [triax:|nav:]OURS=EXPR with scale or unit (e.g. ax_mps2=ACCX*1e-5), as process "
                  "takes it; without --input-profile a plain OURS=THEIRS only renames (time=timestamp too); repeatable");
  sub->add_option("--out", o->out, "Binary file to write")->required();
  add_json_flag(*sub, ctx.json);
  sub->callback([o, &ctx] {
    const bool is_triax = !o->triax.empty();
    if (!is_triax && o->nav.empty()) throw UsageError("convert: give --triax or --nav");
    const auto& in = is_triax ? o->triax : o->nav;
    const bool profiled =
        !o->profile.empty() || !std::all_of(o->columns.begin(), o->columns.end(), plain_rename);
    std::optional<io::InputProfile> profile;
    if (profiled) profile = convert_profile(o->profile, o->columns, is_triax);
    io::ColumnMap map;
    for (const auto& c : profiled ? std::vector<std::string>{} : o->columns) {
      const auto eq = c.find('=');
      if (eq == std::string::npos || eq == 0 || eq + 1 == c.size()) {
        throw UsageError("--column '" + c + "': expected OURS=THEIRS, e.g. time=timestamp");
      }
      map[c.substr(0, eq)] = c.substr(eq + 1);
    }
    namespace fs = std::filesystem;
    for (const auto& p : in) {
      std::error_code ec;
      if (fs::exists(o->out) && fs::equivalent(p, o->out, ec)) throw UsageError("--out '" + o->out + "' is an input file");
      if (io::is_binary_file(p)) throw UsageError("'" + p + "' is already an auvgrav binary file");
    }
    io::ReaderStats stats;
    std::uint64_t n = 0;
    {
      // Written under a temporary name, renamed at the end: a failed or killed run leaves no half file
      // under --out (staged_file.hpp).
      io::StagedFile staged(o->out);
      const std::string& tmp = staged.path();
      if (profile) {  // the profiled readers process uses (input_profile.hpp)
        if (is_triax) {
          const auto r = io::open_profiled_triax(in, *profile);
          io::BinaryWriter w(tmp, io::BinaryRecordType::kTriax);
          TriaxSample s;
          while (r->next(s)) {
            w.write(s);
            ++n;
          }
          w.close();
          stats = r->stats();
        } else {
          const auto r = io::open_profiled_nav(in, *profile);
          io::BinaryWriter w(tmp, io::BinaryRecordType::kNav);
          NavSample s;
          while (r->next(s)) {
            w.write(s);
            ++n;
          }
          w.close();
          stats = r->stats();
        }
      } else if (is_triax) {
        io::TriaxReader r(in, map);
        io::BinaryWriter w(tmp, io::BinaryRecordType::kTriax);
        TriaxSample s;
        while (r.next(s)) {
          w.write(s);
          ++n;
        }
        w.close();
        stats = r.stats();
      } else {
        io::NavReader r(in, map);
        io::BinaryWriter w(tmp, io::BinaryRecordType::kNav);
        NavSample s;
        while (r.next(s)) {
          w.write(s);
          ++n;
        }
        w.close();
        stats = r.stats();
      }
      staged.commit();
    }
    Report& r = ctx.report;
    r.add("out", o->out);
    r.add("kind", std::string(is_triax ? "triax" : "nav"));
    if (profile) r.add("input_profile", profile->name);
    r.add("lines_read", static_cast<double>(stats.lines_read));
    r.add("samples_written", static_cast<double>(n));
    r.add("bad_lines", static_cast<double>(stats.bad_total()));
    for (int i = 0; i < io::kBadLineReasons; ++i) {
      const auto c = stats.bad[static_cast<std::size_t>(i)];
      if (c > 0) r.add(std::string("bad_") + io::to_string(static_cast<io::BadLine>(i)), static_cast<double>(c));
    }
    for (std::size_t i = 0; i < stats.messages.size(); ++i) r.add("bad_line_" + std::to_string(i + 1), stats.messages[i]);
    r.add("bytes", static_cast<double>(fs::file_size(o->out)), "B");
  });
}

}  // namespace auvgrav::cli
