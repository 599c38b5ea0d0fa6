// Fast DDS 2.9 implementation of dds.hpp. The QoS choices are documented in the header; the
// reasons for the KEEP_ALL inputs are measured there as well.
#include "auvgrav/io/dds/dds.hpp"

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <condition_variable>
#include <fastdds/dds/core/policy/QosPolicies.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/log/StdoutErrConsumer.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "auvgrav/engine/pipeline.hpp"
#include "convert.hpp"
#include "dds_test_faults.hpp"

namespace fdds = eprosima::fastdds::dds;  // not `dds`: Fast DDS 2.9 declares a global ::dds namespace
using ReturnCode = eprosima::fastrtps::types::ReturnCode_t;

namespace auvgrav::io {

namespace {

using Clock = std::chrono::steady_clock;

std::int64_t to_ns(const eprosima::fastrtps::rtps::Time_t& t) {
  return static_cast<std::int64_t>(t.seconds()) * 1000000000LL + static_cast<std::int64_t>(t.nanosec());
}

std::int64_t now_utc_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

eprosima::fastrtps::Duration_t to_duration(std::chrono::milliseconds ms) {
  const auto count = ms.count() < 0 ? 0 : ms.count();
  return eprosima::fastrtps::Duration_t(static_cast<std::int32_t>(count / 1000),
                                        static_cast<std::uint32_t>((count % 1000) * 1000000));
}

std::string file_uri(const std::string& path) { return "file://" + std::filesystem::absolute(path).string(); }

/// Polls `done` every 5 ms until it holds or the timeout passes.
bool wait_until(const std::function<bool()>& done, std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  for (;;) {
    if (done()) return true;
    if (Clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

// --- QoS (see dds.hpp) -------------------------------------------------------------------------------

template <class Qos>
void input_qos(Qos& q, int depth) {
  q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  q.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  q.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
  q.history().depth = depth;  // unused with KEEP_ALL; kept equal for readability in tools
  q.resource_limits().max_samples = depth;
  q.resource_limits().max_instances = 1;
  q.resource_limits().max_samples_per_instance = depth;
  q.resource_limits().allocated_samples = std::min(depth, 100);
  q.data_sharing().off();
}

template <class Qos>
void gravity_qos(Qos& q) {
  q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  q.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = kGravityHistoryDepth;
  q.resource_limits().max_samples = kGravityHistoryDepth;
  q.resource_limits().max_instances = 1;
  q.resource_limits().max_samples_per_instance = kGravityHistoryDepth;
  q.resource_limits().allocated_samples = kGravityHistoryDepth;
  q.data_sharing().off();
}

template <class Qos>
void status_qos(Qos& q) {
  q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  q.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
  q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = kStatusHistoryDepth;
  q.resource_limits().max_samples = kStatusHistoryDepth;
  q.resource_limits().max_instances = 1;
  q.resource_limits().max_samples_per_instance = kStatusHistoryDepth;
  q.resource_limits().allocated_samples = kStatusHistoryDepth;
  q.data_sharing().off();
}

template <class Qos>
void source_status_qos(Qos& q, int depth) {
  status_qos(q);
  q.history().depth = depth;
  q.resource_limits().max_samples = depth;
  q.resource_limits().max_samples_per_instance = depth;
  q.resource_limits().allocated_samples = depth;
}

/// FNV-1a 64 of bytes [0, n) of a GUID (12: the participant's prefix, 16: the whole GUID); never 0.
std::uint64_t guid_hash(const std::uint8_t* bytes, std::size_t n) {
  std::uint64_t h = 1469598103934665603ull;
  for (std::size_t i = 0; i < n; ++i) {
    h ^= bytes[i];
    h *= 1099511628211ull;
  }
  return h == 0 ? 1 : h;
}

}  // namespace

// --- config ------------------------------------------------------------------------------------------

bool DdsSecurity::enabled() const {
  return !identity_ca.empty() || !identity_certificate.empty() || !private_key.empty() || !permissions_ca.empty() ||
         !governance.empty() || !permissions.empty();
}

void DdsConfig::validate() const {
  if (domain_id < 0 || domain_id > 232) {
    throw std::invalid_argument("dds.domain_id must be in 0..232 (got " + std::to_string(domain_id) + ")");
  }
  if (participant_name.empty()) throw std::invalid_argument("dds.participant_name must not be empty");
  if (!profiles_file.empty() && !std::ifstream(profiles_file)) {
    throw std::invalid_argument("dds.profiles_file: cannot read '" + profiles_file + "'");
  }
  if (!security.enabled()) return;
  const std::pair<const char*, const std::string*> files[] = {
      {"identity_ca", &security.identity_ca}, {"identity_certificate", &security.identity_certificate},
      {"private_key", &security.private_key}, {"permissions_ca", &security.permissions_ca},
      {"governance", &security.governance},   {"permissions", &security.permissions}};
  for (const auto& [name, path] : files) {
    if (path->empty()) {
      throw std::invalid_argument(std::string("dds.security.") + name +
                                  " is empty: security needs all six files or none");
    }
  }
  for (const auto& [name, path] : files) {
    if (!std::ifstream(*path)) {
      throw std::invalid_argument(std::string("dds.security.") + name + ": cannot read '" + *path + "'");
    }
  }
}

DdsSecurity DdsSecurity::from_dir(const std::string& dir) {
  namespace fs = std::filesystem;
  if (!fs::is_directory(dir)) throw std::invalid_argument("--security: '" + dir + "' is not a folder");
  DdsSecurity s;
  const std::pair<const char*, std::string*> files[] = {
      {"identity_ca.pem", &s.identity_ca},       {"cert.pem", &s.identity_certificate},
      {"key.pem", &s.private_key},               {"permissions_ca.pem", &s.permissions_ca},
      {"governance.p7s", &s.governance},         {"permissions.p7s", &s.permissions}};
  for (const auto& [file, field] : files) {
    const fs::path f = fs::path(dir) / file;
    if (!fs::is_regular_file(f)) {
      throw std::invalid_argument("--security: '" + dir + "' has no " + file +
                                  " (a role folder of tools/make-dds-pki.sh holds identity_ca.pem, cert.pem, "
                                  "key.pem, permissions_ca.pem, governance.p7s, permissions.p7s)");
    }
    *field = f.string();
  }
  return s;
}

const char* to_string(DdsConfig::Transport t) {
  switch (t) {
    case DdsConfig::Transport::kDefault:
      return "default";
    case DdsConfig::Transport::kShm:
      return "shm";
    case DdsConfig::Transport::kUdpLoopback:
      return "udp-loopback";
    case DdsConfig::Transport::kUdp:
      return "udp";
  }
  return "?";
}

// --- the participant -----------------------------------------------------------------------------------

struct DdsNode::Impl {
  DdsConfig config;
  fdds::DomainParticipant* participant = nullptr;
  fdds::Publisher* publisher = nullptr;
  fdds::Subscriber* subscriber = nullptr;
  std::mutex mutex;
  std::map<std::string, fdds::Topic*, std::less<>> topics;
  bool security_on = false;

  /// The participant QoS to start from (dds.hpp, DdsConfig::profiles_file): Fast DDS's default XML
  /// files, then config.profiles_file; the named profile, else the XML default profile, else the defaults.
  fdds::DomainParticipantQos profile_qos(fdds::DomainParticipantFactory& factory) const {
    log_to_stderr();
    factory.load_profiles();  // FASTRTPS_DEFAULT_PROFILES_FILE, ./DEFAULT_FASTRTPS_PROFILES.xml (once per process)
    if (!config.profiles_file.empty() &&
        factory.load_XML_profiles_file(config.profiles_file) != ReturnCode::RETCODE_OK) {
      throw std::invalid_argument("dds.profiles_file: Fast DDS cannot parse '" + config.profiles_file +
                                  "' as XML profiles (its log on stderr says where)");
    }
    fdds::DomainParticipantQos qos;
    if (!config.participant_profile.empty()) {
      if (factory.get_participant_qos_from_profile(config.participant_profile, qos) != ReturnCode::RETCODE_OK) {
        throw std::invalid_argument("dds.participant_profile: no participant profile named '" +
                                    config.participant_profile + "' in the loaded XML profiles");
      }
      return qos;
    }
    factory.get_default_participant_qos(qos);
    return qos;
  }

  explicit Impl(const DdsConfig& c) : config(c) {
    config.validate();
    auto* factory = fdds::DomainParticipantFactory::get_instance();
    fdds::DomainParticipantQos qos = profile_qos(*factory);  // XML profile, or Fast DDS's defaults
    if (qos.name().to_string().empty() || qos.name() == fdds::PARTICIPANT_QOS_DEFAULT.name()) {
      qos.name(config.participant_name);
    }
    using T = DdsConfig::Transport;
    if (config.transport != T::kDefault) {
      qos.transport().use_builtin_transports = false;
      qos.transport().user_transports.clear();
      if (config.transport == T::kShm) {
        qos.transport().user_transports.push_back(
            std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>());
      } else {
        auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
        if (config.transport == T::kUdpLoopback) udp->interfaceWhiteList = {"127.0.0.1"};
        qos.transport().user_transports.push_back(udp);
      }
    }
    auto& p = qos.properties().properties();
    if (config.security.enabled()) {  // toolchain.md §5; replaces a profile's dds.sec.* properties
      p.erase(std::remove_if(p.begin(), p.end(), [](const auto& prop) { return prop.name().rfind("dds.sec.", 0) == 0; }),
              p.end());
      const auto& s = config.security;
      p.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
      p.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_ca", file_uri(s.identity_ca));
      p.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_certificate", file_uri(s.identity_certificate));
      p.emplace_back("dds.sec.auth.builtin.PKI-DH.private_key", file_uri(s.private_key));
      p.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
      p.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions_ca", file_uri(s.permissions_ca));
      p.emplace_back("dds.sec.access.builtin.Access-Permissions.governance", file_uri(s.governance));
      p.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions", file_uri(s.permissions));
      p.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
    }
    security_on = std::any_of(p.begin(), p.end(), [](const auto& prop) { return prop.name() == "dds.sec.auth.plugin"; });
    detail::apply_test_faults(qos, config.transport == T::kUdpLoopback);  // TEST ONLY (dds_test_faults.hpp)
    disable_intraprocess_delivery();
    participant = factory->create_participant(static_cast<fdds::DomainId_t>(config.domain_id), qos);
    if (participant == nullptr) {
      throw std::runtime_error("DDS: cannot create the participant '" + qos.name().to_string() + "' on domain " +
                               std::to_string(config.domain_id) + " (transport " + to_string(config.transport) +
                               (security_on ? ", security on: check the certificate's dates and CA, the key, and "
                                              "the signatures of governance and permissions (Fast DDS's log on stderr says which)"
                                            : "") +
                               ")");
    }
    publisher = participant->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    subscriber = participant->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
    if (publisher == nullptr || subscriber == nullptr) {
      destroy();
      throw std::runtime_error("DDS: cannot create the publisher/subscriber");
    }
  }

  ~Impl() { destroy(); }

  /// Fast DDS's default log consumer writes to stdout, where `--json` puts the one JSON object (a
  /// security handshake refused mid-run broke simulate's JSON); every Fast DDS message goes to stderr
  /// instead. Set once, before the XML profiles are loaded, so that a profile's own <log> section wins.
  static void log_to_stderr() {
    static std::once_flag once;
    std::call_once(once, [] {
      auto consumer = std::make_unique<fdds::StdoutErrConsumer>();
      consumer->stderr_threshold(fdds::Log::Kind::Info);
      fdds::Log::ClearConsumers();
      fdds::Log::RegisterConsumer(std::move(consumer));
    });
  }

  /// Fast DDS 2.9's intraprocess shortcut does not re-send samples that a full KEEP_ALL reader refused
  /// (measured: a 50-sample reader history stalled for good after 150 of 10 000 samples), so the
  /// back-pressure of the inputs would deadlock between a writer and a reader in one process. With
  /// it off, same-process traffic takes the configured transport like any other (a library-wide
  /// setting: every participant in this process uses it; it must be set before the first one).
  static void disable_intraprocess_delivery() {
    static std::once_flag once;
    std::call_once(once, [] {
      eprosima::fastrtps::LibrarySettingsAttributes att =
          eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings();
      att.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
      eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(att);
    });
  }

  void destroy() {
    if (participant == nullptr) return;
    participant->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant);
    participant = nullptr;
  }

  /// The topic of that name, created (and its type registered) on first use.
  fdds::Topic* topic(std::string_view name, fdds::TopicDataType* type_ptr) {
    fdds::TypeSupport type(type_ptr);  // owns type_ptr from here on
    std::lock_guard<std::mutex> lock(mutex);
    auto it = topics.find(name);
    if (it != topics.end()) return it->second;
    if (participant->find_type(type.get_type_name()).empty() &&
        type.register_type(participant) != ReturnCode::RETCODE_OK) {
      throw std::runtime_error("DDS: cannot register type " + type.get_type_name());
    }
    fdds::Topic* t = participant->create_topic(std::string(name), type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    if (t == nullptr) throw std::runtime_error("DDS: cannot create topic " + std::string(name));
    topics.emplace(std::string(name), t);
    return t;
  }
};

DdsNode::DdsNode(const DdsConfig& config) : impl_(std::make_shared<Impl>(config)) {}
DdsNode::~DdsNode() = default;
const DdsConfig& DdsNode::config() const { return impl_->config; }
bool DdsNode::security_enabled() const { return impl_->security_on; }
std::uint64_t DdsNode::source_id() const {
  const auto& prefix = impl_->participant->guid().guidPrefix;
  return guid_hash(prefix.value, 12);
}
std::string DdsNode::participant_name() const { return impl_->participant->get_qos().name().to_string(); }

// --- status message ------------------------------------------------------------------------------------

static_assert(static_cast<int>(engine::Reject::kCount) == kRejectReasons,
              "EngineStatus.rejected[] must have one entry per engine::Reject");

void EngineStatusMsg::set_counters(const engine::RunCounters& c) {
  triax_in = c.triax_in;
  triax_used = c.triax_used;
  nav_in = c.nav_in;
  nav_used = c.nav_used;
  std::copy(c.rejected.begin(), c.rejected.end(), rejected.begin());
  triax_gaps = c.triax_gaps;
  nav_gaps = c.nav_gaps;
  outputs = c.outputs;
  outputs_flagged = c.outputs_flagged;
}

bool EngineStatusMsg::operator==(const EngineStatusMsg& o) const {
  return t_ns == o.t_ns && triax_in == o.triax_in && triax_used == o.triax_used && nav_in == o.nav_in &&
         nav_used == o.nav_used && rejected == o.rejected && triax_gaps == o.triax_gaps && nav_gaps == o.nav_gaps &&
         outputs == o.outputs && outputs_flagged == o.outputs_flagged && lag_s == o.lag_s && health == o.health &&
         drift_b0_mps2 == o.drift_b0_mps2 && drift_b1_mps2_per_day == o.drift_b1_mps2_per_day &&
         thermal_c_mps2_per_K == o.thermal_c_mps2_per_K && thermal_d_mps2_per_Kps == o.thermal_d_mps2_per_Kps &&
         triax_publishers == o.triax_publishers && nav_publishers == o.nav_publishers && triax_lost == o.triax_lost &&
         nav_lost == o.nav_lost && triax_tail_lost == o.triax_tail_lost && nav_tail_lost == o.nav_tail_lost &&
         triax_duplicates == o.triax_duplicates && nav_duplicates == o.nav_duplicates && sources == o.sources &&
         sources_ended == o.sources_ended && sources_lost == o.sources_lost;
}

bool SourceStatusMsg::operator==(const SourceStatusMsg& o) const {
  return t_ns == o.t_ns && source_id == o.source_id && source_name == o.source_name &&
         end_of_stream == o.end_of_stream && has_triax == o.has_triax && has_nav == o.has_nav &&
         triax_written == o.triax_written && triax_unmatched == o.triax_unmatched && triax_failed == o.triax_failed &&
         triax_last_seq == o.triax_last_seq && triax_last_t_ns == o.triax_last_t_ns && nav_written == o.nav_written &&
         nav_unmatched == o.nav_unmatched && nav_failed == o.nav_failed && nav_last_t_ns == o.nav_last_t_ns;
}

// --- writers -------------------------------------------------------------------------------------------

namespace detail {

class WriterCore : public fdds::DataWriterListener {
 public:
  WriterCore(std::shared_ptr<DdsNode::Impl> node, std::string_view topic_name, fdds::TopicDataType* type,
             const fdds::DataWriterQos& qos)
      : node_(std::move(node)),
        max_blocking_(std::chrono::seconds(qos.reliability().max_blocking_time.seconds) +
                      std::chrono::nanoseconds(qos.reliability().max_blocking_time.nanosec)) {
    fdds::Topic* topic = node_->topic(topic_name, type);
    writer_ = node_->publisher->create_datawriter(topic, qos, this, fdds::StatusMask::publication_matched());
    if (writer_ == nullptr) {
      throw std::runtime_error("DDS: cannot create a writer on " + std::string(topic_name) +
                               (node_->security_on ? " (DDS-Security: do this participant's permissions allow "
                                                     "publishing it?)"
                                                   : ""));
    }
  }
  ~WriterCore() override {
    writer_->set_listener(nullptr);
    node_->publisher->delete_datawriter(writer_);
  }
  // DDS thread: the readers matched now (WriterStats::unmatched counts the samples written while 0).
  void on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& st) override {
    matched_now_.store(st.current_count, std::memory_order_relaxed);
  }
  WriterCore(const WriterCore&) = delete;
  WriterCore& operator=(const WriterCore&) = delete;

  bool write(void* msg) {
    // Fast DDS 2.9's KEEP_ALL write() can give up long before max_blocking_time while its history is full
    // (measured: false after 13 ms of 10 s, in ~1 of 10 10 000-sample bursts); the sample was not taken,
    // so it is offered again until max_blocking_time has really passed (nothing duplicated, nothing lost).
    const auto deadline = Clock::now() + max_blocking_;
    bool ok = writer_->write(msg);
    while (!ok && Clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      ok = writer_->write(msg);
    }
    (ok ? published_ : failed_).fetch_add(1, std::memory_order_relaxed);
    if (ok && matched_now_.load(std::memory_order_relaxed) == 0) unmatched_.fetch_add(1, std::memory_order_relaxed);
    return ok;
  }
  int matched() const {
    fdds::PublicationMatchedStatus st;
    writer_->get_publication_matched_status(st);
    return st.current_count;
  }
  bool wait_for_acks(std::chrono::milliseconds timeout) const {
    return writer_->wait_for_acknowledgments(to_duration(timeout)) == ReturnCode::RETCODE_OK;
  }
  WriterStats stats() const { return {published_.load(), failed_.load(), unmatched_.load()}; }

 private:
  std::shared_ptr<DdsNode::Impl> node_;
  std::chrono::nanoseconds max_blocking_;  ///< the QoS's reliability.max_blocking_time
  fdds::DataWriter* writer_ = nullptr;
  std::atomic<std::uint64_t> published_{0}, failed_{0}, unmatched_{0};
  std::atomic<int> matched_now_{0};
};

}  // namespace detail

namespace {

// Engine restart (dds.hpp, "inputs across an engine restart"): the input writers keep their last
// kInputBacklogDepth samples (TRANSIENT_LOCAL) so that a restarted engine's reader receives what was
// published while it was down. Kept apart from input_qos on purpose (other QoS experiments touch that).
fdds::DataWriterQos input_backlog_writer_qos(fdds::DataWriterQos q, int backlog_depth) {
  if (backlog_depth < 1) throw std::invalid_argument("WriterOptions: backlog_depth must be >= 1");
  q.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
  q.history().depth = backlog_depth;
  q.resource_limits().max_samples = backlog_depth;
  q.resource_limits().max_samples_per_instance = backlog_depth;
  return q;
}

fdds::DataWriterQos input_writer_qos(const WriterOptions& o) {
  fdds::DataWriterQos q = fdds::DATAWRITER_QOS_DEFAULT;
  input_qos(q, kInputHistoryDepth);
  q = input_backlog_writer_qos(q, o.backlog_depth);
  q.reliability().max_blocking_time = to_duration(o.max_blocking);
  // When a subscriber's bounded history is full it refuses samples, and the writer re-sends them after
  // its next heartbeat: the default period (3 s) stalled fast streams for seconds at a time; 50 ms keeps
  // back-pressure short (measured with `simulate --publish --rate max`).
  q.reliable_writer_qos().times.heartbeatPeriod = eprosima::fastrtps::Duration_t(0, 50'000'000);
  return q;
}

fdds::DataWriterQos gravity_writer_qos() {
  fdds::DataWriterQos q = fdds::DATAWRITER_QOS_DEFAULT;
  gravity_qos(q);
  return q;
}

fdds::DataWriterQos status_writer_qos() {
  fdds::DataWriterQos q = fdds::DATAWRITER_QOS_DEFAULT;
  status_qos(q);
  return q;
}

fdds::DataWriterQos source_status_writer_qos() {
  fdds::DataWriterQos q = fdds::DATAWRITER_QOS_DEFAULT;
  status_qos(q);  // each writer keeps its own latest status
  return q;
}

}  // namespace

WriterBase::WriterBase(std::unique_ptr<detail::WriterCore> core) : core_(std::move(core)) {}
WriterBase::~WriterBase() = default;
int WriterBase::matched_subscribers() const { return core_->matched(); }
bool WriterBase::wait_for_matched(int n, std::chrono::milliseconds timeout) const {
  return wait_until([&] { return core_->matched() >= n; }, timeout);
}
bool WriterBase::wait_for_acknowledgments(std::chrono::milliseconds timeout) const {
  return core_->wait_for_acks(timeout);
}
WriterStats WriterBase::stats() const { return core_->stats(); }

TriaxWriter::TriaxWriter(DdsNode& node, WriterOptions options)
    : WriterBase(std::make_unique<detail::WriterCore>(
          node.impl(), kTopicTriax, new dds_convert::Checked<auvgrav_msgs::msg::TriaxSamplePubSubType>(), input_writer_qos(options))) {}
bool TriaxWriter::publish(const TriaxSample& s) {
  auto m = dds_convert::to_msg(s);
  return core_->write(&m);
}

NavWriter::NavWriter(DdsNode& node, WriterOptions options)
    : WriterBase(std::make_unique<detail::WriterCore>(
          node.impl(), kTopicNav, new dds_convert::Checked<auvgrav_msgs::msg::NavSolutionPubSubType>(), input_writer_qos(options))) {}
bool NavWriter::publish(const NavSample& s) {
  auto m = dds_convert::to_msg(s);
  return core_->write(&m);
}

GravityWriter::GravityWriter(DdsNode& node)
    : WriterBase(std::make_unique<detail::WriterCore>(
          node.impl(), kTopicGravity, new dds_convert::Checked<auvgrav_msgs::msg::GravityOutputPubSubType>(), gravity_writer_qos())) {}
bool GravityWriter::publish(const engine::TrackPoint& p) {
  auto m = dds_convert::to_msg(p);
  return core_->write(&m);
}

StatusWriter::StatusWriter(DdsNode& node)
    : WriterBase(std::make_unique<detail::WriterCore>(
          node.impl(), kTopicStatus, new dds_convert::Checked<auvgrav_msgs::msg::EngineStatusPubSubType>(), status_writer_qos())) {}
bool StatusWriter::publish(const EngineStatusMsg& s) {
  auto m = dds_convert::to_msg(s);
  return core_->write(&m);
}

SourceStatusWriter::SourceStatusWriter(DdsNode& node)
    : WriterBase(std::make_unique<detail::WriterCore>(node.impl(), kTopicSourceStatus,
                                                      new dds_convert::Checked<auvgrav_msgs::msg::SourceStatusPubSubType>(),
                                                      source_status_writer_qos())) {}
bool SourceStatusWriter::publish(const SourceStatusMsg& s) {
  auto m = dds_convert::to_msg(s);
  return core_->write(&m);
}

// --- readers -------------------------------------------------------------------------------------------

namespace detail {

/// Wakes a poll() waiting on one or more readers. The listener side only increments a generation under
/// the mutex; the polling side never holds the mutex while calling into DDS (no lock-order inversion
/// with Fast DDS's reader lock, which may be held while a listener runs).
class Waker {
 public:
  void notify() {
    {
      std::lock_guard<std::mutex> lock(m_);
      ++generation_;
    }
    cv_.notify_all();
  }
  std::uint64_t generation() {
    std::lock_guard<std::mutex> lock(m_);
    return generation_;
  }
  /// Waits until the generation differs from seen or the deadline passes (at most 50 ms per call,
  /// as a guard against a missed DATA_AVAILABLE edge).
  void wait(std::uint64_t seen, Clock::time_point deadline) {
    std::unique_lock<std::mutex> lock(m_);
    const auto until = std::min(deadline, Clock::now() + std::chrono::milliseconds(50));
    cv_.wait_until(lock, until, [&] { return generation_ != seen; });
  }

 private:
  std::mutex m_;
  std::condition_variable cv_;
  std::uint64_t generation_ = 0;
};

static const char* qos_policy_name(fdds::QosPolicyId_t id) {
  switch (id) {
    case fdds::DURABILITY_QOS_POLICY_ID: return "DURABILITY";
    case fdds::RELIABILITY_QOS_POLICY_ID: return "RELIABILITY";
    case fdds::DEADLINE_QOS_POLICY_ID: return "DEADLINE";
    case fdds::LIVELINESS_QOS_POLICY_ID: return "LIVELINESS";
    case fdds::OWNERSHIP_QOS_POLICY_ID: return "OWNERSHIP";
    case fdds::DESTINATIONORDER_QOS_POLICY_ID: return "DESTINATION_ORDER";
    case fdds::PRESENTATION_QOS_POLICY_ID: return "PRESENTATION";
    case fdds::LATENCYBUDGET_QOS_POLICY_ID: return "LATENCY_BUDGET";
    case fdds::PARTITION_QOS_POLICY_ID: return "PARTITION";
    case fdds::DATAREPRESENTATION_QOS_POLICY_ID: return "DATA_REPRESENTATION";
    default: return "(other)";
  }
}

class ReaderCore : public fdds::DataReaderListener {
 public:
  using MatchHook = std::function<void(int current, int change)>;
  /// The writer's participant (guid_hash of its prefix) and the change, for each match change.
  using SourceHook = std::function<void(std::uint64_t source_id, int change)>;

  ReaderCore(std::shared_ptr<DdsNode::Impl> node, std::string_view topic_name, fdds::TopicDataType* type,
             const fdds::DataReaderQos& qos, std::shared_ptr<Waker> waker, MatchHook on_match = {},
             SourceHook on_source = {})
      : node_(std::move(node)), waker_(std::move(waker)), on_match_(std::move(on_match)), on_source_(std::move(on_source)) {
    fdds::Topic* topic = node_->topic(topic_name, type);
    reader_ = node_->subscriber->create_datareader(topic, qos, this, fdds::StatusMask::all());
    if (reader_ == nullptr) {
      throw std::runtime_error("DDS: cannot create a reader on " + std::string(topic_name) +
                               (node_->security_on ? " (DDS-Security: do this participant's permissions allow "
                                                     "subscribing to it?)"
                                                   : ""));
    }
  }
  ~ReaderCore() override {
    reader_->set_listener(nullptr);
    node_->subscriber->delete_datareader(reader_);
  }
  ReaderCore(const ReaderCore&) = delete;
  ReaderCore& operator=(const ReaderCore&) = delete;

  // DDS threads.
  void on_data_available(fdds::DataReader*) override { waker_->notify(); }
  void on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& st) override {
    publishers_.store(st.current_count);
    int prev = max_publishers_.load();
    while (st.current_count > prev && !max_publishers_.compare_exchange_weak(prev, st.current_count)) {
    }
    if (on_match_) on_match_(st.current_count, st.current_count_change);
    if (on_source_) on_source_(guid_hash(st.last_publication_handle.value, 12), st.current_count_change);
    waker_->notify();
  }
  void on_sample_lost(fdds::DataReader*, const fdds::SampleLostStatus& st) override {
    lost_.store(static_cast<std::uint64_t>(st.total_count));
  }
  void on_sample_rejected(fdds::DataReader*, const fdds::SampleRejectedStatus& st) override {
    rejected_.store(static_cast<std::uint64_t>(st.total_count));
  }
  // A writer on our topic that does not match (a VOLATILE writer against a transient-local reader, a
  // best-effort one against our reliable reader, …) would otherwise be silent: its samples never arrive.
  void on_requested_incompatible_qos(fdds::DataReader* r, const fdds::RequestedIncompatibleQosStatus& st) override {
    const char* policy = qos_policy_name(st.last_policy_id);
    {
      std::lock_guard<std::mutex> lock(m_);
      incompatible_policy_ = policy;
    }
    incompatible_.store(st.total_count);
    std::fprintf(stderr,
                 "auvgrav: warning: a writer on %s offers an incompatible %s QoS: its samples are not received%s\n",
                 r->get_topicdescription()->get_name().c_str(), policy,
                 st.last_policy_id == fdds::DURABILITY_QOS_POLICY_ID
                     ? " (VOLATILE writers, e.g. ROS 2's default: run live with --volatile-inputs)"
                     : "");
  }

  // Caller's thread.
  /// Reception time of the oldest untaken sample, or false when there is none.
  bool head_time(std::int64_t& receive_ns) {
    fdds::SampleInfo info;
    if (reader_->get_first_untaken_info(&info) != ReturnCode::RETCODE_OK) return false;
    receive_ns = to_ns(info.reception_timestamp);
    return true;
  }
  /// Takes the next valid sample into msg; false when there is none.
  template <class Msg>
  bool take(Msg& msg, std::int64_t& receive_ns, std::int64_t& source_ns) {
    std::uint64_t writer = 0;
    return take(msg, receive_ns, source_ns, writer);
  }
  template <class Msg>
  bool take(Msg& msg, std::int64_t& receive_ns, std::int64_t& source_ns, std::uint64_t& writer_id) {
    std::uint64_t source = 0;
    return take(msg, receive_ns, source_ns, writer_id, source);
  }
  template <class Msg>
  bool take(Msg& msg, std::int64_t& receive_ns, std::int64_t& source_ns, std::uint64_t& writer_id,
            std::uint64_t& source_id) {
    fdds::SampleInfo info;
    while (reader_->take_next_sample(&msg, &info) == ReturnCode::RETCODE_OK) {
      if (!info.valid_data) continue;
      receive_ns = to_ns(info.reception_timestamp);
      source_ns = to_ns(info.source_timestamp);
      // Input::writer_id: FNV-1a 64 of the writer's GUID (the publication handle); never 0. source_id: of
      // its participant's GUID prefix (the first 12 bytes), as DdsNode::source_id().
      writer_id = guid_hash(info.publication_handle.value, 16);
      source_id = guid_hash(info.publication_handle.value, 12);
      received_.fetch_add(1, std::memory_order_relaxed);
      return true;
    }
    return false;
  }
  int publishers() const { return publishers_.load(); }
  TopicStats stats() const {
    TopicStats s;
    s.publishers = publishers_.load();
    s.max_publishers = max_publishers_.load();
    s.received = received_.load();
    s.lost = lost_.load();
    s.rejected = rejected_.load();
    s.incompatible_writers = incompatible_.load();
    std::lock_guard<std::mutex> lock(m_);
    s.incompatible_policy = incompatible_policy_;
    return s;
  }
  Waker& waker() { return *waker_; }

 private:
  std::shared_ptr<DdsNode::Impl> node_;
  std::shared_ptr<Waker> waker_;
  MatchHook on_match_;
  SourceHook on_source_;
  fdds::DataReader* reader_ = nullptr;
  std::atomic<int> publishers_{0}, max_publishers_{0};
  std::atomic<std::uint64_t> received_{0}, lost_{0}, rejected_{0}, incompatible_{0};
  mutable std::mutex m_;
  std::string incompatible_policy_;
};

/// poll() over one reader: take, else wait for a wake-up, until the deadline.
template <class Msg, class Plain>
bool poll_one(ReaderCore& core, Received<Plain>& out, std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  Msg msg;
  for (;;) {
    const std::uint64_t seen = core.waker().generation();
    if (core.take(msg, out.receive_time_ns, out.source_time_ns)) {
      out.sample = dds_convert::from_msg(msg);
      return true;
    }
    if (Clock::now() >= deadline) return false;
    core.waker().wait(seen, deadline);
  }
}

}  // namespace detail

namespace {

fdds::DataReaderQos input_reader_qos(int depth, bool durable) {
  fdds::DataReaderQos q = fdds::DATAREADER_QOS_DEFAULT;
  input_qos(q, depth);
  // Engine restart: request the writers' history (TRANSIENT_LOCAL); VOLATILE to match VOLATILE writers.
  if (durable) q.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
  return q;
}

}  // namespace

struct InputSubscriber::Impl {
  std::shared_ptr<detail::Waker> waker = std::make_shared<detail::Waker>();
  std::mutex events_mutex;
  std::vector<MatchEvent> events;
  std::unique_ptr<detail::ReaderCore> triax, nav;

  Impl(DdsNode& node, Options o) {
    if (o.history_depth < 1) throw std::invalid_argument("InputSubscriber: history_depth must be >= 1");
    triax =
        std::make_unique<detail::ReaderCore>(node.impl(), kTopicTriax, new dds_convert::Checked<auvgrav_msgs::msg::TriaxSamplePubSubType>(),
                                             input_reader_qos(o.history_depth, o.durable), waker, hook(InputTopic::kTriax));
    nav = std::make_unique<detail::ReaderCore>(node.impl(), kTopicNav, new dds_convert::Checked<auvgrav_msgs::msg::NavSolutionPubSubType>(),
                                               input_reader_qos(o.history_depth, o.durable), waker, hook(InputTopic::kNav));
  }
  ~Impl() {  // readers first: their listeners use events_mutex
    triax.reset();
    nav.reset();
  }

  detail::ReaderCore::MatchHook hook(InputTopic topic) {
    return [this, topic](int current, int change) {
      std::lock_guard<std::mutex> lock(events_mutex);
      events.push_back(MatchEvent{topic, current, change, now_utc_ns()});
    };
  }

  bool try_take(Input& out) {
    std::int64_t t_triax = 0, t_nav = 0;
    const bool has_triax = triax->head_time(t_triax);
    const bool has_nav = nav->head_time(t_nav);
    if (!has_triax && !has_nav) return false;
    // The sample received first goes first; if the chosen take fails (an invalid-data entry), try the other.
    const bool triax_first = has_triax && (!has_nav || t_triax <= t_nav);
    for (int attempt = 0; attempt < 2; ++attempt) {
      if ((attempt == 0) == triax_first) {
        auvgrav_msgs::msg::TriaxSample m;
        if (triax->take(m, out.receive_time_ns, out.source_time_ns, out.writer_id, out.source_id)) {
          out.sample = dds_convert::from_msg(m);
          return true;
        }
      } else {
        auvgrav_msgs::msg::NavSolution m;
        if (nav->take(m, out.receive_time_ns, out.source_time_ns, out.writer_id, out.source_id)) {
          out.sample = dds_convert::from_msg(m);
          return true;
        }
      }
    }
    return false;
  }
};

InputSubscriber::InputSubscriber(DdsNode& node) : InputSubscriber(node, Options{}) {}
InputSubscriber::InputSubscriber(DdsNode& node, Options options) : impl_(std::make_unique<Impl>(node, options)) {}
InputSubscriber::~InputSubscriber() = default;

bool InputSubscriber::poll(Input& out, std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  for (;;) {
    const std::uint64_t seen = impl_->waker->generation();
    if (impl_->try_take(out)) return true;
    if (Clock::now() >= deadline) return false;
    impl_->waker->wait(seen, deadline);
  }
}

int InputSubscriber::triax_publishers() const { return impl_->triax->publishers(); }
int InputSubscriber::nav_publishers() const { return impl_->nav->publishers(); }
bool InputSubscriber::wait_for_publishers(int triax, int nav, std::chrono::milliseconds timeout) const {
  return wait_until([&] { return triax_publishers() >= triax && nav_publishers() >= nav; }, timeout);
}
std::vector<MatchEvent> InputSubscriber::take_match_events() {
  std::lock_guard<std::mutex> lock(impl_->events_mutex);
  std::vector<MatchEvent> out;
  out.swap(impl_->events);
  return out;
}
TopicStats InputSubscriber::triax_stats() const { return impl_->triax->stats(); }
TopicStats InputSubscriber::nav_stats() const { return impl_->nav->stats(); }

GravitySubscriber::GravitySubscriber(DdsNode& node) {
  fdds::DataReaderQos q = fdds::DATAREADER_QOS_DEFAULT;
  gravity_qos(q);
  core_ =
      std::make_unique<detail::ReaderCore>(node.impl(), kTopicGravity, new dds_convert::Checked<auvgrav_msgs::msg::GravityOutputPubSubType>(),
                                           q, std::make_shared<detail::Waker>());
}
GravitySubscriber::~GravitySubscriber() = default;
bool GravitySubscriber::poll(Received<engine::TrackPoint>& out, std::chrono::milliseconds timeout) {
  return detail::poll_one<auvgrav_msgs::msg::GravityOutput>(*core_, out, timeout);
}
int GravitySubscriber::publishers() const { return core_->publishers(); }
bool GravitySubscriber::wait_for_publishers(int n, std::chrono::milliseconds timeout) const {
  return wait_until([&] { return core_->publishers() >= n; }, timeout);
}
TopicStats GravitySubscriber::stats() const { return core_->stats(); }

StatusSubscriber::StatusSubscriber(DdsNode& node) {
  fdds::DataReaderQos q = fdds::DATAREADER_QOS_DEFAULT;
  status_qos(q);
  core_ = std::make_unique<detail::ReaderCore>(
      node.impl(), kTopicStatus, new dds_convert::Checked<auvgrav_msgs::msg::EngineStatusPubSubType>(), q, std::make_shared<detail::Waker>());
}
StatusSubscriber::~StatusSubscriber() = default;
bool StatusSubscriber::poll(Received<EngineStatusMsg>& out, std::chrono::milliseconds timeout) {
  return detail::poll_one<auvgrav_msgs::msg::EngineStatus>(*core_, out, timeout);
}
int StatusSubscriber::publishers() const { return core_->publishers(); }
bool StatusSubscriber::wait_for_publishers(int n, std::chrono::milliseconds timeout) const {
  return wait_until([&] { return core_->publishers() >= n; }, timeout);
}
TopicStats StatusSubscriber::stats() const { return core_->stats(); }

struct SourceStatusSubscriber::Impl {
  std::mutex events_mutex;
  std::vector<SourceMatchEvent> events;
  std::unique_ptr<detail::ReaderCore> core;

  explicit Impl(DdsNode& node) {
    fdds::DataReaderQos q = fdds::DATAREADER_QOS_DEFAULT;
    source_status_qos(q, kSourceStatusReaderDepth);
    core = std::make_unique<detail::ReaderCore>(
        node.impl(), kTopicSourceStatus, new dds_convert::Checked<auvgrav_msgs::msg::SourceStatusPubSubType>(), q,
        std::make_shared<detail::Waker>(), detail::ReaderCore::MatchHook{}, [this](std::uint64_t source, int change) {
          std::lock_guard<std::mutex> lock(events_mutex);
          if (events.size() < 10000) events.push_back(SourceMatchEvent{source, change, now_utc_ns()});
        });
  }
  ~Impl() { core.reset(); }  // the reader first: its listener uses events_mutex
};

SourceStatusSubscriber::SourceStatusSubscriber(DdsNode& node) : impl_(std::make_unique<Impl>(node)) {}
SourceStatusSubscriber::~SourceStatusSubscriber() = default;
bool SourceStatusSubscriber::poll(Received<SourceStatusMsg>& out, std::uint64_t& from_source,
                                  std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  auvgrav_msgs::msg::SourceStatus msg;
  std::uint64_t writer = 0;
  for (;;) {
    const std::uint64_t seen = impl_->core->waker().generation();
    if (impl_->core->take(msg, out.receive_time_ns, out.source_time_ns, writer, from_source)) {
      out.sample = dds_convert::from_msg(msg);
      return true;
    }
    if (Clock::now() >= deadline) return false;
    impl_->core->waker().wait(seen, deadline);
  }
}
std::vector<SourceMatchEvent> SourceStatusSubscriber::take_match_events() {
  std::lock_guard<std::mutex> lock(impl_->events_mutex);
  std::vector<SourceMatchEvent> out;
  out.swap(impl_->events);
  return out;
}
int SourceStatusSubscriber::publishers() const { return impl_->core->publishers(); }
TopicStats SourceStatusSubscriber::stats() const { return impl_->core->stats(); }

}  // namespace auvgrav::io
