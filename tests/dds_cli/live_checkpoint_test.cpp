// Issue #11, item 3: OUT/checkpoint.json is untrusted input. A real run's checkpoint, then:
//   * every field tampered with (an absolute or escaping recording path, a negative count or time, a wrong
//     type, a missing field, another recording's start) is refused by `live --resume` with a message naming
//     the file and the field, and nothing in OUT is touched;
//   * a copy of OUT resumes its own copy of the recording: the original stays byte-identical.
#include "run_cli.hpp"
#include "spawned.hpp"
#include "../support/dds_domain.hpp"
#include "../support/files.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

using auvgrav::test::CliResult;
using auvgrav::test::run_cli;
using auvgrav::test::Spawned;
using auvgrav::test::slurp;
namespace fs = std::filesystem;
using namespace std::chrono_literals;

namespace {

const std::string kScenario = std::string(AUVGRAV_SOURCE_DIR) + "/tests/data/scenarios/dds_short.yaml";

std::vector<std::string> live_args(const std::string& out, int dom, std::vector<std::string> extra = {}) {
  std::vector<std::string> a = {"live", "--out", out, "--domain-id", std::to_string(dom), "--transport", "shm",
                                "--checkpoint-s", "0.5", "--json"};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

// One short run (120 s of mission at x100), shared by the tests.
class LiveCheckpoint : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new auvgrav::test::TempDir("checkpoint", "run");
    dom_ = auvgrav::test::reserved_dds_domain(200, 224, 20);
    Spawned live(live_args(*dir_ / "out", dom_, {"--idle-exit-s", "2", "--max-duration-s", "60"}), *dir_ / "live.out",
                 *dir_ / "live.err");
    const CliResult sim = run_cli({"simulate", kScenario, "--publish", "--domain-id", std::to_string(dom_),
                                   "--transport", "shm", "--rate", "x100", "--publish-until-s", "120",
                                   "--wait-for-subscriber-s", "30", "--json"});
    const CliResult r = live.wait(90s);
    ASSERT_EQ(sim.exit_code, 0) << sim.err;
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static std::string out() { return *dir_ / "out"; }
  static std::string ckpt() { return out() + "/checkpoint.json"; }

  // Resumes with `j` as the checkpoint and expects a refusal naming the file and `field`; the original
  // checkpoint is put back and the track untouched.
  void expect_refused(const nlohmann::json& j, const std::string& field, const std::string& why) {
    const std::string original = slurp(ckpt()), track = slurp(out() + "/anomaly.csv");
    std::ofstream(ckpt()) << j.dump(2) << "\n";
    const CliResult r = run_cli(live_args(out(), dom_, {"--resume", "--max-duration-s", "1"}));
    std::ofstream(ckpt()) << original;
    EXPECT_NE(r.exit_code, 0) << field << " accepted: " << r.err;
    EXPECT_NE(r.err.find(ckpt()), std::string::npos) << "the message does not name the file: " << r.err;
    EXPECT_NE(r.err.find(field), std::string::npos) << "the message does not name " << field << ": " << r.err;
    EXPECT_NE(r.err.find(why), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
    EXPECT_EQ(slurp(out() + "/anomaly.csv"), track) << field << ": the track was touched";
  }
  static nlohmann::json good() { return nlohmann::json::parse(slurp(ckpt())); }

  static auvgrav::test::TempDir* dir_;
  static int dom_;
};
auvgrav::test::TempDir* LiveCheckpoint::dir_ = nullptr;
int LiveCheckpoint::dom_ = 0;

}  // namespace

TEST_F(LiveCheckpoint, TheRecordingIsNamedRelativeToOut) {
  const auto j = good();
  EXPECT_EQ(j["recording"], "recording");
  EXPECT_GT(j["recording_start_ns"].get<std::int64_t>(), 0);
  EXPECT_EQ(j["version"], 2);
}

TEST_F(LiveCheckpoint, TamperedRecordingPathsAreRefused) {
  auto j = good();
  j["recording"] = "/etc";
  expect_refused(j, "'recording'", "absolute path");
  j["recording"] = "../../etc";
  expect_refused(j, "'recording'", "leaves the output folder");
  j["recording"] = "sub/../../x";
  expect_refused(j, "'recording'", "leaves the output folder");
  j["recording"] = 5;
  expect_refused(j, "'recording'", "relative to the output folder");
  j["recording"] = "nothing_here";
  expect_refused(j, "'recording'", "is not a folder");
  j["recording"] = nullptr;  // recorded outside OUT: --record must be given again
  expect_refused(j, "'recording'", "pass its --record again");
}

TEST_F(LiveCheckpoint, NegativeWrongTypedAndMissingFieldsAreRefused) {
  auto j = good();
  j["outputs"] = -5;
  expect_refused(j, "'outputs'", "must be an integer >= 0 (got -5)");
  j = good();
  j["outputs"] = "12";
  expect_refused(j, "'outputs'", "must be an integer >= 0");
  j = good();
  j["last_t_ns"]["triax"] = -1;
  expect_refused(j, "'last_t_ns.triax'", "(got -1)");
  j = good();
  j["inputs_recorded"]["nav"] = 1.5;
  expect_refused(j, "'inputs_recorded.nav'", "must be an integer >= 0");
  j = good();
  j["tracks"]["csv"]["bytes"] = -100;
  expect_refused(j, "'tracks.csv.bytes'", "(got -100)");
  j = good();
  j["tracks"]["m77t"]["points"] = j["outputs"].get<std::uint64_t>() + 1;
  expect_refused(j, "'tracks.m77t.points'", "more than the outputs");
  j = good();
  j["clean"] = "yes";
  expect_refused(j, "'clean'", "must be true or false");
  j = good();
  j["config_fingerprint"] = 42;
  expect_refused(j, "'config_fingerprint'", "must be a string");
  j = good();
  j["tracks"] = nlohmann::json::array();
  expect_refused(j, "'tracks'", "must be an object");
  j = good();
  j["tracks"].erase("geojson");
  expect_refused(j, "'tracks.geojson'", "field missing");
  j = good();
  j.erase("last_t_ns");
  expect_refused(j, "'last_t_ns'", "field missing");
  j = good();
  j["version"] = 1;
  expect_refused(j, "'version'", "another auvgrav version");
}

TEST_F(LiveCheckpoint, AnotherRecordingOrOneThatEndsBeforeTheCheckpointIsRefused) {
  auto j = good();
  j["recording_start_ns"] = j["recording_start_ns"].get<std::int64_t>() + 1;
  expect_refused(j, "'recording_start_ns'", "not the interrupted run's recording");
  j = good();
  j["last_t_ns"]["nav"] = j["last_t_ns"]["nav"].get<std::int64_t>() + 1000000000;
  const std::string original = slurp(ckpt());
  std::ofstream(ckpt()) << j.dump(2) << "\n";
  const CliResult r = run_cli(live_args(out(), dom_, {"--resume", "--max-duration-s", "1"}));
  std::ofstream(ckpt()) << original;
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("ends before the checkpoint's last_t_ns"), std::string::npos) << r.err;
}

TEST_F(LiveCheckpoint, ACopiedOutFolderResumesItsOwnCopy) {
  const std::string copy = *dir_ / "copy";
  fs::copy(out(), copy, fs::copy_options::recursive);
  const std::string db = out() + "/recording/recording_0.db3";
  ASSERT_TRUE(fs::exists(db));
  const std::string original_db = slurp(db), original_ckpt = slurp(ckpt());
  const CliResult r = run_cli(live_args(copy, dom_, {"--resume", "--max-duration-s", "2"}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.json()["recording"], copy + "/recording") << "resumed another recording than the copy's";
  EXPECT_EQ(slurp(db), original_db) << "the original recording was written to";
  EXPECT_EQ(slurp(ckpt()), original_ckpt) << "the original checkpoint was written to";
  EXPECT_NE(slurp(copy + "/recording/recording_0.db3"), original_db) << "the copy's recording got nothing (status)";
  EXPECT_EQ(nlohmann::json::parse(slurp(copy + "/checkpoint.json"))["recording"], "recording");
}

// Issue #11 finding 9: a recording whose triax topic has another type is refused by `replay`, naming both.
TEST_F(LiveCheckpoint, ReplayRefusesATriaxTopicOfAnotherType) {
  const std::string rec = *dir_ / "typed/recording";  // the .db3 is named after its folder
  fs::create_directories(*dir_ / "typed");
  fs::copy(out() + "/recording", rec, fs::copy_options::recursive);
  fs::remove(rec + "/metadata.yaml");
  const std::string db = rec + "/recording_0.db3";
  ASSERT_EQ(std::system(("sqlite3 -batch '" + db +
                         "' \"UPDATE topics SET type = 'std_msgs/msg/String' WHERE name = '/auvgrav/triax';\"")
                            .c_str()),
            0);
  const CliResult r = run_cli({"replay", "--record", rec, "--out", *dir_ / "typed_out", "--json"});
  EXPECT_NE(r.exit_code, 0) << r.out;
  EXPECT_NE(r.err.find("'/auvgrav/triax' has type 'std_msgs/msg/String'"), std::string::npos) << r.err;
}
