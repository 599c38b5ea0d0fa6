// Recording in the rosbag2 SQLite3 layout: round trip, metadata.yaml, the schema as the sqlite3 CLI
// sees it, the CDR bytes, crash safety (a killed recorder loses at most the open batch), bad input.
#include "auvgrav/io/recording/recording.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <thread>

#include "dds_test_util.hpp"

using namespace std::chrono_literals;
using auvgrav::engine::TrackPoint;
using auvgrav::test::identical;
namespace fs = std::filesystem;

namespace auvgrav::io {
namespace {

class TempDir {
 public:
  explicit TempDir(const std::string& tag)
      : path_(fs::temp_directory_path() / ("auvgrav_rec_" + tag + "_" + std::to_string(getpid()))) {
    fs::remove_all(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  fs::path operator/(const std::string& s) const { return path_ / s; }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

/// Output of a shell command (the sqlite3 CLI), or "<failed>".
std::string run(const std::string& cmd) {
  std::string out;
  std::unique_ptr<FILE, int (*)(FILE*)> p(popen(cmd.c_str(), "r"), pclose);
  if (!p) return "<failed>";
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), static_cast<int>(buf.size()), p.get()) != nullptr) out += buf.data();
  return out;
}

EngineStatusMsg status(int k) {
  EngineStatusMsg s;
  s.t_ns = 1717171717000000000LL + k;
  s.triax_in = 100 * k;
  s.rejected[3] = k;
  s.health = k == 0 ? "ok" : "triax publishers: 2";
  s.drift_b0_mps2 = 1e-5 * k;
  s.triax_publishers = 2;
  return s;
}

constexpr std::int64_t kT0 = 1717171717000000000LL;

// The order of record() calls, with receive times that are not monotonic across topics (as DDS may
// deliver): triax i at kT0 + 10 ms·i, nav j at kT0 + 20 ms·j − 5 ms, gravity every 100 triax.
struct Fixture {
  std::uint32_t n_triax = 1000, n_nav = 500, n_gravity = 10, n_status = 2;
  void record_all(Recorder& r) const {
    for (std::uint32_t i = 0; i < n_triax; ++i) {
      r.record(test::make_triax(i), kT0 + 10'000'000LL * i);
      if (i % 2 == 0) r.record(test::make_nav(i / 2), kT0 + 20'000'000LL * (i / 2) - 5'000'000LL);
      if (i % 100 == 99) r.record(test::make_track(static_cast<int>(i / 100)), kT0 + 10'000'000LL * i + 1);
    }
    r.record(status(0), kT0 + 1);
    r.record(status(1), kT0 + 10'000'000LL * n_triax);
  }
  std::uint64_t total() const { return n_triax + n_nav + n_gravity + n_status; }
};

TEST(Recording, RoundTripReadsBackIdenticalSamplesAndCorrectMetadata) {
  TempDir dir("roundtrip");
  const fs::path bag = dir / "mission";
  Fixture f;
  {
    RecorderOptions opt;
    opt.batch_messages = 64;
    Recorder rec(bag.string(), opt);
    EXPECT_EQ(rec.db_path(), (bag / "mission_0.db3").string());
    f.record_all(rec);
    const auto st = rec.stats();
    EXPECT_EQ(st.triax, f.n_triax);
    EXPECT_EQ(st.total, f.total());
    rec.close();
    rec.close();  // idempotent
  }
  ASSERT_TRUE(fs::exists(bag / "metadata.yaml"));
  ASSERT_TRUE(fs::exists(bag / "mission_0.db3"));
  EXPECT_FALSE(fs::exists(bag / "mission_0.db3-wal"));  // closed back to a single-file database

  const RecordingMetadata meta = read_recording_metadata(bag.string());
  EXPECT_EQ(meta.version, 8);
  EXPECT_EQ(meta.storage_identifier, "sqlite3");
  ASSERT_EQ(meta.relative_file_paths.size(), 1u);
  EXPECT_EQ(meta.relative_file_paths[0], "mission_0.db3");
  EXPECT_EQ(meta.message_count, f.total());
  const std::int64_t t_min = kT0 - 5'000'000LL, t_max = kT0 + 10'000'000LL * f.n_triax;
  EXPECT_EQ(meta.starting_time_ns, t_min);
  EXPECT_EQ(meta.duration_ns, t_max - t_min);
  ASSERT_EQ(meta.topics.size(), 4u);
  std::map<std::string, std::pair<std::string, std::uint64_t>> topics;
  for (const auto& t : meta.topics) {
    topics[t.name] = {t.type, t.message_count};
    EXPECT_EQ(t.serialization_format, "cdr");
  }
  EXPECT_EQ(topics["/auvgrav/triax"],
            std::make_pair(std::string("auvgrav_msgs/msg/TriaxSample"), static_cast<std::uint64_t>(f.n_triax)));
  EXPECT_EQ(topics["/auvgrav/nav"],
            std::make_pair(std::string("auvgrav_msgs/msg/NavSolution"), static_cast<std::uint64_t>(f.n_nav)));
  EXPECT_EQ(topics["/auvgrav/gravity"],
            std::make_pair(std::string("auvgrav_msgs/msg/GravityOutput"), static_cast<std::uint64_t>(f.n_gravity)));
  EXPECT_EQ(topics["/auvgrav/status"],
            std::make_pair(std::string("auvgrav_msgs/msg/EngineStatus"), static_cast<std::uint64_t>(f.n_status)));

  // Recorded order = record() order, samples bit-identical.
  {
    RecordingReader reader(bag.string(), RecordingReader::Order::kRecorded);
    const auto st = reader.stats();
    EXPECT_EQ(st.triax, f.n_triax);
    EXPECT_EQ(st.nav, f.n_nav);
    EXPECT_EQ(st.gravity, f.n_gravity);
    EXPECT_EQ(st.status, f.n_status);
    EXPECT_EQ(st.other, 0u);
    EXPECT_EQ(st.start_ns, t_min);
    EXPECT_EQ(st.end_ns, t_max);
    std::uint32_t nt = 0, nn = 0, ng = 0, ns = 0;
    std::int64_t last_id = 0;
    RecordedMessage m;
    while (reader.next(m)) {
      EXPECT_GT(m.id, last_id);
      last_id = m.id;
      if (m.topic == kRosTopicTriax) {
        EXPECT_TRUE(identical(std::get<TriaxSample>(m.sample), test::make_triax(nt))) << nt;
        EXPECT_EQ(m.timestamp_ns, kT0 + 10'000'000LL * nt);
        ++nt;
      } else if (m.topic == kRosTopicNav) {
        EXPECT_TRUE(identical(std::get<NavSample>(m.sample), test::make_nav(nn))) << nn;
        ++nn;
      } else if (m.topic == kRosTopicGravity) {
        EXPECT_TRUE(identical(std::get<TrackPoint>(m.sample), test::make_track(static_cast<int>(ng)))) << ng;
        ++ng;
      } else {
        EXPECT_EQ(m.topic, kRosTopicStatus);
        EXPECT_TRUE(std::get<EngineStatusMsg>(m.sample) == status(static_cast<int>(ns)));
        ++ns;
      }
    }
    EXPECT_EQ(nt, f.n_triax);
    EXPECT_EQ(nn, f.n_nav);
    EXPECT_EQ(ng, f.n_gravity);
    EXPECT_EQ(ns, f.n_status);
  }
  // Timestamp order (rosbag2 play order): non-decreasing times, ties broken by id; same total.
  {
    RecordingReader reader((bag / "mission_0.db3").string());  // the .db3 directly works too
    RecordedMessage m;
    std::int64_t last_t = std::numeric_limits<std::int64_t>::min(), last_id = 0;
    std::uint64_t n = 0;
    bool first_is_nav = false;
    while (reader.next(m)) {
      if (n == 0) first_is_nav = m.topic == kRosTopicNav;  // nav 0 at kT0 − 5 ms is the earliest
      EXPECT_TRUE(m.timestamp_ns > last_t || (m.timestamp_ns == last_t && m.id > last_id));
      last_t = m.timestamp_ns;
      last_id = m.id;
      ++n;
    }
    EXPECT_EQ(n, f.total());
    EXPECT_TRUE(first_is_nav);
  }
}

TEST(Recording, DatabaseHasTheRosbag2SchemaAsSeenBySqliteCli) {
  TempDir dir("schema");
  const fs::path bag = dir / "b";
  {
    Recorder rec(bag.string());
    Fixture f;
    f.n_triax = 10;
    f.record_all(rec);
  }  // the destructor closes
  const std::string db = (bag / "b_0.db3").string();
  const std::string cli = "sqlite3 -batch '" + db + "' ";
  EXPECT_EQ(run(cli + "'.tables'").find("messages") != std::string::npos, true);
  const std::string tables = run(cli + "\"SELECT name FROM sqlite_master WHERE type='table' ORDER BY name;\"");
  EXPECT_EQ(tables, "message_definitions\nmessages\nmetadata\nschema\ntopics\n");  // rosbag2 storage schema 4
  EXPECT_EQ(run(cli + "\"SELECT schema_version, ros_distro FROM schema;\""), "4|auvgrav\n");
  EXPECT_EQ(run(cli + "\"SELECT topic_type, encoding FROM message_definitions ORDER BY id;\""),
            "auvgrav_msgs/msg/TriaxSample|ros2msg\nauvgrav_msgs/msg/NavSolution|ros2msg\n"
            "auvgrav_msgs/msg/EngineStatus|ros2msg\n");
  EXPECT_EQ(run(cli + "\"SELECT metadata_version FROM metadata;\""), "8\n");
  EXPECT_EQ(run(cli + "\"SELECT name FROM sqlite_master WHERE type='index';\""), "timestamp_idx\n");
  // Column names and types as rosbag2's SqliteStorage creates them.
  EXPECT_EQ(run(cli + "\"SELECT group_concat(name || ':' || type, ',') FROM pragma_table_info('topics');\""),
            "id:INTEGER,name:TEXT,type:TEXT,serialization_format:TEXT,offered_qos_profiles:TEXT,"
            "type_description_hash:TEXT\n");
  EXPECT_EQ(run(cli + "\"SELECT group_concat(name || ':' || type, ',') FROM pragma_table_info('messages');\""),
            "id:INTEGER,topic_id:INTEGER,timestamp:INTEGER,data:BLOB\n");
  EXPECT_EQ(run(cli + "\"SELECT name, type, serialization_format FROM topics ORDER BY id;\""),
            "/auvgrav/triax|auvgrav_msgs/msg/TriaxSample|cdr\n"
            "/auvgrav/nav|auvgrav_msgs/msg/NavSolution|cdr\n"
            "/auvgrav/status|auvgrav_msgs/msg/EngineStatus|cdr\n");
  EXPECT_NE(run(cli + "\"SELECT offered_qos_profiles FROM topics WHERE id = 1;\"").find("history: 2\n  depth: 1000"),
            std::string::npos);
  EXPECT_EQ(run(cli + "'PRAGMA journal_mode;'"), "delete\n");
  EXPECT_EQ(run(cli + "'PRAGMA integrity_check;'"), "ok\n");

  // The payload is plain CDR with the encapsulation header, decodable without fastcdr:
  // 00 01 00 00 | int64 t_ns | 5 × float64 | uint32 seq | uint32 status  (little endian) = 60 bytes.
  const TriaxSample s0 = test::make_triax(0);
  EXPECT_EQ(run(cli + "\"SELECT length(data) FROM messages WHERE id = 1;\""), "60\n");
  EXPECT_EQ(run(cli + "\"SELECT hex(substr(data, 1, 4)) FROM messages WHERE id = 1;\""), "00010000\n");
  auto le_hex = [](const void* p, std::size_t n) {
    std::ostringstream o;
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) {
      char h[3];
      std::snprintf(h, sizeof h, "%02X", b[i]);  // x86-64 is little endian, as CDR_LE
      o << h;
    }
    return o.str();
  };
  EXPECT_EQ(run(cli + "\"SELECT hex(substr(data, 5, 8)) FROM messages WHERE id = 1;\""), le_hex(&s0.t_ns, 8) + "\n");
  EXPECT_EQ(run(cli + "\"SELECT hex(substr(data, 13, 8)) FROM messages WHERE id = 1;\""),
            le_hex(&s0.ax_mps2, 8) + "\n");
  EXPECT_EQ(run(cli + "\"SELECT hex(substr(data, 53, 4)) FROM messages WHERE id = 1;\""), le_hex(&s0.seq, 4) + "\n");
  // A reader with Python's sqlite3 alone decodes every message from the definitions stored in the bag.
  const std::string py = run("/usr/bin/python3 '" + std::string(AUVGRAV_SOURCE_DIR) + "/tests/tools/rosbag2_check.py' '" +
                             bag.string() + "' 2>&1");
  EXPECT_EQ(py.rfind("ok: 17 messages decoded", 0), 0u) << py;
}

// A recorder killed without close(): everything committed is there and intact, the open batch is
// gone as a whole, and there is no metadata.yaml.
TEST(Recording, AKilledRecorderLosesAtMostTheOpenBatch) {
  TempDir dir("crash");
  const fs::path bag = dir / "crash";
  const pid_t pid = fork();
  if (pid == 0) {
    try {
      RecorderOptions opt;
      opt.batch_messages = 100;
      opt.batch_interval = std::chrono::milliseconds(60000);
      auto* rec = new Recorder(bag.string(), opt);  // never destroyed: the process dies
      for (std::uint32_t i = 0; i < 250; ++i) rec->record(test::make_triax(i), kT0 + i);
    } catch (...) {
      std::_Exit(2);
    }
    std::_Exit(0);  // no destructors, no close(): as a crash
  }
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 0);
  EXPECT_FALSE(fs::exists(bag / "metadata.yaml"));
  EXPECT_THROW(read_recording_metadata(bag.string()), std::runtime_error);
  RecordingReader reader(bag.string(), RecordingReader::Order::kRecorded);
  EXPECT_EQ(reader.stats().triax, 200u);  // two committed batches of 100; the last 50 were open
  RecordedMessage m;
  std::uint32_t n = 0;
  bool same = true;
  while (reader.next(m)) same = same && identical(std::get<TriaxSample>(m.sample), test::make_triax(n++));
  EXPECT_EQ(n, 200u);
  EXPECT_TRUE(same);
  EXPECT_EQ(run("sqlite3 -batch '" + (bag / "crash_0.db3").string() + "' 'PRAGMA integrity_check;'"), "ok\n");
}

// The background commit: a quiet recorder still commits within batch_interval.
TEST(Recording, AnOpenBatchIsCommittedWithinTheInterval) {
  TempDir dir("interval");
  const fs::path bag = dir / "quiet";
  const pid_t pid = fork();
  if (pid == 0) {
    RecorderOptions opt;
    opt.batch_messages = 1000000;
    opt.batch_interval = std::chrono::milliseconds(100);
    auto* rec = new Recorder(bag.string(), opt);
    for (std::uint32_t i = 0; i < 50; ++i) rec->record(test::make_nav(i), kT0 + i);
    std::this_thread::sleep_for(600ms);  // nothing new arrives; the flusher must commit
    std::_Exit(0);
  }
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  RecordingReader reader(bag.string());
  EXPECT_EQ(reader.stats().nav, 50u);
}

TEST(Recording, UnknownTopicsAreSkippedAndCountedAndBadPayloadsNamed) {
  TempDir dir("foreign");
  const fs::path bag = dir / "f";
  {
    Recorder rec(bag.string());
    rec.record(test::make_triax(1), kT0 + 1);
    rec.record(test::make_triax(2), kT0 + 2);
  }
  const std::string cli = "sqlite3 -batch '" + (bag / "f_0.db3").string() + "' ";
  // Another ROS 2 topic in the same bag (as `ros2 bag record -a` would add).
  run(cli +
      "\"INSERT INTO topics (name, type, serialization_format, offered_qos_profiles, type_description_hash) VALUES "
      "('/chatter', 'std_msgs/msg/String', 'cdr', '', ''); INSERT INTO messages (topic_id, timestamp, data) "
      "VALUES (2, " +
      std::to_string(kT0) + ", x'000100000600000068656c6c6f00');\"");
  {
    RecordingReader reader(bag.string());
    EXPECT_EQ(reader.stats().other, 1u);
    EXPECT_EQ(reader.stats().triax, 2u);
    EXPECT_EQ(reader.topics().size(), 2u);
    RecordedMessage m;
    int n = 0;
    while (reader.next(m)) {
      EXPECT_EQ(m.topic, kRosTopicTriax);
      ++n;
    }
    EXPECT_EQ(n, 2);
  }
  run(cli + "\"UPDATE messages SET data = x'00010000' WHERE id = 2;\"");  // truncated triax
  RecordingReader reader(bag.string(), RecordingReader::Order::kRecorded);
  RecordedMessage m;
  ASSERT_TRUE(reader.next(m));
  try {
    reader.next(m);
    FAIL() << "a truncated payload decoded";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("message id 2"), std::string::npos) << e.what();
  }
}

// The source status round-trips; an EngineStatus recorded before its loss fields were appended (the
// layout up to nav_publishers: the payload of a recording made before them) still decodes, the loss fields
// 0, and a payload cut anywhere else is still refused.
TEST(Recording, SourceStatusRoundTripsAndAnEngineStatusWithoutTheLossFieldsStillDecodes) {
  TempDir dir("oldstatus");
  const fs::path bag = dir / "s";
  EngineStatusMsg st = status(1);
  st.nav_publishers = 3;  // nonzero: tells it from the alignment padding before the loss fields
  SourceStatusMsg src;
  src.t_ns = kT0;
  src.source_id = 0x1234567890abcdefull;
  src.source_name = "auvgrav-simulate";
  src.end_of_stream = true;
  src.has_triax = true;
  src.triax_written = 1000;
  src.triax_unmatched = 17;
  src.triax_last_seq = 999;
  src.triax_last_t_ns = kT0 + 5;
  {
    Recorder rec(bag.string());
    rec.record(st, kT0 + 1);
    rec.record(src, kT0 + 2);
    rec.record(st, kT0 + 3);
  }
  const std::string cli = "sqlite3 -batch '" + (bag / "s_0.db3").string() + "' ";
  // Message 1 to the old layout: the 60 bytes of the loss fields go, and the 4 bytes of padding before
  // them if nav_publishers (3) is not just before them.
  const bool padded = run(cli + "\"SELECT hex(substr(data, length(data) - 63, 4)) FROM messages WHERE id = 1;\"") ==
                      "00000000\n";
  const std::string cut = padded ? "64" : "60";
  run(cli + "\"UPDATE messages SET data = substr(data, 1, length(data) - " + cut + ") WHERE id = 1;\"");
  run(cli + "\"UPDATE messages SET data = substr(data, 1, length(data) - 20) WHERE id = 3;\"");  // cut elsewhere
  RecordingReader reader(bag.string(), RecordingReader::Order::kRecorded);
  EXPECT_EQ(reader.stats().status, 2u);
  EXPECT_EQ(reader.stats().source_status, 1u);
  RecordedMessage m;
  ASSERT_TRUE(reader.next(m));
  ASSERT_TRUE(std::holds_alternative<EngineStatusMsg>(m.sample));
  EXPECT_TRUE(std::get<EngineStatusMsg>(m.sample) == st);
  ASSERT_TRUE(reader.next(m));
  EXPECT_EQ(m.topic, kRosTopicSourceStatus);
  ASSERT_TRUE(std::holds_alternative<SourceStatusMsg>(m.sample));
  EXPECT_TRUE(std::get<SourceStatusMsg>(m.sample) == src);
  EXPECT_THROW(reader.next(m), std::runtime_error);
}

// Issue #11 finding 9: one of our topic names under another type was skipped without a word (its
// messages counted as "other"), so a replay silently had no triax. It is refused, naming topic and type —
// by the reader (replay, process --record) and by the recorder's append (live --resume).
TEST(Recording, AKnownTopicWithAnotherTypeIsRefusedNamingTopicAndType) {
  TempDir dir("wrongtype");
  const fs::path bag = dir / "w";
  {
    Recorder rec(bag.string());
    rec.record(test::make_triax(1), kT0 + 1);
    rec.record(test::make_nav(2), kT0 + 2);
  }
  const std::string cli = "sqlite3 -batch '" + (bag / "w_0.db3").string() + "' ";
  ASSERT_EQ(run(cli + "\"UPDATE topics SET type = 'std_msgs/msg/String' WHERE name = '/auvgrav/triax';\""), "");
  ASSERT_EQ(run(cli + "\"SELECT type FROM topics WHERE name = '/auvgrav/triax';\""), "std_msgs/msg/String\n");
  for (const auto order : {RecordingReader::Order::kRecorded, RecordingReader::Order::kTimestamp}) {
    try {
      RecordingReader reader(bag.string(), order);
      FAIL() << "a /auvgrav/triax typed std_msgs/msg/String was read";
    } catch (const std::runtime_error& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("topic '/auvgrav/triax'"), std::string::npos) << what;
      EXPECT_NE(what.find("'std_msgs/msg/String'"), std::string::npos) << what;
      EXPECT_NE(what.find("expected 'auvgrav_msgs/msg/TriaxSample'"), std::string::npos) << what;
    }
  }
  fs::remove(bag / "metadata.yaml");
  try {
    RecorderOptions o;
    o.append = true;
    Recorder rec(bag.string(), o);
    FAIL() << "append to a /auvgrav/triax typed std_msgs/msg/String";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("'std_msgs/msg/String'"), std::string::npos) << e.what();
  }
}

TEST(Recording, RefusesBadFoldersAndOptions) {
  TempDir dir("bad");
  fs::create_directories(dir.path() / "full");
  std::ofstream(dir / "full/x.txt") << "x";
  EXPECT_THROW(Recorder((dir / "full").string()), std::runtime_error);
  RecorderOptions opt;
  opt.batch_messages = 0;
  EXPECT_THROW(Recorder((dir / "a").string(), opt), std::invalid_argument);
  opt = RecorderOptions{};
  opt.batch_interval = std::chrono::milliseconds(0);
  EXPECT_THROW(Recorder((dir / "b").string(), opt), std::invalid_argument);
  EXPECT_THROW(RecordingReader((dir / "missing").string()), std::runtime_error);
  // An existing empty folder is fine, also with a trailing slash.
  fs::create_directories(dir.path() / "empty");
  Recorder ok((dir.path() / "empty").string() + "/");
  ok.record(test::make_triax(0), kT0);
  ok.close();
  EXPECT_TRUE(fs::exists(dir / "empty/empty_0.db3"));
  EXPECT_THROW(ok.record(test::make_triax(1), kT0), std::logic_error);
  EXPECT_EQ(read_recording_metadata((dir.path() / "empty").string()).message_count, 1u);
}

}  // namespace
}  // namespace auvgrav::io

namespace auvgrav::io {
namespace {

// An engine restarting mid-mission: the recording of a killed recorder is continued. The topics table
// is kept (one row per topic), messages.id goes on from the last committed one, and close() writes a
// metadata.yaml counting both sessions.
TEST(Recording, AppendContinuesAKilledRecordingWithItsTopicsAndIds) {
  TempDir dir("append");
  const fs::path bag = dir / "resumed";
  const pid_t pid = fork();
  if (pid == 0) {
    try {
      RecorderOptions opt;
      opt.batch_messages = 100;
      opt.batch_interval = std::chrono::milliseconds(60000);
      auto* rec = new Recorder(bag.string(), opt);  // never destroyed: the process dies
      for (std::uint32_t i = 0; i < 260; ++i) {
        rec->record(test::make_triax(i), kT0 + i);
        if (i % 5 == 0) rec->record(test::make_nav(i / 5), kT0 + i);
      }
    } catch (...) {
      std::_Exit(2);
    }
    std::_Exit(0);
  }
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 0);
  // Committed: 3 batches of 100 of the 312 messages; the last 12 were in the open batch.
  std::uint64_t triax0 = 0, nav0 = 0;
  {
    RecordingReader r(bag.string(), RecordingReader::Order::kRecorded);
    const auto s = r.stats();
    triax0 = s.triax;
    nav0 = s.nav;
    EXPECT_EQ(s.total, 300u);
    EXPECT_EQ(s.last_id, 300);
  }
  // As a schema-4 recording made before the type hashes were computed: its hashes empty.
  const std::string db = (bag / "resumed_0.db3").string();
  EXPECT_EQ(run("sqlite3 -batch '" + db + "' \"UPDATE topics SET type_description_hash = ''; UPDATE "
                "message_definitions SET type_description_hash = ''; SELECT COUNT(*) FROM topics WHERE "
                "type_description_hash = '';\""),
            "2\n");
  {
    RecorderOptions opt;
    opt.append = true;
    Recorder rec(bag.string(), opt);
    const auto at = rec.stats_at_open();
    EXPECT_EQ(at.triax, triax0);
    EXPECT_EQ(at.nav, nav0);
    EXPECT_EQ(at.last_id, 300);
    for (std::uint32_t i = static_cast<std::uint32_t>(triax0); i < 270; ++i) rec.record(test::make_triax(i), kT0 + i);
    rec.record(test::make_track(1), kT0 + 300);
    rec.close();
    EXPECT_EQ(rec.stats().triax, 270u);
    EXPECT_EQ(rec.stats().last_id, static_cast<std::int64_t>(300 + (270 - triax0) + 1));
  }
  RecordingReader r(bag.string(), RecordingReader::Order::kRecorded);
  EXPECT_EQ(r.topics().size(), 3u);  // triax, nav (first session), gravity (second): no duplicate rows
  RecordedMessage m;
  std::int64_t id = 0;
  std::uint32_t triax = 0;
  bool same = true, ids_consecutive = true;
  while (r.next(m)) {
    ids_consecutive = ids_consecutive && m.id == id + 1;
    id = m.id;
    if (const auto* t = std::get_if<TriaxSample>(&m.sample)) same = same && identical(*t, test::make_triax(triax++));
  }
  EXPECT_TRUE(ids_consecutive);
  EXPECT_TRUE(same);
  EXPECT_EQ(triax, 270u);
  const auto meta = read_recording_metadata(bag.string());
  EXPECT_EQ(meta.message_count, 300 + (270 - triax0) + 1);
  EXPECT_EQ(r.count_after(kRosTopicGravity, 300), 1u);
  EXPECT_EQ(r.count_after(kRosTopicTriax, 300), 270 - triax0);
  EXPECT_EQ(run("sqlite3 -batch '" + (bag / "resumed_0.db3").string() + "' 'PRAGMA integrity_check;'"), "ok\n");
  // The resume filled the hashes in: every topic's and definition's equals Python's recomputation.
  const std::string py = run("/usr/bin/python3 '" + std::string(AUVGRAV_SOURCE_DIR) + "/tests/tools/rosbag2_check.py' '" +
                             bag.string() + "' 2>&1");
  EXPECT_EQ(py.rfind("ok: ", 0), 0u) << py;
  EXPECT_EQ(run("sqlite3 -batch '" + db + "' \"SELECT COUNT(*) FROM topics WHERE type_description_hash LIKE 'RIHS01_%';\""),
            "3\n");
}

TEST(Recording, AppendRefusesAMissingOrCorruptRecording) {
  TempDir dir("append_bad");
  RecorderOptions opt;
  opt.append = true;
  const auto refused = [&](const fs::path& p, const std::string& what) {
    try {
      Recorder rec(p.string(), opt);
      ADD_FAILURE() << what << ": not refused";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("cannot resume"), std::string::npos) << what << ": " << e.what();
    }
  };
  refused(dir / "none", "missing folder");
  fs::create_directories(dir / "empty");
  refused(dir / "empty", "folder without a database");
  fs::create_directories(dir / "junk");
  std::ofstream(dir / "junk" / "junk_0.db3", std::ios::binary) << std::string(8192, 'x');
  EXPECT_THROW(Recorder((dir / "junk").string(), opt), std::runtime_error);
  // A database whose pages were overwritten in the middle fails the integrity check.
  {
    Recorder rec((dir / "torn").string());
    for (std::uint32_t i = 0; i < 3000; ++i) rec.record(test::make_triax(i), kT0 + i);
    rec.close();
  }
  const fs::path db = dir / "torn" / "torn_0.db3";
  {
    std::fstream f(db, std::ios::binary | std::ios::in | std::ios::out);
    f.seekp(static_cast<std::streamoff>(fs::file_size(db) / 2));
    const std::string garbage(4096, '\x5a');
    f.write(garbage.data(), static_cast<std::streamsize>(garbage.size()));
  }
  EXPECT_THROW(Recorder((dir / "torn").string(), opt), std::runtime_error);
}

}  // namespace
}  // namespace auvgrav::io
