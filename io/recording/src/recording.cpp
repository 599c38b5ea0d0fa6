// rosbag2-layout recording (SQLite3 + metadata.yaml); the layout is documented in recording.hpp.
#include "auvgrav/io/recording/recording.hpp"
#include "auvgrav/io/recording/ros2_type_hash.hpp"

#include <sqlite3.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "convert.hpp"

namespace fs = std::filesystem;

namespace auvgrav::io {

namespace {

namespace msg = auvgrav_msgs::msg;

enum class Kind { kTriax = 0, kNav, kGravity, kStatus, kSourceStatus, kCount };

struct TopicDef {
  std::string_view name;
  std::string_view type;
  const char* qos_yaml;  // rosbag2 offered_qos_profiles (rmw enums: history 1 keep-last, 2 keep-all;
                         // reliability 1 reliable; durability 1 transient-local, 2 volatile)
};

// Durations: rmw's "infinite" as rosbag2 (Humble) writes it.
#define AUVGRAV_QOS_YAML(history, depth, durability)                                            \
  "- history: " #history "\n  depth: " #depth "\n  reliability: 1\n  durability: " #durability  \
  "\n  deadline:\n    sec: 9223372036\n    nsec: 854775807\n  lifespan:\n    sec: 9223372036\n" \
  "    nsec: 854775807\n  liveliness: 1\n  liveliness_lease_duration:\n    sec: 9223372036\n"   \
  "    nsec: 854775807\n  avoid_ros_namespace_conventions: false"

// QoS as in dds.hpp: inputs KEEP_ALL (bounded 1000) transient-local (the writers), gravity KEEP_LAST 100 volatile,
// status and source_status KEEP_LAST 1 transient-local (the writers).
const TopicDef kTopics[] = {
    {kRosTopicTriax, kRosTypeTriax, AUVGRAV_QOS_YAML(2, 1000, 1)},
    {kRosTopicNav, kRosTypeNav, AUVGRAV_QOS_YAML(2, 1000, 1)},
    {kRosTopicGravity, kRosTypeGravity, AUVGRAV_QOS_YAML(1, 100, 2)},
    {kRosTopicStatus, kRosTypeStatus, AUVGRAV_QOS_YAML(1, 1, 1)},
    {kRosTopicSourceStatus, kRosTypeSourceStatus, AUVGRAV_QOS_YAML(1, 1, 1)},
};
#undef AUVGRAV_QOS_YAML
static_assert(sizeof(kTopics) / sizeof(kTopics[0]) == static_cast<std::size_t>(Kind::kCount));

const TopicDef& def(Kind k) { return kTopics[static_cast<int>(k)]; }

// rosbag2 storage schema 4 (message definitions and type hashes): the .msg text of each type, stored in
// message_definitions with encoding "ros2msg" (generated from io/dds/msg/*.msg by io/CMakeLists.txt).
struct MessageDefinition {
  std::string_view type;
  std::string_view msg;
};
const MessageDefinition kMessageDefinitions[] = {
#include "auvgrav_msg_definitions.inc"
};
constexpr int kStorageSchemaVersion = 4;
constexpr int kMetadataVersion = 8;

std::string_view message_definition(std::string_view type) {
  for (const auto& d : kMessageDefinitions)
    if (d.type == type) return d.msg;
  return {};
}

// The RIHS01 type hash of each of our types (ros2_type_hash.hpp), computed once from its .msg text, as
// rosbag2 stores it with the topic and the definition (and rmw announces it).
const std::string& type_hash(std::string_view type) {
  static const std::map<std::string, std::string, std::less<>> hashes = [] {
    std::map<std::string, std::string, std::less<>> h;
    for (const auto& d : kMessageDefinitions) {
      const std::string name(d.type);
      h[name] = rihs01_type_hash(parse_ros2_msg(d.msg, name));
    }
    return h;
  }();
  static const std::string none;
  const auto it = hashes.find(type);
  return it == hashes.end() ? none : it->second;
}

bool kind_of_type(std::string_view type, Kind& out) {
  for (int i = 0; i < static_cast<int>(Kind::kCount); ++i) {
    if (kTopics[i].type == type) {
      out = static_cast<Kind>(i);
      return true;
    }
  }
  return false;
}

std::string yaml_quote(std::string_view s) {
  std::string out = "\"";
  for (char c : s) {
    switch (c) {
      case '\\':
        out += "\\\\";
        break;
      case '"':
        out += "\\\"";
        break;
      case '\n':
        out += "\\n";
        break;
      default:
        out += c;
    }
  }
  return out + "\"";
}

/// A sqlite3 connection with throwing helpers.
class Db {
 public:
  Db(const std::string& path, int flags) : path_(path) {
    if (sqlite3_open_v2(path.c_str(), &db_, flags, nullptr) != SQLITE_OK) {
      std::string err = db_ != nullptr ? sqlite3_errmsg(db_) : "out of memory";
      sqlite3_close(db_);
      db_ = nullptr;
      throw std::runtime_error("recording: cannot open " + path + ": " + err);
    }
    sqlite3_busy_timeout(db_, 5000);
  }
  ~Db() { close(); }
  Db(const Db&) = delete;
  Db& operator=(const Db&) = delete;

  void close() {
    if (db_ != nullptr) sqlite3_close(db_);  // statements are finalized by their owners first
    db_ = nullptr;
  }
  sqlite3* get() const { return db_; }
  const std::string& path() const { return path_; }

  void exec(const char* sql) {
    char* err = nullptr;
    if (sqlite3_exec(db_, sql, nullptr, nullptr, &err) != SQLITE_OK) {
      std::string msg = err != nullptr ? err : sqlite3_errmsg(db_);
      sqlite3_free(err);
      throw std::runtime_error("recording: " + path_ + ": " + msg + " (in: " + sql + ")");
    }
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error("recording: " + path_ + ": " + what + ": " + sqlite3_errmsg(db_));
  }

 private:
  std::string path_;
  sqlite3* db_ = nullptr;
};

class Stmt {
 public:
  Stmt(Db& db, const char* sql) : db_(&db) {
    if (sqlite3_prepare_v2(db.get(), sql, -1, &s_, nullptr) != SQLITE_OK) db.fail(std::string("prepare ") + sql);
  }
  ~Stmt() { sqlite3_finalize(s_); }
  Stmt(const Stmt&) = delete;
  Stmt& operator=(const Stmt&) = delete;
  sqlite3_stmt* get() const { return s_; }
  /// SQLITE_ROW → true, SQLITE_DONE → false, else throws.
  bool step() {
    const int rc = sqlite3_step(s_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    db_->fail("step");
  }
  void reset() {
    sqlite3_reset(s_);
    sqlite3_clear_bindings(s_);
  }
  std::string text(int col) const {
    const unsigned char* t = sqlite3_column_text(s_, col);
    return t != nullptr ? std::string(reinterpret_cast<const char*>(t)) : std::string();
  }

 private:
  Db* db_;
  sqlite3_stmt* s_ = nullptr;
};

std::int64_t steady_ms() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

template <class PubSub, class Msg>
bool decode(const void* blob, int size, Msg& m) {
  return dds_convert::deserialize<PubSub>(static_cast<const std::uint8_t*>(blob), static_cast<std::size_t>(size), m);
}

// An EngineStatus recorded before its loss fields existed (triax_lost … sources_lost, appended at the end):
// the same CDR up to nav_publishers. It decodes, with those fields 0, when it is exactly that layout: its
// body padded to 8 bytes plus the loss fields' 60 bytes is the size of the message it decodes to.
bool decode_status(const void* blob, int size, msg::EngineStatus& m) {
  if (decode<msg::EngineStatusPubSubType>(blob, size, m)) return true;
  constexpr std::size_t kLossFieldBytes = 6 * 8 + 3 * 4;
  if (size < 8) return false;
  const auto* bytes = static_cast<const std::uint8_t*>(blob);
  std::vector<std::uint8_t> padded(bytes, bytes + size);
  const std::size_t body = static_cast<std::size_t>(size) - 4;
  padded.resize(4 + (body + 7) / 8 * 8 + kLossFieldBytes, 0);
  if (!dds_convert::deserialize<msg::EngineStatusPubSubType>(padded.data(), padded.size(), m)) return false;
  return dds_convert::serialize<msg::EngineStatusPubSubType>(m).size() == padded.size();
}

}  // namespace

// --- Recorder ----------------------------------------------------------------------------------------------

struct Recorder::Impl {
  RecorderOptions options;
  std::string folder, name, db_path;
  std::unique_ptr<Db> db;
  std::unique_ptr<Stmt> insert;
  std::int64_t topic_id[static_cast<int>(Kind::kCount)] = {0, 0, 0, 0, 0};
  RecordingStats stats, stats_at_open;

  std::mutex mutex;  // db, transaction state, stats (record() vs the flusher thread)
  std::condition_variable cv;
  bool in_txn = false;
  std::int64_t txn_start_ms = 0;
  std::size_t pending = 0;
  bool stop = false;
  bool failed = false;
  bool closed = false;
  bool schema4 = false;  // rosbag2 storage schema 4 tables (schema, metadata, message_definitions, type hashes)
  std::thread flusher;

  Impl(const std::string& folder_arg, RecorderOptions o) : options(o) {
    if (options.batch_messages < 1) throw std::invalid_argument("recorder: batch_messages must be >= 1");
    if (options.batch_interval.count() <= 0) throw std::invalid_argument("recorder: batch_interval must be > 0");
    fs::path p = fs::path(folder_arg).lexically_normal();
    if (p.filename().empty()) p = p.parent_path();
    folder = p.string();
    name = p.filename().string();
    if (name.empty() || name == "." || name == "..") {
      throw std::invalid_argument("recorder: bad recording folder '" + folder_arg + "'");
    }
    std::error_code ec;
    if (options.append) {
      open_existing(p);
    } else {
      if (fs::exists(p, ec)) {
        if (!fs::is_directory(p, ec) || !fs::is_empty(p, ec)) {
          throw std::runtime_error("recorder: '" + folder + "' exists and is not an empty folder");
        }
      } else if (!fs::create_directories(p, ec)) {
        throw std::runtime_error("recorder: cannot create folder '" + folder + "': " + ec.message());
      }
      db_path = (p / (name + "_0.db3")).string();
      db = std::make_unique<Db>(db_path, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_FULLMUTEX);
      db->exec("PRAGMA journal_mode=WAL;");
      db->exec(options.synchronous_full ? "PRAGMA synchronous=FULL;" : "PRAGMA synchronous=NORMAL;");
      // rosbag2_storage_sqlite3 SqliteStorage::initialize(), storage schema 4.
      db->exec("CREATE TABLE schema(schema_version INTEGER PRIMARY KEY, ros_distro TEXT NOT NULL);");
      db->exec(("INSERT INTO schema(schema_version, ros_distro) VALUES (" + std::to_string(kStorageSchemaVersion) +
                ", 'auvgrav');").c_str());
      db->exec("CREATE TABLE metadata(id INTEGER PRIMARY KEY, metadata_version INTEGER NOT NULL, metadata TEXT NOT NULL);");
      db->exec(
          "CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT NOT NULL, type TEXT NOT NULL, "
          "serialization_format TEXT NOT NULL, offered_qos_profiles TEXT NOT NULL, "
          "type_description_hash TEXT NOT NULL);");
      db->exec(
          "CREATE TABLE message_definitions(id INTEGER PRIMARY KEY, topic_type TEXT NOT NULL, encoding TEXT NOT NULL, "
          "encoded_message_definition TEXT NOT NULL, type_description_hash TEXT NOT NULL);");
      schema4 = true;
      db->exec(
          "CREATE TABLE messages(id INTEGER PRIMARY KEY, topic_id INTEGER NOT NULL, "
          "timestamp INTEGER NOT NULL, data BLOB NOT NULL);");
      db->exec("CREATE INDEX timestamp_idx ON messages (timestamp ASC);");
    }
    insert = std::make_unique<Stmt>(*db, "INSERT INTO messages (timestamp, topic_id, data) VALUES (?, ?, ?);");
    flusher = std::thread([this] { flush_loop(); });
  }

  ~Impl() { stop_flusher(); }

  void stop_flusher() {
    {
      std::lock_guard<std::mutex> lock(mutex);
      stop = true;
    }
    cv.notify_all();
    if (flusher.joinable()) flusher.join();
  }

  void flush_loop() {
    std::unique_lock<std::mutex> lock(mutex);
    const auto tick = std::max(options.batch_interval / 4, std::chrono::milliseconds(1));
    while (!stop) {
      cv.wait_for(lock, tick, [this] { return stop; });
      if (stop) break;
      if (in_txn && !failed && steady_ms() - txn_start_ms >= options.batch_interval.count()) {
        try {
          commit_locked();
        } catch (const std::exception& e) {
          failed = true;
          std::cerr << e.what() << '\n';
        }
      }
    }
  }

  /// RecorderOptions::append: the existing database of folder p, checked, its topics and counts loaded.
  void open_existing(const fs::path& p) {
    std::error_code ec;
    if (!fs::is_directory(p, ec)) throw std::runtime_error("recorder: cannot resume '" + folder + "': no such folder");
    fs::path file = p / (name + "_0.db3");
    try {  // metadata.yaml names the file when present (a clean close)
      const auto meta = read_recording_metadata(p.string());
      if (!meta.relative_file_paths.empty()) file = p / meta.relative_file_paths.front();
    } catch (const std::exception&) {
    }
    db_path = file.string();
    if (!fs::exists(file, ec)) throw std::runtime_error("recorder: cannot resume '" + folder + "': no database " + db_path);
    db = std::make_unique<Db>(db_path, SQLITE_OPEN_READWRITE | SQLITE_OPEN_FULLMUTEX);
    {
      Stmt st(*db, "PRAGMA quick_check;");
      const std::string r = st.step() ? st.text(0) : std::string("no answer");
      if (r != "ok") throw std::runtime_error("recorder: cannot resume " + db_path + ": integrity check failed: " + r);
    }
    {
      Stmt st(*db, "SELECT COUNT(*) FROM sqlite_master WHERE type='table' AND name IN ('topics','messages');");
      st.step();
      if (sqlite3_column_int(st.get(), 0) != 2) {
        throw std::runtime_error("recorder: cannot resume " + db_path + ": no rosbag2 topics/messages tables");
      }
    }
    db->exec("PRAGMA journal_mode=WAL;");
    db->exec(options.synchronous_full ? "PRAGMA synchronous=FULL;" : "PRAGMA synchronous=NORMAL;");
    {  // a recording of schema 4 (ours since issue 14) or an older one (no schema table): continued as it is
      Stmt st(*db, "SELECT COUNT(*) FROM sqlite_master WHERE type='table' AND name IN ('schema','metadata','message_definitions');");
      st.step();
      schema4 = sqlite3_column_int(st.get(), 0) == 3;
    }
    if (schema4) {  // a schema-4 recording made before the type hashes were computed: its empty hashes filled in
      for (const char* table : {"topics", "message_definitions"}) {
        for (const TopicDef& d : kTopics) {
          const std::string& hash = type_hash(d.type);
          Stmt up(*db, (std::string("UPDATE ") + table + " SET type_description_hash = ? WHERE " +
                        (std::string(table) == "topics" ? "type" : "topic_type") + " = ? AND type_description_hash = '';")
                           .c_str());
          sqlite3_bind_text(up.get(), 1, hash.data(), static_cast<int>(hash.size()), SQLITE_TRANSIENT);
          sqlite3_bind_text(up.get(), 2, d.type.data(), static_cast<int>(d.type.size()), SQLITE_TRANSIENT);
          up.step();
        }
      }
    }
    std::map<std::int64_t, int> kind_of_id;
    {
      Stmt st(*db, "SELECT id, name, type FROM topics ORDER BY id;");
      while (st.step()) {
        Kind k;
        for (const TopicDef& d : kTopics) {
          if (d.name == st.text(1) && d.type != st.text(2)) {
            throw std::runtime_error("recorder: cannot resume " + db_path + ": topic '" + st.text(1) + "' has type '" +
                                     st.text(2) + "', expected '" + std::string(d.type) + "'");
          }
        }
        if (!kind_of_type(st.text(2), k)) continue;  // a topic we do not write: kept as it is
        if (st.text(1) != def(k).name) {
          throw std::runtime_error("recorder: cannot resume " + db_path + ": topic '" + st.text(1) + "' has type " +
                                   st.text(2) + " (expected the name " + std::string(def(k).name) + ")");
        }
        topic_id[static_cast<int>(k)] = sqlite3_column_int64(st.get(), 0);
        kind_of_id[sqlite3_column_int64(st.get(), 0)] = static_cast<int>(k);
      }
    }
    {
      Stmt st(*db, "SELECT topic_id, COUNT(*), MIN(timestamp), MAX(timestamp) FROM messages GROUP BY topic_id;");
      bool any = false;
      while (st.step()) {
        const auto count = static_cast<std::uint64_t>(sqlite3_column_int64(st.get(), 1));
        const auto it = kind_of_id.find(sqlite3_column_int64(st.get(), 0));
        switch (it == kind_of_id.end() ? -1 : it->second) {
          case static_cast<int>(Kind::kTriax):
            stats.triax += count;
            break;
          case static_cast<int>(Kind::kNav):
            stats.nav += count;
            break;
          case static_cast<int>(Kind::kGravity):
            stats.gravity += count;
            break;
          case static_cast<int>(Kind::kStatus):
            stats.status += count;
            break;
          case static_cast<int>(Kind::kSourceStatus):
            stats.source_status += count;
            break;
          default:
            stats.other += count;
        }
        stats.total += count;
        const std::int64_t lo = sqlite3_column_int64(st.get(), 2), hi = sqlite3_column_int64(st.get(), 3);
        stats.start_ns = any ? std::min(stats.start_ns, lo) : lo;
        stats.end_ns = any ? std::max(stats.end_ns, hi) : hi;
        any = true;
      }
    }
    {
      Stmt st(*db, "SELECT COALESCE(MAX(id), 0) FROM messages;");
      st.step();
      stats.last_id = sqlite3_column_int64(st.get(), 0);
    }
    stats_at_open = stats;
    const fs::path meta = p / "metadata.yaml";
    if (fs::exists(meta, ec) && !fs::remove(meta, ec)) {
      throw std::runtime_error("recorder: cannot remove the stale " + meta.string() + ": " + ec.message());
    }
  }

  void check_usable() const {
    if (closed) throw std::logic_error("recorder: " + folder + " is closed");
    if (failed) throw std::runtime_error("recorder: " + folder + " failed earlier; not recording");
  }

  void begin_locked() {
    db->exec("BEGIN TRANSACTION;");
    in_txn = true;
    txn_start_ms = steady_ms();
  }

  void commit_locked() {
    if (!in_txn) return;
    db->exec("COMMIT;");
    in_txn = false;
    pending = 0;
  }

  std::int64_t topic_locked(Kind k) {
    auto& id = topic_id[static_cast<int>(k)];
    if (id != 0) return id;
    const TopicDef& d = def(k);
    if (schema4) {  // the type's definition, once per type (rosbag2 writes it with the first topic of the type)
      Stmt have(*db, "SELECT COUNT(*) FROM message_definitions WHERE topic_type = ?;");
      sqlite3_bind_text(have.get(), 1, d.type.data(), static_cast<int>(d.type.size()), SQLITE_TRANSIENT);
      have.step();
      if (sqlite3_column_int(have.get(), 0) == 0) {
        const std::string_view msg = message_definition(d.type);
        const std::string& hash = type_hash(d.type);
        Stmt md(*db,
                "INSERT INTO message_definitions (topic_type, encoding, encoded_message_definition, "
                "type_description_hash) VALUES (?, 'ros2msg', ?, ?);");
        sqlite3_bind_text(md.get(), 1, d.type.data(), static_cast<int>(d.type.size()), SQLITE_TRANSIENT);
        sqlite3_bind_text(md.get(), 2, msg.data(), static_cast<int>(msg.size()), SQLITE_TRANSIENT);
        sqlite3_bind_text(md.get(), 3, hash.data(), static_cast<int>(hash.size()), SQLITE_TRANSIENT);
        md.step();
      }
    }
    Stmt st(*db, schema4 ? "INSERT INTO topics (name, type, serialization_format, offered_qos_profiles, "
                           "type_description_hash) VALUES (?, ?, 'cdr', ?, ?);"
                         : "INSERT INTO topics (name, type, serialization_format, offered_qos_profiles) "
                           "VALUES (?, ?, 'cdr', ?);");
    sqlite3_bind_text(st.get(), 1, d.name.data(), static_cast<int>(d.name.size()), SQLITE_TRANSIENT);
    sqlite3_bind_text(st.get(), 2, d.type.data(), static_cast<int>(d.type.size()), SQLITE_TRANSIENT);
    sqlite3_bind_text(st.get(), 3, d.qos_yaml, -1, SQLITE_STATIC);
    if (schema4) {
      const std::string& hash = type_hash(d.type);
      sqlite3_bind_text(st.get(), 4, hash.data(), static_cast<int>(hash.size()), SQLITE_TRANSIENT);
    }
    st.step();
    id = sqlite3_last_insert_rowid(db->get());
    return id;
  }

  void write(Kind k, const std::vector<std::uint8_t>& data, std::int64_t t_ns) {
    std::lock_guard<std::mutex> lock(mutex);
    check_usable();
    try {
      if (!in_txn) begin_locked();
      const std::int64_t tid = topic_locked(k);
      sqlite3_bind_int64(insert->get(), 1, t_ns);
      sqlite3_bind_int64(insert->get(), 2, tid);
      sqlite3_bind_blob(insert->get(), 3, data.data(), static_cast<int>(data.size()), SQLITE_STATIC);
      insert->step();
      insert->reset();
      stats.last_id = sqlite3_last_insert_rowid(db->get());
      ++pending;
      switch (k) {
        case Kind::kTriax:
          ++stats.triax;
          break;
        case Kind::kNav:
          ++stats.nav;
          break;
        case Kind::kGravity:
          ++stats.gravity;
          break;
        case Kind::kStatus:
          ++stats.status;
          break;
        case Kind::kSourceStatus:
          ++stats.source_status;
          break;
        case Kind::kCount:
          break;
      }
      if (stats.total == 0 || t_ns < stats.start_ns) stats.start_ns = t_ns;
      if (stats.total == 0 || t_ns > stats.end_ns) stats.end_ns = t_ns;
      ++stats.total;
      if (pending >= options.batch_messages) commit_locked();
    } catch (...) {
      failed = true;
      throw;
    }
  }

  void close() {
    if (closed) return;
    stop_flusher();
    std::lock_guard<std::mutex> lock(mutex);
    closed = true;
    if (failed) {  // keep what was committed; no metadata for a failed recording
      insert.reset();
      db->close();
      throw std::runtime_error("recorder: " + folder + " had failed; closed without metadata.yaml");
    }
    commit_locked();
    insert.reset();
    const std::string metadata = metadata_yaml_locked();
    if (schema4) {  // rosbag2 keeps the bag's metadata in the database too (one row: the last close)
      db->exec("DELETE FROM metadata;");
      Stmt st(*db, "INSERT INTO metadata (metadata_version, metadata) VALUES (?, ?);");
      sqlite3_bind_int(st.get(), 1, kMetadataVersion);
      sqlite3_bind_text(st.get(), 2, metadata.data(), static_cast<int>(metadata.size()), SQLITE_TRANSIENT);
      st.step();
    }
    db->exec("PRAGMA journal_mode=DELETE;");  // checkpoints the WAL: one self-contained .db3
    db->close();
    const fs::path final_path = fs::path(folder) / "metadata.yaml";
    const fs::path tmp_path = fs::path(folder) / "metadata.yaml.tmp";
    {
      std::ofstream out(tmp_path, std::ios::binary | std::ios::trunc);
      out << metadata;
      out.flush();
      if (!out) throw std::runtime_error("recorder: cannot write " + tmp_path.string());
    }
    std::error_code ec;
    fs::rename(tmp_path, final_path, ec);
    if (ec) throw std::runtime_error("recorder: cannot write " + final_path.string() + ": " + ec.message());
  }

  /// rosbag2 metadata, version 5, from the database contents (as SqliteStorage::get_metadata).
  std::string metadata_yaml_locked() {
    Stmt st(*db,
            "SELECT topics.name, topics.type, topics.serialization_format, topics.offered_qos_profiles, "
            "COUNT(messages.id), MIN(messages.timestamp), MAX(messages.timestamp) FROM topics "
            "LEFT JOIN messages ON messages.topic_id = topics.id GROUP BY topics.id ORDER BY topics.id;");
    std::ostringstream topics;
    std::uint64_t total = 0;
    std::int64_t t_min = std::numeric_limits<std::int64_t>::max(), t_max = std::numeric_limits<std::int64_t>::min();
    while (st.step()) {
      const auto count = static_cast<std::uint64_t>(sqlite3_column_int64(st.get(), 4));
      if (count > 0) {
        t_min = std::min<std::int64_t>(t_min, sqlite3_column_int64(st.get(), 5));
        t_max = std::max<std::int64_t>(t_max, sqlite3_column_int64(st.get(), 6));
      }
      total += count;
      topics << "    - topic_metadata:\n"
             << "        name: " << st.text(0) << "\n"
             << "        type: " << st.text(1) << "\n"
             << "        serialization_format: " << st.text(2) << "\n"
             << "        offered_qos_profiles: " << yaml_quote(st.text(3)) << "\n";
      if (schema4) topics << "        type_description_hash: " << type_hash(st.text(1)) << "\n";
      topics << "      message_count: " << count << "\n";
    }
    if (total == 0) t_min = t_max = 0;
    const std::string file = name + "_0.db3";
    std::ostringstream y;
    y << "rosbag2_bagfile_information:\n"
      << "  version: " << (schema4 ? kMetadataVersion : 5) << "\n"
      << "  storage_identifier: sqlite3\n"
      << "  duration:\n    nanoseconds: " << (t_max - t_min) << "\n"
      << "  starting_time:\n    nanoseconds_since_epoch: " << t_min << "\n"
      << "  message_count: " << total << "\n"
      << "  topics_with_message_count:" << (topics.str().empty() ? " []\n" : "\n") << topics.str()
      << "  compression_format: \"\"\n"
      << "  compression_mode: \"\"\n"
      << "  relative_file_paths:\n    - " << file << "\n"
      << "  files:\n"
      << "    - path: " << file << "\n"
      << "      starting_time:\n        nanoseconds_since_epoch: " << t_min << "\n"
      << "      duration:\n        nanoseconds: " << (t_max - t_min) << "\n"
      << "      message_count: " << total << "\n";
    if (schema4) y << "  custom_data:\n    auvgrav_bag_time: receive\n  ros_distro: auvgrav\n";
    return y.str();
  }
};

Recorder::Recorder(const std::string& folder, RecorderOptions options)
    : impl_(std::make_unique<Impl>(folder, options)) {}

Recorder::~Recorder() {
  try {
    impl_->close();
  } catch (const std::exception& e) {
    std::cerr << e.what() << '\n';
  }
}

void Recorder::record(const TriaxSample& s, std::int64_t receive_time_ns) {
  impl_->write(Kind::kTriax, dds_convert::serialize<msg::TriaxSamplePubSubType>(dds_convert::to_msg(s)),
               receive_time_ns);
}
void Recorder::record(const NavSample& s, std::int64_t receive_time_ns) {
  impl_->write(Kind::kNav, dds_convert::serialize<msg::NavSolutionPubSubType>(dds_convert::to_msg(s)), receive_time_ns);
}
void Recorder::record(const engine::TrackPoint& p, std::int64_t time_ns) {
  impl_->write(Kind::kGravity, dds_convert::serialize<msg::GravityOutputPubSubType>(dds_convert::to_msg(p)), time_ns);
}
void Recorder::record(const EngineStatusMsg& s, std::int64_t time_ns) {
  impl_->write(Kind::kStatus, dds_convert::serialize<msg::EngineStatusPubSubType>(dds_convert::to_msg(s)), time_ns);
}

void Recorder::record(const SourceStatusMsg& s, std::int64_t receive_time_ns) {
  impl_->write(Kind::kSourceStatus, dds_convert::serialize<msg::SourceStatusPubSubType>(dds_convert::to_msg(s)),
               receive_time_ns);
}

void Recorder::flush() {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  impl_->check_usable();
  try {
    impl_->commit_locked();
  } catch (...) {
    impl_->failed = true;
    throw;
  }
}

void Recorder::close() { impl_->close(); }

RecordingStats Recorder::stats() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->stats;
}
RecordingStats Recorder::stats_at_open() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->stats_at_open;
}
const std::string& Recorder::folder() const { return impl_->folder; }
const std::string& Recorder::db_path() const { return impl_->db_path; }

// --- metadata.yaml -------------------------------------------------------------------------------------------

RecordingMetadata read_recording_metadata(const std::string& folder) {
  const std::string path = (fs::path(folder) / "metadata.yaml").string();
  try {
    const YAML::Node root = YAML::LoadFile(path);
    const YAML::Node info = root["rosbag2_bagfile_information"];
    if (!info) throw std::runtime_error("no rosbag2_bagfile_information");
    RecordingMetadata m;
    m.version = info["version"].as<int>();
    m.storage_identifier = info["storage_identifier"].as<std::string>();
    for (const auto& f : info["relative_file_paths"]) m.relative_file_paths.push_back(f.as<std::string>());
    m.starting_time_ns = info["starting_time"]["nanoseconds_since_epoch"].as<std::int64_t>();
    m.duration_ns = info["duration"]["nanoseconds"].as<std::int64_t>();
    m.message_count = info["message_count"].as<std::uint64_t>();
    for (const auto& t : info["topics_with_message_count"]) {
      RecordingMetadata::Topic topic;
      topic.name = t["topic_metadata"]["name"].as<std::string>();
      topic.type = t["topic_metadata"]["type"].as<std::string>();
      topic.serialization_format = t["topic_metadata"]["serialization_format"].as<std::string>();
      topic.message_count = t["message_count"].as<std::uint64_t>();
      m.topics.push_back(topic);
    }
    return m;
  } catch (const YAML::Exception& e) {
    throw std::runtime_error("recording: " + path + ": " + e.what());
  }
}

// --- RecordingReader ---------------------------------------------------------------------------------------

struct RecordingReader::Impl {
  std::string db_path;
  std::unique_ptr<Db> db;
  std::unique_ptr<Stmt> query;
  std::map<std::int64_t, std::pair<std::string, int>> topics;  // id → (name, Kind or -1)

  Impl(const std::string& path, Order order) {
    fs::path p(path);
    std::error_code ec;
    if (fs::is_directory(p, ec)) {
      fs::path dir = p.lexically_normal();
      if (dir.filename().empty()) dir = dir.parent_path();
      fs::path candidate = dir / (dir.filename().string() + "_0.db3");
      try {  // metadata.yaml names the file when present
        const auto meta = read_recording_metadata(dir.string());
        if (!meta.relative_file_paths.empty()) candidate = dir / meta.relative_file_paths.front();
      } catch (const std::exception&) {
      }
      p = candidate;
    }
    db_path = p.string();
    if (!fs::exists(p, ec)) throw std::runtime_error("recording: no database " + db_path);
    db = std::make_unique<Db>(db_path, SQLITE_OPEN_READONLY | SQLITE_OPEN_FULLMUTEX);
    {
      Stmt st(*db, "SELECT COUNT(*) FROM sqlite_master WHERE type='table' AND name IN ('topics','messages');");
      st.step();
      if (sqlite3_column_int(st.get(), 0) != 2) {
        throw std::runtime_error("recording: " + db_path + " has no rosbag2 topics/messages tables");
      }
    }
    {
      Stmt st(*db, "SELECT id, name, type FROM topics ORDER BY id;");
      while (st.step()) {
        Kind k;
        const std::string name = st.text(1), type = st.text(2);
        const int kind = kind_of_type(type, k) ? static_cast<int>(k) : -1;
        // One of our topic names with another type would be skipped without a word (its messages
        // counted as "other"): a recording whose /auvgrav/triax is not TriaxSample is refused instead.
        for (const TopicDef& d : kTopics) {
          if (d.name == name && d.type != type) {
            throw std::runtime_error("recording: " + db_path + ": topic '" + name + "' has type '" + type +
                                     "', expected '" + std::string(d.type) + "'");
          }
        }
        topics[sqlite3_column_int64(st.get(), 0)] = {name, kind};
      }
    }
    query = std::make_unique<Stmt>(*db, order == Order::kTimestamp
                                            ? "SELECT id, topic_id, timestamp, data FROM messages "
                                              "ORDER BY timestamp, id;"
                                            : "SELECT id, topic_id, timestamp, data FROM messages ORDER BY id;");
  }

  ~Impl() {
    query.reset();
    db->close();
  }

  bool next(RecordedMessage& out) {
    while (query->step()) {
      sqlite3_stmt* s = query->get();
      const std::int64_t id = sqlite3_column_int64(s, 0);
      auto it = topics.find(sqlite3_column_int64(s, 1));
      if (it == topics.end() || it->second.second < 0) continue;  // unknown topic: skipped, counted in stats
      const void* blob = sqlite3_column_blob(s, 3);
      const int size = sqlite3_column_bytes(s, 3);
      bool ok = false;
      switch (static_cast<Kind>(it->second.second)) {
        case Kind::kTriax: {
          msg::TriaxSample m;
          ok = decode<msg::TriaxSamplePubSubType>(blob, size, m);
          if (ok) out.sample = dds_convert::from_msg(m);
          break;
        }
        case Kind::kNav: {
          msg::NavSolution m;
          ok = decode<msg::NavSolutionPubSubType>(blob, size, m);
          if (ok) out.sample = dds_convert::from_msg(m);
          break;
        }
        case Kind::kGravity: {
          msg::GravityOutput m;
          ok = decode<msg::GravityOutputPubSubType>(blob, size, m);
          if (ok) out.sample = dds_convert::from_msg(m);
          break;
        }
        case Kind::kStatus: {
          msg::EngineStatus m;
          ok = decode_status(blob, size, m);  // also the layout before the loss fields
          if (ok) out.sample = dds_convert::from_msg(m);
          break;
        }
        case Kind::kSourceStatus: {
          msg::SourceStatus m;
          ok = decode<msg::SourceStatusPubSubType>(blob, size, m);
          if (ok) out.sample = dds_convert::from_msg(m);
          break;
        }
        case Kind::kCount:
          break;
      }
      if (!ok) {
        throw std::runtime_error("recording: " + db_path + ": message id " + std::to_string(id) + " on " +
                                 it->second.first + " does not decode (" + std::to_string(size) + " bytes)");
      }
      out.id = id;
      out.timestamp_ns = sqlite3_column_int64(s, 2);
      out.topic = it->second.first;
      return true;
    }
    return false;
  }

  RecordingStats stats() const {
    RecordingStats r;
    Stmt st(*db, "SELECT topic_id, COUNT(*), MIN(timestamp), MAX(timestamp) FROM messages GROUP BY topic_id;");
    bool any = false;
    while (st.step()) {
      const auto count = static_cast<std::uint64_t>(sqlite3_column_int64(st.get(), 1));
      auto it = topics.find(sqlite3_column_int64(st.get(), 0));
      const int kind = it == topics.end() ? -1 : it->second.second;
      switch (kind) {
        case static_cast<int>(Kind::kTriax):
          r.triax += count;
          break;
        case static_cast<int>(Kind::kNav):
          r.nav += count;
          break;
        case static_cast<int>(Kind::kGravity):
          r.gravity += count;
          break;
        case static_cast<int>(Kind::kStatus):
          r.status += count;
          break;
        case static_cast<int>(Kind::kSourceStatus):
          r.source_status += count;
          break;
        default:
          r.other += count;
      }
      r.total += count;
      const std::int64_t lo = sqlite3_column_int64(st.get(), 2), hi = sqlite3_column_int64(st.get(), 3);
      r.start_ns = any ? std::min(r.start_ns, lo) : lo;
      r.end_ns = any ? std::max(r.end_ns, hi) : hi;
      any = true;
    }
    Stmt last(*db, "SELECT COALESCE(MAX(id), 0) FROM messages;");
    last.step();
    r.last_id = sqlite3_column_int64(last.get(), 0);
    return r;
  }
};

RecordingReader::RecordingReader(const std::string& folder_or_db3, Order order)
    : impl_(std::make_unique<Impl>(folder_or_db3, order)) {}
RecordingReader::~RecordingReader() = default;
bool RecordingReader::next(RecordedMessage& out) { return impl_->next(out); }
RecordingStats RecordingReader::stats() const { return impl_->stats(); }
std::uint64_t RecordingReader::count_after(std::string_view topic, std::int64_t after_id) const {
  Stmt st(*impl_->db,
          "SELECT COUNT(*) FROM messages JOIN topics ON topics.id = messages.topic_id "
          "WHERE topics.name = ? AND messages.id > ?;");
  sqlite3_bind_text(st.get(), 1, topic.data(), static_cast<int>(topic.size()), SQLITE_TRANSIENT);
  sqlite3_bind_int64(st.get(), 2, after_id);
  st.step();
  return static_cast<std::uint64_t>(sqlite3_column_int64(st.get(), 0));
}
std::vector<RecordedTopic> RecordingReader::topics() const {
  std::vector<RecordedTopic> out;
  Stmt st(*impl_->db, "SELECT id, name, type, serialization_format, offered_qos_profiles FROM topics ORDER BY id;");
  while (st.step()) {
    out.push_back({sqlite3_column_int64(st.get(), 0), st.text(1), st.text(2), st.text(3), st.text(4)});
  }
  return out;
}
const std::string& RecordingReader::db_path() const { return impl_->db_path; }

}  // namespace auvgrav::io
