// DDS-Security (PKI-DH authentication, Access-Permissions, AES-GCM-GMAC) through DdsConfig::security,
// with a PKI made by io/dds/security/make_test_pki.sh: authenticated participants talk; an
// unauthenticated participant, or one certified by another CA, can neither read nor inject.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "auvgrav/io/dds/dds.hpp"
#include "dds_test_util.hpp"

using namespace std::chrono_literals;
using auvgrav::test::identical;
namespace fs = std::filesystem;

namespace auvgrav::io {
namespace {

fs::path g_pki;

class Pki : public ::testing::Environment {
 public:
  void SetUp() override {
    test::clean_shm_at_exit();
    g_pki = fs::temp_directory_path() / ("auvgrav_dds_pki_" + std::to_string(getpid()));
    fs::remove_all(g_pki);
    const std::string cmd = "sh '" + std::string(AUVGRAV_SOURCE_DIR) + "/io/dds/security/make_test_pki.sh' '" +
                            g_pki.string() + "' > /dev/null 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  }
  void TearDown() override { fs::remove_all(g_pki); }
};
const auto* const g_env = ::testing::AddGlobalTestEnvironment(new Pki);

DdsConfig plain(const std::string& name) {
  DdsConfig c;
  c.domain_id = test::test_domain(test::Suite::kSecurity);
  c.transport = DdsConfig::Transport::kUdpLoopback;
  c.participant_name = name;
  return c;
}

/// A secured participant: `who` is engine or sensor; `set` is "" (the test CA) or "rogue".
DdsConfig secured(const std::string& who, const std::string& set = "") {
  DdsConfig c = plain("auvgrav-" + who);
  const fs::path d = set.empty() ? g_pki : g_pki / set;
  c.security.identity_ca = (d / "ca_cert.pem").string();
  c.security.identity_certificate = (d / (who + "_cert.pem")).string();
  c.security.private_key = (d / (who + "_key.pem")).string();
  c.security.permissions_ca = (d / "ca_cert.pem").string();
  c.security.governance = (d / "governance.smime").string();
  c.security.permissions = (d / "permissions.smime").string();
  return c;
}

/// Publishes n samples (waiting for acks from the matched readers, if any) and returns how many
/// `sub` received within the time limit.
int publish_and_count(TriaxWriter& writer, InputSubscriber& sub, int n, std::chrono::milliseconds wait) {
  for (int i = 0; i < n; ++i) writer.publish(test::make_triax(static_cast<std::uint32_t>(i)));
  int got = 0;
  Input in;
  const auto deadline = std::chrono::steady_clock::now() + wait;
  while (got < n && std::chrono::steady_clock::now() < deadline && sub.poll(in, 100ms)) {
    if (in.is_triax() &&
        identical(std::get<TriaxSample>(in.sample), test::make_triax(static_cast<std::uint32_t>(got)))) {
      ++got;
    }
  }
  return got;
}

TEST(DdsSecurity, AuthenticatedParticipantsExchangeSamples) {
  DdsNode engine(secured("engine"));
  DdsNode sensor(secured("sensor"));
  InputSubscriber sub(engine);
  TriaxWriter writer(sensor);
  ASSERT_TRUE(writer.wait_for_matched(1, 15s)) << "secured participants did not match";
  ASSERT_TRUE(sub.wait_for_publishers(1, 0, 5s));
  EXPECT_EQ(publish_and_count(writer, sub, 20, 10s), 20);
}

TEST(DdsSecurity, AnUnauthenticatedParticipantCanNeitherReadNorInject) {
  DdsNode engine(secured("engine"));
  DdsNode sensor(secured("sensor"));
  DdsNode intruder(plain("intruder"));
  InputSubscriber engine_sub(engine);
  InputSubscriber intruder_sub(intruder);
  TriaxWriter sensor_writer(sensor);
  TriaxWriter intruder_writer(intruder);
  // The legitimate pair matches; give discovery time to (not) match the intruder as well.
  ASSERT_TRUE(sensor_writer.wait_for_matched(1, 15s));
  std::this_thread::sleep_for(2s);
  EXPECT_EQ(sensor_writer.matched_subscribers(), 1) << "the secured writer matched the intruder's reader";
  EXPECT_EQ(engine_sub.triax_publishers(), 1) << "the secured reader matched the intruder's writer";
  // The intruder's reader and writer match each other (both unsecured), but nothing secured.
  EXPECT_EQ(intruder_sub.triax_publishers(), 1);
  EXPECT_EQ(intruder_writer.matched_subscribers(), 1);

  // Reading: the secured stream reaches the engine, never the intruder.
  EXPECT_EQ(publish_and_count(sensor_writer, engine_sub, 20, 10s), 20);
  Input in;
  EXPECT_FALSE(intruder_sub.poll(in, 1s));
  EXPECT_EQ(intruder_sub.triax_stats().received, 0u);

  // Injecting: what the intruder publishes never reaches the engine.
  for (std::uint32_t i = 0; i < 20; ++i) intruder_writer.publish(test::make_triax(1000 + i));
  EXPECT_FALSE(engine_sub.poll(in, 1s));
  EXPECT_EQ(engine_sub.triax_stats().received, 20u);
}

TEST(DdsSecurity, AParticipantCertifiedByAnotherCaCanNeitherReadNorInject) {
  DdsNode engine(secured("engine"));
  DdsNode sensor(secured("sensor"));
  DdsNode rogue(secured("sensor", "rogue"));  // same names, same governance, wrong CA
  InputSubscriber engine_sub(engine);
  InputSubscriber rogue_sub(rogue);
  TriaxWriter sensor_writer(sensor);
  TriaxWriter rogue_writer(rogue);
  ASSERT_TRUE(sensor_writer.wait_for_matched(1, 15s));
  std::this_thread::sleep_for(2s);
  EXPECT_EQ(sensor_writer.matched_subscribers(), 1);
  EXPECT_EQ(engine_sub.triax_publishers(), 1);
  // The rogue's reader and writer match each other (same CA), but nothing of the real CA.
  EXPECT_EQ(rogue_sub.triax_publishers(), 1);
  EXPECT_EQ(rogue_writer.matched_subscribers(), 1);
  EXPECT_EQ(publish_and_count(sensor_writer, engine_sub, 20, 10s), 20);
  Input in;
  EXPECT_FALSE(rogue_sub.poll(in, 1s));
  for (std::uint32_t i = 0; i < 20; ++i) rogue_writer.publish(test::make_triax(2000 + i));
  EXPECT_FALSE(engine_sub.poll(in, 1s));
  EXPECT_EQ(engine_sub.triax_stats().received, 20u);
}

TEST(DdsSecurity, AMissingSecurityFileIsAConfigurationError) {
  DdsConfig c = secured("engine");
  c.security.private_key = (g_pki / "no_such_key.pem").string();
  try {
    DdsNode node(c);
    FAIL() << "accepted a missing key";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("private_key"), std::string::npos) << e.what();
  }
  // A file that exists but is not what it should be: Fast DDS refuses the participant.
  c = secured("engine");
  c.security.identity_certificate = (g_pki / "governance.xml").string();
  EXPECT_THROW(DdsNode node(c), std::runtime_error);
}

// --- Fast DDS XML profiles (DdsConfig::profiles_file / participant_profile) ---------------------------------

/// An XML profiles file with one participant profile named `name` (not the default profile: the XML stays
/// loaded in this process, and a default profile would change every later participant of these tests)
/// whose properties turn on security with the files of `set`.
std::string write_security_profile(const std::string& name, const DdsConfig& set) {
  const fs::path f = g_pki / (name + ".xml");
  const auto prop = [](const std::string& k, const std::string& v) {
    return "<property><name>" + k + "</name><value>" + v + "</value></property>\n";
  };
  const auto uri = [](const std::string& p) { return "file://" + fs::absolute(p).string(); };
  const auto& s = set.security;
  std::ofstream(f) << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
                      "<dds><profiles xmlns=\"http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles\">\n"
                      "<participant profile_name=\"" + name + "\"><rtps><propertiesPolicy><properties>\n" +
                          prop("dds.sec.auth.plugin", "builtin.PKI-DH") +
                          prop("dds.sec.auth.builtin.PKI-DH.identity_ca", uri(s.identity_ca)) +
                          prop("dds.sec.auth.builtin.PKI-DH.identity_certificate", uri(s.identity_certificate)) +
                          prop("dds.sec.auth.builtin.PKI-DH.private_key", uri(s.private_key)) +
                          prop("dds.sec.access.plugin", "builtin.Access-Permissions") +
                          prop("dds.sec.access.builtin.Access-Permissions.permissions_ca", uri(s.permissions_ca)) +
                          prop("dds.sec.access.builtin.Access-Permissions.governance", uri(s.governance)) +
                          prop("dds.sec.access.builtin.Access-Permissions.permissions", uri(s.permissions)) +
                          prop("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC") +
                          "</properties></propertiesPolicy></rtps></participant>\n</profiles></dds>\n";
  return f.string();
}

TEST(DdsProfiles, AnXmlParticipantProfileWithSecurityPropertiesIsHonoured) {
  DdsConfig c = plain("auvgrav-engine");
  c.profiles_file = write_security_profile("secure_engine", secured("engine"));
  c.participant_profile = "secure_engine";
  DdsNode engine(c);
  EXPECT_TRUE(engine.security_enabled());
  DdsNode sensor(secured("sensor"));
  DdsNode intruder(plain("intruder"));
  InputSubscriber sub(engine);
  TriaxWriter writer(sensor);
  TriaxWriter intruder_writer(intruder);
  ASSERT_TRUE(writer.wait_for_matched(1, 15s)) << "the profile's security did not authenticate the engine";
  std::this_thread::sleep_for(2s);
  EXPECT_EQ(intruder_writer.matched_subscribers(), 0) << "the secured-by-profile engine matched an unsecured writer";
  EXPECT_EQ(publish_and_count(writer, sub, 20, 10s), 20);
}

TEST(DdsProfiles, SecurityFilesInTheConfigReplaceTheProfiles) {
  // The profile says "rogue CA"; DdsConfig::security (what --security sets) says the test CA, and wins.
  DdsConfig c = secured("engine");
  c.profiles_file = write_security_profile("rogue_engine", secured("engine", "rogue"));
  c.participant_profile = "rogue_engine";
  DdsNode engine(c);
  EXPECT_TRUE(engine.security_enabled());
  DdsNode sensor(secured("sensor"));
  InputSubscriber sub(engine);
  TriaxWriter writer(sensor);
  ASSERT_TRUE(writer.wait_for_matched(1, 15s)) << "the profile's rogue identity was used instead of the config's";
  EXPECT_EQ(publish_and_count(writer, sub, 5, 10s), 5);
}

TEST(DdsProfiles, AMissingProfileOrAnUnreadableFileIsAConfigurationError) {
  DdsConfig c = plain("p");
  c.profiles_file = write_security_profile("some_profile", secured("engine"));
  c.participant_profile = "no_such_profile";
  try {
    DdsNode node(c);
    FAIL() << "accepted a missing profile";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_profile"), std::string::npos) << e.what();
  }
  c = plain("p");
  c.profiles_file = (g_pki / "ca_cert.pem").string();  // exists, not XML
  try {
    DdsNode node(c);
    FAIL() << "accepted a file that is not XML profiles";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("profiles_file"), std::string::npos) << e.what();
  }
  c.profiles_file = (g_pki / "no_such.xml").string();
  EXPECT_THROW(DdsNode node(c), std::invalid_argument);
}

TEST(DdsSecurityDir, ARoleFolderGivesTheSixFiles) {
  const fs::path d = g_pki / "role";
  fs::create_directories(d);
  for (const char* f : {"identity_ca.pem", "cert.pem", "key.pem", "permissions_ca.pem", "governance.p7s"})
    std::ofstream(d / f) << "x";
  try {
    (void)DdsSecurity::from_dir(d.string());
    FAIL() << "accepted a folder without permissions.p7s";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("permissions.p7s"), std::string::npos) << e.what();
  }
  std::ofstream(d / "permissions.p7s") << "x";
  const DdsSecurity s = DdsSecurity::from_dir(d.string());
  EXPECT_EQ(s.identity_certificate, (d / "cert.pem").string());
  EXPECT_EQ(s.permissions, (d / "permissions.p7s").string());
  EXPECT_TRUE(s.enabled());
}

}  // namespace
}  // namespace auvgrav::io
