#pragma once
/// @file dds.hpp
/// Live transport over DDS (Fast DDS 2.9) behind a plain-C++ API. No Fast DDS, fastcdr or generated
/// type appears here (style.md point 2): every class is a pimpl, and the samples are the project's plain
/// structs (models/samples.hpp, engine/track.hpp).
///
/// Topics and types (ROS 2 compatible: topic "rt/<ros name>", type "<pkg>::msg::dds_::<T>_", @final
/// structs, CDR; the IDL is io/dds/idl/, the matching ROS 2 .msg files are io/dds/msg/):
///
///   topic               ROS 2 name        DDS type                                 plain struct
///   rt/auvgrav/triax    /auvgrav/triax    auvgrav_msgs::msg::dds_::TriaxSample_    TriaxSample
///   rt/auvgrav/nav      /auvgrav/nav      auvgrav_msgs::msg::dds_::NavSolution_    NavSample
///   rt/auvgrav/gravity  /auvgrav/gravity  auvgrav_msgs::msg::dds_::GravityOutput_  engine::TrackPoint
///   rt/auvgrav/status   /auvgrav/status   auvgrav_msgs::msg::dds_::EngineStatus_   EngineStatusMsg
///   rt/auvgrav/source_status  /auvgrav/source_status  auvgrav_msgs::msg::dds_::SourceStatus_  SourceStatusMsg
///
/// Everything on the wire is SI (gravity terms in m/s², not mGal); time stamps are one int64 t_ns,
/// UTC nanoseconds since the Unix epoch (the engine's time base), not builtin_interfaces/Time.
///
/// QoS per topic (writers and readers alike; data sharing off everywhere — it made latency worse in the
/// toolchain measurements and leaves files in /dev/shm):
///
///   * triax, nav (sensor inputs, must never be silently dropped): RELIABLE, VOLATILE, history KEEP_ALL
///     bounded by resource limits max_samples = max_samples_per_instance = kInputHistoryDepth (1000),
///     max_instances 1. Memory is bounded on both sides, and nothing is dropped: a reader whose history
///     is full refuses (does not acknowledge) further samples, the writer keeps them and re-sends, and
///     when the writer's own 1000 samples are all unacknowledged its publish() blocks for at most
///     WriterOptions::max_blocking and then returns false (counted in WriterStats::failed) — back-pressure
///     to the producer instead of loss. KEEP_LAST was measured and rejected: with KEEP_LAST 1000 on both
///     sides, a reader consuming at 5 kHz lost 8400 of 10 000 samples published at full speed from another
///     process (Fast DDS replaces the oldest unacknowledged sample). KEEP_ALL is not a matching criterion,
///     so a third-party KEEP_LAST writer (e.g. a ROS 2 default publisher) still matches our reader.
///     Inputs across an engine restart: the input writers are TRANSIENT_LOCAL and keep their last
///     kInputBacklogDepth samples (KEEP_ALL, so a sample is only dropped from the writer's history once
///     every matched reader acknowledged it and room is needed); InputSubscriber is TRANSIENT_LOCAL by
///     default, so a restarted engine receives that history on matching. The engine removes what its
///     recording already holds and counts what could not be recovered (auvgrav live --resume).
///     Bound: with history D (WriterOptions::backlog_depth, default kInputBacklogDepth = 1000), rate r
///     and u samples the engine had received but not yet committed to its recording when it died (at
///     most one commit batch, ≤ 1 s), nothing is lost while the outage stays under (D − u)/r: with
///     D = 1000, 100 s of nav at 10 Hz (20 s at 50 Hz), 1000 s of triax at 1 Hz. After a crash (no
///     goodbye from the dead participant) the writers keep the dead reader matched until its lease
///     expires (Fast DDS default 20 s); once the history is full of samples it never acknowledged,
///     publish() blocks (back-pressure, as above) instead of dropping; after that, or after a clean stop,
///     the oldest samples are dropped from the history, and the restarted engine counts the hole
///     (live --resume: triax by seq, nav estimated from its interval).
///     Measured (tests/dds_cli/live_resume_test scenario: simulate --publish --rate x50, live stopped after
///     ~8 s and restarted 2 s later): with D = 5000 (simulate --backlog-samples 5000) nothing missing;
///     with VOLATILE inputs the same scenario lost 3010 of 19 011 samples (273 triax, 2737 nav; counted by
///     live --resume as 273 by seq and 2737 estimated). The cost of a larger D: a producer that outruns
///     the engine (simulate --rate max) queues up to D samples: live's triax latency p50 ≈ 0.2 s with
///     D = 5000 against ≈ 0.02 s with D = 1000 (main job's mission, same machine load). A TRANSIENT_LOCAL
///     reader does not match a VOLATILE writer: InputSubscriber::Options::durable = false
///     (`live --volatile-inputs`) for those.
///   * gravity (output stream): RELIABLE, VOLATILE, KEEP_LAST kGravityHistoryDepth (100). A slow display
///     must never stall the engine; a reader that falls more than 100 outputs behind loses the oldest
///     (reported by its sample_lost counter).
///   * status: RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1: a late joiner receives the latest status at once.
///   * source_status (what an input publisher says it wrote, 1 Hz and an end-of-stream mark): RELIABLE,
///     TRANSIENT_LOCAL; each writer keeps its latest (KEEP_LAST 1), the reader KEEP_LAST kSourceStatusReaderDepth
///     (one topic instance shared by every source; taken at once by the engine).
///
/// Threads: DDS delivers on its own threads; the subscribers hand samples to the caller on the caller's
/// thread through poll(). Each writer or subscriber may be used from one thread at a time; different
/// objects may be used from different threads. All objects keep their DdsNode's participant alive, so
/// destruction order does not matter.

#include <array>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "auvgrav/engine/track.hpp"
#include "auvgrav/models/samples.hpp"

namespace auvgrav::engine {
struct RunCounters;
}

namespace auvgrav::io {

inline constexpr std::string_view kTopicTriax = "rt/auvgrav/triax";
inline constexpr std::string_view kTopicNav = "rt/auvgrav/nav";
inline constexpr std::string_view kTopicGravity = "rt/auvgrav/gravity";
inline constexpr std::string_view kTopicStatus = "rt/auvgrav/status";
inline constexpr std::string_view kTopicSourceStatus = "rt/auvgrav/source_status";

/// Registered DDS type names (fastddsgen -typeros2).
inline constexpr std::string_view kDdsTypeTriax = "auvgrav_msgs::msg::dds_::TriaxSample_";
inline constexpr std::string_view kDdsTypeNav = "auvgrav_msgs::msg::dds_::NavSolution_";
inline constexpr std::string_view kDdsTypeGravity = "auvgrav_msgs::msg::dds_::GravityOutput_";
inline constexpr std::string_view kDdsTypeStatus = "auvgrav_msgs::msg::dds_::EngineStatus_";
inline constexpr std::string_view kDdsTypeSourceStatus = "auvgrav_msgs::msg::dds_::SourceStatus_";

/// The same types in ROS 2 form (rosbag2 topics table, `ros2 interface show`).
inline constexpr std::string_view kRosTypeTriax = "auvgrav_msgs/msg/TriaxSample";
inline constexpr std::string_view kRosTypeNav = "auvgrav_msgs/msg/NavSolution";
inline constexpr std::string_view kRosTypeGravity = "auvgrav_msgs/msg/GravityOutput";
inline constexpr std::string_view kRosTypeStatus = "auvgrav_msgs/msg/EngineStatus";
inline constexpr std::string_view kRosTypeSourceStatus = "auvgrav_msgs/msg/SourceStatus";

inline constexpr int kInputHistoryDepth = 1000;       ///< triax, nav: KEEP_ALL bounded to this many samples
inline constexpr int kInputBacklogDepth = 1000;       ///< triax, nav writers: default TRANSIENT_LOCAL history
inline constexpr int kGravityHistoryDepth = 100;      ///< gravity: KEEP_LAST depth
inline constexpr int kStatusHistoryDepth = 1;         ///< status: KEEP_LAST depth (TRANSIENT_LOCAL)
inline constexpr int kRejectReasons = 11;             ///< EngineStatusMsg::rejected size (= engine::Reject::kCount)
inline constexpr std::size_t kHealthMaxLength = 128;  ///< EngineStatus.health is a string<128> on the wire
inline constexpr std::size_t kSourceNameMaxLength = 64;  ///< SourceStatus.source_name is a string<64>
inline constexpr int kSourceStatusReaderDepth = 64;      ///< source_status reader: KEEP_LAST depth

/// DDS-Security (OMG DDS-Security 1.1 builtin plugins: PKI-DH authentication, Access-Permissions
/// access control, AES-GCM-GMAC cryptography). All six are paths to files (plain paths, not URIs);
/// all empty = security off, all set = on, anything else is a configuration error.
/// tools/make-dds-pki.sh makes a deployment set with least-privilege permissions (one folder per role,
/// read by from_dir); io/dds/security/make_test_pki.sh a permissive test set.
struct DdsSecurity {
  std::string identity_ca;           ///< PEM certificate of the identity CA
  std::string identity_certificate;  ///< PEM certificate of this participant, signed by the identity CA
  std::string private_key;           ///< PEM private key of this participant
  std::string permissions_ca;        ///< PEM certificate of the permissions CA
  std::string governance;            ///< governance document, S/MIME-signed by the permissions CA
  std::string permissions;           ///< permissions document, S/MIME-signed by the permissions CA
  bool enabled() const;

  /// The six files of one folder, as tools/make-dds-pki.sh writes it for a role (`--security DIR`):
  /// identity_ca.pem, cert.pem, key.pem, permissions_ca.pem, governance.p7s, permissions.p7s.
  /// @throws std::invalid_argument naming the folder and the first missing file.
  static DdsSecurity from_dir(const std::string& dir);
};

struct DdsConfig {
  enum class Transport {
    kDefault,      ///< Fast DDS builtins: shared memory to processes on this host + UDPv4 across hosts
    kShm,          ///< shared memory only (this host)
    kUdpLoopback,  ///< UDPv4 on 127.0.0.1 only (this host; tests)
    kUdp,          ///< UDPv4 on every interface, no shared memory
  };
  int domain_id = 0;  ///< 0 … 232 (always this one: a profile's <domainId> is not used)
  /// kDefault keeps the participant profile's transports (Fast DDS's builtins when it sets none); the
  /// others replace them.
  Transport transport = Transport::kDefault;
  /// Used unless the participant profile names the participant.
  std::string participant_name = "auvgrav";
  /// Security files; when set, they replace any dds.sec.* properties of the participant profile. When
  /// empty, a profile's own dds.sec.* properties (Fast DDS XML) still apply.
  DdsSecurity security;

  /// Fast DDS XML profiles (participant QoS). The participant starts from, in this order of precedence:
  /// the fields above that are set (transport other than kDefault, security), then the XML participant
  /// profile, then Fast DDS's defaults. The XML comes from FASTRTPS_DEFAULT_PROFILES_FILE and
  /// ./DEFAULT_FASTRTPS_PROFILES.xml (Fast DDS's own rules), then profiles_file if set. The profile is
  /// participant_profile (a profile_name) if set, else the one marked is_default_profile="true", else none.
  /// Only the participant's QoS is taken: the topics' QoS are auvgrav's (above) and are not read from XML.
  std::string profiles_file;
  std::string participant_profile;

  /// @throws std::invalid_argument naming the field (domain_id range, a partial security set, a
  ///         security file or profiles file that cannot be read).
  void validate() const;
};

const char* to_string(DdsConfig::Transport t);

/// One DDS domain participant. Cheap to share: writers and subscribers are created on it and keep it
/// alive. Creating it performs no discovery wait.
///
/// Process-wide side effect: the first DdsNode switches off Fast DDS's intraprocess delivery for the
/// whole process (library setting), so writers and readers in one process talk through the configured
/// transport. With Fast DDS 2.9's intraprocess shortcut, samples that a full KEEP_ALL reader refused
/// were not re-sent, and the input back-pressure above stalled for good (measured: after 150 of 10 000
/// samples with a 50-sample reader history; with the shortcut off, 10 000/10 000).
class DdsNode {
 public:
  /// @throws std::invalid_argument from DdsConfig::validate, std::runtime_error when Fast DDS refuses
  ///         to create the participant (e.g. a security file it cannot parse).
  explicit DdsNode(const DdsConfig& config);
  ~DdsNode();
  DdsNode(const DdsNode&) = delete;
  DdsNode& operator=(const DdsNode&) = delete;

  const DdsConfig& config() const;
  /// True when the participant runs DDS-Security (from DdsConfig::security or the XML profile).
  bool security_enabled() const;
  /// This participant's source id: FNV-1a 64 of its GUID prefix (never 0), as Input::source_id and
  /// SourceStatusMsg::source_id give it for the samples and statuses it writes.
  std::uint64_t source_id() const;
  /// The participant's name (the XML profile's, else DdsConfig::participant_name).
  std::string participant_name() const;

  struct Impl;
  /// Internal (used by the writers, subscribers and tests in io/).
  const std::shared_ptr<Impl>& impl() const { return impl_; }

 private:
  std::shared_ptr<Impl> impl_;
};

/// The status message published on rt/auvgrav/status (plain mirror of the EngineStatus IDL).
struct EngineStatusMsg {
  std::int64_t t_ns = 0;  ///< when the status was formed, UTC ns
  std::int64_t triax_in = 0, triax_used = 0, nav_in = 0, nav_used = 0;
  std::array<std::int64_t, kRejectReasons> rejected{};  ///< per engine::Reject, in its order
  std::int64_t triax_gaps = 0, nav_gaps = 0, outputs = 0, outputs_flagged = 0;
  double lag_s = 0;                    ///< newest output time behind wall clock, s
  std::string health = "ok";           ///< at most kHealthMaxLength bytes are sent (longer is cut)
  double drift_b0_mps2 = 0;            ///< current calibration (drift::Parameter kB0), m/s²
  double drift_b1_mps2_per_day = 0;    ///< kB1, (m/s²)/day
  double thermal_c_mps2_per_K = 0;     ///< kC, (m/s²)/K
  double thermal_d_mps2_per_Kps = 0;   ///< kD, (m/s²)/(K/s)
  std::uint32_t triax_publishers = 0;  ///< writers matched on rt/auvgrav/triax (InputSubscriber)
  std::uint32_t nav_publishers = 0;
  // Loss accounting (README "Loss accounting"; the same numbers as live's summary.json).
  std::int64_t triax_lost = 0, nav_lost = 0;            ///< never received: gaps + tail
  std::int64_t triax_tail_lost = 0, nav_tail_lost = 0;  ///< of them, after the last received (source status)
  std::int64_t triax_duplicates = 0, nav_duplicates = 0;
  std::uint32_t sources = 0;        ///< input publishers known from rt/auvgrav/source_status
  std::uint32_t sources_ended = 0;  ///< sent their end-of-stream mark
  std::uint32_t sources_lost = 0;   ///< left without one

  /// Copies the engine's counters (triax/nav in/used, rejected by reason, gaps, outputs).
  void set_counters(const engine::RunCounters& counters);
  bool operator==(const EngineStatusMsg& o) const;
};

/// What an input publisher says it wrote (rt/auvgrav/source_status; io/dds/idl/SourceStatus.idl).
struct SourceStatusMsg {
  std::int64_t t_ns = 0;           ///< when the status was formed, UTC ns
  std::uint64_t source_id = 0;     ///< DdsNode::source_id() of the writing participant
  std::string source_name;         ///< at most kSourceNameMaxLength bytes are sent
  bool end_of_stream = false;      ///< the last status: the publisher writes nothing more
  bool has_triax = false, has_nav = false;
  std::int64_t triax_written = 0, triax_unmatched = 0, triax_failed = 0;
  std::uint32_t triax_last_seq = 0;  ///< of the last triax written (when triax_written > 0)
  std::int64_t triax_last_t_ns = 0;
  std::int64_t nav_written = 0, nav_unmatched = 0, nav_failed = 0;
  std::int64_t nav_last_t_ns = 0;  ///< of the last nav written (when nav_written > 0)
  bool operator==(const SourceStatusMsg& o) const;
};

struct WriterOptions {
  /// Inputs only (KEEP_ALL): how long publish() waits for room when all kInputHistoryDepth samples are
  /// still unacknowledged by a matched reader, before it gives up and returns false.
  std::chrono::milliseconds max_blocking{1000};
  /// Inputs only: the history the writer keeps (TRANSIENT_LOCAL) for a reader that restarts, and the
  /// most it may run ahead of a slow reader (≥ 1). More covers a longer engine outage; it also lets a
  /// producer that outruns the engine queue that much more (latency under bursts, see dds.hpp).
  int backlog_depth = kInputBacklogDepth;
};

struct WriterStats {
  std::uint64_t published = 0;  ///< accepted by DDS
  std::uint64_t failed = 0;     ///< publish() returned false (back-pressure timeout or error)
  /// Accepted while no reader was matched (included in published): kept only in the writer's
  /// TRANSIENT_LOCAL history, so a reader (re)joining later receives them only while that history still
  /// holds them (a partition longer than the lease unmatches the reader; the subscriber counts the rest).
  std::uint64_t unmatched = 0;
};

namespace detail {
class WriterCore;
class ReaderCore;
}  // namespace detail

/// What every writer offers besides publish().
class WriterBase {
 public:
  ~WriterBase();
  WriterBase(const WriterBase&) = delete;
  WriterBase& operator=(const WriterBase&) = delete;

  /// Readers currently matched.
  int matched_subscribers() const;
  /// Waits until at least n readers are matched; false on timeout.
  bool wait_for_matched(int n, std::chrono::milliseconds timeout) const;
  /// Waits until every matched reliable reader acknowledged everything published; false on timeout.
  bool wait_for_acknowledgments(std::chrono::milliseconds timeout) const;
  WriterStats stats() const;

 protected:
  explicit WriterBase(std::unique_ptr<detail::WriterCore> core);
  std::unique_ptr<detail::WriterCore> core_;
};

/// rt/auvgrav/triax writer (as the triax electronics, or the simulator).
class TriaxWriter : public WriterBase {
 public:
  explicit TriaxWriter(DdsNode& node, WriterOptions options = {});
  /// false when DDS did not accept the sample within max_blocking (see the file comment); never drops.
  bool publish(const TriaxSample& s);
};

/// rt/auvgrav/nav writer.
class NavWriter : public WriterBase {
 public:
  explicit NavWriter(DdsNode& node, WriterOptions options = {});
  bool publish(const NavSample& s);
};

/// rt/auvgrav/gravity writer (the live engine's output).
class GravityWriter : public WriterBase {
 public:
  explicit GravityWriter(DdsNode& node);
  bool publish(const engine::TrackPoint& p);
};

/// rt/auvgrav/status writer.
class StatusWriter : public WriterBase {
 public:
  explicit StatusWriter(DdsNode& node);
  bool publish(const EngineStatusMsg& s);
};

/// rt/auvgrav/source_status writer (every input publisher of ours: simulate --publish). Keeps its latest
/// status (TRANSIENT_LOCAL) for a reader that (re)joins.
class SourceStatusWriter : public WriterBase {
 public:
  explicit SourceStatusWriter(DdsNode& node);
  bool publish(const SourceStatusMsg& s);
};

/// A received sample with its times.
template <class T>
struct Received {
  T sample{};
  std::int64_t receive_time_ns = 0;  ///< UTC ns when this participant received it (Fast DDS stamp)
  std::int64_t source_time_ns = 0;   ///< UTC ns when the writer wrote it (writer's clock)
};

/// One input for the engine: a triax or a navigation sample.
struct Input {
  std::variant<TriaxSample, NavSample> sample;
  std::int64_t receive_time_ns = 0;  ///< as Received
  std::int64_t source_time_ns = 0;
  /// Which writer sent it (a 64-bit hash of its GUID, never 0): tells a writer re-sending its history
  /// from another writer publishing the same samples.
  std::uint64_t writer_id = 0;
  /// The writing participant (FNV-1a 64 of its GUID prefix, never 0): SourceStatusMsg::source_id.
  std::uint64_t source_id = 0;
  bool is_triax() const { return sample.index() == 0; }
};

enum class InputTopic { kTriax, kNav };

/// A change in the writers matched on one input topic (a publisher appeared or went away).
struct MatchEvent {
  InputTopic topic = InputTopic::kTriax;
  int current_count = 0;  ///< writers matched after the change
  int change = 0;         ///< +1 appeared, −1 gone (may be larger when several changed at once)
  std::int64_t t_ns = 0;  ///< UTC ns when the change was seen
};

/// Counters of one subscribed topic.
struct TopicStats {
  int publishers = 0;          ///< writers matched now
  int max_publishers = 0;      ///< most writers matched at the same time so far (2+ on an input = alarm)
  std::uint64_t received = 0;  ///< samples handed out by poll()
  std::uint64_t lost = 0;      ///< DDS SAMPLE_LOST total: samples that will never arrive (a KEEP_LAST
                               ///< or best-effort writer overran us). 0 with our own writers.
  std::uint64_t rejected = 0;  ///< DDS SAMPLE_REJECTED total: history full, refused *for now*. With a
                               ///< reliable writer this is back-pressure (re-sent later), not loss.
  std::uint64_t incompatible_writers = 0;  ///< DDS REQUESTED_INCOMPATIBLE_QOS total: writers on the topic that
                                           ///< did not match (their samples are never received); e.g. a
                                           ///< VOLATILE writer against the default transient-local reader
  std::string incompatible_policy;         ///< the last policy that failed ("DURABILITY", …), empty if none
};

/// Subscribes to rt/auvgrav/triax and rt/auvgrav/nav and hands the samples to the caller.
///
/// Queue and back-pressure: the bounded, thread-safe queue is each topic's DataReader history
/// (KEEP_ALL, at most Options::history_depth samples), filled by DDS on its threads; poll() takes from
/// it on the caller's thread. The DDS listener never blocks: it only records matches, lost/rejected
/// counts and wakes poll(). When a history is full, the reader stops acknowledging and reliable writers
/// hold and re-send (see the file comment), so nothing is lost and memory stays bounded.
/// Order: each topic in publication order per writer; between the two topics, the sample received
/// first is handed out first (the engine accepts any interleaving).
class InputSubscriber {
 public:
  struct Options {
    int history_depth = kInputHistoryDepth;  ///< per topic, ≥ 1
    /// TRANSIENT_LOCAL: receive the writers' kept history on joining (an engine restarting mid-mission
    /// gets what was published while it was down). false: VOLATILE, which also matches VOLATILE
    /// third-party writers (a TRANSIENT_LOCAL reader does not).
    bool durable = true;
  };
  explicit InputSubscriber(DdsNode& node);
  InputSubscriber(DdsNode& node, Options options);
  ~InputSubscriber();
  InputSubscriber(const InputSubscriber&) = delete;
  InputSubscriber& operator=(const InputSubscriber&) = delete;

  /// Next input, waiting up to timeout; false if none arrived in time.
  bool poll(Input& out, std::chrono::milliseconds timeout);

  int triax_publishers() const;
  int nav_publishers() const;
  /// Waits until at least that many writers are matched on each topic; false on timeout.
  bool wait_for_publishers(int triax, int nav, std::chrono::milliseconds timeout) const;
  /// The match changes since the last call (oldest first).
  std::vector<MatchEvent> take_match_events();
  TopicStats triax_stats() const;
  TopicStats nav_stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Subscribes to rt/auvgrav/gravity (tests, displays, the main job's accuracy print).
class GravitySubscriber {
 public:
  explicit GravitySubscriber(DdsNode& node);
  ~GravitySubscriber();
  GravitySubscriber(const GravitySubscriber&) = delete;
  GravitySubscriber& operator=(const GravitySubscriber&) = delete;

  bool poll(Received<engine::TrackPoint>& out, std::chrono::milliseconds timeout);
  int publishers() const;
  bool wait_for_publishers(int n, std::chrono::milliseconds timeout) const;
  TopicStats stats() const;

 private:
  std::unique_ptr<detail::ReaderCore> core_;
};

/// Subscribes to rt/auvgrav/status (TRANSIENT_LOCAL: the latest status arrives on joining).
class StatusSubscriber {
 public:
  explicit StatusSubscriber(DdsNode& node);
  ~StatusSubscriber();
  StatusSubscriber(const StatusSubscriber&) = delete;
  StatusSubscriber& operator=(const StatusSubscriber&) = delete;

  bool poll(Received<EngineStatusMsg>& out, std::chrono::milliseconds timeout);
  int publishers() const;
  bool wait_for_publishers(int n, std::chrono::milliseconds timeout) const;
  TopicStats stats() const;

 private:
  std::unique_ptr<detail::ReaderCore> core_;
};

/// A source-status writer that matched (+1) or went away (−1: unmatched, e.g. its lease expired).
struct SourceMatchEvent {
  std::uint64_t source_id = 0;  ///< of the writer's participant
  int change = 0;
  std::int64_t t_ns = 0;        ///< UTC ns when seen
};

/// Subscribes to rt/auvgrav/source_status (TRANSIENT_LOCAL: each source's latest status on joining).
class SourceStatusSubscriber {
 public:
  explicit SourceStatusSubscriber(DdsNode& node);
  ~SourceStatusSubscriber();
  SourceStatusSubscriber(const SourceStatusSubscriber&) = delete;
  SourceStatusSubscriber& operator=(const SourceStatusSubscriber&) = delete;

  /// The next status; `from_source` is the writing participant's id (compare with msg.source_id).
  bool poll(Received<SourceStatusMsg>& out, std::uint64_t& from_source, std::chrono::milliseconds timeout);
  /// Writers matched / gone since the last call, oldest first.
  std::vector<SourceMatchEvent> take_match_events();
  int publishers() const;
  TopicStats stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace auvgrav::io
