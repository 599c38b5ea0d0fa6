// Progress of `process` on stderr (README "Progress", io/cli/progress.hpp), on and off a terminal, with
// the real binary: off a terminal, plain periodic lines (here every 1 ms: AUVGRAV_PROGRESS=0.001) with the
// pass, percentage and ETA, and nothing for a run shorter than the default 30 s; on a terminal (a pty from
// util-linux `script`), one line redrawn with '\r' and a "done" line; AUVGRAV_PROGRESS=off silences both.
// stdout stays the --json object in every case.
#include "run_cli.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

using auvgrav::test::run_cli;
namespace fs = std::filesystem;

namespace {

const std::string kSrc = AUVGRAV_SOURCE_DIR;

struct Mission {
  fs::path dir = fs::temp_directory_path() / ("auvgrav_progress_" + std::to_string(::getpid()));
  Mission() {
    fs::remove_all(dir);
    // 100 Hz for 30 min: 172 800 triax samples, so that both passes report (every 65 536 samples).
    const auto r = run_cli({"simulate", kSrc + "/tests/data/scenarios/short_survey.yaml", "--set",
                            "sensor.log_rate_hz=100", "--set", "sensor.internal_rate_hz=100", "--out",
                            (dir / "sim").string()});
    EXPECT_EQ(r.exit_code, 0) << r.err;
  }
  ~Mission() { fs::remove_all(dir); }
  std::vector<std::string> process(const std::string& out) const {
    return {"process", "--triax", (dir / "sim" / "triax.csv").string(), "--nav", (dir / "sim" / "nav.csv").string(),
            "--ties", (dir / "sim" / "ties.csv").string(), "--out", (dir / out).string(), "--json"};
  }
};

auvgrav::test::CliResult with_env(const char* value, const std::vector<std::string>& args) {
  if (value) ::setenv("AUVGRAV_PROGRESS", value, 1);
  else ::unsetenv("AUVGRAV_PROGRESS");
  auto r = run_cli(args);
  ::unsetenv("AUVGRAV_PROGRESS");
  return r;
}

// Runs the command on a pseudo-terminal (stderr and stdout both on it); returns what the terminal got.
std::string on_terminal(const std::string& env, const std::vector<std::string>& args) {
  std::string cmd = env + " '" + std::string(AUVGRAV_BIN) + "'";
  for (const auto& a : args) cmd += " '" + a + "'";
  const std::string line = "script -qec \"" + cmd + "\" /dev/null";
  std::string out;
  std::unique_ptr<FILE, int (*)(FILE*)> p(popen(line.c_str(), "r"), pclose);
  if (!p) return "<popen failed>";
  char buf[4096];
  while (std::fgets(buf, sizeof buf, p.get()) != nullptr) out += buf;
  return out;
}

}  // namespace

TEST(CliProgress, PeriodicLinesOffATerminalNothingForAShortRun) {
  const Mission m;
  auto r = with_env("0.001", m.process("a"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NO_THROW(r.json());  // stdout is only the JSON object
  EXPECT_NE(r.err.find("process pass 1/2 (calibration fit): "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("process pass 2/2 (track): "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(" %  elapsed "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("ETA "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("triax samples, data time 2026-03-01T00:"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find('\r'), std::string::npos) << "no redraw off a terminal";
  // The default period (30 s) is longer than this run: no progress line at all.
  r = with_env(nullptr, m.process("b"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err.find("pass 1/2"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("ETA"), std::string::npos) << r.err;
}

TEST(CliProgress, OneRedrawnLineOnATerminalAndOffSilencesIt) {
  ASSERT_EQ(std::system("script -V > /dev/null 2>&1"), 0) << "util-linux script(1) is needed for a pty";
  const Mission m;
  std::string t = on_terminal("", m.process("c"));
  EXPECT_NE(t.find("\rprocess pass 1/2 (calibration fit): "), std::string::npos) << t;
  EXPECT_NE(t.find(" %  elapsed "), std::string::npos) << t;
  EXPECT_NE(t.find("ETA "), std::string::npos) << t;
  EXPECT_NE(t.find("\rprocess done in "), std::string::npos) << t;
  EXPECT_NE(t.find("\"outputs\":"), std::string::npos) << t;  // the JSON, on the same terminal
  t = on_terminal("AUVGRAV_PROGRESS=off", m.process("d"));
  EXPECT_EQ(t.find("pass 1/2"), std::string::npos) << t;
  EXPECT_EQ(t.find("done in"), std::string::npos) << t;
  EXPECT_NE(t.find("\"outputs\":"), std::string::npos) << t;
}
