// onboard::CheckpointWriter (io/onboard/src/onboard_support.hpp): live's checkpoint.json written off the
// live loop. The newest checkpoint wins, drain() returns once it is on disk, a write failure reaches the
// loop (the next submit or drain throws with the file's name), and the destructor writes what is pending.

#include "onboard_support.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>

namespace {

namespace fs = std::filesystem;
using auvgrav::io::onboard::CheckpointWriter;

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("auvgrav_ckw_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(CheckpointWriter, TheNewestCheckpointIsOnDiskAfterDrainAndNoTemporaryIsLeft) {
  const fs::path d = fresh_dir("newest");
  std::ofstream(d / "data.csv") << "a,b\n1,2\n";
  for (const bool durable : {true, false}) {
    {
      // data.csv exists, the WAL does not (yet): a missing file is skipped, not an error.
      CheckpointWriter w(d / "checkpoint.json", {d / "data.csv", d / "data.db3-wal"}, durable);
      for (int i = 1; i <= 50; ++i) w.submit("{\"n\": " + std::to_string(i) + "}\n");
      w.drain();
      EXPECT_EQ(slurp(d / "checkpoint.json"), "{\"n\": 50}\n");
      EXPECT_FALSE(fs::exists(d / "checkpoint.json.tmp"));
      EXPECT_GE(w.written(), 1u);
      EXPECT_EQ(w.written() + w.superseded(), 50u);  // each one written or replaced by a newer one
      EXPECT_GE(w.max_s(), 0.0);
      EXPECT_LE(w.total_s(), 60.0);
      w.submit("{\"n\": 51}\n");
    }  // the destructor writes the pending one
    EXPECT_EQ(slurp(d / "checkpoint.json"), "{\"n\": 51}\n");
  }
  fs::remove_all(d);
}

TEST(CheckpointWriter, AFailedWriteIsRethrownToTheLoopWithTheFileName) {
  const fs::path d = fresh_dir("fails");
  const fs::path gone = d / "no-such-folder" / "checkpoint.json";
  CheckpointWriter w(gone, {}, true);
  w.submit("{}\n");
  try {
    w.drain();
    FAIL() << "drain() returned after a failed write";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("checkpoint.json.tmp"), std::string::npos) << e.what();
  }
  EXPECT_THROW(w.submit("{}\n"), std::runtime_error);
  EXPECT_EQ(w.written(), 0u);
  fs::remove_all(d);
}

}  // namespace
