// auvgrav simulate SCENARIO.yaml --out DIR [--seed N] [--set key=value ...] [--publish [--rate R]]
// Simulates a mission with known truth and writes triax.csv, nav.csv, ties.csv, truth.csv and
// scenario.resolved.yaml (formats: io/formats/include/auvgrav/io/formats/csv.hpp); with --publish it is also a DDS
// publisher of the triax and navigation streams (two writers, as on a vehicle).

#include "auvgrav/io/dds/dds.hpp"
#include "auvgrav/io/formats/mission_files.hpp"
#include "auvgrav/io/config/scenario_file.hpp"
#include "auvgrav/io/formats/staged_file.hpp"
#include "auvgrav/scenarios/simulator.hpp"
#include "auvgrav/scenarios/threaded_sink.hpp"
#include "cli/args.hpp"
#include "cli/commands.hpp"
#include "cli/onboard_args.hpp"
#include "cli/progress.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <thread>

namespace auvgrav::cli {
namespace {

// Publishes the simulator's samples, paced against the wall clock (realtime, ×N) or as fast as the
// reliable writers accept them (max; back-pressure from the subscriber's bounded history).
class PublishingSink final : public scenarios::SimulationSink {
 public:
  /// triax_node and nav_node may be the same participant (one identity) or two (--nav-security).
  PublishingSink(io::DdsNode& triax_node, io::DdsNode& nav_node, const io::WriterOptions& wo, double speedup,
                 scenarios::SimulationSink* also, double from_s = 0, double until_s = 0)
      : triax_(triax_node, wo), nav_(nav_node, wo), speedup_(speedup), also_(also), from_s_(from_s), until_s_(until_s) {
    // rt/auvgrav/source_status (README "Loss accounting"): one writer per participant, for the streams it
    // writes. A participant whose permissions lack the topic still publishes its data, with a warning.
    add_source(triax_node, true, &triax_node == &nav_node);
    if (&triax_node != &nav_node) add_source(nav_node, false, true);
    status_thread_ = std::thread([this] { status_loop(); });
  }
  ~PublishingSink() override { stop_status_thread(); }
  PublishingSink(const PublishingSink&) = delete;
  PublishingSink& operator=(const PublishingSink&) = delete;
  bool wait_for_subscriber(std::chrono::milliseconds timeout) {
    return triax_.wait_for_matched(1, timeout) && nav_.wait_for_matched(1, timeout);
  }
  void on_triax(const TriaxSample& s, const scenarios::TruthSample& t) override {
    if (in_window(s.t_ns)) {
      pace(s.t_ns);
      publish(triax_, s);
    }
    if (also_) also_->on_triax(s, t);
  }
  void on_nav(const NavSample& s) override {
    if (in_window(s.t_ns) && in_nav_outage(s.t_ns)) {
      ++nav_withheld_;
    } else if (in_window(s.t_ns)) {
      pace(s.t_ns);
      publish(nav_, s);
    }
    if (also_) also_->on_nav(s);
  }
  void on_tie(const GravityTie& t) override {
    if (also_) also_->on_tie(t);
  }
  void on_progress(double f) override {
    if (also_) also_->on_progress(f);
  }
  /// The end of the stream: everything acknowledged (10 s at most), then the end-of-stream mark, then up to
  /// end_wait for a subscriber to hold all of it: one that left (a partition longer than the lease) and
  /// rejoins in that time gets the kept history and the mark. True when every writer has a subscriber that
  /// acknowledged everything.
  bool finish(std::chrono::milliseconds end_wait) {
    triax_.wait_for_acknowledgments(std::chrono::milliseconds(10000));
    nav_.wait_for_acknowledgments(std::chrono::milliseconds(10000));
    stop_status_thread();
    send_statuses(true);
    const auto deadline = std::chrono::steady_clock::now() + end_wait;
    bool said = false;
    for (;;) {
      bool all = triax_.matched_subscribers() > 0 && nav_.matched_subscribers() > 0;
      for (const auto& src : sources_) all = all && src.writer->matched_subscribers() > 0;
      if (all) {
        all = triax_.wait_for_acknowledgments(std::chrono::milliseconds(200)) &&
              nav_.wait_for_acknowledgments(std::chrono::milliseconds(200));
        for (const auto& src : sources_) all = all && src.writer->wait_for_acknowledgments(std::chrono::milliseconds(200));
      }
      if (all) return true;
      if (std::chrono::steady_clock::now() >= deadline) return false;
      if (!said) {
        said = true;
        std::fprintf(stderr,
                     "auvgrav simulate: the end of the stream is not acknowledged by a subscriber (none matched on "
                     "every topic): waiting up to %.1f s (--end-wait-s) for one to (re)join\n",
                     std::chrono::duration<double>(end_wait).count());
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  }
  std::uint64_t statuses_sent() const { return statuses_sent_.load(); }
  bool source_status_on() const { return !sources_.empty(); }
  std::uint64_t published() const { return triax_.stats().published + nav_.stats().published; }
  /// Published while no subscriber was matched (WriterStats::unmatched), per stream.
  std::uint64_t triax_unmatched() const { return triax_.stats().unmatched; }
  std::uint64_t triax_published() const { return triax_.stats().published; }
  std::uint64_t nav_published() const { return nav_.stats().published; }
  std::uint64_t nav_unmatched() const { return nav_.stats().unmatched; }
  std::uint64_t failed() const { return failed_; }
  std::uint64_t retries() const { return retries_; }
  std::uint64_t nav_withheld() const { return nav_withheld_; }
  /// --nav-outage-s FROM,TO: navigation samples in [FROM, TO) s after the first sample are not published.
  void set_nav_outage(double from_s, double to_s) {
    outage_from_s_ = from_s;
    outage_to_s_ = to_s;
  }

 private:
  // A reliable writer whose subscriber's bounded history is full refuses for a while (back-pressure):
  // the sample is offered again until accepted, for at most 60 s, so nothing is dropped silently; a
  // sample still refused then is counted as failed.
  template <typename W, typename S>
  void publish(W& w, const S& s) {
    for (int attempt = 0; attempt < 60; ++attempt) {
      if (w.publish(s)) {
        if constexpr (std::is_same_v<S, TriaxSample>) {
          triax_last_seq_.store(s.seq);
          triax_last_t_ns_.store(s.t_ns);
        } else {
          nav_last_t_ns_.store(s.t_ns);
        }
        return;
      }
      ++retries_;
    }
    ++failed_;
    ++(std::is_same_v<S, TriaxSample> ? triax_failed_ : nav_failed_);
  }
  std::atomic<std::uint64_t> triax_failed_{0}, nav_failed_{0};
  std::atomic<std::uint32_t> triax_last_seq_{0};
  std::atomic<std::int64_t> triax_last_t_ns_{0}, nav_last_t_ns_{0};

  struct Source {
    std::unique_ptr<io::SourceStatusWriter> writer;
    std::uint64_t id = 0;
    std::string name;
    bool triax = false, nav = false;
  };
  std::vector<Source> sources_;
  std::thread status_thread_;
  std::mutex status_m_;
  std::condition_variable status_cv_;
  bool status_stop_ = false;
  std::atomic<std::uint64_t> statuses_sent_{0};

  void add_source(io::DdsNode& node, bool triax, bool nav) {
    try {
      Source src{std::make_unique<io::SourceStatusWriter>(node), node.source_id(), node.participant_name(), triax, nav};
      sources_.push_back(std::move(src));
    } catch (const std::exception& e) {
      std::fprintf(stderr,
                   "auvgrav simulate: WARNING: %s: no source status (rt/auvgrav/source_status) for the %s stream: "
                   "a subscriber cannot count its tail if the link drops before the end\n",
                   e.what(), triax ? (nav ? "triax and nav" : "triax") : "nav");
    }
  }
  // A periodic status read while a sample is being written may count it before its seq/t_ns is stored: the
  // status then says one sample less than written (a lower bound, never more). The end-of-stream status is
  // sent after the last sample, exact.
  void send_statuses(bool end_of_stream) {
    const auto now_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                            std::chrono::system_clock::now().time_since_epoch()).count();
    const io::WriterStats ts = triax_.stats(), ns = nav_.stats();
    for (auto& src : sources_) {
      io::SourceStatusMsg m;
      m.t_ns = now_ns;
      m.source_id = src.id;
      m.source_name = src.name;
      m.end_of_stream = end_of_stream;
      m.has_triax = src.triax;
      m.has_nav = src.nav;
      if (src.triax) {
        m.triax_written = static_cast<std::int64_t>(ts.published);
        m.triax_unmatched = static_cast<std::int64_t>(ts.unmatched);
        m.triax_failed = static_cast<std::int64_t>(triax_failed_.load());
        m.triax_last_seq = triax_last_seq_.load();
        m.triax_last_t_ns = triax_last_t_ns_.load();
      }
      if (src.nav) {
        m.nav_written = static_cast<std::int64_t>(ns.published);
        m.nav_unmatched = static_cast<std::int64_t>(ns.unmatched);
        m.nav_failed = static_cast<std::int64_t>(nav_failed_.load());
        m.nav_last_t_ns = nav_last_t_ns_.load();
      }
      if (src.writer->publish(m)) ++statuses_sent_;
    }
  }
  // 1 Hz, from the first sample on (a status before any sample says nothing).
  void status_loop() {
    std::unique_lock<std::mutex> lock(status_m_);
    while (!status_cv_.wait_for(lock, std::chrono::seconds(1), [this] { return status_stop_; })) {
      lock.unlock();
      if (triax_.stats().published + nav_.stats().published > 0) send_statuses(false);
      lock.lock();
    }
  }
  void stop_status_thread() {
    {
      std::lock_guard<std::mutex> lock(status_m_);
      status_stop_ = true;
    }
    status_cv_.notify_all();
    if (status_thread_.joinable()) status_thread_.join();
  }
  std::uint64_t retries_ = 0;

  // --publish-from-s / --publish-until-s: only samples whose time since the mission's first sample is in
  // [from, until) are published (until 0 = to the end); the files (--out) still get everything.
  bool in_window(std::int64_t t_ns) {
    if (!have_first_) {
      have_first_ = true;
      first_ns_ = t_ns;
    }
    const double rel = static_cast<double>(t_ns - first_ns_) * 1e-9;
    return rel >= from_s_ && (until_s_ <= 0 || rel < until_s_);
  }
  bool in_nav_outage(std::int64_t t_ns) const {
    const double rel = static_cast<double>(t_ns - first_ns_) * 1e-9;
    return outage_to_s_ > outage_from_s_ && rel >= outage_from_s_ && rel < outage_to_s_;
  }
  double outage_from_s_ = 0, outage_to_s_ = 0;
  std::uint64_t nav_withheld_ = 0;
  bool have_first_ = false;
  std::int64_t first_ns_ = 0;

  void pace(std::int64_t t_ns) {
    if (speedup_ <= 0) return;  // max
    if (!started_) {
      started_ = true;
      t0_ns_ = t_ns;
      wall0_ = std::chrono::steady_clock::now();
      return;
    }
    const auto due = wall0_ + std::chrono::nanoseconds(static_cast<std::int64_t>(static_cast<double>(t_ns - t0_ns_) / speedup_));
    std::this_thread::sleep_until(due);
  }
  io::TriaxWriter triax_;
  io::NavWriter nav_;
  double speedup_;
  scenarios::SimulationSink* also_;
  double from_s_, until_s_;
  bool started_ = false;
  std::int64_t t0_ns_ = 0;
  std::chrono::steady_clock::time_point wall0_;
  std::uint64_t failed_ = 0;
};

double parse_rate(const std::string& r) {
  if (r == "max") return 0.0;
  if (r == "realtime") return 1.0;
  if (!r.empty() && r[0] == 'x') {
    char* end = nullptr;
    const double v = std::strtod(r.c_str() + 1, &end);
    if (end && *end == '\0' && v > 0 && std::isfinite(v)) return v;
  }
  throw UsageError("--rate: '" + r + "' is not realtime, max or xN (N > 0, e.g. x10)");
}

}  // namespace

void add_simulate(CLI::App& app, Context& ctx) {
  struct Opts {
    std::string scenario, out;
    std::optional<std::uint64_t> seed;
    std::vector<std::string> overrides;
    bool publish = false;
    std::string rate = "realtime";
    DdsOpts dds;
    std::string nav_security;
    double wait_s = 60;
    double publish_from_s = 0, publish_until_s = 0;
    std::string nav_outage;
    int backlog_samples = io::kInputBacklogDepth;
    std::string ready_file;
    double end_wait_s = 10;
  };
  auto o = std::make_shared<Opts>();
  auto* sub = app.add_subcommand("simulate", "Simulate a mission with known truth (triax, nav, ties, truth CSV files)");
  sub->add_option("scenario", o->scenario, "Scenario file (YAML; see scenarios/)")->required()->check(CLI::ExistingFile);
  sub->add_option("--out", o->out, "Output folder (created if missing); required unless --publish");
  sub->add_option("--seed", o->seed, "Random seed (overrides the scenario's)");
  sub->add_option("--set", o->overrides, "Override a scenario value, KEY=VALUE (dotted key, YAML value); repeatable");
  sub->add_flag("--publish", o->publish, "Also publish the triax and nav streams over DDS (rt/auvgrav/triax, rt/auvgrav/nav)");
  sub->add_option("--rate", o->rate, "With --publish: realtime, xN (N times faster) or max")->capture_default_str();
  add_dds_options(*sub, o->dds);
  sub->add_option("--nav-security", o->nav_security,
                  "With --publish: publish the navigation from a second participant with this DDS-Security role "
                  "folder (the nav computer's identity; --security is then the triax sensor's), as on a vehicle "
                  "where each has its own least-privilege permissions")
      ->check(CLI::ExistingDirectory);
  sub->add_option("--publish-from-s", o->publish_from_s,
                  "With --publish: publish only samples at least this long after the mission's first sample "
                  "(a publisher restarting mid-mission)")
      ->check(finite());
  sub->add_option("--publish-until-s", o->publish_until_s,
                  "With --publish: stop publishing samples this long after the first (0 = to the end)")
      ->check(finite());
  sub->add_option("--nav-outage-s", o->nav_outage,
                  "With --publish: FROM,TO — withhold the navigation samples in [FROM, TO) s after the first "
                  "sample (a navigation dropout on the wire; the files still get them)");
  sub->add_option("--backlog-samples", o->backlog_samples,
                  "With --publish: samples each writer keeps for a subscriber that restarts (TRANSIENT_LOCAL "
                  "history; also how far it may run ahead of a slow subscriber)")
      ->check(CLI::Range(1, 1000000))
      ->capture_default_str();
  sub->add_option("--end-wait-s", o->end_wait_s,
                  "With --publish: at the end, how long to wait for a subscriber to acknowledge the whole stream "
                  "and its end-of-stream mark (rt/auvgrav/source_status), also one that rejoins after a partition")
      ->check(CLI::Range(0.0, 86400.0))
      ->capture_default_str();
  sub->add_option("--wait-for-subscriber-s", o->wait_s, "With --publish: how long to wait for a subscriber")->check(finite());
  sub->add_option("--ready-file", o->ready_file,
                  "With --publish: create this file once both streams have a matched subscriber, just before the "
                  "first sample is published (a script starts what needs the stream running)");
  add_json_flag(*sub, ctx.json);
  sub->callback([o, &ctx] {
    if (o->out.empty() && !o->publish) throw UsageError("--out: required (unless --publish)");
    if (!o->ready_file.empty() && !o->publish) throw UsageError("--ready-file: needs --publish");
    if (!o->nav_security.empty() && o->dds.security.empty())
      throw UsageError("--nav-security: needs --security (the triax publisher's role folder)");
    const double speedup = parse_rate(o->rate);
    std::vector<std::string> overrides = o->overrides;
    if (o->seed) overrides.push_back("seed=" + std::to_string(*o->seed));
    const io::ScenarioFile file = io::load_scenario_file(o->scenario, overrides);
    const scenarios::Scenario& sc = file.scenario;
    scenarios::Simulator sim(sc);
    Progress progress("simulate " + sc.name);
    // Every file is written under a ".partial" name and renamed when the run is complete (staged_file.hpp).
    std::optional<io::StagedFile> resolved;
    std::optional<io::MissionCsvWriter> writer;
    if (!o->out.empty()) {
      std::filesystem::create_directories(o->out);
      resolved.emplace((std::filesystem::path(o->out) / "scenario.resolved.yaml").string());
      std::ofstream f(resolved->path());
      if (!f) throw std::runtime_error("cannot write '" + resolved->path() + "'");
      io::write_resolved_scenario(file, f);
      f.close();
      if (!f) throw std::runtime_error("write error on '" + resolved->path() + "'");
      writer.emplace(o->out, [&](double fr) { progress.update(fr); });
    }
    scenarios::SimulationStats st;
    std::uint64_t published = 0, failed = 0, retries = 0, nav_withheld = 0, triax_unmatched = 0, nav_unmatched = 0;
    std::uint64_t triax_published = 0, nav_published = 0, statuses_sent = 0;
    bool end_acknowledged = false, source_status_on = false;
    if (o->publish) {
      io::DdsNode node(dds_config(o->dds, "auvgrav-simulate"));
      std::optional<io::DdsNode> nav_node;
      if (!o->nav_security.empty()) {
        DdsOpts nav = o->dds;
        nav.security = o->nav_security;
        nav_node.emplace(dds_config(nav, "auvgrav-simulate-nav"));
      }
      io::WriterOptions wo;
      wo.backlog_depth = o->backlog_samples;
      PublishingSink pub(node, nav_node ? *nav_node : node, wo, speedup, writer ? &*writer : nullptr,
                         o->publish_from_s, o->publish_until_s);
      if (!o->nav_outage.empty()) {
        const auto w = parse_number_list(o->nav_outage, 2, "--nav-outage-s");
        pub.set_nav_outage(w[0], w[1]);
      }
      if (!pub.wait_for_subscriber(std::chrono::milliseconds(static_cast<std::int64_t>(o->wait_s * 1000))))
        throw std::runtime_error("no subscriber matched rt/auvgrav/triax and rt/auvgrav/nav on domain " +
                                 std::to_string(o->dds.domain_id) + " within " + std::to_string(o->wait_s) + " s" +
                                 (node.security_enabled()
                                      ? " (DDS-Security on: a subscriber needs a certificate of the same identity CA "
                                        "and permissions to subscribe; an unsecured one is not matched)"
                                      : ""));
      if (!o->ready_file.empty()) {
        std::ofstream ready(o->ready_file);
        ready << "matched\n";
        if (!ready.flush()) throw std::runtime_error("--ready-file: cannot write '" + o->ready_file + "'");
      }
      st = sim.run(pub);
      end_acknowledged = pub.finish(std::chrono::milliseconds(static_cast<std::int64_t>(o->end_wait_s * 1000)));
      statuses_sent = pub.statuses_sent();
      source_status_on = pub.source_status_on();
      if (!end_acknowledged)
        std::fprintf(stderr,
                     "auvgrav simulate: WARNING: no subscriber acknowledged the end of the stream within "
                     "--end-wait-s %.1f: what it did not receive is counted only from the last source status it got\n",
                     o->end_wait_s);
      published = pub.published();
      failed = pub.failed();
      retries = pub.retries();
      nav_withheld = pub.nav_withheld();
      triax_unmatched = pub.triax_unmatched();
      triax_published = pub.triax_published();
      nav_published = pub.nav_published();
      nav_unmatched = pub.nav_unmatched();
      if (triax_unmatched + nav_unmatched > 0) {
        std::fprintf(stderr,
                     "auvgrav simulate: WARNING: %llu triax and %llu nav samples were published while no "
                     "subscriber was matched (a partition or a subscriber restart): only the last "
                     "--backlog-samples %d of each stream can reach a subscriber that (re)joins\n",
                     static_cast<unsigned long long>(triax_unmatched), static_cast<unsigned long long>(nav_unmatched),
                     o->backlog_samples);
      }
    } else {
      // The simulation and the nav rows on this thread, the triax and truth rows on a second.
      scenarios::ThreadedSink threaded(*writer, 4096, 4, /*nav_on_caller=*/true);
      st = sim.run(threaded);
      threaded.finish();
    }
    if (writer) writer->close();
    if (resolved) resolved->commit();
    progress.finish();
    const double elapsed = progress.elapsed_s();
    ctx.report.add("scenario", sc.name);
    if (!o->out.empty()) ctx.report.add("out", o->out);
    ctx.report.add("seed", static_cast<double>(sc.seed));
    ctx.report.add("mission_duration_s", st.duration_s, "s");
    ctx.report.add("triax_samples", static_cast<double>(st.triax_samples));
    ctx.report.add("nav_samples", static_cast<double>(st.nav_samples));
    ctx.report.add("nav_dropouts", static_cast<double>(st.nav_dropouts));
    ctx.report.add("b1_change_since_bench_mgal_per_day", st.b1_change_mgal_per_day);
    ctx.report.add("settling_change_since_bench_mgal", st.settling_change_mgal);
    ctx.report.add("ties", static_cast<double>(st.ties));
    ctx.report.add("clipped_samples", static_cast<double>(st.clipped_samples));
    ctx.report.add("internal_steps", static_cast<double>(st.internal_steps));
    if (o->publish) {
      ctx.report.add("published", static_cast<double>(published));
      ctx.report.add("publish_retries", static_cast<double>(retries));
      ctx.report.add("publish_failed", static_cast<double>(failed));
      ctx.report.add("nav_withheld", static_cast<double>(nav_withheld));
      ctx.report.add("triax_published", static_cast<double>(triax_published));
      ctx.report.add("nav_published", static_cast<double>(nav_published));
      ctx.report.add("triax_published_unmatched", static_cast<double>(triax_unmatched));
      ctx.report.add("nav_published_unmatched", static_cast<double>(nav_unmatched));
      ctx.report.add("source_status", source_status_on ? 1.0 : 0.0);
      ctx.report.add("source_statuses_sent", static_cast<double>(statuses_sent));
      ctx.report.add("end_of_stream_acknowledged", end_acknowledged ? 1.0 : 0.0);
      if (failed > 0) ctx.exit_code = 1;
    }
    ctx.report.add("elapsed_s", elapsed, "s");
    ctx.report.add("internal_steps_per_s", elapsed > 0 ? static_cast<double>(st.internal_steps) / elapsed : 0.0);
  });
}

}  // namespace auvgrav::cli
