// auvgrav convert — triax or navigation CSV (csv.hpp) to the AUVGRAV1 binary input format (binary.hpp),
// the fast input path of `auvgrav process` (which tells the formats apart by the file's magic).
// The CSV is read as `process` reads it: bad lines are skipped, counted by reason and the first of them
// reported as "file:line: reason"; the binary file holds exactly the samples `process` would have used,
// bit for bit.

#include "auvgrav/io/formats/binary.hpp"
#include "auvgrav/io/formats/csv_reader.hpp"
#include "auvgrav/io/formats/staged_file.hpp"
#include "cli/args.hpp"
#include "cli/commands.hpp"

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace auvgrav::cli {

void add_convert(CLI::App& app, Context& ctx) {
  struct Opts {
    std::vector<std::string> triax, nav, columns;
    std::string out;
  };
  auto o = std::make_shared<Opts>();
  auto* sub = app.add_subcommand("convert", "Triax or nav CSV to the AUVGRAV1 binary input format (fast input of process)");
  auto* tr = sub->add_option("--triax", o->triax, "Triax CSV file(s), in time order")->check(CLI::ExistingFile);
  auto* nv = sub->add_option("--nav", o->nav, "Navigation CSV file(s), in time order")->check(CLI::ExistingFile);
  tr->excludes(nv);
  sub->add_option("--column", o->columns, "Column mapping OURS=THEIRS (e.g. time=timestamp); repeatable");
  sub->add_option("--out", o->out, "Binary file to write")->required();
  add_json_flag(*sub, ctx.json);
  sub->callback([o, &ctx] {
    const bool is_triax = !o->triax.empty();
    if (!is_triax && o->nav.empty()) throw UsageError("convert: give --triax or --nav");
    const auto& in = is_triax ? o->triax : o->nav;
    io::ColumnMap map;
    for (const auto& c : o->columns) {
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
      if (is_triax) {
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
