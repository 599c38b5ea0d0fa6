#pragma once
/// @file recording.hpp
/// Recording of everything the live engine received (and what it published), in the rosbag2 SQLite3
/// layout of the current rosbag2 storage plugin (storage schema 4, metadata version 8: rosbag2 now writes 9,
/// which differs only in the QoS form, and reads 8; the rosbags library reads up to 8), so that ROS 2
/// tools read it without help: the message definitions are in the bag, so `ros2 bag info`, the `rosbags`
/// library or any reader that decodes from the stored definitions needs no auvgrav package; `ros2 bag play`
/// republishes the messages, and a ROS 2 node that subscribes to them needs the auvgrav_msgs package
/// built (io/dds/msg/README.md). Any SQLite tool reads it too, and reprocessing starts from exactly what
/// the vehicle saw. No SQLite, Fast DDS or generated type appears here.
///
/// Layout: a folder NAME/ with
///   * NAME_0.db3 — SQLite3, rosbag2_storage_sqlite3's schema 4:
///       CREATE TABLE schema(schema_version INTEGER PRIMARY KEY, ros_distro TEXT NOT NULL);  -- (4, 'auvgrav')
///       CREATE TABLE metadata(id INTEGER PRIMARY KEY, metadata_version INTEGER NOT NULL, metadata TEXT NOT NULL);
///       CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT NOT NULL, type TEXT NOT NULL,
///                           serialization_format TEXT NOT NULL, offered_qos_profiles TEXT NOT NULL,
///                           type_description_hash TEXT NOT NULL);
///       CREATE TABLE message_definitions(id INTEGER PRIMARY KEY, topic_type TEXT NOT NULL,
///                           encoding TEXT NOT NULL, encoded_message_definition TEXT NOT NULL,
///                           type_description_hash TEXT NOT NULL);
///       CREATE TABLE messages(id INTEGER PRIMARY KEY, topic_id INTEGER NOT NULL,
///                             timestamp INTEGER NOT NULL, data BLOB NOT NULL);
///       CREATE INDEX timestamp_idx ON messages (timestamp ASC);
///     topics.name is the ROS 2 name (kRosTopic*: "/auvgrav/triax", the DDS topic without "rt"),
///     topics.type the ROS 2 type ("auvgrav_msgs/msg/TriaxSample"), serialization_format "cdr",
///     offered_qos_profiles the writer QoS in rosbag2's YAML form (dds.hpp documents the QoS).
///     message_definitions: one row per type, encoding "ros2msg", the text of io/dds/msg/<Type>.msg (built
///     in). type_description_hash, in both tables and in metadata.yaml, is the type's RIHS01 hash (REP
///     2011), computed from that .msg text as ROS 2's rosidl_generator_type_description computes it
///     (ros2_type_hash.hpp; what rmw announces for the type, so a reader can match a live graph). A
///     schema-4 recording made before the hashes were computed gets them filled in when it is resumed.
///     metadata: one row, version 8, the metadata.yaml text below, written by close().
///     messages.timestamp — the bag time — is the **receive time** of the sample (UTC ns of the engine's
///     clock, as rosbag2 records), so `ros2 bag play` replays the arrival order and pacing the engine saw;
///     the source stamp (when the sensor or navigation formed the sample) is the payload's t_ns, and
///     the engine's output is computed from it. messages.data: the CDR payload exactly as on the wire,
///     4-byte encapsulation header (00 01 00 00, CDR little endian) + body, produced by the fastddsgen
///     PubSubTypes. messages.id is the order of record() calls.
///   * metadata.yaml — rosbag2_bagfile_information, version 8: storage_identifier sqlite3,
///     relative_file_paths, files, duration, starting_time, message_count, topics_with_message_count (with
///     type_description_hash), compression_format/mode "", custom_data {auvgrav_bag_time: receive},
///     ros_distro auvgrav — written by close(). A recording whose process died has no metadata.yaml (as
///     with rosbag2; `ros2 bag reindex` or RecordingReader, which reads the .db3, still work).
///   A recording made before schema 4 (no schema table) is read, and continued by --resume, as it is.
///
/// Durability: the database is in WAL mode while recording (synchronous NORMAL, or FULL with
/// RecorderOptions::synchronous_full). Messages are written
/// inside transactions committed every RecorderOptions::batch_messages messages and at least every
/// batch_interval (a background thread commits a transaction older than that), so a crash loses at most
/// the last uncommitted batch and never leaves a half-written message; close() commits everything,
/// switches the file back to a rollback journal (a plain single-file .db3) and writes metadata.yaml.

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "auvgrav/engine/track.hpp"
#include "auvgrav/io/dds/dds.hpp"
#include "auvgrav/models/samples.hpp"

namespace auvgrav::io {

inline constexpr std::string_view kRosTopicTriax = "/auvgrav/triax";
inline constexpr std::string_view kRosTopicNav = "/auvgrav/nav";
inline constexpr std::string_view kRosTopicGravity = "/auvgrav/gravity";
inline constexpr std::string_view kRosTopicStatus = "/auvgrav/status";
inline constexpr std::string_view kRosTopicSourceStatus = "/auvgrav/source_status";

struct RecorderOptions {
  std::size_t batch_messages = 1000;               ///< commit after this many messages (≥ 1)
  std::chrono::milliseconds batch_interval{1000};  ///< … or when the open transaction is this old (> 0)
  /// Continue an existing recording (an engine restarting mid-mission): the folder's .db3 is opened, its
  /// integrity checked (PRAGMA quick_check), its topics table kept and messages.id continued;
  /// metadata.yaml (stale from now on) is removed and written again by close().
  bool append = false;
  /// PRAGMA synchronous=FULL instead of NORMAL: every commit is fsync'ed, so a power loss cannot take
  /// back a committed transaction (with NORMAL a process crash cannot, a power loss may).
  bool synchronous_full = false;
};

/// Message counts of a recording.
struct RecordingStats {
  std::uint64_t triax = 0, nav = 0, gravity = 0, status = 0;
  std::uint64_t source_status = 0;  ///< /auvgrav/source_status (none in a recording made before it existed)
  std::uint64_t other = 0;  ///< messages of topics this reader does not know (skipped by next())
  std::uint64_t total = 0;
  std::int64_t start_ns = 0;  ///< smallest timestamp (0 when empty)
  std::int64_t end_ns = 0;    ///< largest timestamp
  std::int64_t last_id = 0;   ///< largest messages.id (0 when empty)
};

/// Writes one recording. Not thread-safe: call from one thread (its own background thread only commits).
class Recorder {
 public:
  /// Creates `folder` (which must not exist, or be an empty directory) and folder/<name>_0.db3, where
  /// <name> is the folder's last path component. With options.append, opens that database instead; the
  /// folder and database must exist, hold the rosbag2 tables and pass the integrity check.
  /// @throws std::invalid_argument for bad options, std::runtime_error naming the path otherwise.
  explicit Recorder(const std::string& folder, RecorderOptions options = {});
  /// Closes if still open; errors are printed to stderr (destructors do not throw).
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  /// Records a received input sample under its topic, stamped with the receive time (UTC ns).
  /// @throws std::runtime_error on a database error (disk full…). The recorder is then failed: every
  ///         later call throws; what was committed before stays readable.
  void record(const TriaxSample& s, std::int64_t receive_time_ns);
  void record(const NavSample& s, std::int64_t receive_time_ns);
  /// Records a published output (time = when it was published).
  void record(const engine::TrackPoint& p, std::int64_t time_ns);
  void record(const EngineStatusMsg& s, std::int64_t time_ns);
  /// Records a received input publisher's status (rt/auvgrav/source_status), stamped with the receive time.
  void record(const SourceStatusMsg& s, std::int64_t receive_time_ns);

  /// Commits the open transaction now.
  void flush();
  /// Commits, writes metadata.yaml, closes the database. Idempotent. @throws std::runtime_error.
  void close();

  /// Counts of everything in the recording (with append: what was there plus what was recorded since).
  RecordingStats stats() const;
  /// With append: the counts found when the recording was opened.
  RecordingStats stats_at_open() const;
  const std::string& folder() const;
  const std::string& db_path() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// One message read back.
struct RecordedMessage {
  std::int64_t id = 0;            ///< messages.id (recording order)
  std::int64_t timestamp_ns = 0;  ///< messages.timestamp (receive time, UTC ns)
  std::string topic;              ///< ROS 2 topic name
  std::variant<TriaxSample, NavSample, engine::TrackPoint, EngineStatusMsg, SourceStatusMsg> sample;
};

/// One row of the topics table.
struct RecordedTopic {
  std::int64_t id = 0;
  std::string name, type, serialization_format, offered_qos_profiles;
};

/// What metadata.yaml says (parsed, for checks and `info`-style printing).
struct RecordingMetadata {
  int version = 0;
  std::string storage_identifier;
  std::vector<std::string> relative_file_paths;
  std::int64_t starting_time_ns = 0;
  std::int64_t duration_ns = 0;
  std::uint64_t message_count = 0;
  struct Topic {
    std::string name, type, serialization_format;
    std::uint64_t message_count = 0;
  };
  std::vector<Topic> topics;
};

/// Reads metadata.yaml of a recording folder. @throws std::runtime_error if missing or malformed.
RecordingMetadata read_recording_metadata(const std::string& folder);

/// Reads a recording (the folder, or a .db3 directly) message by message.
class RecordingReader {
 public:
  enum class Order {
    kTimestamp,  ///< by (timestamp, id): rosbag2's play order
    kRecorded,   ///< by id: the order the recorder was called in (the live engine's consumption order;
                 ///< use this to replay the live path exactly)
  };
  /// @throws std::runtime_error when the database cannot be opened or lacks the rosbag2 tables.
  explicit RecordingReader(const std::string& folder_or_db3, Order order = Order::kTimestamp);
  ~RecordingReader();
  RecordingReader(const RecordingReader&) = delete;
  RecordingReader& operator=(const RecordingReader&) = delete;

  /// Next message of a known topic, decoded; false at the end. Messages of unknown topics are skipped
  /// (RecordingStats::other); a payload that does not decode throws std::runtime_error naming its id.
  bool next(RecordedMessage& out);

  /// Counts from the database (not from metadata.yaml).
  RecordingStats stats() const;
  /// Messages of one ROS 2 topic (e.g. kRosTopicGravity) with messages.id > after_id.
  std::uint64_t count_after(std::string_view topic, std::int64_t after_id) const;
  std::vector<RecordedTopic> topics() const;
  const std::string& db_path() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace auvgrav::io
