// A subscriber built ONLY from the shipped IDL (tests/dds/idl_only_subscriber, configured and
// built by the fixture test dds.idl_only_subscriber.build) receives Telemetry from the project's
// publisher: what a user's own tool does. With DDS Security on the publisher's side, the same
// subscriber gets it with the shipped dds/config/cyclonedds-secure.xml (and an observer's
// credentials), and nothing without it.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>

#include "dds_test_support.hpp"

namespace adrc::test {
namespace {

using namespace std::chrono_literals;

TEST(IdlOnlySubscriber, ReceivesTelemetryFromTheProjectsPublisher) {
  const dds::BusConfig config = test_bus("idlonly");
  const std::string topic = config.topic_name<dds::Telemetry>();
  const std::string count = scaled_rate(1000);  // 2 s of samples
  Child subscriber({ADRC_IDL_ONLY_SUBSCRIBER, std::to_string(config.domain_id), topic, count, "30"},
                   temp_path("idl.out"), temp_path("idl.err"));
  Child publisher({ADRC_TEST_PUBLISHER, "--rate", scaled_rate(500), "--duration", "30",
                   "--wait-readers", "1", "--wait-timeout", "20", "--domain",
                   std::to_string(config.domain_id), "--topic-prefix", config.topic_prefix},
                  temp_path("ipub.out"), temp_path("ipub.err"));
  const int rc = subscriber.wait(60s);
  const std::string out = read_file(temp_path("idl.out"));
  EXPECT_EQ(rc, 0) << out << read_file(temp_path("idl.err")) << read_file(temp_path("ipub.err"));
  // Exit 0: at least `count` samples arrived, every one consistent with the publisher's pattern.
  EXPECT_NE(out.find("telemetry_subscriber: received "), std::string::npos) << out;
  EXPECT_NE(out.find(", 0 inconsistent"), std::string::npos) << out;
}

TEST(IdlOnlySubscriber, ReadsASecureBenchWithTheShippedSecureConfigurationOnly) {
  const dds::BusConfig config = test_bus("idlsec");
  const std::string topic = config.topic_name<dds::Telemetry>();
  const std::string creds = std::string(ADRC_TEST_SECURITY_DIR) + "/main";
  Child publisher({ADRC_TEST_PUBLISHER, "--rate", scaled_rate(200), "--duration", "30",
                   "--domain", std::to_string(config.domain_id), "--topic-prefix",
                   config.topic_prefix, "--dds-security", creds},
                  temp_path("spub.out"), temp_path("spub.err"));
  // Without the secure configuration: nothing (3 s).
  const RunResult plain =
      run({ADRC_IDL_ONLY_SUBSCRIBER, std::to_string(config.domain_id), topic, "1", "3"}, 30s);
  EXPECT_NE(plain.exit_code, 0) << plain.out;
  EXPECT_NE(plain.out.find("received 0 samples"), std::string::npos) << plain.out;
  // With it (after the loopback configuration), as a user would set it up.
  const std::string uri = std::getenv("CYCLONEDDS_URI");
  setenv("CYCLONEDDS_URI", (uri + ",file://" ADRC_DDS_SECURE_CONFIG).c_str(), 1);
  setenv("ADRC_DDS_SECURITY", creds.c_str(), 1);
  setenv("ADRC_DDS_ROLE", "observer", 1);
  const RunResult secure =
      run({ADRC_IDL_ONLY_SUBSCRIBER, std::to_string(config.domain_id), topic, "100", "20"}, 40s);
  setenv("CYCLONEDDS_URI", uri.c_str(), 1);
  EXPECT_EQ(secure.exit_code, 0) << secure.out << secure.err << read_file(temp_path("spub.err"));
  EXPECT_NE(secure.out.find(", 0 inconsistent"), std::string::npos) << secure.out;
}

}  // namespace
}  // namespace adrc::test
