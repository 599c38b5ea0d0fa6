// DDS-Security against `auvgrav live` itself (issue 11, finding 1). The real binaries: `auvgrav live
// --security engine`, the authorised publishers `auvgrav simulate --publish --security sensor --nav-security
// nav`, and participants of tests/dds_cli/security_peer.cpp (the library's own participant code with another
// security folder) as the authorised gravity monitor and as intruders. The PKI is made at test time by
// tools/make-dds-pki.sh, so no certificate in the tree can expire; the expired one ended 5 days ago.
//
// One live run serves every case (SecureLive::SetUpTestSuite, ~30 s): live, the authorised monitor and the
// authorised sensor and nav authenticate first; once the sensor and nav stream the dds_short mission (x100,
// ~17 s), the intruders start and run to the end, each trying to inject triax (and nav) samples and to read
// gravity. Then:
//   * live received exactly the simulator's samples (any injected one would be one too many) from one
//     triax writer, and the authorised monitor received every gravity output;
//   * no intruder's writer was ever matched by a reader, nor its gravity reader by a writer, and it
//     received no gravity.
// The intruders: no security at all; certificates from another CA (same names, a sensor and a monitor with
// that CA's permissions); an expired certificate of
// the right CA, valid from 9 to 5 days ago (a sensor and a monitor whose own clock is set 7 days back with
// auvgrav_security_peer --clock-offset-s, so that its own Fast DDS accepts the certificate and live has to
// refuse it; at the real time Fast DDS refuses to create the participant, checked too; the PKI is backdated
// 10 days, make-dds-pki.sh --not-before, so that the CAs and live's certificate were valid then, so the
// refusal is live's); a valid nav certificate whose signed
// permissions lack the triax and gravity topics (the local access control refuses the endpoints); the same
// nav certificate with permissions granting everything, signed by another permissions CA (its local checks
// pass; live refuses the forged permissions).
// Then a second, short run: live secured through a Fast DDS XML profile (FASTRTPS_DEFAULT_PROFILES_FILE,
// no --security), so an unauthenticated publisher is not matched (the reproduction), the
// authorised one is.
#include "run_cli.hpp"
#include "../support/dds_domain.hpp"
#include "../support/files.hpp"

#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <thread>
#include <vector>

using auvgrav::test::CliResult;
using auvgrav::test::run_cli;
using auvgrav::test::slurp;
using nlohmann::json;
namespace fs = std::filesystem;
using namespace std::chrono_literals;

namespace {

const std::string kSource = AUVGRAV_SOURCE_DIR;
const std::string kScenario = kSource + "/tests/data/scenarios/dds_short.yaml";
const std::string kPkiTool = kSource + "/tools/make-dds-pki.sh";

// A domain id of the dds_cli range (200..224; ../support/dds_domain.hpp); the PKI's governance and
// permissions cover exactly that range.
int domain(int offset) { return auvgrav::test::reserved_dds_domain(200, 224, 100 + offset); }

/// A child process with stdout and stderr to files.
class Proc {
 public:
  Proc(const std::vector<std::string>& args, const fs::path& out, const fs::path& err,
       const std::map<std::string, std::string>& env = {})
      : out_(out), err_(err) {
    std::vector<std::string> copy = args;
    std::vector<char*> argv;
    for (auto& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    pid_ = fork();
    if (pid_ == 0) {
      const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int n = ::open("/dev/null", O_RDONLY);
      if (o >= 0) dup2(o, 1);
      if (e >= 0) dup2(e, 2);
      if (n >= 0) dup2(n, 0);
      for (const auto& [k, v] : env) ::setenv(k.c_str(), v.c_str(), 1);
      execvp(argv[0], argv.data());
      _exit(127);
    }
  }
  ~Proc() {
    if (pid_ > 0 && rc_ < 0) {
      ::kill(pid_, SIGKILL);
      wait();
    }
  }
  Proc(const Proc&) = delete;
  Proc& operator=(const Proc&) = delete;
  void terminate() const {
    if (pid_ > 0 && rc_ < 0) ::kill(pid_, SIGTERM);
  }
  /// Still running (not yet waited for, and waitpid says it has not exited).
  bool running() {
    if (pid_ <= 0 || rc_ >= 0) return false;
    int status = 0;
    if (::waitpid(pid_, &status, WNOHANG) != pid_) return true;
    rc_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    return false;
  }
  int wait() {
    if (pid_ > 0 && rc_ < 0) {
      int status = 0;
      ::waitpid(pid_, &status, 0);
      rc_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    }
    return rc_;
  }
  std::string out() const { return slurp(out_); }
  std::string err() const { return slurp(err_); }
  /// stdout as one JSON object (an object with "parse_error" if it is not one).
  json out_json() const {
    try {
      return json::parse(out());
    } catch (const std::exception& e) {
      return json{{"parse_error", e.what()}, {"stdout", out()}, {"stderr", err()}};
    }
  }

 private:
  pid_t pid_ = -1;
  int rc_ = -1;
  fs::path out_, err_;
};

bool sh(const std::string& cmd, std::string* why) {
  const int rc = std::system(cmd.c_str());
  if (rc != 0 && why) *why += "command failed (" + std::to_string(rc) + "): " + cmd + "\n";
  return rc == 0;
}

std::vector<std::string> peer(int dom, const std::string& security, std::vector<std::string> extra) {
  std::vector<std::string> a = {AUVGRAV_SECURITY_PEER, "--domain", std::to_string(dom), "--transport", "udp-loopback"};
  if (!security.empty()) {
    a.push_back("--security");
    a.push_back(security);
  }
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

std::vector<std::string> live_args(const std::string& out, int dom, std::vector<std::string> extra) {
  std::vector<std::string> a = {AUVGRAV_BIN,   "live",         "--out",       out,  "--domain-id", std::to_string(dom),
                                "--transport", "udp-loopback", "--idle-exit-s", "3", "--max-duration-s", "120",
                                "--json"};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

std::vector<std::string> publish_args(int dom, std::vector<std::string> extra, const std::string& rate = "max") {
  std::vector<std::string> a = {"simulate",    kScenario,      "--publish", "--rate", rate, "--domain-id",
                                std::to_string(dom), "--transport", "udp-loopback", "--json"};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

/// The last `n` characters of a file, for a setup failure's message.
std::string tail(const fs::path& f, std::size_t n = 1500) {
  const std::string s = slurp(f);
  return "--- " + f.filename().string() + " (last " + std::to_string(std::min(n, s.size())) + " of " +
         std::to_string(s.size()) + " bytes):\n" + (s.size() > n ? s.substr(s.size() - n) : s) + "\n";
}

bool wait_for_file(const fs::path& f, std::chrono::seconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (fs::exists(f)) return true;
    std::this_thread::sleep_for(100ms);
  }
  return false;
}

/// What the one secured live run produced (SecureLive::SetUpTestSuite).
struct World {
  std::unique_ptr<auvgrav::test::TempDir> dir;
  std::string setup_error;
  int live_rc = -1;
  json live;
  std::string live_err;
  CliResult sim;
  json sim_json;
  std::map<std::string, json> peers;  // by case name
  std::map<std::string, std::string> peer_err;
};
World* g_world = nullptr;

class SecureLive : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    g_world = new World;
    World& w = *g_world;
    w.dir = std::make_unique<auvgrav::test::TempDir>("dds_cli", "security");
    const fs::path d = w.dir->path;
    const std::string pki = (d / "pki").string(), rogue = (d / "rogue").string(), forged = (d / "forged").string();
    std::string& why = w.setup_error;
    // The PKI backdated 10 days (CAs and certificates valid from then), every certificate valid to 12 days
    // from now; the expired one from 9 to 5 days ago. Its intruder's clock is 7 days behind.
    const std::string tool = "bash '" + kPkiTool + "' --domains 200-224 --days 12 ";
    const auto stamp = [](int days_ago) {
      const std::time_t t = std::time(nullptr) - static_cast<std::time_t>(days_ago) * 86400;
      char b[32];
      std::strftime(b, sizeof b, "%Y%m%d%H%M%SZ", std::gmtime(&t));
      return std::string(b);
    };
    bool ok = sh(tool + "--not-before " + stamp(10) + " '" + pki + "' > /dev/null", &why) &&
              sh(tool + "--role sensor --dest '" + pki + "/expired' --not-before " + stamp(9) + " --not-after " +
                     stamp(5) + " '" + pki + "' > /dev/null",
                 &why) &&
              sh(tool + "--role monitor --dest '" + pki + "/expired_monitor' --not-before " + stamp(9) +
                     " --not-after " + stamp(5) + " '" + pki + "' > /dev/null",
                 &why) &&
              sh("bash '" + kPkiTool + "' --domains 200-224 --days 2 --role sensor '" + rogue + "' > /dev/null", &why) &&
              sh("bash '" + kPkiTool + "' --domains 200-224 --days 2 --role monitor '" + rogue + "' > /dev/null", &why);
    if (ok) {
      // The nav identity with permissions granting every auvgrav topic, signed by the rogue permissions CA.
      fs::create_directories(forged);
      for (const char* f : {"identity_ca.pem", "cert.pem", "key.pem"}) fs::copy_file(pki + "/nav/" + f, forged + "/" + f);
      fs::copy_file(rogue + "/ca/permissions_ca.pem", forged + "/permissions_ca.pem");
      fs::copy_file(rogue + "/sensor/governance.p7s", forged + "/governance.p7s");
      std::string perm = slurp(pki + "/nav/permissions.xml");
      const std::string from =
          "<publish><topics><topic>rt/auvgrav/nav</topic><topic>rt/auvgrav/source_status</topic></topics></publish>";
      const auto at = perm.find(from);
      ok = at != std::string::npos;
      if (!ok) why += "nav/permissions.xml has no '" + from + "'\n";
      if (ok) {
        perm.replace(at, from.size(),
                     "<publish><topics><topic>rt/auvgrav/*</topic></topics></publish>"
                     "<subscribe><topics><topic>rt/auvgrav/*</topic></topics></subscribe>");
        std::ofstream(forged + "/permissions.xml") << perm;
        ok = sh("openssl smime -sign -text -in '" + forged + "/permissions.xml' -out '" + forged +
                    "/permissions.p7s' -signer '" + rogue + "/ca/permissions_ca.pem' -inkey '" + rogue +
                    "/ca/permissions_ca_key.pem'",
                &why);
      }
    }
    if (!ok) return;

    const int dom = domain(0);
    Proc live(live_args((d / "live").string(), dom, {"--security", pki + "/engine"}), d / "live.out", d / "live.err");
    auto peer_proc = [&](const std::string& name, std::vector<std::string> args,
                         const std::map<std::string, std::string>& env = {}) {
      return std::make_unique<Proc>(args, d / (name + ".out"), d / (name + ".err"), env);
    };
    const std::vector<std::string> intrude = {"--publish-triax", "--read-gravity", "--duration-s", "150"};
    std::map<std::string, std::unique_ptr<Proc>> peers;
    // The authorised parties authenticate first: live, its gravity monitor, then the sensor and nav (the
    // intruders come after). With Debian's Fast DDS 2.9 an authorised participant that started together with
    // a crowd of failing intruders sometimes never completed its handshake with live (the monitor once in
    // CI, the sensor once under a load of 5: 60 s without a match); see the README's DDS-Security section.
    const auto t0 = std::chrono::steady_clock::now();
    const auto at = [&t0] {
      const std::chrono::duration<double> e = std::chrono::steady_clock::now() - t0;
      char b[32];
      std::snprintf(b, sizeof b, "%.1f s", e.count());
      return std::string(b);
    };
    peers["monitor"] = peer_proc(
        "monitor", peer(dom, pki + "/monitor", {"--read-gravity", "--ready-file", (d / "monitor.ready").string(),
                                                "--duration-s", "150"}));
    if (!wait_for_file(d / "monitor.ready", 90s)) {
      why += "the monitor never matched live's gravity writer (" + at() + ")\n" + tail(d / "live.err") +
             tail(d / "monitor.err");
      return;
    }
    std::printf("security_live_test: monitor matched live after %s\n", at().c_str());
    // x100: the 29-minute mission streams for ~17 s, so the intruders started below try while it flows.
    std::vector<std::string> sim_args = publish_args(
        dom,
        {"--security", pki + "/sensor", "--nav-security", pki + "/nav", "--wait-for-subscriber-s", "90",
         "--ready-file", (d / "sim.ready").string()},
        "x100");
    sim_args.insert(sim_args.begin(), AUVGRAV_BIN);
    Proc sim(sim_args, d / "sim.out", d / "sim.err");
    if (!wait_for_file(d / "sim.ready", 95s)) {
      why += "the authorised sensor and nav never matched live (" + at() + ")\n" + tail(d / "live.err") +
             tail(d / "sim.err");
      return;
    }
    std::printf("security_live_test: sensor and nav matched live after %s\n", at().c_str());

    auto all = intrude;
    all.push_back("--publish-nav");
    peers["unauthenticated"] = peer_proc("unauthenticated", peer(dom, "", all));
    // Another CA with the same names: its sensor tries to inject, its monitor to read.
    peers["wrong_ca"] = peer_proc("wrong_ca", peer(dom, rogue + "/sensor", {"--publish-triax", "--duration-s", "150"}));
    peers["wrong_ca_monitor"] =
        peer_proc("wrong_ca_monitor", peer(dom, rogue + "/monitor", {"--read-gravity", "--duration-s", "150"}));
    {
      // Its own clock says 7 days ago, inside the certificate's validity: its Fast DDS accepts the certificate.
      const std::string back = std::to_string(-7 * 86400);
      peers["expired"] = peer_proc(
          "expired", peer(dom, pki + "/expired", {"--publish-triax", "--duration-s", "150", "--clock-offset-s", back}));
      peers["expired_monitor"] = peer_proc(
          "expired_monitor",
          peer(dom, pki + "/expired_monitor", {"--read-gravity", "--duration-s", "150", "--clock-offset-s", back}));
    }
    peers["expired_local"] = peer_proc("expired_local", peer(dom, pki + "/expired", {"--publish-triax", "--duration-s", "1"}));
    peers["lacks_topic"] = peer_proc("lacks_topic", peer(dom, pki + "/nav", intrude));
    peers["forged_permissions"] = peer_proc("forged_permissions", peer(dom, forged, all));
    // The intruders must be on the wire while the stream flows, or the injection cases prove nothing.
    std::this_thread::sleep_for(3s);
    if (!sim.running())
      why += "the authorised stream ended within 3 s of the intruders' start (" + at() +
             "): they never tried while it flowed\n";
    w.sim.exit_code = sim.wait();
    w.sim.out = sim.out();
    w.sim.err = sim.err();
    std::printf("security_live_test: the stream ended after %s\n", at().c_str());
    try {
      w.sim_json = w.sim.json();
    } catch (const std::exception& e) {
      why += std::string("simulate printed no JSON: ") + e.what() + "\n" + w.sim.err;
    }
    w.live_rc = live.wait();
    w.live = live.out_json();
    w.live_err = live.err();
    for (auto& [name, p] : peers) p->terminate();
    for (auto& [name, p] : peers) {
      p->wait();
      w.peers[name] = p->out_json();
      w.peer_err[name] = p->err();
    }
  }
  static void TearDownTestSuite() {
    delete g_world;
    g_world = nullptr;
  }
  void SetUp() override { ASSERT_TRUE(g_world->setup_error.empty()) << g_world->setup_error; }

  /// An intruder that was on the wire: its endpoints existed, it published, and nothing matched it.
  enum Endpoints { kTriax = 1, kNav = 2, kGravity = 4 };
  static void expect_shut_out(const std::string& name, int endpoints) {
    const json& p = g_world->peers.at(name);
    SCOPED_TRACE(name + ": " + p.dump());
    ASSERT_EQ(p.value("participant", ""), "ok") << g_world->peer_err.at(name);
    EXPECT_EQ(p.value("security_enabled", true), name != "unauthenticated");
    for (const auto& [bit, topic] : {std::pair<int, std::string>{kTriax, "triax"}, {kNav, "nav"}}) {
      if (!(endpoints & bit)) continue;
      EXPECT_EQ(p.value(topic + "_endpoint", ""), "ok");
      EXPECT_GT(p.value(topic + "_published", 0), 100) << "it did not really try to inject " << topic;
      EXPECT_EQ(p.value(topic + "_max_matched", -1), 0) << "live's " << topic << " reader matched the intruder's writer";
    }
    if (endpoints & kGravity) {
      EXPECT_EQ(p.value("gravity_endpoint", ""), "ok");
      EXPECT_EQ(p.value("gravity_max_publishers", -1), 0) << "live's gravity writer matched the intruder's reader";
      EXPECT_EQ(p.value("gravity_received", -1), 0);
    }
  }
  /// live took exactly the authorised stream from exactly one triax writer.
  static void expect_live_took_only_the_authorised_stream() {
    const World& w = *g_world;
    SCOPED_TRACE("live: " + w.live.dump() + "\n" + w.live_err + "\nsimulate: " + w.sim.out + w.sim.err);
    ASSERT_EQ(w.sim.exit_code, 0);
    ASSERT_EQ(w.live_rc, 0);
    EXPECT_EQ(w.live.value("triax_received", -1.0), w.sim_json.value("triax_samples", -2.0));
    EXPECT_EQ(w.live.value("nav_received", -1.0), w.sim_json.value("nav_samples", -2.0));
    EXPECT_EQ(w.live.value("max_triax_publishers", -1.0), 1.0);
  }
};

TEST_F(SecureLive, AuthorisedSensorAndNavDeliverEverySampleAndTheMonitorReadsEveryOutput) {
  const World& w = *g_world;
  expect_live_took_only_the_authorised_stream();
  EXPECT_EQ(w.sim_json.value("publish_failed", -1.0), 0.0);
  EXPECT_EQ(w.sim_json.value("published", -1.0),
            w.sim_json.value("triax_samples", 0.0) + w.sim_json.value("nav_samples", 0.0));
  EXPECT_GT(w.sim_json.value("triax_samples", 0.0), 1000.0);
  EXPECT_EQ(w.live.value("triax_lost", -1.0), 0.0);
  EXPECT_EQ(w.live.value("nav_lost", -1.0), 0.0);
  const json& m = w.peers.at("monitor");
  SCOPED_TRACE("monitor: " + m.dump() + "\n" + w.peer_err.at("monitor"));
  EXPECT_EQ(m.value("security_enabled", false), true);
  EXPECT_EQ(m.value("gravity_endpoint", ""), "ok");
  EXPECT_GT(w.live.value("outputs", 0.0), 50.0);
  EXPECT_EQ(m.value("gravity_received", -1.0), w.live.value("outputs", -2.0));
}

TEST_F(SecureLive, AnUnauthenticatedParticipantCanNeitherInjectNorRead) {
  expect_shut_out("unauthenticated", kTriax | kNav | kGravity);
  expect_live_took_only_the_authorised_stream();
}

TEST_F(SecureLive, ACertificateFromAnotherCaCanNeitherInjectNorRead) {
  expect_shut_out("wrong_ca", kTriax);
  expect_shut_out("wrong_ca_monitor", kGravity);
  expect_live_took_only_the_authorised_stream();
}

TEST_F(SecureLive, AnExpiredCertificateCanNeitherInjectNorRead) {
  // Fast DDS refuses to create a participant with its own expired certificate...
  const json& local = g_world->peers.at("expired_local");
  EXPECT_EQ(local.value("participant", ""), "refused") << local.dump();
  // ...so the intruder that gets on the wire is one whose clock is wrong: live must refuse it itself.
  expect_shut_out("expired", kTriax);
  expect_shut_out("expired_monitor", kGravity);
  expect_live_took_only_the_authorised_stream();
}

TEST_F(SecureLive, PermissionsWithoutTheTopicRefuseTheEndpoints) {
  // The nav computer's genuine identity: its signed permissions publish rt/auvgrav/nav (and its source status) only.
  const json& p = g_world->peers.at("lacks_topic");
  SCOPED_TRACE(p.dump());
  ASSERT_EQ(p.value("participant", ""), "ok");
  EXPECT_EQ(p.value("security_enabled", false), true);
  EXPECT_EQ(p.value("triax_endpoint", ""), "refused");
  EXPECT_NE(p.value("triax_error", "").find("permissions"), std::string::npos);
  EXPECT_EQ(p.value("gravity_endpoint", ""), "refused");
  expect_live_took_only_the_authorised_stream();
}

TEST_F(SecureLive, ForgedPermissionsForTheTopicCanNeitherInjectNorRead) {
  // The same identity with permissions granting everything, signed by another permissions CA: its own
  // Fast DDS accepts them, live does not.
  expect_shut_out("forged_permissions", kTriax | kNav | kGravity);
  expect_live_took_only_the_authorised_stream();
}

TEST(SecureLiveCli, ABadSecurityFolderOrProfileIsAUsageError) {
  auvgrav::test::TempDir d("dds_cli", "security_usage");
  fs::create_directories(d.path / "role");
  std::ofstream(d.path / "role" / "cert.pem") << "x";
  CliResult r = run_cli({"live", "--out", d / "live", "--security", d / "role"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("identity_ca.pem"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());
  r = run_cli({"simulate", kScenario, "--publish", "--nav-security", d / "role"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--nav-security"), std::string::npos) << r.err;
  std::ofstream(d.path / "profile.xml") << "<?xml version=\"1.0\"?><dds><profiles "
                                           "xmlns=\"http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles\">"
                                           "<participant profile_name=\"a\"><rtps/></participant></profiles></dds>";
  r = run_cli({"live", "--out", d / "live", "--dds-profile", d / "profile.xml", "--dds-participant-profile", "nosuch",
               "--max-duration-s", "1"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("nosuch"), std::string::npos) << r.err;
}

TEST(SecureLiveXmlProfile, LiveSecuredByTheDefaultProfileFileRefusesAnUnauthenticatedPublisher) {
  auvgrav::test::TempDir d("dds_cli", "security_xml");
  std::string why;
  ASSERT_TRUE(sh("bash '" + kPkiTool + "' --domains 200-224 --days 2 '" + (d / "pki") + "' > /dev/null", &why)) << why;
  const std::string e = d / "pki/engine";
  std::ofstream(d.path / "secure.xml")
      << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
         "<dds><profiles xmlns=\"http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles\">\n"
         " <participant profile_name=\"secure_engine\" is_default_profile=\"true\"><rtps><propertiesPolicy><properties>\n"
         "  <property><name>dds.sec.auth.plugin</name><value>builtin.PKI-DH</value></property>\n"
         "  <property><name>dds.sec.auth.builtin.PKI-DH.identity_ca</name><value>file://" + e + "/identity_ca.pem</value></property>\n"
         "  <property><name>dds.sec.auth.builtin.PKI-DH.identity_certificate</name><value>file://" + e + "/cert.pem</value></property>\n"
         "  <property><name>dds.sec.auth.builtin.PKI-DH.private_key</name><value>file://" + e + "/key.pem</value></property>\n"
         "  <property><name>dds.sec.access.plugin</name><value>builtin.Access-Permissions</value></property>\n"
         "  <property><name>dds.sec.access.builtin.Access-Permissions.permissions_ca</name><value>file://" + e + "/permissions_ca.pem</value></property>\n"
         "  <property><name>dds.sec.access.builtin.Access-Permissions.governance</name><value>file://" + e + "/governance.p7s</value></property>\n"
         "  <property><name>dds.sec.access.builtin.Access-Permissions.permissions</name><value>file://" + e + "/permissions.p7s</value></property>\n"
         "  <property><name>dds.sec.crypto.plugin</name><value>builtin.AES-GCM-GMAC</value></property>\n"
         " </properties></propertiesPolicy></rtps></participant>\n"
         "</profiles></dds>\n";
  const int dom = domain(1);
  Proc live(live_args(d / "live", dom, {}), d.path / "live.out", d.path / "live.err",
            {{"FASTRTPS_DEFAULT_PROFILES_FILE", d / "secure.xml"}});
  // The reproduction: an unauthenticated `simulate --publish` against a live given a security profile.
  const CliResult intruder = run_cli(publish_args(dom, {"--wait-for-subscriber-s", "8", "--publish-until-s", "120"}));
  EXPECT_EQ(intruder.exit_code, 1) << intruder.out << intruder.err;
  EXPECT_NE(intruder.err.find("no subscriber matched"), std::string::npos) << intruder.err;
  const CliResult ok = run_cli(publish_args(dom, {"--security", d / "pki/sensor", "--nav-security", d / "pki/nav",
                                                  "--wait-for-subscriber-s", "30", "--publish-until-s", "120"}));
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  ASSERT_EQ(live.wait(), 0) << live.err();
  const json l = live.out_json();
  const json s = ok.json();
  EXPECT_EQ(l.value("triax_received", -1.0) + l.value("nav_received", -1.0), s.value("published", -2.0)) << l.dump();
  EXPECT_GT(s.value("published", 0.0), 1000.0);
  EXPECT_EQ(l.value("max_triax_publishers", -1.0), 1.0);
}

}  // namespace
